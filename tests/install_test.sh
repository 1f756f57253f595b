#!/usr/bin/env bash
# install_test.sh SOURCE_DIR BUILD_DIR -- the installed library: cmake --install BUILD_DIR
# into a temporary prefix; its layout (public headers only, under include/scissor_xval/;
# the CMake package; scissor_xval.pc; bin/ and libexec/); each public header compiles on
# its own; examples/downstream built against the prefix with find_package and with
# pkg-config, run on the paper case, and its t_stop and peak hinge force against the
# installed scissor-xval analytic's summary.json (jq). Prints "N passed, N failed".
set -u
src=$1
build=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
fail=0
check() { # check DESCRIPTION CONDITION...
    local what=$1
    shift
    if "$@"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: $what" >&2; fi
}
status() { "$@" >"$tmp/out" 2>"$tmp/err"; echo $?; }
prefix=$tmp/prefix
case_file=$src/data/cases/paper.ini

check "cmake --install exits 0" test "$(status cmake --install "$build" --prefix "$prefix")" = 0
inc=$prefix/include/scissor_xval
for h in mechanism.h analytic.h clearance.h compare.h sweep.h; do
    check "include/scissor_xval/$h installed" test -f "$inc/$h"
done
check "no private header installed" \
    test -z "$(find "$prefix/include" -name '*_internal.h' -o -name models.h -o -name commands.h \
        -o -name analytic_ic.h)"
check "no header outside include/scissor_xval/" \
    test -z "$(find "$prefix/include" -mindepth 1 -maxdepth 1 ! -name scissor_xval)"
check "the CMake package" test -f "$prefix/lib/cmake/scissor_xval/scissor_xvalConfig.cmake"
check "scissor_xval.pc" test -f "$prefix/lib/pkgconfig/scissor_xval.pc"
check "pkg-config --cflags: C flags only (no -std=c++)" test -z "$(PKG_CONFIG_PATH="$prefix/lib/pkgconfig" \
    pkg-config --cflags scissor_xval | grep -e -std=)"
check "bin/scissor-xval" test -x "$prefix/bin/scissor-xval"
check "the engine build under libexec/" test -x "$prefix/libexec/scissor-xval/scissor-xval-engines"
check "nothing but scissor-xval in bin/" test "$(ls "$prefix/bin")" = scissor-xval

# every public header on its own (its includes are the installed ones)
for h in "$inc"/*.h; do
    check "$(basename "$h") compiles alone" \
        cc -std=c17 -fsyntax-only -Wall -Wextra -Werror -I"$prefix/include" -x c \
        - <<<"#include <scissor_xval/$(basename "$h")>"
done

# the installed program, and the front end finding the installed engine build (a command
# it hands over: compare --help runs in scissor-xval-engines)
check "installed analytic exits 0" \
    test "$(status "$prefix/bin/scissor-xval" analytic "$case_file" -o "$tmp/analytic" -q)" = 0
check "installed compare --help runs (libexec)" \
    test "$(status "$prefix/bin/scissor-xval" compare --help)" = 0
check "compare --help printed its usage" grep -q "usage: scissor-xval compare" "$tmp/out"
want_t=$(jq -r '.stop.t' "$tmp/analytic/summary.json")
want_f=$(jq -r '.peak_force.magnitude' "$tmp/analytic/summary.json")
want_j=$(jq -r '.peak_force.joint' "$tmp/analytic/summary.json")

# example output: "t_stop T s" and "peak_hinge_force F N at JOINT, t = T s" (%.17g). The
# same double within cJSON's print: summary.json has 15 digits where they read back within
# DBL_EPSILON relative (cJSON's print_number: 8884.75993774253 for 8884.7599377425286).
same_numbers() {
    awk -v a="$1" -v b="$2" 'function abs(x) { return x < 0 ? -x : x }
        BEGIN { m = abs(a) > abs(b) ? abs(a) : abs(b)
                exit !(a != "" && b != "" && abs(a - b) <= m * 2.220446049250313e-16) }'
}
check_run() { # check_run HOW PROGRAM
    local how=$1 prog=$2
    check "$how: runs (exit 0)" test "$(status "$prog" "$case_file")" = 0
    local t f j
    t=$(awk '$1 == "t_stop" { print $2 }' "$tmp/out")
    f=$(awk '$1 == "peak_hinge_force" { print $2 }' "$tmp/out")
    j=$(awk '$1 == "peak_hinge_force" { sub(",", "", $5); print $5 }' "$tmp/out")
    check "$how: t_stop $t = summary's $want_t" same_numbers "$t" "$want_t"
    check "$how: peak force $f = summary's $want_f" same_numbers "$f" "$want_f"
    check "$how: peak at $j = summary's $want_j" test "$j" = "$want_j"
    check "$how: bad case exits 2" test "$(status "$prog" "$tmp/nosuch.ini")" = 2
}

# find_package
check "find_package: configure" test "$(status cmake -S "$src/examples/downstream" \
    -B "$tmp/cmake-build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release)" = 0 ||
    cat "$tmp/err" >&2
check "find_package: build" test "$(status cmake --build "$tmp/cmake-build")" = 0 ||
    cat "$tmp/out" "$tmp/err" >&2
check_run find_package "$tmp/cmake-build/peak_force"

# pkg-config (static libraries: --static), from a copy of the example's directory
cp -r "$src/examples/downstream" "$tmp/pc-build"
rm -rf "$tmp/pc-build/build"
check "pkg-config: make" test "$(status env PKG_CONFIG_PATH="$prefix/lib/pkgconfig" \
    make -C "$tmp/pc-build" peak_force)" = 0 || cat "$tmp/out" "$tmp/err" >&2
check_run pkg-config "$tmp/pc-build/peak_force"

# the installed compare holds every engine of this build: naming Simbody twice gets past
# "not built into this binary" to "named twice" (the front end's registry flavour stops
# at the first); linked by pkg-config's full line (every library in order)
cat >"$tmp/registry.c" <<'C'
#include <scissor_xval/compare.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
int main(int argc, char **argv)
{
    (void)argc;
    char err[SX_ERRLEN] = "";
    sx_case *c = malloc(sizeof *c);
    if (c == NULL || sx_case_read(argv[1], c, err, sizeof err) != SX_OK) {
        return 2;
    }
    sx_compare_study_options opt;
    sx_compare_study_default_options(&opt);
    opt.engine_count = 2;
    opt.engines_explicit = 1;
    snprintf(opt.engines[0], sizeof opt.engines[0], "%s", argv[2]);
    snprintf(opt.engines[1], sizeof opt.engines[1], "%s", argv[2]);
    sx_compare_study *s = NULL;
    sx_status st = sx_compare_study_run(c, &opt, &s, err, sizeof err);
    printf("%d %s\n", (int)st, err);
    sx_compare_study_destroy(s);
    free(c);
    return 0;
}
C
for engine in simbody mujoco; do
    [ -f "$prefix/lib/libsx_$engine.a" ] || continue
    check "registry: $engine program links" test "$(status env PKG_CONFIG_PATH="$prefix/lib/pkgconfig" \
        sh -c 'cc -std=c17 -o "$1" "$2" $(pkg-config --cflags --libs --static scissor_xval)' sh \
        "$tmp/registry" "$tmp/registry.c")" = 0 || cat "$tmp/err" >&2
    check "registry: $engine is built in" \
        grep -q "$engine named twice" <("$tmp/registry" "$src/data/cases/units-1.ini" "$engine")
done

echo "$pass passed, $fail failed"
test "$fail" = 0
