#!/usr/bin/env bash
# scissor-xval ode on a linkage file: the general files (bodies, points, reactions,
# input, summary.json), a one-line refusal of what ODE cannot represent (exit 2, nothing
# written), bad input (2), an off-grid --dt (2), Ctrl-C (130, nothing written), --help.
source "$(dirname "${BASH_SOURCE[0]}")/../engine_cli.sh" "$@"
check help 0 "$exe" ode --help
grep -q "linkage file" "$tmp/out" || { echo "FAIL help: no word on linkage files"; fail=1; }
check pendulum 0 "$exe" ode "$data/linkages/pendulum.ini" -o "$tmp/p" --dt 5e-4
for f in bodies.csv points.csv reactions.csv input.csv summary.json; do
    [ -s "$tmp/p/$f" ] || { echo "FAIL pendulum: $f missing"; fail=1; }
done
[ "$(head -1 "$tmp/p/reactions.csv")" = "t,pin_fx,pin_fy,pin_mz" ] &&
    [ "$(head -1 "$tmp/p/input.csv")" = "t,s,s_rate,s_accel,drive,input_force,energy" ] &&
    [ "$(wc -l <"$tmp/p/input.csv")" = 3002 ] ||
    { echo "FAIL pendulum: headers or rows"; head -1 "$tmp/p/reactions.csv" "$tmp/p/input.csv"; fail=1; }
grep -q '"model":[[:space:]]*"ode"' "$tmp/p/summary.json" &&
    grep -q '"reason":[[:space:]]*"t_end"' "$tmp/p/summary.json" &&
    grep -q '"max_joint_separation"' "$tmp/p/summary.json" &&
    grep -q '"peak_force"' "$tmp/p/summary.json" ||
    { echo "FAIL pendulum: summary.json"; fail=1; }
grep -q "stop: t_end at t = 3 s" "$tmp/out" || { echo "FAIL pendulum: stdout"; cat "$tmp/out"; fail=1; }
check no-write 0 "$exe" ode "$data/linkages/slider-crank.ini" -o "$tmp/n" --no-write -q
[ ! -e "$tmp/n" ] || { echo "FAIL no-write: $tmp/n created"; fail=1; }
# past the health limits: no result (exit 1, nothing written) unless --allow-coarse (warned)
check coarse 1 "$exe" ode "$data/linkages/slider-crank.ini" -o "$tmp/c" --dt 5e-3
grep -q "too coarse for this linkage.*nothing written" "$tmp/err" && [ ! -e "$tmp/c/summary.json" ] ||
    { echo "FAIL coarse: message or output"; cat "$tmp/err"; fail=1; }
check allow-coarse 0 "$exe" ode "$data/linkages/slider-crank.ini" -o "$tmp/c" --dt 5e-3 --allow-coarse -q
grep -q "warning: .*too coarse for this linkage" "$tmp/err" && grep -q "too coarse" "$tmp/c/summary.json" ||
    { echo "FAIL allow-coarse: warning"; cat "$tmp/err"; fail=1; }
# what ODE cannot represent: one line naming it, exit 2, nothing written
sed -e 's/^mass = 2$/mass = 0/' -e 's/^inertia = .*/inertia = 0/' "$data/linkages/pendulum.ini" >"$tmp/massless.ini"
check massless 2 "$exe" ode "$tmp/massless.ini" -o "$tmp/m"
[ "$(wc -l <"$tmp/err")" = 1 ] && grep -q "body 'rod': mass and inertia 0: ODE needs a positive mass" "$tmp/err" &&
    [ ! -e "$tmp/m" ] || { echo "FAIL massless: message or output"; cat "$tmp/err"; fail=1; }
# bad input: a misspelled key (the reader's message), a file that is not there, --dt off the grid
sed -e 's/^inertia = /inertai = /' "$data/linkages/pendulum.ini" >"$tmp/typo.ini"
check typo 2 "$exe" ode "$tmp/typo.ini" -o "$tmp/t"
grep -q "inertai: unknown key in \[body rod\]; did you mean inertia" "$tmp/err" || { echo "FAIL typo: message"; cat "$tmp/err"; fail=1; }
check missing 2 "$exe" ode "$tmp/nothing.ini" -o "$tmp/t"
check off-grid 2 "$exe" ode "$data/linkages/pendulum.ini" -o "$tmp/t" --dt 3e-4
grep -q -- "--dt" "$tmp/err" && [ ! -e "$tmp/t" ] || { echo "FAIL off-grid: message"; cat "$tmp/err"; fail=1; }
# a case with units of their own and a motion drive: the case's run (K0's servo, which the
# linkage run lacks), the scissor files only, theta_2.. and the drive force among them
sed -e 's/^\[initial\]$/[drive]\nmode = motion\nmotion_time = 0.3\n[initial]/' -e 's/^slider_force = -40.0$//' \
    "$data/cases/tapered-boom.ini" >"$tmp/boom-motion.ini"
check boom-motion 0 "$exe" ode "$tmp/boom-motion.ini" -o "$tmp/bm" -q
head -1 "$tmp/bm/trajectory.csv" | grep -q "theta_2" && [ -s "$tmp/bm/forces.csv" ] &&
    [ ! -e "$tmp/bm/bodies.csv" ] && grep -q '"reason":[[:space:]]*"motion_time"' "$tmp/bm/summary.json" &&
    python3 -c "import csv,sys; r=list(csv.DictReader(open(sys.argv[1]))); sys.exit(not (abs(float(r[-1]['t'])-0.3)<1e-12 and max(abs(float(x['drive_force'])) for x in r)>0))" "$tmp/bm/trajectory.csv" ||
    { echo "FAIL boom-motion: files, stop or drive force"; cat "$tmp/err"; ls "$tmp/bm"; fail=1; }
# Ctrl-C: a long run interrupted, exit 130, nothing written
sed -e 's/^t_end = 2/t_end = 400/' "$data/linkages/four-bar.ini" >"$tmp/long.ini"
"$exe" ode "$tmp/long.ini" -o "$tmp/long" -q 2>"$tmp/err" &
pid=$!
sleep 1
kill -INT $pid
wait $pid
rc=$?
[ $rc = 130 ] && [ -z "$(ls -A "$tmp/long" 2>/dev/null)" ] && grep -q "interrupted by signal 2" "$tmp/err" ||
    { echo "FAIL interrupted: exit $rc (expected 130), or files written"; cat "$tmp/err"; ls "$tmp/long"; fail=1; }
finish cli_ode_linkage
