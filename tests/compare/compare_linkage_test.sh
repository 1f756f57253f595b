#!/usr/bin/env bash
# compare_linkage_test.sh BIN CASES_DIR -- the general IC solver (linkage/) as one more
# model of `scissor-xval compare`:
# - a case of equal units (units-1): the analytic reference, ODE and the general solver
#   side by side (--engines ode,linkage): errors-linkage.csv, work-precision.csv and
#   engines.csv have its rungs; its finest run agrees with the closed form (an independent
#   derivation) to 1e-13 rad in theta and 1e-10 of the peak joint force; its run
#   directory's summary.json is the linkage model's;
# - a case with units of their own (tapered-boom), the default list: the reference is the
#   general solver (DIR/linkage, no DIR/analytic; report.md says so), every engine builds
#   it from its linkage and runs (engines.csv pairs each with the reference), the paper
#   audit and the force probe are not run, exit 0; a second run reuses the reference;
#   the boom in motion mode: the engine that refuses it (MuJoCo: no motion mode) is listed
#   as skipped (stderr, errors.json, report.md), ODE runs it (K0's servo), also named alone
#   (--engines ode, exit 0);
# - a tolerance outside [1e-15, 1e-3] in --ladder linkage=...: exit 2, nothing written.
set -u
bin=$1
cases=$2
source "$(dirname "$0")/check_lib.sh"

# --- equal units: analytic reference, ODE, the general solver
o=$tmp/u1
"$bin" compare "$cases/units-1.ini" -o "$o" --engines ode,linkage --dt 1e-3,5e-4 --no-plots \
    --no-probe --no-audit -q >"$tmp/out" 2>"$tmp/err"
rc=$?
check "units-1 ode,linkage: exit 0 (got $rc)" test $rc -eq 0
[ $rc -eq 0 ] || cat "$tmp/out" "$tmp/err" >&2
check "units-1: errors-linkage.csv written" test -s "$o/errors-linkage.csv"
for t in 1e-08 1e-10 1e-12; do
    check "units-1: run directory linkage-acc$t" test -s "$o/linkage-acc$t/trajectory.csv"
    check "units-1: linkage rung $t in work-precision.csv" grep -q "^linkage,$t," "$o/work-precision.csv"
done
check "units-1: the rung's summary.json is the linkage model's" \
    grep -q '"model":[[:space:]]*"linkage"' "$o/linkage-acc1e-12/summary.json"
check "units-1: engines.csv pairs ode with linkage" grep -q "^ode,linkage," "$o/engines.csv"
rows=$(($(wc -l <"$o/errors-linkage.csv") - 1))
theta=$(csv_value "$o/errors-linkage.csv" theta_max_abs "$rows")
force=$(csv_value "$o/errors-linkage.csv" force_rel "$rows")
check "units-1: linkage vs the closed form, theta $theta <= 1e-13 rad" le "$theta" 1e-13
check "units-1: linkage vs the closed form, force $force <= 1e-10 of the peak" le "$force" 1e-10
check "units-1: the reference is analytic" test -s "$o/analytic/trajectory.csv"

# --- units of their own: the general solver is the reference, the others refused
b=$tmp/boom
"$bin" compare "$cases/tapered-boom.ini" -o "$b" --no-plots >"$tmp/out" 2>"$tmp/err"
rc=$?
check "tapered-boom: exit 0 (got $rc)" test $rc -eq 0
[ $rc -eq 0 ] || cat "$tmp/out" "$tmp/err" >&2
check "tapered-boom: the reference directory is linkage/" test -s "$b/linkage/trajectory.csv"
check "tapered-boom: the reference keeps the units' own angles" \
    grep -q '^t,theta,omega,delta,drive_force,theta_2,' "$b/linkage/trajectory.csv"
check "tapered-boom: no analytic/ directory" test ! -e "$b/analytic"
check "tapered-boom: report.md names the general solver as the reference" \
    grep -q "^Reference: the general influence-coefficient solver of linkage/" "$b/report.md"
for e in ode simbody mujoco; do
    check "tapered-boom: $e ran beside the reference (engines.csv)" grep -q "^linkage,$e," "$b/engines.csv"
done
check "tapered-boom: nothing skipped" python3 -c "import json,sys; d=json.load(open('$b/errors.json')); sys.exit(len(d.get('engines_skipped', [])) != 0)"
check "tapered-boom: the audit is not run" grep -q "Paper audit: not run: .*units of their own" "$tmp/out"
check "tapered-boom: the linkage ladder ran" test -s "$b/linkage-acc1e-12/trajectory.csv"
"$bin" compare "$cases/tapered-boom.ini" -o "$b" --no-plots >"$tmp/out2" 2>"$tmp/err2"
check "tapered-boom again: exit 0" test $? -eq 0
check "tapered-boom again: the reference reused" grep -q "compare: linkage .*reference.*reused" "$tmp/err2"
# the boom in motion mode: MuJoCo refuses it, listed as skipped; ODE runs it (K0's servo)
sed -e '/^slider_force/d' -e '/^\[initial\]/i [drive]\nmode = motion\nmotion_profile = cycloidal\nmotion_time = 0.5\n' \
    "$cases/tapered-boom.ini" >"$tmp/boom-motion.ini"
"$bin" compare "$tmp/boom-motion.ini" -o "$tmp/bm" --no-plots >"$tmp/out" 2>"$tmp/err"
rc=$?
check "boom in motion mode: exit 0 (got $rc)" test $rc -eq 0
check "boom in motion mode: mujoco listed as skipped on stderr" \
    grep -q "engine skipped (cannot model this case): mujoco: .*mode = motion" "$tmp/err"
check "boom in motion mode: mujoco in errors.json's engines_skipped, ode not" \
    python3 -c "import json,sys; d=json.load(open('$tmp/bm/errors.json')); s=d['engines_skipped']; sys.exit(not (any(x.startswith('mujoco:') for x in s) and not any(x.startswith('ode:') for x in s)))"
check "boom in motion mode: report.md lists the skipped engine" grep -q "skipped (cannot model this case): mujoco" "$tmp/bm/report.md"
check "boom in motion mode: simbody ran" grep -q "^linkage,simbody," "$tmp/bm/engines.csv"
check "boom in motion mode: ode ran (K0's servo)" grep -q "^linkage,ode," "$tmp/bm/engines.csv"
"$bin" compare "$tmp/boom-motion.ini" -o "$tmp/boom-ode" --engines ode >"$tmp/out" 2>"$tmp/err"
rc=$?
check "boom in motion mode --engines ode: exit 0 (got $rc)" test $rc -eq 0

# a bad tolerance of its ladder: bad input before anything runs, nothing written
"$bin" compare "$cases/units-1.ini" -o "$tmp/bad" --ladder linkage=1e-20 -q >"$tmp/out" 2>"$tmp/err"
rc=$?
check "--ladder linkage=1e-20: exit 2 (got $rc)" test $rc -eq 2
check "--ladder linkage=1e-20: the message" grep -q "linkage: tolerance 1e-20: expected one in \[1e-15, 1e-3\]" "$tmp/err"
check "--ladder linkage=1e-20: nothing written" test ! -e "$tmp/bad"

echo "compare_linkage: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
