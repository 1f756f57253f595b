/* test_sx_test.c -- the assertion header's rules (tests/sx_test.h), each case run and
 * its verdict read off the pass/fail counters: tolerances, NaN, infinities, bad
 * tolerances. The failures provoked here print their FAIL lines to /dev/null. */
#include "sx_test.h"

#include <stdio.h>
#include <stdlib.h>
#include <fcntl.h>
#include <unistd.h>

static int verdicts_wrong = 0;
static int quiet_fd = -1, saved_fd = -1;

/* stderr to /dev/null while a failure is provoked, and back */
static void silence(int on)
{
    fflush(stderr);
    if (on) {
        saved_fd = dup(2);
        dup2(quiet_fd, 2);
    } else {
        dup2(saved_fd, 2);
        close(saved_fd);
    }
}

static void expect(int passed, int want, const char *what)
{
    if (passed != want) {
        verdicts_wrong++;
        fprintf(stderr, "FAIL: %s %s, expected it to %s\n", what, passed ? "passed" : "failed",
                want ? "pass" : "fail");
    }
}

/* Run one check silenced and compare its verdict with `want`. */
#define VERDICT(want, what, check)                                                           \
    do {                                                                                     \
        int before_ = sx_test_passed_count;                                                  \
        silence(1);                                                                          \
        check;                                                                               \
        silence(0);                                                                          \
        expect(sx_test_passed_count > before_, want, what);                                  \
    } while (0)

int main(void)
{
    quiet_fd = open("/dev/null", O_WRONLY);
    if (quiet_fd < 0) {
        return 1;
    }
    VERDICT(1, "rel at the edge", sx_test_close(1.0 + 0x1p-20, 1.0, 0.0, 0x1p-20, "rel edge"));
    VERDICT(0, "rel over", sx_test_close(1.0 + 3e-9, 1.0, 0.0, 1e-9, "rel over"));
    VERDICT(0, "abs + rel |0|", sx_test_close(2e-9, 0.0, 1e-9, 1e-9, "abs+rel"));
    VERDICT(1, "abs + rel summed", sx_test_close(1.0 + 1.5e-9, 1.0, 1e-9, 1e-9, "abs+rel sum"));
    VERDICT(0, "rel against 0", sx_test_rel(1e-300, 0.0, 1e-3, "rel vs 0"));
    VERDICT(1, "rel 0 against 0", sx_test_rel(0.0, 0.0, 0.0, "rel 0 vs 0"));
    VERDICT(1, "abs at the edge", sx_test_abs(0.5, 0.0, 0.5, "abs edge"));
    VERDICT(0, "abs over", sx_test_abs(-0.6, 0.0, 0.5, "abs over"));
    VERDICT(0, "NaN against NaN", sx_test_abs(NAN, NAN, 1.0, "nan nan"));
    VERDICT(0, "NaN against a number", sx_test_rel(NAN, 1.0, 1.0, "nan"));
    VERDICT(0, "a number against NaN", sx_test_abs(1.0, NAN, 1.0, "vs nan"));
    VERDICT(1, "inf against inf", sx_test_abs(INFINITY, INFINITY, 0.0, "inf"));
    VERDICT(0, "-inf against inf", sx_test_rel(-INFINITY, INFINITY, 1.0, "-inf"));
    VERDICT(0, "finite against inf", sx_test_abs(1e308, INFINITY, 1e308, "big vs inf"));
    VERDICT(0, "infinite tolerance", sx_test_abs(1.0, 2.0, INFINITY, "inf tol"));
    VERDICT(0, "NaN tolerance", sx_test_abs(1.0, 1.0, NAN, "nan tol"));
    VERDICT(0, "negative tolerance", sx_test_rel(1.0, 1.0, -1e-9, "negative tol"));
    VERDICT(1, "a true condition", sx_test_true(1 == 1, "true"));
    VERDICT(0, "a false condition", sx_test_true(1 == 2, "false"));
    close(quiet_fd);

    /* every check above was counted once; the provoked failures are not this test's */
    const int total = sx_test_passed_count + sx_test_failed_count;
    const int ok = verdicts_wrong == 0 && total == 19;
    printf("test_sx_test: %d verdicts wrong, %d checks counted\n", verdicts_wrong, total);
    /* sx_test_summary of a program that checked nothing fails */
    sx_test_passed_count = sx_test_failed_count = 0;
    int empty = sx_test_summary("(nothing checked)");
    printf("test_sx_test: %s\n", ok && empty == 1 ? "ok" : "FAILED");
    return ok && empty == 1 ? 0 : 1;
}
