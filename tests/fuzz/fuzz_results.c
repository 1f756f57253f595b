/* fuzz_results.c -- libFuzzer harness for the CSV reader used by diff: the input is
 * split at form feeds into trajectory.csv, hinges.csv and forces.csv of a scratch
 * directory, then read back. Any input must give a result or a one-line error. */
#include "mechanism.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static char dir[256];

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (dir[0] == '\0') {
        const char *base = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
        snprintf(dir, sizeof dir, "%s/sx-fuzz-results-%d", base, (int)getpid());
        char err[SX_ERRLEN];
        if (sx_mkdir_p(dir, err, sizeof err) != SX_OK) {
            abort();
        }
    }
    size_t start = 0;
    for (int i = 0; i < SX_RESULT_FILES; i++) {
        size_t end = start;
        while (end < size && data[end] != '\f') {
            end++;
        }
        char path[512];
        snprintf(path, sizeof path, "%s/%s", dir, sx_result_file_names[i]);
        FILE *f = fopen(path, "wb");
        if (f == NULL) {
            abort();
        }
        fwrite(data + start, 1, end - start, f);
        fclose(f);
        start = end < size ? end + 1 : end;
    }
    sx_result *r = NULL;
    sx_topology *topo = NULL;
    char err[SX_ERRLEN] = "";
    sx_status st = sx_result_read(dir, &r, &topo, err, sizeof err);
    if (st == SX_OK) {
        for (size_t k = 0; k < r->rows; k++) {
            if (k > 0 && !(r->t[k] > r->t[k - 1])) {
                abort(); /* times must increase */
            }
        }
    } else if (err[0] == '\0' || strchr(err, '\n') != NULL) {
        abort();
    }
    sx_result_destroy(r);
    sx_topology_destroy(topo);
    return 0;
}
