#!/usr/bin/env bash
# smooth_deployment_test.sh BIN ROOT -- scripts/smooth-deployment (analytic, quick) and its
# table against an independent derivation, with the tolerances stated here:
#   constant F = -40 N: omega at theta_stop -14.8 rad/s (+- 0.05), largest hinge force
#     8885 N (+- 0.5) at k_1, at theta_stop;
#   cycloidal, T = 2.675 s: largest hinge force 463 N (+- 0.5), 19x lower than the constant
#     force's; drive force between -283.5 N (+- 0.15) and +18.3 N (+- 0.05);
#   both profiles end at T at rest; the plot is written (PNG and SVG) with gnuplot.
set -u
bin=$1
root=$2
source "$(dirname "$0")/check_lib.sh"
"$root/scripts/smooth-deployment" --sx "$bin" -o "$tmp/s" >"$tmp/out" 2>"$tmp/err"
check "script exit 0 (the sweep and the runs agree)" test $? = 0
t=$tmp/s/table.csv
# val DRIVE COLUMN
val() { awk -F, -v d="$1" -v c="$2" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == c) k = i }
                                     $1 == d && $2 == "analytic" { print $k }' "$t"; }
check "constant: omega -14.8 (got $(val constant omega_end))" near "$(val constant omega_end)" -14.8 0.05
check "constant: 8885 N (got $(val constant peak_hinge_force))" near "$(val constant peak_hinge_force)" 8885 0.5
check "constant: at k_1" test "$(val constant peak_hinge_joint)" = k_1
check "constant: at theta_stop" near "$(val constant peak_hinge_theta)" 0.1 1e-9
check "cycloidal: 463 N (got $(val cycloidal peak_hinge_force))" near "$(val cycloidal peak_hinge_force)" 463 0.5
check "cycloidal: 19x lower" awk -v a="$(val constant peak_hinge_force)" -v b="$(val cycloidal peak_hinge_force)" 'BEGIN { exit !(a / b >= 19) }'
check "cycloidal: drive min -283.5 (got $(val cycloidal drive_force_min))" near "$(val cycloidal drive_force_min)" -283.5 0.15
check "cycloidal: drive max 18.3 (got $(val cycloidal drive_force_max))" near "$(val cycloidal drive_force_max)" 18.3 0.05
for d in cycloidal quintic; do
    check "$d: ends at T" near "$(val $d t_end)" 2.675 1e-12
    check "$d: at rest" near "$(val $d omega_end)" 0 1e-9
done
check "constant drive force is -40" test "$(val constant drive_force_min) $(val constant drive_force_max)" = "-40 -40"
check "table.md names the three drives" test "$(grep -c -E '^\| (constant F = -40 N|cycloidal, T = 2.675 s|quintic, T = 2.675 s) \|' "$tmp/s/table.md")" = 3
if command -v gnuplot >/dev/null 2>&1; then
    check "smooth.png" test -s "$tmp/s/smooth.png"
    check "smooth.svg names the drives" grep -q "cycloidal" "$tmp/s/smooth.svg"
fi
"$root/scripts/smooth-deployment" --bogus >/dev/null 2>&1
check "bad option exits 2" test $? = 2
echo "smooth_deployment: $pass passed, $fail failed"
test "$fail" = 0
