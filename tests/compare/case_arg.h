/* case_arg.h -- the compare tests' command line: CASE [more...], the case read. */
#ifndef SX_CASE_ARG_H
#define SX_CASE_ARG_H

#include "mechanism.h"

#include <stdio.h>

/* Read argv[1] into *c; needs argc >= want + 1 (usage: the rest of the line). Returns
 * 0 on success, else the exit status (2 usage, 1 an unreadable case). */
static inline int sx_test_case_arg(int argc, char **argv, int want, const char *usage,
                                   sx_case *c)
{
    if (argc < want + 1) {
        fprintf(stderr, "usage: %s\n", usage);
        return 2;
    }
    char err[SX_ERRLEN];
    if (sx_case_read(argv[1], c, err, sizeof err) != SX_OK) {
        fprintf(stderr, "%s\n", err);
        return 1;
    }
    return 0;
}

#endif
