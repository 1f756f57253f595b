/* fuzz_linkage.c -- libFuzzer harness for the linkage-file reader. Any input must end in
 * SX_OK with a linkage that passes its structural checks, or in a one-line "NAME:..."
 * error with no linkage. */
#include "mechanism_linkage.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    sx_linkage *L = NULL;
    char err[SX_ERRLEN] = "";
    sx_status st = sx_linkage_parse_text("fuzz.ini", (const char *)data, size, &L, err, sizeof err);
    if (st == SX_OK) {
        char err2[SX_ERRLEN];
        if (L == NULL || sx_linkage_check(L, err2, sizeof err2) != SX_OK)
            abort(); /* accepted a linkage its own checks refuse */
    } else if (L != NULL || strncmp(err, "fuzz.ini:", 9) != 0 || strchr(err, '\n') != NULL) {
        abort(); /* every error names the file and is one line */
    }
    sx_linkage_destroy(L);
    return 0;
}
