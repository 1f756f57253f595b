/* sx_test_case.h -- the engines' tests' case loading: a case of data/cases by name
 * (SX_DATA_DIR is the test target's compile definition); a case that does not read
 * ends the test program (exit 1) with the case's message. */
#ifndef SX_TEST_CASE_H
#define SX_TEST_CASE_H

#include "mechanism.h"

#include <stdio.h>
#include <stdlib.h>

static inline void sx_test_load_case(const char *name, sx_case *c)
{
    char path[1024], err[SX_ERRLEN];
    snprintf(path, sizeof path, "%s/cases/%s", SX_DATA_DIR, name);
    if (sx_case_read(path, c, err, sizeof err) != SX_OK) {
        fprintf(stderr, "%s\n", err);
        exit(1);
    }
}

#endif
