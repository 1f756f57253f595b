#!/usr/bin/env bash
# Motion mode's start (odesim/README.md, "the servo"): paper-smooth.ini (cycloidal) against
# the analytic inverse dynamics. The first 10 ms (rows 0-9, where the old warm-up
# extrapolation from steps 3, 6, 9 put row 0 off by 8.3e-7 of the peak at dt 1e-3 and
# 5.3e-7 at 2.5e-4) within 3e-7 of the peaks for the drive force and k_1's force at dt
# 1e-3, 5e-4, 2.5e-4; over all rows, the observed order from 1e-3 to 5e-4 >= 1.8 for
# theta, delta, the drive force and k_1's force.
set -u
exe=$1 data=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
case=$data/cases/paper-smooth.ini
"$exe" analytic "$case" -o "$tmp/a" >/dev/null 2>&1 || { echo "FAIL analytic"; exit 1; }
# max |a - b| / peak |a| of column COL over the rows with t <= TMAX (the stop row excluded)
err() { # file_a file_b column tmax
    awk -F, -v col="$3" -v tmax="$4" '
        FNR == 1 { for (i = 1; i <= NF; i++) if ($i == col) c = i; next }
        NR == FNR { a[FNR] = $c; ta[FNR] = $1; na = FNR; next }
        FNR < na && ta[FNR] == $1 { p = a[FNR] < 0 ? -a[FNR] : a[FNR]; if (p > peak) peak = p
          if ($1 + 0 <= tmax + 0) { d = a[FNR] - $c; if (d < 0) d = -d; if (d > e) e = d } }
        END { if (c == 0 || peak == 0) { print "nan"; exit 1 }; printf "%.6e\n", e / peak }' "$1" "$2"
}
for dt in 1e-3 5e-4 2.5e-4; do
    "$exe" ode "$case" -o "$tmp/o$dt" --dt "$dt" -q >/dev/null 2>&1 || { echo "FAIL ode $dt"; exit 1; }
    for fc in trajectory.csv:drive_force forces.csv:k_1_fy; do
        f=${fc%%:*} col=${fc#*:}
        e=$(err "$tmp/a/$f" "$tmp/o$dt/$f" "$col" 0.0095)
        echo "dt $dt: $col, first 10 ms: $e of the peak"
        awk -v e="$e" 'BEGIN { exit !(e <= 3e-7) }' || { echo "FAIL dt $dt: $col first rows beyond 3e-7"; fail=1; }
    done
done
for fc in trajectory.csv:theta trajectory.csv:delta trajectory.csv:drive_force forces.csv:k_1_fy; do
    f=${fc%%:*} col=${fc#*:}
    e1=$(err "$tmp/a/$f" "$tmp/o1e-3/$f" "$col" 1e9) e2=$(err "$tmp/a/$f" "$tmp/o5e-4/$f" "$col" 1e9)
    awk -v a="$e1" -v b="$e2" -v col="$col" 'BEGIN { o = log(a / b) / log(2)
        printf "%s: all rows %.3g (1e-3), %.3g (5e-4), order %.2f\n", col, a, b, o; exit !(o >= 1.8) }' ||
        { echo "FAIL $col: order below 1.8"; fail=1; }
done
[ $fail = 0 ] && echo "motion_start: all passed"
exit $fail
