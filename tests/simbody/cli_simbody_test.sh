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
finish cli_simbody
