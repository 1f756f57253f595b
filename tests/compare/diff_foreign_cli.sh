#!/usr/bin/env bash
# diff_foreign_cli.sh BIN CASES_DIR -- `scissor-xval diff` on another tool's files as a
# user runs it: an analytic run of units-1 (1 ms) and one on a 0.5 ms grid; a foreign
# trajectory.csv made from the first (comment lines, spaces, theta and t swapped, an
# extra column, no hinges.csv or forces.csv, no summary.json). Checks the exit codes
# (0 pass, 1 fail, 2 bad input), the notes (missing and extra columns by file, the stop
# rows not compared), --require naming the missing columns, the one-line FILE:LINE
# error, the per-group floors and the grid options.
set -u
bin=$1
cases=$2
source "$(dirname "$0")/check_lib.sh"

"$bin" analytic "$cases/units-1.ini" -o "$tmp/ours" -q >/dev/null
{ cat "$cases/units-1.ini"; echo "sample_interval = 0.0005"; } >"$tmp/fine.ini"
"$bin" analytic "$tmp/fine.ini" -o "$tmp/fine" -q >/dev/null
mkdir -p "$tmp/f"
awk -F, 'NR == 1 { print "# from another tool"; print " theta , t , energy"; next }
         { printf " %s , %s , 1\n", $2, $1; if (NR % 50 == 0) print "" }' \
    "$tmp/ours/trajectory.csv" >"$tmp/f/trajectory.csv"

run() { # run EXPECTED_EXIT NAME ARGS...: output in $tmp/out, $tmp/err
    local want=$1 name=$2
    shift 2
    "$bin" diff "$@" >"$tmp/out" 2>"$tmp/err"
    local rc=$?
    check "$name: exit $rc, expected $want" test $rc = "$want"
    [ $rc = "$want" ] || cat "$tmp/out" "$tmp/err" >&2
}
# columns one run lacks fail the diff (exit 1), the message names the way out
run 1 "foreign theta, columns missing" "$tmp/ours" "$tmp/f"
check "missing columns: the summary says so" \
    grep -q "^FAIL: 0 of 1 columns out of tolerance; 451 matched rows (A 451 rows, B 451 rows); NOT COMPARED: 47 columns a run lacks$" "$tmp/out"
check "missing columns: --allow-missing named" grep -q "^not compared: 47 selected columns.*--allow-missing$" "$tmp/out"
run 0 "foreign theta, --allow-missing" "$tmp/ours" "$tmp/f" --allow-missing
check "one column compared" grep -q "^PASS: 0 of 1 columns" "$tmp/out"
check "missing listed by file" grep -q "^note: missing in $tmp/f: hinges.csv: all 30 columns" "$tmp/out"
check "extra listed" grep -q "^note: extra in $tmp/f.*trajectory.csv: energy" "$tmp/out"
check "stop rows not compared" grep -q "^stop: not compared (A flags its stop row, B flags none)" "$tmp/out"
run 0 "--columns theta" "$tmp/f" "$tmp/ours" --columns theta -q
run 1 "--columns theta,omega" "$tmp/f" "$tmp/ours" --columns theta,omega -q
run 2 "--require" "$tmp/f" "$tmp/ours" --require 'theta,*_x'
check "--require names them" grep -q "lacks i_11_x i_12_x j_11_x j_12_x k_1_x$" "$tmp/err"
# a bad cell: one line FILE:LINE: column 'X': what was expected
sed -i '30s/.*/ 1.5x , 0.029 , 1/' "$tmp/f/trajectory.csv"
run 2 "bad cell" "$tmp/ours" "$tmp/f"
check "FILE:LINE: column: expected" grep -qx "scissor-xval: diff .*: $tmp/f/trajectory.csv:30: column 'theta': expected a finite number, got '1.5x'" "$tmp/err"
check "one line" test "$(wc -l <"$tmp/err")" = 1
# grids: 0.5 ms against 1 ms
run 2 "0.5 ms vs 1 ms" "$tmp/ours" "$tmp/fine"
check "grid mismatch named" grep -q "grid mismatch" "$tmp/err"
run 0 "--common-times" "$tmp/fine" "$tmp/ours" --common-times --rel 1e-9 -q
run 0 "--common-times, 1 ms first" "$tmp/ours" "$tmp/fine" --common-times --rel 1e-9 -q
check "stop rows paired" grep -q "^stop: A t = " "$tmp/out"
run 0 "--interpolate" "$tmp/ours" "$tmp/fine" --interpolate --rel 1e-9
check "interp column" grep -q "interp$" "$tmp/out"
check "resampling noted" grep -q "^note: $tmp/fine resampled (GSL cspline) onto" "$tmp/out"
# floors per group: 1 ms against 0.5 ms differ by ~1e-12; --abs 0 --rel 0 fails, a
# position floor alone leaves theta failing, floors for every unit pass
run 1 "no tolerance" "$tmp/ours" "$tmp/fine" --common-times --abs 0 --rel 0 --floor 0 -q
run 0 "floors for every unit" "$tmp/ours" "$tmp/fine" --common-times --abs 0 --rel 0 \
    --floor 'rad=1e-6,rad/s=1e-6,rad/s^2=1e-6,s=1e-6,m=1e-6,m/s=1e-6,m/s^2=1e-6,N=1e-6,N m=1e-6' -q
run 1 "metres only" "$tmp/ours" "$tmp/fine" --common-times --abs 0 --rel 0 --floor m=1 --columns 'theta,*_x' -q
run 2 "bad group" "$tmp/ours" "$tmp/fine" --floor metres=1
check "bad group named" grep -q "^scissor-xval: --floor: 'metres' is no group" "$tmp/err"
run 0 "--peak" "$tmp/ours" "$tmp/fine" --common-times --peak --rel 1e-9 --floor N=1e-9

echo "diff_foreign_cli: $pass passed, $fail failed"
test $fail = 0 && test $pass -gt 0
