#!/usr/bin/env bash
# scissor-xval simbody: outputs, exit statuses (0 ok, 1 failure, 2 bad input, 130
# interrupted), motion mode, --help.
source "$(dirname "${BASH_SOURCE[0]}")/../engine_cli.sh" "$@"
check help 0 "$exe" simbody --help
grep -q "usage: scissor-xval simbody" "$tmp/out" || { echo "FAIL help text"; fail=1; }
check run 0 "$exe" simbody "$tmp/short.ini" -o "$tmp/o"
check_written "$tmp/o"
grep -q '"model":[[:space:]]*"simbody"' "$tmp/o/summary.json" &&
    grep -q '"max_constraint_violation"' "$tmp/o/summary.json" &&
    grep -q '"reason":[[:space:]]*"t_end"' "$tmp/o/summary.json" ||
    { echo "FAIL summary.json lacks model/checks/stop"; fail=1; }
check_rows "$tmp/o" 52
# the same columns as every other tool: diff against the analytic run passes at 1e-6
check analytic 0 "$exe" analytic "$tmp/short.ini" -o "$tmp/a" -q
check diff 0 "$exe" diff "$tmp/a" "$tmp/o" --rel 1e-6 --abs 1e-6
check cpodes 0 "$exe" simbody "$tmp/short.ini" -o "$tmp/c" --integrator cpodes --accuracy 1e-8 -q
check no-write 0 "$exe" simbody "$tmp/short.ini" -o "$tmp/n" --no-write -q
[ -e "$tmp/n" ] && { echo "FAIL no-write wrote $tmp/n"; fail=1; }
# motion mode (every key of the format is modelled): the drive force is the inverse
# dynamics, non-zero, and the run ends at T with the stop row
grep -v '^slider_force' "$tmp/short.ini" >"$tmp/motion.ini"
printf '[drive]\nmode = motion\nmotion_time = 0.04\n' >>"$tmp/motion.ini"
check motion 0 "$exe" simbody "$tmp/motion.ini" -o "$tmp/m" -q
[ "$(wc -l <"$tmp/m/trajectory.csv")" = 42 ] || { echo "FAIL motion rows: $(wc -l <"$tmp/m/trajectory.csv")"; fail=1; }
awk -F, 'NR > 2 && $5 != 0 { found = 1 } END { exit !found }' "$tmp/m/trajectory.csv" ||
    { echo "FAIL motion: drive_force all zero"; fail=1; }
grep -q '"reason":[[:space:]]*"motion_time"' "$tmp/m/summary.json" || { echo "FAIL motion stop"; fail=1; }
check missing-case 2 "$exe" simbody "$tmp/nope.ini"
check bad-accuracy 2 "$exe" simbody "$tmp/short.ini" --accuracy 1.5
check bad-accuracy2 2 "$exe" simbody "$tmp/short.ini" --accuracy -1
check bad-accuracy3 2 "$exe" simbody "$tmp/short.ini" --accuracy 1e-300   # would crawl
check bad-integrator 2 "$exe" simbody "$tmp/short.ini" --integrator euler
check bad-option 2 "$exe" simbody "$tmp/short.ini" --frobnicate
check usage 2 "$exe" simbody
# SIGINT during a run: the message, nothing written, then death by SIGINT (a shell's 130)
interrupted interrupt INT 0.3 "$exe" simbody "$data/cases/paper.ini" -o "$tmp/i"
grep -q "interrupted by signal 2 at t = " "$tmp/err" || { echo "FAIL interrupt message"; fail=1; }
[ -e "$tmp/i/summary.json" ] && { echo "FAIL interrupt wrote summary.json"; fail=1; }
# a linkage file (no [mechanism]): the general files, its rows on the grid, the reactions
# beside the general solver's (the test: test_simbody_linkage), the tree in summary.json
sed -e 's/^t_end = 3/t_end = 0.1/' "$data/linkages/pendulum.ini" >"$tmp/pendulum.ini"
check linkage 0 "$exe" simbody "$tmp/pendulum.ini" -o "$tmp/l"
for f in bodies.csv points.csv reactions.csv input.csv summary.json; do
    [ -s "$tmp/l/$f" ] || { echo "FAIL linkage: $f missing"; fail=1; }
done
[ "$(head -1 "$tmp/l/reactions.csv")" = "t,pin_fx,pin_fy,pin_mz" ] &&
    [ "$(head -1 "$tmp/l/input.csv")" = "t,s,s_rate,s_accel,drive,input_force,energy" ] &&
    [ "$(wc -l <"$tmp/l/input.csv")" = 102 ] ||
    { echo "FAIL linkage: headers or rows"; head -1 "$tmp/l/reactions.csv"; wc -l "$tmp/l/input.csv"; fail=1; }
grep -q '"tree":[[:space:]]*"rod on ground: Pin(pin)"' "$tmp/l/summary.json" &&
    grep -q '"accuracy":[[:space:]]*1e-11' "$tmp/l/summary.json" &&
    grep -q '"reason":[[:space:]]*"t_end"' "$tmp/l/summary.json" ||
    { echo "FAIL linkage summary.json: tree, accuracy or stop"; fail=1; }
check linkage-solver 0 "$exe" linkage "$tmp/pendulum.ini" -o "$tmp/lr" -q
paste -d, "$tmp/l/reactions.csv" "$tmp/lr/reactions.csv" | awk -F, 'NR > 1 {
    for (i = 2; i <= 4; i++) { d = $i - $(i + 4); if (d < 0) d = -d; if (d > 1e-7) bad = 1 } }
    END { exit bad }' || { echo "FAIL linkage: reactions differ from the solver's by > 1e-7 N"; fail=1; }
# a linkage it cannot build: one line naming the body and why, exit 2, nothing written
cat >"$tmp/leaf.ini" <<'LNK'
[ground]
point.O = 0 0
[body rod]
mass = 1
inertia = 0.1
point.O = 0 0
point.tip = 1 0
[body block]
mass = 0
inertia = 0
pose = 1 0 0
point.P = 0 0
[joint pin]
type = revolute
first = rod.O
second = ground.O
[joint weld]
type = fixed
first = block.P
second = rod.tip
[input]
joint = pin
value = 0.3
[run]
t_end = 0.1
LNK
check massless-leaf 2 "$exe" simbody "$tmp/leaf.ini" -o "$tmp/leaf"
[ "$(wc -l <"$tmp/err")" = 1 ] && grep -q "body 'block' has no mass" "$tmp/err" && [ ! -e "$tmp/leaf/summary.json" ] ||
    { echo "FAIL massless leaf: message or output"; cat "$tmp/err"; fail=1; }
sed -e 's/^first = rod.O/first = rod.Q/' "$tmp/pendulum.ini" >"$tmp/badpoint.ini"
check bad-linkage 2 "$exe" simbody "$tmp/badpoint.ini" -o "$tmp/bad"
[ "$(wc -l <"$tmp/err")" = 1 ] || { echo "FAIL bad linkage: not one line"; cat "$tmp/err"; fail=1; }
# SIGINT during a linkage run: nothing written, death by SIGINT
interrupted linkage-interrupt INT 0.3 "$exe" simbody "$data/linkages/slider-crank.ini" -o "$tmp/li"
grep -q "interrupted by signal 2 at t = " "$tmp/err" || { echo "FAIL linkage interrupt message"; cat "$tmp/err"; fail=1; }
[ -e "$tmp/li/summary.json" ] && { echo "FAIL linkage interrupt wrote summary.json"; fail=1; }
finish cli_simbody
