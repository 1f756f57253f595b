/* sx_check.h -- assertions for the compare tests (GSL test/results.c style): quiet on
 * success, "observed vs expected" at full precision on failure, NaN/Inf explicit. */
#ifndef SX_CHECK_H
#define SX_CHECK_H

#include <math.h>
#include <stdio.h>

static int sx_check_failures = 0;

/* |observed - expected| <= abs_tol + rel_tol * |expected|; NaN never passes,
 * infinities pass only when equal. */
static inline void sx_check_close(double observed, double expected, double abs_tol,
                                  double rel_tol, const char *what, const char *file, int line)
{
    int ok;
    if (isnan(observed) || isnan(expected)) {
        ok = 0;
    } else if (isinf(observed) || isinf(expected)) {
        ok = observed == expected;
    } else {
        ok = fabs(observed - expected) <= abs_tol + rel_tol * fabs(expected);
    }
    if (!ok) {
        sx_check_failures++;
        fprintf(stderr, "%s:%d: FAIL %s: observed %.17g vs expected %.17g (abs %g, rel %g)\n",
                file, line, what, observed, expected, abs_tol, rel_tol);
    }
}

static inline void sx_check_true(int cond, const char *what, const char *file, int line)
{
    if (!cond) {
        sx_check_failures++;
        fprintf(stderr, "%s:%d: FAIL %s\n", file, line, what);
    }
}

#define SX_CHECK_CLOSE(obs, exp, abs_tol, rel_tol)                                       \
    sx_check_close((obs), (exp), (abs_tol), (rel_tol), #obs, __FILE__, __LINE__)
#define SX_CHECK(cond) sx_check_true((cond) != 0, #cond, __FILE__, __LINE__)

#endif
