#!/usr/bin/env bash
# compare_smooth_test.sh BIN CASES_DIR -- the drive laws in the validation layer: compare on
# data/cases/paper-smooth.ini (motion mode, cycloidal) with a short ladder, and the diff of
# the analytic inverse dynamics against the ODE servo. Checks: the error tables and the
# convergence table carry drive_force, base_force, base_moment; the observed order of the
# drive force, the base wrench and the hinge forces between dt 1e-3 and 5e-4 is >= 1.8
# (measured 1.988, 1.994, 1.994, 1.988); the run ends at T in both models (stop-time
# error 0, no theta_stop event); the study's drive error equals the diff's (two codes, the
# same rows); the diff passes at --rel 1e-3 and fails on drive_force at --rel 1e-8.
set -u
bin=$1
cases=$2
source "$(dirname "$0")/check_lib.sh"
csv() { csv_value "$@"; }

out=$tmp/cmp
mkdir -p "$out" && touch "$out/.incomplete" "$out/audit.md" "$out/probe.md" # as an earlier force-mode study leaves (interrupted)
"$bin" compare "$cases/paper-smooth.ini" -o "$out" --engines ode --dt 1e-3,5e-4 --no-plots -q >"$tmp/stdout" 2>"$tmp/stderr"
check "compare exit 0" test $? = 0
for q in drive_force base_force base_moment; do
    check "errors.csv has ${q}_max_abs" test "$(csv "$out/errors.csv" ${q}_max_abs 1)" != missing
    check "errors.csv has ${q}_stop_err" test "$(csv "$out/errors.csv" ${q}_stop_err 1)" != missing
    p=$(csv "$out/convergence.csv" order_grid_$q 1)
    check "order of $q >= 1.8 (got $p)" ge "$p" 1.8
    check "errors.json names $q" grep -q "\"$q\"" "$out/errors.json"
done
p=$(csv "$out/convergence.csv" order_grid_force 1)
check "order of the hinge forces >= 1.8 (got $p)" ge "$p" 1.8
# motion mode ends at T = 2.675 s in both models: no stop-time error
same() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a != "" && a + 0 == b + 0) }'; } # one double
check "t_stop = T" same "$(csv "$out/errors.csv" t_stop 2)" 2.6749999999999998
check "stop-time error 0" test "$(csv "$out/errors.csv" stop_time_err 2)" = 0
rel=$(csv "$out/errors.csv" drive_force_rel 2)
check "drive force within 1e-5 of its peak at dt 5e-4 (got $rel)" le "$rel" 1e-5
check "report names drive_force (N)" grep -q "drive_force (N)" "$out/report.md"
check "report names base_moment (N m)" grep -q "base_moment (N m)" "$out/report.md"
check "report states the motion" grep -q "prescribed cycloidal motion over T = 2.675 s" "$out/report.md"
check "audit not run (motion)" grep -q "Paper audit: not run" "$tmp/stdout"
check "no audit.md or probe.md" test ! -e "$out/audit.md" -a ! -e "$out/probe.md"

# the diff of the two models' inverse dynamics, as a user runs it
a=$out/analytic
o=$out/ode-dt0.0005
"$bin" diff "$a" "$o" --rel 1e-3 --csv "$tmp/diff.csv" >"$tmp/diff.out"
check "diff analytic vs ODE servo passes at --rel 1e-3" test $? = 0
check "diff: 129 columns, 2676 rows" grep -q "^PASS: 0 of 129 columns out of tolerance; 2676 matched rows" "$tmp/diff.out"
check "diff: both stop at T" grep -q "dt_stop = 0.000e+00 s" "$tmp/diff.out"
check "diff: the floors of the new groups" grep -q "drive_force 2.84 N, base_force 0.099 N, base_moment 0.0258 N m" "$tmp/diff.out"
d_diff=$(awk -F, '$1 == "drive_force" { print $3 }' "$tmp/diff.csv")
d_study=$(csv "$out/errors.csv" drive_force_max_abs 2)
# the same double (the two CSVs may print it differently)
check "diff's drive_force max_abs = the study's ($d_diff, $d_study)" \
    awk -v a="$d_diff" -v b="$d_study" 'BEGIN { exit !(a + 0 == b + 0 && a != "") }'
"$bin" diff "$a" "$o" --rel 1e-8 --columns drive_force -q >/dev/null
check "diff fails on drive_force at --rel 1e-8" test $? = 1
"$bin" diff "$a" "$o" --rel 1e-8 --columns 'base_*' -q >/dev/null
check "diff fails on the base wrench at --rel 1e-8" test $? = 1

echo "compare_smooth: $pass passed, $fail failed"
test "$fail" = 0
