#!/usr/bin/env bash
# scissor-xval simbody: outputs, exit statuses (0 ok, 1 failure, 2 bad input, 130
# interrupted), motion mode, --help.
set -u
exe=$1 data=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
check() { # name expected-status command...
    local name=$1 want=$2; shift 2
    "$@" >"$tmp/out" 2>"$tmp/err"
    local got=$?
    if [ "$got" != "$want" ]; then
        echo "FAIL $name: exit $got, expected $want"; cat "$tmp/err"; fail=1
    fi
}
check help 0 "$exe" simbody --help
grep -q "usage: scissor-xval simbody" "$tmp/out" || { echo "FAIL help text"; fail=1; }
cat > "$tmp/short.ini" <<'INI'
[mechanism]
units = 2
pole_length = 0.5
pole_radius = 0.002
pole_mass = 1.0
[load]
slider_force = -40.0
[initial]
theta = 2.5
[run]
theta_stop = 0.1
t_end = 0.05
INI
check run 0 "$exe" simbody "$tmp/short.ini" -o "$tmp/o"
for f in trajectory.csv hinges.csv forces.csv summary.json; do
    [ -s "$tmp/o/$f" ] || { echo "FAIL run: $f missing"; fail=1; }
done
grep -q '"model":[[:space:]]*"simbody"' "$tmp/o/summary.json" &&
    grep -q '"max_constraint_violation"' "$tmp/o/summary.json" &&
    grep -q '"reason":[[:space:]]*"t_end"' "$tmp/o/summary.json" ||
    { echo "FAIL summary.json lacks model/checks/stop"; fail=1; }
[ "$(wc -l <"$tmp/o/trajectory.csv")" = 52 ] || { echo "FAIL rows: $(wc -l <"$tmp/o/trajectory.csv")"; fail=1; }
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
grep -q '"reason":[[:space:]]*"theta_stop"' "$tmp/m/summary.json" || { echo "FAIL motion stop"; fail=1; }
check missing-case 2 "$exe" simbody "$tmp/nope.ini"
check bad-accuracy 2 "$exe" simbody "$tmp/short.ini" --accuracy 1.5
check bad-accuracy2 2 "$exe" simbody "$tmp/short.ini" --accuracy -1
check bad-accuracy3 2 "$exe" simbody "$tmp/short.ini" --accuracy 1e-300   # would crawl
check bad-integrator 2 "$exe" simbody "$tmp/short.ini" --integrator euler
check bad-option 2 "$exe" simbody "$tmp/short.ini" --frobnicate
check usage 2 "$exe" simbody
# SIGINT during a run: exit 130, the message, nothing written
check interrupt 130 timeout --preserve-status -s INT 0.3 "$exe" simbody "$data/cases/paper.ini" -o "$tmp/i"
grep -q "interrupted by signal 2 at t = " "$tmp/err" || { echo "FAIL interrupt message"; fail=1; }
[ -e "$tmp/i/summary.json" ] && { echo "FAIL interrupt wrote summary.json"; fail=1; }
[ $fail = 0 ] && echo "cli_simbody: all passed"
exit $fail
