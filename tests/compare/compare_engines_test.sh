#!/usr/bin/env bash
# compare_engines_test.sh BIN CASES_DIR -- compare's engines from the CLI:
# --engines ode (the default list's layout: no errors-*.csv, one engine in the report),
# --engines ode,rk4 (errors-rk4.csv, work-precision.csv with a row per run, engines.csv
# with the pair, report.md's Engines section and the "Engines:" finding on stdout),
# --external with one of the study's own runs (its row equals that run's), and the bad
# input: an unknown engine, an engine named twice, --ladder for an engine not in the
# study, --label without --external, a missing external directory, a foreign run of
# another chain: exit 2 and one line naming the problem; a foreign run on a coarser grid
# is compared (external_test.sh has the foreign-style cases).
set -u
bin=$1
cases=$2
source "$(dirname "$0")/check_lib.sh"
csv() { csv_value "$@"; }
case=$cases/units-1.ini
rows() { echo $(($(wc -l <"$1") - 1)); }

"$bin" compare "$case" -o "$tmp/ode" --engines ode --dt 2e-3,1e-3 --no-plots -q >"$tmp/stdout" 2>"$tmp/stderr"
rc=$?
check "--engines ode: exit 0 (got $rc)" test $rc = 0
check "--engines ode: work-precision.csv has 2 rows" test "$(rows "$tmp/ode/work-precision.csv")" = 2
check "--engines ode: no errors-*.csv" test -z "$(ls "$tmp/ode" | grep '^errors-')"
check "--engines ode: no Engines line on stdout (one engine)" test -z "$(grep '^Engines:' "$tmp/stdout")"
check "--engines ode: report.md has the Engines finding" grep -q '^- \*\*Engines:\*\* cheapest run' "$tmp/ode/report.md"

out=$tmp/two
"$bin" compare "$case" -o "$out" --engines ode,rk4 --dt 2e-3,1e-3 --ladder rk4=4e-3,2e-3,1e-3 \
    --no-plots --no-probe --no-audit --jobs 2 >"$tmp/stdout" 2>"$tmp/stderr"
rc=$?
check "--engines ode,rk4: exit 0 (got $rc)" test $rc = 0
check "work-precision.csv: 5 rows (2 ode, 3 rk4)" test "$(rows "$out/work-precision.csv")" = 5
check "work-precision.csv: the documented columns first" \
    test "$(head -1 "$out/work-precision.csv" | cut -d, -f1-6)" = "engine,setting,wall_s,steps,theta_err,force_rel_err"
check "errors-rk4.csv: 3 rows" test "$(rows "$out/errors-rk4.csv")" = 3
check "errors.csv: the ode ladder (2 rows)" test "$(rows "$out/errors.csv")" = 2
check "engines.csv: one pair ode,rk4" test "$(csv "$out/engines.csv" engine_b 1)" = rk4
# work-precision's theta error is the errors files' theta_max_abs of the same run
check "ode dt 1e-3: theta_err = errors.csv's" \
    test "$(csv "$out/work-precision.csv" theta_err 2)" = "$(csv "$out/errors.csv" theta_max_abs 2)"
check "rk4 dt 4e-3: force_rel_err = errors-rk4.csv's" \
    test "$(csv "$out/work-precision.csv" force_rel_err 3)" = "$(csv "$out/errors-rk4.csv" force_rel 1)"
check "progress lines of the rk4 runs" grep -q 'compare: rk4-dt0.004' "$tmp/stderr"
check "Engines finding on stdout" grep -Eq '^Engines: cheapest run with the worst hinge force within 0.01 of its peak: (RK4 \(analytic EOM\)|ODE) dt' "$tmp/stdout" # which is cheaper depends on the machine's load
check "report.md: Engines section" grep -q '^## Engines' "$out/report.md"
check "report.md: engine against engine" grep -q 'RK4 (analytic EOM) dt 0.001 s (B) vs ODE dt 0.001 s (A)' "$out/report.md"

"$bin" compare "$case" -o "$tmp/ext" --engines ode --dt 2e-3,1e-3 --external "$out/ode-dt0.001" \
    --label theirs --no-plots --no-probe --no-audit -q >"$tmp/stdout" 2>"$tmp/stderr"
rc=$?
check "--external: exit 0 (got $rc)" test $rc = 0
check "--external: its row in work-precision.csv" test "$(csv "$tmp/ext/work-precision.csv" engine 3)" = theirs
check "--external: its theta error = the run's own" \
    test "$(csv "$tmp/ext/work-precision.csv" theta_err 3)" = "$(csv "$out/work-precision.csv" theta_err 2)"
check "--external: errors-theirs.csv" test -f "$tmp/ext/errors-theirs.csv"
check "--external: in the report" grep -q 'theirs (external)' "$tmp/ext/report.md"

# bad input: exit 2 and one line
bad() {
    local what=$1 want=$2
    shift 2
    "$bin" compare "$case" -o "$tmp/bad" "$@" --no-plots -q >/dev/null 2>"$tmp/stderr"
    local rc=$?
    check "$what: exit 2 (got $rc)" test $rc = 2
    check "$what: message '$want'" grep -q -- "$want" "$tmp/stderr"
    check "$what: one line" test "$(wc -l <"$tmp/stderr")" = 1
}
bad "unknown engine" "--engines: unknown engine 'nosuch' (expected ode, " --engines ode,nosuch
bad "engine twice" "--engines: ode named twice" --engines ode,ode
bad "--ladder not in the study" "--ladder: rk4 is not among the engines" --engines ode --ladder rk4=1e-3
bad "--ladder bad list" "--ladder: expected comma-separated" --ladder rk4=1e-3,x
bad "--label alone" "--label: needs --external DIR" --label x
bad "label of an engine" "--label: 'rk4' is an engine's name" --external "$out/ode-dt0.001" --label rk4 --dt 2e-3
bad "missing external" "--external $tmp/nosuch" --external "$tmp/nosuch" --dt 2e-3
"$bin" analytic "$cases/paper.ini" -o "$tmp/paper" -q >/dev/null 2>&1
bad "external of another chain" "--external $tmp/paper: 4 units, the case has 1" --external "$tmp/paper" --dt 2e-3
# a foreign run on another grid (1.5 ms, coarser): accepted since the tolerant reader and
# the resampler (compared at its times, the reference resampled there: external_test.sh)
sed 's/^\[run\]$/[run]\nsample_interval = 0.0015/' "$case" >"$tmp/grid.ini"
"$bin" ode "$tmp/grid.ini" -o "$tmp/grid" --dt 5e-4 -q >/dev/null 2>&1
check "the 1.5 ms run exists" test -f "$tmp/grid/trajectory.csv"
"$bin" compare "$case" -o "$tmp/gridcmp" --engines ode --dt 2e-3 --external "$tmp/grid" \
    --no-plots --no-probe --no-audit -q >/dev/null 2>"$tmp/stderr"
check "external on another grid: exit 0" test $? = 0
check "external on another grid: compared at its times" grep -q 'Grid: coarser than the reference' "$tmp/gridcmp/report.md"
# MuJoCo as the primary engine: its convergence ladder is its main variant (rk4) alone,
# decreasing; the one run at its defaults is not part of it (it joins as a second engine)
"$bin" compare "$cases/units-1.ini" -o "$tmp/mjfirst" --engines mujoco --no-plots --no-probe \
    --no-audit -q >/dev/null 2>"$tmp/stderr"
rc=$?
check "mujoco first: exit 0 (no [tolerances]; got $rc: $(head -c 200 "$tmp/stderr"))" test $rc = 0
check "mujoco first: rk4 rungs only" test "$(cut -d, -f7 "$tmp/mjfirst/work-precision.csv" | sed 1d | sort -u)" = rk4
echo "compare_engines_test: $pass passed, $fail failed"
test $fail = 0
