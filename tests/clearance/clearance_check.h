/* clearance_check.h -- the assertion API of tests/sx_test.h (GSL style: quiet on
 * success, observed vs expected at full precision on failure), local to this folder
 * until the shared header is on the branch. */
#ifndef SX_CLEARANCE_CHECK_H
#define SX_CLEARANCE_CHECK_H

#include <math.h>
#include <stdarg.h>
#include <stdio.h>

static int check_passed = 0;
static int check_failed = 0;

static void check_report(int ok, const char *file, int line, const char *detail, const char *fmt,
                         va_list ap)
{
    if (ok) {
        check_passed++;
        return;
    }
    check_failed++;
    fprintf(stderr, "FAIL %s:%d: ", file, line);
    vfprintf(stderr, fmt, ap);
    fprintf(stderr, ": %s\n", detail);
}

/* |obs - exp| <= tol; NaN or Inf pass only when equal. */
static void sx_test_abs_at(double obs, double exp, double tol, const char *file, int line,
                           const char *fmt, ...) __attribute__((format(printf, 6, 7)));
static void sx_test_abs_at(double obs, double exp, double tol, const char *file, int line,
                           const char *fmt, ...)
{
    int ok = isfinite(obs) && isfinite(exp) ? fabs(obs - exp) <= tol : obs == exp;
    char detail[256];
    snprintf(detail, sizeof detail, "observed %.17g vs expected %.17g (abs tol %.3g, err %.3g)",
             obs, exp, tol, fabs(obs - exp));
    va_list ap;
    va_start(ap, fmt);
    check_report(ok, file, line, detail, fmt, ap);
    va_end(ap);
}

static void sx_test_true_at(int cond, const char *file, int line, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static void sx_test_true_at(int cond, const char *file, int line, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    check_report(cond, file, line, "condition is false", fmt, ap);
    va_end(ap);
}

#define sx_test_abs(obs, exp, tol, ...) sx_test_abs_at(obs, exp, tol, __FILE__, __LINE__, __VA_ARGS__)
#define sx_test_true(cond, ...) sx_test_true_at((cond), __FILE__, __LINE__, __VA_ARGS__)

static int sx_test_summary(const char *name)
{
    printf("%s: %d passed, %d failed\n", name, check_passed, check_failed);
    return check_failed == 0 && check_passed > 0 ? 0 : 1;
}

#endif
