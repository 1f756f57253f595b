// format.cc -- the number text of the CSV writers: the shortest decimal that reads back
// to the same double (Dragonbox, through Debian's libfmt), e.g. 2.675 where %.17g writes
// 2.6749999999999998. Exponent notation below 1e-4 and from 1e16 (as %g does), no -0.
// tests/test_format.c checks round trip, shortness and the special values.
#include <fmt/compile.h>
#include <fmt/format.h>

#include <cmath>
#include <cstring>

extern "C" int sx_format_double(double value, char *buf, int size);

extern "C" int sx_format_double(double value, char *buf, int size)
{
    if (size < 1) {
        return -1;
    }
    if (value == 0.0) {
        value = 0.0; // -0 is written as 0
    } else if (std::isnan(value)) {
        value = std::fabs(value); // "nan", never "-nan"
    }
    // into a local buffer through a plain pointer (fmt's fast path; format_to_n's
    // truncating iterator costs twice as much), at most 24 characters
    char text[32];
    const int n = static_cast<int>(fmt::format_to(text, FMT_COMPILE("{}"), value) - text);
    if (n >= size) {
        return -1;
    }
    std::memcpy(buf, text, static_cast<size_t>(n));
    buf[n] = '\0';
    return n;
}
