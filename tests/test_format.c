/* test_format.c -- sx_format_double against glibc on special values, the decimal-notation
 * boundaries and half a million random values: every text reads back to the same double
 * (sign of zero included), and it has no more significant digits than the shortest
 * correctly rounded "%.{p}g" that reads back; with as many digits, the same digits. */
#include "mechanism.h"
#include "sx_test.h"

#include <ctype.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static int failures = 0, shorter = 0;

/* The significant digits of a decimal text: no sign, point, exponent, leading or
 * trailing zeros ("-0.00120e+05" -> "12"). */
static void significand(const char *text, char *out)
{
    size_t n = 0;
    for (const char *p = text; *p && *p != 'e' && *p != 'E'; p++) {
        if (isdigit((unsigned char)*p) && !(n == 0 && *p == '0')) {
            out[n++] = *p;
        }
    }
    while (n > 0 && out[n - 1] == '0') {
        n--;
    }
    out[n] = '\0';
}

static void check(double v)
{
    char text[SX_FORMAT_DOUBLE_MAX], ref[64], da[64], db[64];
    int n = sx_format_double(v, text, sizeof text);
    double back = n > 0 ? strtod(text, NULL) : NAN;
    int ok = n > 0 && (size_t)n == strlen(text) && memcmp(&back, &v, sizeof v) == 0;
    /* glibc's shortest correctly rounded text */
    int p = 15; /* most doubles need 16 or 17 digits: search up from 15, else down */
    snprintf(ref, sizeof ref, "%.*g", p, v);
    if (strtod(ref, NULL) == v) {
        while (p > 1) {
            snprintf(ref, sizeof ref, "%.*g", p - 1, v);
            if (strtod(ref, NULL) != v) {
                break;
            }
            p--;
        }
    } else {
        for (p = 16; p < 17; p++) {
            snprintf(ref, sizeof ref, "%.*g", p, v);
            if (strtod(ref, NULL) == v) {
                break;
            }
        }
    }
    snprintf(ref, sizeof ref, "%.*g", p, v);
    significand(text, da);
    significand(ref, db);
    size_t la = strlen(da), lb = strlen(db);
    if (ok && la < lb) {
        shorter++; /* a shorter decimal inside the rounding interval, not the nearest */
    } else if (ok && strcmp(da, db) != 0) {
        ok = 0;
    }
    if (!ok && failures++ < 20) {
        fprintf(stderr, "FAIL: %.17g: sx_format_double '%s', glibc shortest '%s'\n", v, text, ref);
    }
}

int main(void)
{
    const double special[] = {0.0, 1.0, 0.1, 0.5, 1e-5, 1e-4, 9.9999e-5, 0.0001, 1e16, 1e17,
                              9.999999999999999e16, 12345678901234567.0, 1e21, 1e300, 5e-324,
                              2.2250738585072014e-308, 1.7976931348623157e308,
                              3.141592653589793, 3.041592653589793, 0.1 + 0.2, 1.0 / 3.0,
                              -40.0, 8884.76, 1e100, 123e-20, 2.6753566300960827};
    for (size_t i = 0; i < sizeof special / sizeof special[0]; i++) {
        check(special[i]);
        check(-special[i]);
    }
    char text[SX_FORMAT_DOUBLE_MAX];
    sx_test_true(sx_format_double(NAN, text, sizeof text) > 0 && strstr(text, "nan") != NULL,
                 "NaN reads as nan: '%s'", text);
    sx_test_true(sx_format_double(-INFINITY, text, sizeof text) > 0 && strcmp(text, "-inf") == 0,
                 "-inf: '%s'", text);
    sx_test_true(sx_format_double(0.1, text, sizeof text) == 3 && strcmp(text, "0.1") == 0,
                 "0.1: '%s'", text);
    sx_test_true(sx_format_double(1.0, text, 16) == -1, "a buffer under %d is refused",
                 SX_FORMAT_DOUBLE_MAX);
    for (int e = -330; e <= 310; e++) {
        check(pow(10.0, e));
        check(nextafter(pow(10.0, e), 0.0));
        check(nextafter(pow(10.0, e), INFINITY));
        check(ldexp(1.0, e * 3)); /* powers of two: asymmetric rounding intervals */
    }
    uint64_t x = 0x9E3779B97F4A7C15ULL;
    for (int i = 0; i < 250000; i++) {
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
    sx_test_true(failures == 0, "%d values do not read back or differ from glibc", failures);
    printf("shorter than glibc's shortest correctly rounded text (and read back): %d\n", shorter);
    return sx_test_summary("test_format");
}
