// format.cc -- fast "%.17g" for the CSV writers: double-conversion (Debian's
// libdouble-conversion, the converter used by V8 and others) configured to give exactly
// glibc's %.17g text, several times faster. tests/test_format.c checks the equality.
#include <double-conversion/double-conversion.h>

extern "C" int sx_format_g17(double value, char *buf, int size);

extern "C" int sx_format_g17(double value, char *buf, int size)
{
    using double_conversion::DoubleToStringConverter;
    using double_conversion::StringBuilder;
    // %g with precision 17: fixed notation for exponents -4..16, else d.ddde+XX with at
    // least two exponent digits; trailing zeros and a bare point removed.
    static const DoubleToStringConverter converter(
        DoubleToStringConverter::EMIT_POSITIVE_EXPONENT_SIGN |
            DoubleToStringConverter::NO_TRAILING_ZERO,
        "inf", "nan", 'e', 0, 0, 4, 0, 2);
    StringBuilder builder(buf, size);
    if (value != value) {
        // glibc prints the sign of a NaN: -nan
        builder.AddString(__builtin_signbit(value) ? "-nan" : "nan");
    } else if (!converter.ToPrecision(value, 17, &builder)) {
        return -1;
    }
    int n = builder.position();
    builder.Finalize();
    return n;
}
