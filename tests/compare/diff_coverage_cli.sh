#!/usr/bin/env bash
# diff_coverage_cli.sh BIN CASES_DIR -- `scissor-xval diff` passes only what it compared
# as a user runs it on the paper case (4 units):
# - a foreign run that stops early (t = 0 .. 0.002 s): the reference's rows after its
#   end are not compared and fail the diff (exit 1, the summary says how many and where)
#   unless the comparison is narrowed (--t-max, --subset); --common-times and
#   --interpolate do not hide them;
# - a result of ours with hinges.csv cut to three columns, and a foreign forces.csv with
#   unit 1's columns only (refused before as "4 units, ... has 1", accepted by compare
#   --external): the columns one run lacks fail the diff, the message names
#   --allow-missing; with it (or --columns) the common columns pass; --units;
# - a --tolerances glob that matches no column: exit 2, FILE:LINE;
# - the static case (every velocity zero up to the integrator's noise): analytic vs ODE
#   passes --peak --rel 1e-3, a velocity 1e-2 m/s off still fails;
# - --csv: the shortest round-trip number text (0.0005, not 0.00050000000000000001).
set -u
bin=$1
cases=$2
source "$(dirname "$0")/check_lib.sh"

run() { # run EXPECTED_EXIT NAME ARGS...: output in $tmp/out, $tmp/err
    local want=$1 name=$2
    shift 2
    "$bin" diff "$@" >"$tmp/out" 2>"$tmp/err"
    local rc=$?
    check "$name: exit $rc, expected $want" test $rc = "$want"
    [ $rc = "$want" ] || cat "$tmp/out" "$tmp/err" >&2
}

p=$tmp/paper
"$bin" analytic "$cases/paper.ini" -o "$p" -q >/dev/null
rows=$(($(wc -l <"$p/trajectory.csv") - 1))

# --- 1. a foreign run that stops early
mkdir -p "$tmp/short"
head -4 "$p/trajectory.csv" | cut -d, -f1,2 >"$tmp/short/trajectory.csv"
run 1 "stopped early" "$p" "$tmp/short" --columns theta
left=$((rows - 3))
check "stopped early: the summary says what was not compared" \
    grep -q "^FAIL: 0 of 1 columns out of tolerance; 3 matched rows (A $rows rows, B 3 rows); NOT COMPARED: $left rows (A $left, B 0) outside the other run's span$" "$tmp/out"
check "stopped early: where, and how to narrow" \
    grep -q "^not compared: $left rows of A, t = 0.003 .. [0-9.]* s, after B's last row (t = 0.002 s): narrow the comparison with --t-max 0.002" "$tmp/out"
run 1 "stopped early, either order" "$tmp/short" "$p" --columns theta -q
run 1 "stopped early, --common-times" "$p" "$tmp/short" --columns theta --common-times -q
run 1 "stopped early, --interpolate" "$p" "$tmp/short" --columns theta --interpolate -q
run 0 "stopped early, --t-max 0.002" "$p" "$tmp/short" --columns theta --t-max 0.002
check "--t-max: the rows left out counted" grep -q "^left out: $left + 0 rows outside --t-min/--t-max$" "$tmp/out"
run 0 "stopped early, --subset" "$p" "$tmp/short" --columns theta --subset -q
run 1 "--t-min after the short run" "$p" "$tmp/short" --columns theta --t-min 0.001 -q
run 2 "--t-min >= --t-max" "$p" "$tmp/short" --t-min 1 --t-max 0.5
# a run of ours whose rows lie after the other's stop: covered by t_stop's verdict
mkdir -p "$tmp/stop"
head -4 "$p/trajectory.csv" | cut -d, -f1,2 >"$tmp/stop/trajectory.csv"
printf '{"stop": {"t": 0.002}}\n' >"$tmp/stop/summary.json"
run 1 "stopped early, its stop flagged: t_stop fails" "$p" "$tmp/stop" --columns theta,t_stop -q
check "t_stop and theta at the stop fail, the rows after B's stop left to them" \
    grep -q "^FAIL: 2 of 2 columns out of tolerance; 3 matched rows (A $rows rows, B 3 rows)$" "$tmp/out"
run 1 "stopped early, its stop flagged, t_stop not selected" "$p" "$tmp/stop" --columns theta -q

# --- 2. columns one run lacks
mkdir -p "$tmp/cut"
cp "$p"/*.csv "$p/summary.json" "$tmp/cut/"
cut -d, -f1-3 "$p/hinges.csv" >"$tmp/cut/hinges.csv"
run 1 "hinges.csv cut to three columns" "$p" "$tmp/cut"
check "cut: summary" grep -q "^FAIL: 0 of 47 columns out of tolerance; $rows matched rows (A $rows rows, B $rows rows); NOT COMPARED: 82 columns a run lacks$" "$tmp/out"
check "cut: the flag named" grep -q "^not compared: 82 selected columns.*--columns, or.*--allow-missing$" "$tmp/out"
check "cut: which ones" grep -q "^note: missing in $tmp/cut: hinges.csv: 82 of 84 columns, all but i_11_x i_11_y (not compared)$" "$tmp/out"
run 0 "cut, --allow-missing" "$p" "$tmp/cut" --allow-missing -q
run 0 "cut, --columns of both" "$p" "$tmp/cut" --columns 'theta,i_11_x,i_11_y,k_*_fx' -q

# --- 3. one unit rule with compare --external: forces.csv with unit 1's columns only
mkdir -p "$tmp/unit1"
cp "$p/trajectory.csv" "$tmp/unit1/"
cut -d, -f1-4 "$p/forces.csv" >"$tmp/unit1/forces.csv"
run 1 "unit 1's columns only" "$p" "$tmp/unit1" -q
check "unit 1: --allow-missing named" grep -q "^not compared: 122 selected columns.*--allow-missing$" "$tmp/out"
run 0 "unit 1's columns only, --allow-missing" "$p" "$tmp/unit1" --allow-missing -q
run 0 "unit 1's columns only, B first" "$tmp/unit1" "$p" --allow-missing -q
run 0 "unit 1's columns only, --units 4" "$tmp/unit1" "$tmp/unit1" --units 4 --allow-missing -q
run 2 "--units 2 against a 4-unit result of ours" "$tmp/unit1" "$p" --units 2
check "--units: named" grep -q "$p: a result of 4 units; expected 2 (--units)" "$tmp/err"
run 2 "--units 0" "$p" "$p" --units 0
mkdir -p "$tmp/unit5"
cp "$p/trajectory.csv" "$tmp/unit5/"
printf 't,k_5_fx\n0,1\n' >"$tmp/unit5/forces.csv"
run 2 "a run naming more units than the reference" "$p" "$tmp/unit5"
check "more units: named" grep -q "$tmp/unit5: 5 units ($tmp/unit5/forces.csv names k_5); expected 4 (as $p)" "$tmp/err"
"$bin" analytic "$cases/units-1.ini" -o "$tmp/one" -q >/dev/null
run 2 "two results of ours, 4 and 1 units" "$p" "$tmp/one"
check "two results: named" grep -q "has 4 units, $tmp/one has 1; expected the same mechanism" "$tmp/err"

# --- 4. a tolerance glob that matches no column
printf 'column,abs,rel\ntheta,1e-9,0\nnosuch_*,1,0\n' >"$tmp/tol.csv"
run 2 "--tolerances glob matching nothing" "$p" "$p" --tolerances "$tmp/tol.csv"
check "--tolerances: FILE:LINE" grep -q "$tmp/tol.csv:3: column 'nosuch_\*' matches no column" "$tmp/err"
check "--tolerances: one line" test "$(wc -l <"$tmp/err")" = 1

# --- 5. zero quantities: the static case, analytic against ODE
"$bin" analytic "$cases/static-equilibrium.ini" -o "$tmp/sa" -q >/dev/null
"$bin" ode "$cases/static-equilibrium.ini" -o "$tmp/so" -q >/dev/null
run 0 "static, --peak --rel 1e-3" "$tmp/sa" "$tmp/so" --peak --rel 1e-3
check "static: the floors from the kinematic scales named" \
    grep -q "^note: peak below the case's kinematic scale S_g (T = 0.25 s, the longer run's duration), floor F \* S_g: omega (peak [0-9.e+-]*, S_g 6.28 rad/s), delta (.*), velocity (.*S_g 5.66 m/s), acceleration" "$tmp/out"
mkdir -p "$tmp/sw"
cp "$tmp/so"/* "$tmp/sw/"
awk -F, -v OFS=, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "i_12_vx") k = i; print; next }
                  { $k = $k + 0.01; print }' "$tmp/so/hinges.csv" >"$tmp/sw/hinges.csv"
run 1 "static, a velocity 1e-2 m/s off" "$tmp/sa" "$tmp/sw" --peak --rel 1e-3 --top 1
check "static: that velocity fails" grep -q "^i_12_vx *FAIL" "$tmp/out"
# golden tolerance entries keep their meaning: the static golden run still passes
# exactly, and a velocity 1e-10 m/s off fails its golden file's abs (1e-15 m/s)
run 1 "static, tolerance file: no kinematic floor" "$tmp/sa" "$tmp/so" --peak --rel 1e-3 \
    --tolerances "$cases/../golden/static-equilibrium/ode/tolerances.csv" -q

# --- 6. --csv: the shortest round-trip text
run 0 "--csv" "$p" "$p" --rel 5e-4 --csv "$tmp/d.csv" -q
check "--csv rel_tol 0.0005" test "$(csv_value "$tmp/d.csv" rel_tol 1)" = 0.0005
check "--csv abs_tol 1e-12, not 9.9999999999999998e-13" test "$(csv_value "$tmp/d.csv" abs_tol 1)" = 1e-12

echo "diff_coverage_cli: $pass passed, $fail failed"
test $fail = 0 && test $pass -gt 0
