/* fuzz_case.c -- libFuzzer harness for the case-file reader. Any input must end in
 * SX_OK with a case that validates, or in a one-line "NAME:LINE: ..." error; a case
 * read must build as a linkage (sx_linkage_from_case) or be refused in one line naming
 * the file (a chain that cannot close at theta0). */
#include "mechanism_linkage_scissor.h"
#include "mechanism.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    sx_case c;
    char err[SX_ERRLEN] = "";
    sx_status st = sx_case_parse_text("fuzz.ini", (const char *)data, size, &c, err, sizeof err);
    if (st == SX_OK) {
        char err2[SX_ERRLEN];
        if (sx_case_validate(&c, err2, sizeof err2) != SX_OK) {
            abort(); /* accepted a case its own validator refuses */
        }
        sx_linkage *L = NULL;
        if (c.units <= 64 && sx_linkage_from_case(&c, &L, err2, sizeof err2) != SX_OK &&
            (strncmp(err2, "fuzz.ini: ", 10) != 0 || strchr(err2, '\n') != NULL)) {
            abort(); /* a refusal names the file, on one line */
        }
        sx_linkage_destroy(L);
    } else if (strncmp(err, "fuzz.ini:", 9) != 0 || strchr(err, '\n') != NULL) {
        abort(); /* every error names the file and is one line */
    }
    return 0;
}
