/* sx_test.h -- GSL-style assertions (test/gsl_test.h): quiet on success, print
 * "observed vs expected" at full precision on failure, NaN/Inf/zero handled explicitly.
 * Each test program ends with `return sx_test_summary("name");`. */
#ifndef SX_TEST_H
#define SX_TEST_H

#include <math.h>
#include <stdarg.h>
#include <stdio.h>

static int sx_test_passed_count __attribute__((unused)) = 0;
static int sx_test_failed_count __attribute__((unused)) = 0;

static inline void sx_test_report(int ok, const char *file, int line, const char *fmt, va_list ap,
                                  const char *detail) __attribute__((format(printf, 4, 0)));
static inline void sx_test_report(int ok, const char *file, int line, const char *fmt, va_list ap,
                                  const char *detail)
{
    if (ok) {
        sx_test_passed_count++;
        return;
    }
    sx_test_failed_count++;
    fprintf(stderr, "FAIL %s:%d: ", file, line);
    vfprintf(stderr, fmt, ap);
    fprintf(stderr, ": %s\n", detail);
}

/* |obs - exp| <= tol |exp|; exp == 0 requires |obs| <= tol; NaN never passes unless
 * both are NaN; infinities must match exactly. */
static inline void sx_test_rel_at(double obs, double exp, double tol, const char *file, int line,
                           const char *fmt, ...) __attribute__((format(printf, 6, 7)));
static inline void sx_test_rel_at(double obs, double exp, double tol, const char *file, int line,
                           const char *fmt, ...)
{
    int ok;
    if (isnan(obs) || isnan(exp)) {
        ok = isnan(obs) && isnan(exp);
    } else if (isinf(obs) || isinf(exp)) {
        ok = obs == exp;
    } else if (exp == 0.0) {
        ok = fabs(obs) <= tol;
    } else {
        ok = fabs(obs - exp) <= tol * fabs(exp);
    }
    char detail[256];
    snprintf(detail, sizeof detail, "observed %.17g vs expected %.17g (rel tol %.3g, rel err %.3g)",
             obs, exp, tol, exp != 0.0 ? fabs(obs - exp) / fabs(exp) : fabs(obs));
    va_list ap;
    va_start(ap, fmt);
    sx_test_report(ok, file, line, fmt, ap, detail);
    va_end(ap);
}

/* |obs - exp| <= tol. */
static inline void sx_test_abs_at(double obs, double exp, double tol, const char *file, int line,
                           const char *fmt, ...) __attribute__((format(printf, 6, 7)));
static inline void sx_test_abs_at(double obs, double exp, double tol, const char *file, int line,
                           const char *fmt, ...)
{
    int ok = isfinite(obs) && isfinite(exp) ? fabs(obs - exp) <= tol : obs == exp;
    char detail[256];
    snprintf(detail, sizeof detail, "observed %.17g vs expected %.17g (abs tol %.3g, err %.3g)",
             obs, exp, tol, fabs(obs - exp));
    va_list ap;
    va_start(ap, fmt);
    sx_test_report(ok, file, line, fmt, ap, detail);
    va_end(ap);
}

static inline void sx_test_true_at(int cond, const char *file, int line, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static inline void sx_test_true_at(int cond, const char *file, int line, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    sx_test_report(cond, file, line, fmt, ap, "condition is false");
    va_end(ap);
}

#define sx_test_rel(obs, exp, tol, ...) sx_test_rel_at(obs, exp, tol, __FILE__, __LINE__, __VA_ARGS__)
#define sx_test_abs(obs, exp, tol, ...) sx_test_abs_at(obs, exp, tol, __FILE__, __LINE__, __VA_ARGS__)
#define sx_test_true(cond, ...) sx_test_true_at((cond), __FILE__, __LINE__, __VA_ARGS__)

/* Print the closing line and return the exit code. */
static inline int sx_test_summary(const char *name)
{
    printf("%s: %d passed, %d failed\n", name, sx_test_passed_count, sx_test_failed_count);
    return sx_test_failed_count == 0 && sx_test_passed_count > 0 ? 0 : 1;
}

#endif
