/* simbody_test_util.h -- shared helpers of the Simbody tests: load a case, run it. */
#ifndef SX_SIMBODY_TEST_UTIL_H
#define SX_SIMBODY_TEST_UTIL_H

#include "simbodysim.h"
#include "sx_test.h"
#include "sx_test_case.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A Simbody run at the default options (accuracy `accuracy` if > 0); exits on failure. */
static sx_result *run_simbody(const sx_case *c, const sx_topology *topo, double accuracy,
                              sx_simbody_stats *s)
{
    sx_simbody_options o = sx_simbody_default_options();
    if (accuracy > 0.0) {
        o.accuracy = accuracy;
    }
    sx_result *r = sx_result_create(topo);
    char err[SX_ERRLEN];
    if (r == NULL || sx_simbody_run(c, topo, &o, r, s, err, sizeof err) != SX_OK) {
        fprintf(stderr, "simbody run failed: %s\n", err);
        exit(1);
    }
    return r;
}

#endif
