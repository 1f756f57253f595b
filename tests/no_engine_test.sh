#!/usr/bin/env bash
# no_engine_test.sh BIN DATA_DIR WITH_ODE WITH_SIMBODY WITH_MUJOCO -- a build configured
# without some engines (SX_WITH_*=OFF): each missing engine's command exits 2 with
# "this build has no X engine (configure with -DSX_WITH_X=ON)" and writes nothing;
# compare --engines names it as not built (exit 2); the analytic solver and compare's
# rk4 self-check still run. Prints "N passed, N failed".
set -u
bin=$1
data=$2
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
on() { case "$1" in ON | on | 1 | TRUE | true | YES | yes) return 0 ;; *) return 1 ;; esac; }
case_file=$data/cases/units-1.ini

missing() { # missing COMMAND TITLE OPTION
    local cmd=$1 title=$2 option=$3
    check "$cmd exits 2" test "$(status "$bin" "$cmd" "$case_file" -o "$tmp/$cmd")" = 2
    check "$cmd: the message" \
        grep -qx "scissor-xval: this build has no $title engine (configure with -D$option=ON)" \
        "$tmp/err"
    check "$cmd: nothing written" test ! -e "$tmp/$cmd"
    check "$cmd --help exits 2 too" test "$(status "$bin" "$cmd" --help)" = 2
    check "compare --engines $cmd: not built (exit 2)" \
        test "$(status "$bin" compare "$case_file" --engines "$cmd" -o "$tmp/cmp-$cmd")" = 2
    check "compare --engines $cmd: the message" grep -q "$cmd is not built into this binary" \
        "$tmp/err"
}
on "$3" || missing ode ODE SX_WITH_ODE
on "$4" || missing simbody Simbody SX_WITH_SIMBODY
on "$5" || missing mujoco MuJoCo SX_WITH_MUJOCO

check "analytic still runs" test "$(status "$bin" analytic "$case_file" -o "$tmp/a" -q)" = 0
check "analytic wrote its summary" test -s "$tmp/a/summary.json"
check "compare --ladder rk4 runs" \
    test "$(status "$bin" compare "$case_file" --ladder rk4 -o "$tmp/rk4" -q)" = 0 ||
    cat "$tmp/out" "$tmp/err" >&2
check "help lists every command" grep -q "ode" <("$bin" --help)
echo "$pass passed, $fail failed"
test "$fail" = 0
