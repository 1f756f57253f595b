/* test_format.c -- sx_format_g17 against snprintf's "%.17g" on special values, the
 * decimal-notation boundaries and two million random values: every text reads back to
 * the same double, and it is glibc's text except on an exact decimal tie at the 17th
 * digit (double-conversion rounds ties away from zero, glibc to even: both texts are
 * the same number of digits, one unit apart in the last, and read back identically). */
#include "mechanism.h"
#include "sx_test.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static int mismatches = 0, ties = 0;

/* The same text but for the last digit, one unit apart. */
static int last_digit_tie(const char *a, const char *b)
{
    size_t n = strlen(a);
    if (n != strlen(b) || n == 0 || strncmp(a, b, n - 1) != 0) {
        return 0;
    }
    int d = b[n - 1] - a[n - 1];
    return d == 1 || d == -1;
}

static void check(double v)
{
    char a[64], b[64];
    snprintf(a, sizeof a, "%.17g", v);
    int n = sx_format_g17(v, b, sizeof b);
    int same = n >= 0 && (size_t)n == strlen(b) && strcmp(a, b) == 0;
    int reads_back = n >= 0 && strtod(b, NULL) == v && signbit(strtod(b, NULL)) == signbit(v);
    if (!same && reads_back && last_digit_tie(a, b)) {
        ties++;
        return;
    }
    if (!same || !reads_back) {
        if (mismatches++ < 20) {
            fprintf(stderr, "FAIL: %%.17g '%s' vs sx_format_g17 '%s'\n", a, b);
        }
    }
}

int main(void)
{
    const double special[] = {0.0, -0.0, 1.0, -1.0, 0.1, 0.5, 1e-5, 1e-4, 9.9999e-5, 0.0001,
                              1e16, 1e17, 9.999999999999999e16, 12345678901234567.0, 1e21, 1e300,
                              5e-324, 2.2250738585072014e-308, 1.7976931348623157e308,
                              3.141592653589793, 3.041592653589793, 0.1 + 0.2, 1.0 / 3.0,
                              -40.0, 8884.76, 1e100, 123e-20};
    for (size_t i = 0; i < sizeof special / sizeof special[0]; i++) {
        check(special[i]);
        check(-special[i]);
    }
    for (int e = -330; e <= 310; e++) {
        check(pow(10.0, e));
        check(nextafter(pow(10.0, e), 0.0));
        check(nextafter(pow(10.0, e), INFINITY));
    }
    uint64_t x = 0x9E3779B97F4A7C15ULL;
    for (int i = 0; i < 1000000; i++) {
        x ^= x << 13; /* xorshift64 */
        x ^= x >> 7;
        x ^= x << 17;
        double v;
        memcpy(&v, &x, sizeof v);
        if (isfinite(v)) {
            check(v);
        }
        check((double)(x >> 11) * 0x1.0p-53 * 1000.0 - 500.0); /* typical magnitudes */
    }
    sx_test_true(mismatches == 0, "%d values formatted differently from %%.17g", mismatches);
    printf("exact ties rounded differently from glibc (and read back identically): %d\n", ties);
    return sx_test_summary("test_format");
}
