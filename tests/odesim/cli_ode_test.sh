#!/usr/bin/env bash
# scissor-xval ode: outputs, exit statuses (0 ok, 1 failure, 2 bad input), --help.
source "$(dirname "${BASH_SOURCE[0]}")/../engine_cli.sh" "$@"
check help 0 "$exe" ode --help
grep -q "usage: scissor-xval ode" "$tmp/out" || { echo "FAIL help text"; fail=1; }
check run 0 "$exe" ode "$tmp/short.ini" -o "$tmp/o" --dt 2e-4
check_written "$tmp/o"
grep -q '"erp"' "$tmp/o/summary.json" && grep -q '"max_joint_separation"' "$tmp/o/summary.json" &&
    grep -q '"reason":[[:space:]]*"t_end"' "$tmp/o/summary.json" ||
    { echo "FAIL summary.json lacks settings/health"; fail=1; }
check_rows "$tmp/o" 52
check rerun 0 "$exe" ode "$tmp/short.ini" -o "$tmp/o2" --dt 2e-4
for f in trajectory.csv hinges.csv forces.csv; do   # two processes, bit-identical files
    cmp -s "$tmp/o/$f" "$tmp/o2/$f" || { echo "FAIL rerun: $f differs"; fail=1; }
done
check quick 0 "$exe" ode "$tmp/short.ini" -o "$tmp/q" --stepper quick
# a far too coarse step: written only with --allow-coarse, with a warning naming the
# health figures (and recorded in summary.json)
check coarse 0 "$exe" ode "$data/cases/paper.ini" -o "$tmp/c" --dt 0.05 --allow-coarse
grep -q "warning: .*dt 0.05 s is too coarse.*joint separation" "$tmp/err" ||
    { echo "FAIL coarse: no warning"; cat "$tmp/err"; fail=1; }
grep -q '"warnings":[[:space:]]*\[[[:space:]]*"dt 0.05 s is too coarse' "$tmp/c/summary.json" ||
    { echo "FAIL coarse: warning not in summary.json"; fail=1; }
# past the hard limits (joint separation > 1e-2 l or energy residual > 5e-2): no result,
# and the suggested dt does do: one run at it, clean (no warning, empty warnings list)
for dt in 0.5 0.05; do
    check hopeless-$dt 1 "$exe" ode "$data/cases/paper.ini" -o "$tmp/h$dt" --dt $dt
    grep -q "dt $dt s is too coarse for this case: joint separation .* (.* of the pole length; limit 0.01), energy residual .* (limit 0.05); --dt .* should do (its estimated peak-force error .* %, from runs at .*); nothing written" "$tmp/err" ||
        { echo "FAIL hopeless-$dt: message"; cat "$tmp/err"; fail=1; }
    [ ! -e "$tmp/h$dt" ] || { echo "FAIL hopeless-$dt: files written"; fail=1; }
    ok_dt=$(sed -n 's/.*--dt \([0-9.e-]*\) should do.*/\1/p' "$tmp/err")
    [ -n "$ok_dt" ] || { echo "FAIL hopeless-$dt: no suggested dt"; cat "$tmp/err"; fail=1; }
    check suggested-$dt 0 "$exe" ode "$data/cases/paper.ini" -o "$tmp/s$dt" --dt "$ok_dt"
    [ ! -s "$tmp/err" ] || { echo "FAIL suggested dt $ok_dt (from $dt) warns"; cat "$tmp/err"; fail=1; }
    grep -q '"warnings":[[:space:]]*\[\]' "$tmp/s$dt/summary.json" ||
        { echo "FAIL suggested $ok_dt: summary.json lacks an empty warnings list"; fail=1; }
done
# the warning band: written, warned, exit 0
check warn-band 0 "$exe" ode "$data/cases/paper.ini" -o "$tmp/w" --dt 0.01
grep -q "warning: .*dt 0.01 s is too coarse.*warn above" "$tmp/err" ||
    { echo "FAIL warn-band: no warning"; cat "$tmp/err"; fail=1; }
# absurd step counts and steps off the sample grid: the rule compare applies too
check tiny-dt 2 timeout 20 "$exe" ode "$data/cases/paper.ini" -o "$tmp/t" --dt 1e-12
grep -q -- "--dt: 1e-12 s needs 1e+13 steps" "$tmp/err" || { echo "FAIL tiny-dt message"; cat "$tmp/err"; fail=1; }
check off-grid 2 "$exe" ode "$data/cases/paper.ini" -o "$tmp/g" --dt 0.0015
grep -q -- "--dt: 0.0015 s does not divide the sample interval 0.001 s" "$tmp/err" ||
    { echo "FAIL off-grid message"; cat "$tmp/err"; fail=1; }
check off-grid-compare 2 "$exe" compare "$data/cases/paper.ini" -o "$tmp/cg" --dt 0.0015
grep -q -- "--dt: 0.0015 s does not divide the sample interval 0.001 s" "$tmp/err" ||
    { echo "FAIL off-grid compare message"; cat "$tmp/err"; fail=1; }
check fine 0 "$exe" ode "$tmp/short.ini" -o "$tmp/f" --dt 2e-4
[ ! -s "$tmp/err" ] || { echo "FAIL fine: unexpected stderr"; cat "$tmp/err"; fail=1; }
check missing-case 2 "$exe" ode "$tmp/nope.ini"   # bad input, as in every command
printf '[mechanism]\nunits = 0\n' > "$tmp/bad.ini"
check bad-case 2 "$exe" ode "$tmp/bad.ini" -o "$tmp/b"
[ "$(wc -l <"$tmp/err")" = 1 ] || { echo "FAIL bad-case: not one line"; cat "$tmp/err"; fail=1; }
check bad-dt 2 "$exe" ode "$tmp/short.ini" --dt -1
check bad-stepper 2 "$exe" ode "$tmp/short.ini" --stepper rk4
check bad-option 2 "$exe" ode "$tmp/short.ini" --frobnicate
# after an ODE error the world is leaked on purpose (README-odesim.md): no leak check here
ASAN_OPTIONS="${ASAN_OPTIONS:-}:detect_leaks=0" check breakdown 1 "$exe" ode "$tmp/short.ini" -o "$tmp/x" --cfm 0
grep -q "solver breakdown" "$tmp/err" || { echo "FAIL breakdown message"; cat "$tmp/err"; fail=1; }
# the drive laws: a force table beside the case file, and a prescribed motion (the
# servo): drive_force in trajectory.csv, the base wrench in forces.csv, the summary's peaks
mkdir -p "$tmp/drive"
printf 't,F\n0,-40\n0.02,-10\n' > "$tmp/drive/F.csv"
sed -e 's/^slider_force = -40.0$//' -e 's/^\[initial\]$/[drive]\nmode = table\nforce_table = F.csv\n[initial]/' \
    "$tmp/short.ini" > "$tmp/drive/table.ini"
check table 0 "$exe" ode "$tmp/drive/table.ini" -o "$tmp/dt" --dt 2e-4
awk -F, 'NR == 1 { ok = $5 == "drive_force" } $1 == "0.01" { ok = ok && $5 == -25 } END { exit !ok }' \
    "$tmp/dt/trajectory.csv" || { echo "FAIL table: drive_force column"; head -3 "$tmp/dt/trajectory.csv"; fail=1; }
head -1 "$tmp/dt/forces.csv" | grep -q 'prism_x,base_fx,base_fy,base_mz$' ||
    { echo "FAIL table: base columns"; fail=1; }
sed -e 's/^slider_force = -40.0$/gravity_y = -9.81/' -e 's/^\[initial\]$/[drive]\nmode = motion\nmotion_profile = quintic\nmotion_time = 0.04\n[initial]/' \
    "$tmp/short.ini" > "$tmp/drive/motion.ini"
check motion 0 "$exe" ode "$tmp/drive/motion.ini" -o "$tmp/dm" --dt 2e-4
grep -q '"reason":[[:space:]]*"motion_time"' "$tmp/dm/summary.json" &&
    grep -q '"drive_force":[[:space:]]*{' "$tmp/dm/summary.json" &&
    grep -q '"mz":[[:space:]]*{' "$tmp/dm/summary.json" && grep -q '"servo: ' "$tmp/dm/summary.json" ||
    { echo "FAIL motion: summary.json"; fail=1; }
[ "$(tail -1 "$tmp/dm/trajectory.csv" | cut -d, -f1)" = 0.04 ] ||
    { echo "FAIL motion: does not end at T"; tail -1 "$tmp/dm/trajectory.csv"; fail=1; }
finish cli_ode
