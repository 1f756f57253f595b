#!/usr/bin/env bash
# compare_findings_test.sh BIN CASES_DIR -- compare says what it found:
# - -q prints the verdict line, FAIL with the failing checks (an order_min that one dt
#   cannot measure is "not measured", never -inf);
# - a second study into the same directory leaves nothing of the first but the runs it
#   reuses, and a directory that holds anything else is refused with nothing removed;
# - a static case: relative errors of the quantities at rest against their scale (not 1),
#   no "0.0 % late", orders at rounding named so (the RK4 ladder of a case at rest);
# - a case that does not deploy by t_end: the audit says so instead of comparing stop times;
#   a case whose theta_stop falls at t_end: the runs that end otherwise are named;
# - the printed eq. 35's energy and K0 residuals in one sentence (analytic and compare),
#   with the numbers of the run's own summary.json;
# - a ladder whose error does not fall (ODE's forces at rest grow as dt shrinks) is a
#   finding, and a failed check (order_floor) only with [tolerances] order_min;
# - work-precision.csv has the shortest round-trip numbers.
set -u
bin=$1
cases=$2
source "$(dirname "$0")/check_lib.sh"
csv() { csv_value "$@"; }
lines() { wc -l <"$1"; }

# --- -q: the verdict line (the paper case at one dt fails its [tolerances])
"$bin" compare "$cases/paper.ini" -o "$tmp/q" --engines ode --dt 1e-3 --no-plots --no-probe \
    -q >"$tmp/stdout" 2>"$tmp/stderr"
rc=$?
check "-q one dt: exit 1 (got $rc)" test $rc = 1
check "-q: the verdict line" grep -q '^verdict: FAIL (against \[tolerances\]' "$tmp/stdout"
check "-q: the failing checks named" grep -q 'failed: theta_rel .* > 1e-06 (theta)' "$tmp/stdout"
check "-q: order_min not measured with one dt" \
    grep -q 'order_min not measured (needs two time steps)' "$tmp/stdout"
check "-q: no -inf anywhere" test -z "$(grep -l -- '-inf' "$tmp/stdout" "$tmp/q/report.md" "$tmp/q/errors.json")"
check "-q: the findings still" grep -q '^Paper audit: ' "$tmp/stdout"
check "-q: verdict last" test "$(tail -1 "$tmp/stdout" | cut -c1-8)" = "verdict:"
cp "$tmp/stdout" "$tmp/q.out"
check "errors.json: order_min null, failed" \
    python3 -c "import json,sys; c=[x for x in json.load(open(sys.argv[1]))['verdict']['checks'] if x['name']=='order_min'][0]; sys.exit(not (c['value'] is None and not c['pass']))" "$tmp/q/errors.json"

# --- eq. 35's residuals in words, with the run's own numbers
"$bin" analytic "$cases/paper.ini" --method paper-long -o "$tmp/long" >"$tmp/stdout" 2>&1
e=$(python3 -c "import json,sys; print('%.3g' % json.load(open(sys.argv[1]))['checks']['energy_residual'])" "$tmp/long/summary.json")
k=$(python3 -c "import json,sys; print('%.3g' % json.load(open(sys.argv[1]))['checks']['k0_residual_max'])" "$tmp/long/summary.json")
sentence="eq. 35 as printed (long form) is not a consistent equation of motion: its energy residual is $e (the work done is not the kinetic energy gained) and its K0 residual $k N"
check "analytic paper-long: the sentence on stdout (energy $e, K0 $k N)" grep -qF "finding: $sentence" "$tmp/stdout"
check "analytic paper-long: summary.json findings" grep -qF "\"$sentence" "$tmp/long/summary.json"
check "analytic paper-long: the paper case's 0.59 and 99.6 N" test "$e,$k" = "0.59,99.6"
"$bin" analytic "$cases/paper.ini" -o "$tmp/ic" >"$tmp/stdout" 2>&1
check "analytic ic: no such finding" test -z "$(grep -e 'finding:' -e findings "$tmp/stdout" "$tmp/ic/summary.json")"
check "compare's audit finding has it too" grep -qF "Eq. 35 as printed (long form) is not a consistent equation of motion: its energy residual is $e" "$tmp/q/report.md"

# --- a second study into the same directory
d=$tmp/again
"$bin" compare "$cases/units-1.ini" -o "$d" --engines ode,rk4 --dt 2e-3,1e-3 --no-probe --no-audit \
    --no-plots -q >/dev/null 2>&1
check "first study: errors-rk4.csv and rk4 runs" test -f "$d/errors-rk4.csv" -a -d "$d/rk4-dt0.001"
kept_before=$(cd "$d" && stat -c '%n %.9Y %s' analytic/* ode-dt0.001/*)
"$bin" compare "$cases/units-1.ini" -o "$d" --engines ode --dt 1e-3,5e-4 --no-probe --no-audit \
    --no-plots -q >/dev/null 2>"$tmp/stderr"
rc=$?
check "second study: exit 0 (got $rc: $(head -c 300 "$tmp/stderr"))" test $rc = 0
check "second study: no errors-rk4.csv" test ! -e "$d/errors-rk4.csv"
# what stays of the first is exactly the runs the second reuses (same case and settings:
# the reference and ode-dt0.001), untouched; another engine's runs and rungs are gone
check "second study: exactly its own runs (got $(ls "$d" | tr '\n' ' '))" \
    test "$(ls -d "$d"/*/ | xargs -n1 basename | tr '\n' ' ')" = "analytic ode-dt0.0005 ode-dt0.001 "
check "second study: the reused runs are the first's, untouched" \
    test "$(cd "$d" && stat -c '%n %.9Y %s' analytic/* ode-dt0.001/*)" = "$kept_before"
check "second study: the first's other outputs gone (no rk4 run in its tables)" \
    test -z "$(grep -l -e '^rk4,' -e 'rk4-dt' "$d"/*.csv "$d"/errors.json)"
check "second study: its own run" test -f "$d/ode-dt0.0005/trajectory.csv"
check "second study: no audit or probe of the first (none asked)" test ! -e "$d/audit.md" -a ! -e "$d/probe.md"
before=$(ls -R "$d" | md5sum)
echo "mine" >"$d/notes.txt"
"$bin" compare "$cases/units-1.ini" -o "$d" --engines ode --dt 1e-3 --no-plots -q >/dev/null 2>"$tmp/stderr"
rc=$?
check "a file of the user's in a study: exit 2 (got $rc)" test $rc = 2
check "a file of the user's: one line naming it" grep -q "holds 'notes.txt'.*nothing was removed" "$tmp/stderr"
check "a file of the user's: one line" test "$(lines "$tmp/stderr")" = 1
rm "$d/notes.txt"
check "a file of the user's: the study untouched" test "$(ls -R "$d" | md5sum)" = "$before"
mkdir -p "$tmp/other" && echo x >"$tmp/other/data.txt"
"$bin" compare "$cases/units-1.ini" -o "$tmp/other" --engines ode --dt 1e-3 --no-plots -q >/dev/null 2>"$tmp/stderr"
rc=$?
check "a directory that is no study: exit 2 (got $rc)" test $rc = 2
check "a directory that is no study: says so" grep -q "is not empty and is not a compare study" "$tmp/stderr"
check "a directory that is no study: nothing added or removed" test "$(ls -A "$tmp/other")" = data.txt
"$bin" compare "$cases/units-1.ini" -o "$d" --engines ode --dt 1e-3 --ladder nosuch=1 -q >/dev/null 2>&1
check "bad input: the earlier study stays" test -f "$d/ode-dt0.0005/trajectory.csv" -a -f "$d/report.md"
cp -r "$d/ode-dt0.0005" "$tmp/misspelt" && sed -i '1s/i_12_x/i_12_vz/' "$tmp/misspelt/hinges.csv"
"$bin" compare "$cases/units-1.ini" -o "$d" --engines ode --dt 1e-3 --external "$tmp/misspelt" \
    --no-plots -q >/dev/null 2>"$tmp/stderr"
rc=$?
check "a bad --external file: exit 2 (got $rc)" test $rc = 2
check "a bad --external file: the earlier study stays" test "$(ls -R "$d" | md5sum)" = "$before"

# --- a static case (the chain at rest until t_end)
s=$tmp/static
"$bin" compare "$cases/static-equilibrium.ini" -o "$s" --engines ode --dt 1e-3,5e-4,2.5e-4 \
    --no-plots --no-probe >"$tmp/stdout" 2>"$tmp/stderr"
rc=$?
check "static: exit 0 (no [tolerances]; got $rc)" test $rc = 0
check "static: no '0.0 %'" test -z "$(grep -F '0.0 %' "$tmp/stdout" "$s/report.md" "$s/audit.md")"
check "static: the audit says neither deploys" \
    grep -q 'The IC solution does not reach theta_stop = 0.1 rad by t_end = 0.25 s' "$tmp/stdout"
for q in omega velocity acceleration delta; do
    r=$(csv "$s/errors.csv" ${q}_rel 1)
    check "static: $q at rest relative to its scale, not 1 (got $r)" le "$r" 1e-6
done
r=$(csv "$s/theta-bins.csv" omega_rel 1)
check "static: theta-bins.csv's omega_rel relative to its scale too (got $r)" le "$r" 1e-6
check "static: errors.json: omega zero in the reference, rel = max_abs / scale" \
    python3 -c "import json,sys; e=json.load(open(sys.argv[1]))['errors'][0]['omega']; sys.exit(not (e['zero_in_reference'] and abs(e['rel'] - e['max_abs'] / e['scale']) <= 1e-12 * e['rel'] and e['scale'] > 1))" "$s/errors.json"
check "static: report.md says which quantities are 0" grep -q 'omega 0 in the reference, relative to its scale 7.071' "$s/report.md"
# ODE's forces at rest: CFM's regularization grows as dt shrinks (measured 6.8e-8,
# 3.7e-7, 5.7e-7 N): a finding, no failed check without order_min
check "static: the force floor on stdout" \
    grep -q '^Ladders: .*ODE: force error does not fall below 9.6e-10 of its peak at dt < 0.001 s' "$tmp/stdout"
check "static: the floor in report.md's findings" grep -q '^- \*\*Ladders:\*\* .*ODE: force error does not fall' "$s/report.md"
check "static: the floor table" grep -q '^| ODE | force | dt < 0.001 s | 9.63[0-9]e-10 |' "$s/report.md"
check "static: work-precision.csv's setting 0.0005, shortest text" test "$(csv "$s/work-precision.csv" setting 2)" = 0.0005
check "static: errors.csv's dt 0.00025, shortest text" test "$(csv "$s/errors.csv" dt 3)" = 0.00025
check "static: convergence.csv's dt_fine 0.0005, shortest text" test "$(csv "$s/convergence.csv" dt_fine 1)" = 0.0005
# with order_min asked for, the floor is a failed check (order_floor, beside order_min)
sed 's/^t_end = 0.25$/t_end = 0.25\n\n[tolerances]\norder_min = 0/' "$cases/static-equilibrium.ini" >"$tmp/static-order.ini"
"$bin" compare "$tmp/static-order.ini" -o "$tmp/static-order" --engines ode --dt 1e-3,5e-4,2.5e-4 \
    --no-plots --no-probe --no-audit -q >"$tmp/stdout" 2>"$tmp/stderr"
rc=$?
check "static, order_min: exit 1 (got $rc)" test $rc = 1
check "static, order_min: order_floor failed" grep -q '^verdict: FAIL .*failed:.* order_floor -1.531 < 0.5 (force floor 9.6e-10 below dt 0.001)' "$tmp/stdout"
check "static, order_min: in report.md's verdict" grep -q '^| order_floor | -1.531 | 0.5 | force floor 9.6e-10 below dt 0.001 | \*\*FAIL\*\* |' "$tmp/static-order/report.md"
# the RK4 ladder at rest: errors at rounding, no orders from them; the ODE second (a
# floor of an engine that is not the primary: a finding)
"$bin" compare "$cases/static-equilibrium.ini" -o "$tmp/static-rk4" --engines rk4,ode --dt 1e-3,5e-4,2.5e-4 \
    --no-plots --no-probe --no-audit >"$tmp/stdout" 2>"$tmp/stderr"
check "static rk4: orders at rounding on stdout" grep -q 'order, two finest dt, sample grid: theta at-rounding omega at-rounding' "$tmp/stdout"
check "static rk4: at rounding in report.md" grep -q '^| 0.0005 -> 0.00025 | at rounding | at rounding |' "$tmp/static-rk4/report.md"
check "static rk4: orders NaN in convergence.csv" test "$(csv "$tmp/static-rk4/convergence.csv" order_grid_omega 2)" = nan
check "static rk4: at rounding in errors.json" grep -q '"grid_at_rounding"' "$tmp/static-rk4/errors.json"
check "static rk4: the ODE's floor (second engine) found" grep -q '^Ladders: ODE: delta error does not fall' "$tmp/stdout"

# --- a case that does not deploy by t_end (2 s; the IC reaches theta_stop at 2.675 s)
sed 's/^t_end = .*/t_end = 2.0/' "$cases/paper.ini" >"$tmp/short.ini"
grep -q '^t_end = 2.0' "$tmp/short.ini" || printf '[run]\nt_end = 2.0\n' >>"$tmp/short.ini"
"$bin" compare "$tmp/short.ini" -o "$tmp/short" --engines ode --dt 1e-3 --no-plots --no-probe \
    -q >"$tmp/stdout" 2>"$tmp/stderr"
check "short t_end: the IC does not reach theta_stop" \
    grep -q 'The IC solution does not reach theta_stop = 0.1 rad by t_end = 2 s.*; the printed eq. 35 (long form) reaches it at t = 1.876 s' "$tmp/stdout"

# --- theta_stop reached at t_end: t_end = the IC's t_stop to 11 digits; the ODE run (whose
# crossing is 1e-5 s later) ends at t_end: the stop rows are of different events
sed 's/^t_end = .*/t_end = 2.6753566301/' "$cases/paper.ini" >"$tmp/at-end.ini"
"$bin" compare "$tmp/at-end.ini" -o "$tmp/at-end" --engines ode --dt 1e-3,5e-4 --no-plots --no-probe \
    --no-audit -q >"$tmp/stdout" 2>"$tmp/stderr"
check "theta_stop at t_end: the Stop finding" \
    grep -q '^Stop: the reference ends at theta_stop (t = 2.6753566301 s); ODE dt 0.0005 s at t_end' "$tmp/stdout"
check "theta_stop at t_end: in report.md's findings" grep -q '^- \*\*Stop:\*\* the reference ends at theta_stop' "$tmp/at-end/report.md"
check "paper: no Stop finding (both end at theta_stop)" test -z "$(grep '^Stop:' "$tmp/q.out")"

# every check at rounding (an RK4 ladder that is the reference to rounding before the motion
# starts): order_min holds, and so does the verdict (it said FAIL with every check "pass")
sed -e 's/^t_end = .*/t_end = 0.2/' "$cases/paper.ini" >"$tmp/short.ini"
"$bin" compare "$tmp/short.ini" --engines rk4 --ladder rk4=0.01,0.005 -o "$tmp/short" -q \
    >"$tmp/short.out" 2>&1
rc=$?
check "all checks at rounding: exit 0 (got $rc)" test $rc = 0
check "all checks at rounding: verdict PASS" grep -q '^verdict: PASS (against \[tolerances\]' "$tmp/short.out"
check "all checks at rounding: order_min passes" grep -q '^| order_min | n/a | 1.85 | theta, forces at rounding | pass |' "$tmp/short/report.md"

echo "compare_findings: $pass passed, $fail failed"
test $fail = 0
