// format.cc -- the CSV writers' number text: the shortest decimal that reads back to the
// same double, by fmt (Debian's libfmt, Dragonbox inside), with a compiled format
// string. tests/test_format.c checks the round trip and the length against glibc.
#include <fmt/compile.h>
#include <fmt/format.h>

extern "C" int sx_format_double(double value, char *buf, int size);

extern "C" int sx_format_double(double value, char *buf, int size)
{
    // the longest shortest text is 24 characters (-2.2250738585072014e-308)
    if (size < 32) { // SX_FORMAT_DOUBLE_MAX
        return -1;
    }
    char *end = fmt::format_to(buf, FMT_COMPILE("{}"), value);
    *end = '\0';
    return static_cast<int>(end - buf);
}
