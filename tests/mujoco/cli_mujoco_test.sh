#!/usr/bin/env bash
# scissor-xval mujoco: outputs, exit statuses (0 ok, 2 bad input, killed by SIGINT), the
# refusal of a case key the engine does not model, --help.
source "$(dirname "${BASH_SOURCE[0]}")/../engine_cli.sh" "$@"
check help 0 "$exe" mujoco --help
grep -q "usage: scissor-xval mujoco" "$tmp/out" && grep -q -- "--settings S" "$tmp/out" ||
    { echo "FAIL help text"; fail=1; }
check run 0 "$exe" mujoco "$tmp/short.ini" -o "$tmp/o"
check_written "$tmp/o"
grep -q '"model":[[:space:]]*"mujoco"' "$tmp/o/summary.json" &&
    grep -q '"engine":[[:space:]]*"MuJoCo 2' "$tmp/o/summary.json" &&
    grep -q '"max_constraint_violation"' "$tmp/o/summary.json" &&
    grep -q '"clearance"' "$tmp/o/summary.json" &&
    grep -q '"reason":[[:space:]]*"t_end"' "$tmp/o/summary.json" ||
    { echo "FAIL summary.json lacks model/engine/checks/clearance/stop"; fail=1; }
check_rows "$tmp/o" 52
grep -q "tuned rk4 dt 0.00025" "$tmp/out" || { echo "FAIL stdout"; cat "$tmp/out"; fail=1; }
# the same columns as ode's: diff takes the two (comparable, never 2) and, both engines
# deterministic, fails at diff's default tolerances: exit 1 (60 of 75 columns out,
# errors ~1e-6 of the peaks at dt 1e-3)
"$exe" ode "$tmp/short.ini" -o "$tmp/ode" -q 2>/dev/null
"$exe" diff "$tmp/ode" "$tmp/o" -q >/dev/null 2>&1
rc=$?
[ $rc = 1 ] || { echo "FAIL diff against ode: exit $rc, expected 1 (compared, out of tolerance)"; fail=1; }
for args in "--integrator euler" "--integrator implicit" "--settings defaults" "--dt 1e-3"; do
    # shellcheck disable=SC2086
    check "run $args" 0 "$exe" mujoco "$tmp/short.ini" -o "$tmp/v" -q $args
done
# MuJoCo's defaults on the paper case: written, flagged (stderr and summary.json)
check defaults-flagged 0 "$exe" mujoco "$data/cases/paper.ini" -o "$tmp/d" --settings defaults --integrator euler
grep -q "warning: mujoco .*: the closure at i_11 is violated by .* m at t = .*: this is not the mechanism's motion" "$tmp/err" ||
    { echo "FAIL defaults: no warning"; cat "$tmp/err"; fail=1; }
grep -q '"warnings":[[:space:]]*\[[[:space:]]*"the closure at i_11' "$tmp/d/summary.json" ||
    { echo "FAIL defaults: warning not in summary.json"; fail=1; }
grep -q '"warnings":[[:space:]]*\[\]' "$tmp/o/summary.json" || { echo "FAIL tuned run warned"; fail=1; }
check no-write 0 "$exe" mujoco "$tmp/short.ini" -o "$tmp/nw" --no-write -q
[ ! -e "$tmp/nw" ] || { echo "FAIL no-write wrote"; fail=1; }
# a case key the engine does not model: exit 2, one line naming the key and the engine
sed -e 's/^slider_force = -40.0$//' -e 's/^\[initial\]$/[drive]\nmode = motion\nmotion_time = 0.04\n[initial]/' \
    "$tmp/short.ini" > "$tmp/motion.ini"
check motion 2 "$exe" mujoco "$tmp/motion.ini" -o "$tmp/m"
grep -qx "scissor-xval: $tmp/motion.ini: mujoco: \[drive\] mode = motion is not supported by this engine" "$tmp/err" &&
    [ "$(wc -l <"$tmp/err")" = 1 ] || { echo "FAIL motion message"; cat "$tmp/err"; fail=1; }
[ ! -e "$tmp/m" ] || { echo "FAIL motion: output written"; fail=1; }
# a force table is modelled
mkdir -p "$tmp/drive"
printf 't,F\n0,-40\n0.02,-10\n' > "$tmp/drive/F.csv"
sed -e 's/^slider_force = -40.0$//' -e 's/^\[initial\]$/[drive]\nmode = table\nforce_table = F.csv\n[initial]/' \
    "$tmp/short.ini" > "$tmp/drive/table.ini"
check table 0 "$exe" mujoco "$tmp/drive/table.ini" -o "$tmp/dt"
awk -F, 'NR == 1 { ok = $5 == "drive_force" } $1 == "0.01" { ok = ok && $5 == -25 } END { exit !ok }' \
    "$tmp/dt/trajectory.csv" || { echo "FAIL table: drive_force column"; fail=1; }
check off-grid 2 "$exe" mujoco "$data/cases/paper.ini" -o "$tmp/g" --dt 0.0015
grep -q -- "--dt: 0.0015 s does not divide the sample interval 0.001 s" "$tmp/err" ||
    { echo "FAIL off-grid message"; cat "$tmp/err"; fail=1; }
check tiny-dt 2 "$exe" mujoco "$data/cases/paper.ini" -o "$tmp/t" --dt 1e-12
check bad-integrator 2 "$exe" mujoco "$tmp/short.ini" --integrator rk45
grep -q "scissor-xval: --integrator: expected rk4, euler or implicit, got 'rk45'" "$tmp/err" ||
    { echo "FAIL bad-integrator message"; cat "$tmp/err"; fail=1; }
check bad-settings 2 "$exe" mujoco "$tmp/short.ini" --settings tight
check bad-dt 2 "$exe" mujoco "$tmp/short.ini" --dt -1
check bad-option 2 "$exe" mujoco "$tmp/short.ini" --frobnicate
check two-cases 2 "$exe" mujoco "$tmp/short.ini" "$tmp/short.ini"
check missing-case 2 "$exe" mujoco "$tmp/nope.ini"
# Ctrl-C: the message with the time, nothing written, then death by SIGINT (a shell's 130)
sed -e 's/^t_end = 0.05$/t_end = 1000/' -e 's/^theta_stop = 0.1$/theta_stop = 3.1/' \
    -e 's/^slider_force = -40.0$/slider_force = 0/' "$tmp/short.ini" > "$tmp/long.ini"
interrupted interrupt INT 1 "$exe" mujoco "$tmp/long.ini" -o "$tmp/i"
grep -q "interrupted by signal 2 at t = " "$tmp/err" || { echo "FAIL interrupt message"; cat "$tmp/err"; fail=1; }
[ ! -e "$tmp/i/summary.json" ] || { echo "FAIL interrupt: summary.json written"; fail=1; }
# a linkage file (no [mechanism]): the general files, summary.json with the linkage
check linkage 0 "$exe" mujoco "$data/linkages/four-bar.ini" -o "$tmp/l"
for f in bodies.csv points.csv reactions.csv input.csv summary.json; do
    [ -s "$tmp/l/$f" ] || { echo "FAIL linkage: $f missing"; fail=1; }
done
[ ! -e "$tmp/l/trajectory.csv" ] || { echo "FAIL linkage: trajectory.csv written"; fail=1; }
[ "$(wc -l <"$tmp/l/input.csv")" = 2002 ] || { echo "FAIL linkage: input.csv rows"; fail=1; }
head -1 "$tmp/l/reactions.csv" | grep -qx 't,O_fx,O_fy,O_mz,A_fx,A_fy,A_mz,B_fx,B_fy,B_mz,D_fx,D_fy,D_mz' ||
    { echo "FAIL linkage: reactions.csv header"; fail=1; }
awk -F, 'NR == 2 { exit !($6 != "nan" && $6 + 0 != 0) }' "$tmp/l/input.csv" || { echo "FAIL linkage: input_force"; fail=1; }
grep -q '"model":[[:space:]]*"mujoco"' "$tmp/l/summary.json" &&
    grep -q '"linkage":' "$tmp/l/summary.json" &&
    grep -q '"reason":[[:space:]]*"t_end"' "$tmp/l/summary.json" &&
    grep -q '"max_constraint_violation_joint":[[:space:]]*"D"' "$tmp/l/summary.json" ||
    { echo "FAIL linkage: summary.json"; cat "$tmp/l/summary.json"; fail=1; }
grep -q "linkage four-bar: 3 moving bodies, 4 joints" "$tmp/out" || { echo "FAIL linkage stdout"; cat "$tmp/out"; fail=1; }
# a linkage the engine cannot represent: exit 2, one line naming it, nothing written
sed -e '/^magnitude = /d' -e 's/^mode = force$/mode = motion\nmotion_time = 1/' -e 's/^rate = 2.0$/rate = 0\nstop = 3/' \
    "$data/linkages/four-bar.ini" > "$tmp/motion-link.ini"
check linkage-motion 2 "$exe" mujoco "$tmp/motion-link.ini" -o "$tmp/lm"
grep -qx "mujoco: $tmp/motion-link.ini: \[drive\] mode = motion is not supported by this engine" "$tmp/err" ||
    { echo "FAIL linkage-motion message"; cat "$tmp/err"; fail=1; }
[ "$(wc -l <"$tmp/err")" = 1 ] && [ ! -e "$tmp/lm" ] || { echo "FAIL linkage-motion: lines or output"; fail=1; }
# bad linkage content: the reader's line, exit 2
sed -e 's/^mass = 2.5$/mass = heavy/' "$data/linkages/four-bar.ini" > "$tmp/bad-link.ini"
check linkage-bad 2 "$exe" mujoco "$tmp/bad-link.ini" -o "$tmp/lb"
grep -q "bad-link.ini:[0-9]*: mass: " "$tmp/err" && [ ! -e "$tmp/lb" ] ||
    { echo "FAIL linkage-bad message"; cat "$tmp/err"; fail=1; }
# units of their own: the case's linkage, both sets of files, theta_2 in trajectory.csv
check units 0 "$exe" mujoco "$data/cases/tapered-boom.ini" -o "$tmp/u" -q
for f in trajectory.csv hinges.csv forces.csv bodies.csv reactions.csv input.csv summary.json; do
    [ -s "$tmp/u/$f" ] || { echo "FAIL units: $f missing"; fail=1; }
done
head -1 "$tmp/u/trajectory.csv" | grep -q ',theta_2,' || { echo "FAIL units: no theta_2"; fail=1; }
grep -q '"case":' "$tmp/u/summary.json" && grep -q '"reason":[[:space:]]*"theta_stop"' "$tmp/u/summary.json" ||
    { echo "FAIL units: summary.json"; fail=1; }
# Ctrl-C in a linkage run: the message, no summary.json, death by SIGINT
sed -e 's/^t_end = 2$/t_end = 100/' "$data/linkages/four-bar.ini" > "$tmp/long-link.ini"
interrupted linkage-interrupt INT 1 "$exe" mujoco "$tmp/long-link.ini" -o "$tmp/li"
grep -q "interrupted by signal 2 at t = " "$tmp/err" || { echo "FAIL linkage interrupt message"; cat "$tmp/err"; fail=1; }
[ ! -e "$tmp/li/summary.json" ] || { echo "FAIL linkage interrupt: summary.json written"; fail=1; }
finish cli_mujoco
