/* fuzz_sweep.c -- libFuzzer harness for the sweep-file reader. The input becomes a
 * sweep file in a scratch directory that also holds a valid base case "base.ini";
 * any input must give a sweep (whose cases 0 and last build) or a one-line error. */
#include "sweep.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static const char base_case[] =
    "[mechanism]\nunits = 4\npole_length = 0.5\npole_radius = 0.002\npole_mass = 1\n"
    "[load]\nslider_force = -40\n[initial]\ntheta = 3.0\n[run]\ntheta_stop = 0.1\n"
    "t_end = 10\n";

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static char dir[256], path[300];
    char err[SX_ERRLEN] = "";
    if (dir[0] == '\0') {
        const char *base = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
        snprintf(dir, sizeof dir, "%s/sx-fuzz-sweep-%d", base, (int)getpid());
        snprintf(path, sizeof path, "%s/sweep.ini", dir);
        if (sx_mkdir_p(dir, err, sizeof err) != SX_OK ||
            sx_write_file_atomic(dir, "base.ini", base_case, err, sizeof err) != SX_OK) {
            abort();
        }
    }
    FILE *f = fopen(path, "wb");
    if (f == NULL) {
        abort();
    }
    fwrite(data, 1, size, f);
    fclose(f);
    sx_sweep *s = NULL;
    sx_status st = sx_sweep_read(path, &s, err, sizeof err);
    if (st == SX_OK) {
        if (s->total < 1 || s->key_count < 1) {
            abort();
        }
        sx_case c;
        if (sx_sweep_case(s, s->total - 1, &c, err, sizeof err) != SX_OK) {
            abort(); /* read promised its last case is valid */
        }
    } else if (err[0] == '\0' || strchr(err, '\n') != NULL) {
        abort();
    }
    sx_sweep_destroy(s);
    return 0;
}
