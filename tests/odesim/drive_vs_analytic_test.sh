#!/usr/bin/env bash
# The drive laws, the two models against each other at dt = 2.5e-4 (ODE). Motion
# mode: the ODE servo's drive force within 1e-3 of the peak of the analytic inverse
# dynamics' (its target); in every case the base wrench likewise, and (through
# scissor-xval diff) theta and every hinge force within 1e-3 of the forces' peak. Cases:
# the paper chain along a cycloid over 2.675 s (massless K0); the slider-mass chain along
# a quintic with gravity, pivot springs and dampers (massive K0: the slider's motor as
# the servo); the same chain driven by a force table with kinks inside steps.
set -u
exe=$1 data=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
TOL=1e-3
# the largest |a - b| of column COL over the rows of two CSVs (same grid; the stop rows,
# the last, compared only when at the same t), against TOL x the peak |a|; prints it
column_check() { # name file_a file_b column
    awk -F, -v col="$4" -v tol=$TOL -v name="$1" '
        FNR == 1 { for (i = 1; i <= NF; i++) if ($i == col) c = i; next }
        NR == FNR { a[FNR] = $c; ta[FNR] = $1; na = FNR; next }
        { nb = FNR
          if (FNR == na && ta[FNR] != $1) next
          if (!(FNR in a) || ta[FNR] != $1) { print "FAIL " name ": grids differ at row " FNR; bad = 1; exit }
          d = a[FNR] - $c; if (d < 0) d = -d; if (d > e) { e = d; te = $1 }
          p = a[FNR] < 0 ? -a[FNR] : a[FNR]; if (p > peak) peak = p }
        END { if (bad) exit 1
              if (c == 0 || na != nb || peak == 0) { print "FAIL " name ": column " col ", rows " na " vs " nb; exit 1 }
              printf "%s: %s max difference %.3g of peak %.6g (t = %s)\n", name, col, e / peak, peak, te
              exit !(e <= tol * peak) }' "$2" "$3" || { echo "FAIL $1: $4 beyond $TOL of its peak"; fail=1; }
}
run_pair() { # name case
    local name=$1 case=$2
    "$exe" analytic "$case" -o "$tmp/$name-a" >/dev/null 2>"$tmp/err" ||
        { echo "FAIL $name: analytic"; cat "$tmp/err"; fail=1; return; }
    "$exe" ode "$case" -o "$tmp/$name-o" --dt 2.5e-4 >/dev/null 2>"$tmp/err" ||
        { echo "FAIL $name: ode"; cat "$tmp/err"; fail=1; return; }
    column_check "$name" "$tmp/$name-a/trajectory.csv" "$tmp/$name-o/trajectory.csv" drive_force
    for col in base_fx base_fy base_mz; do
        column_check "$name" "$tmp/$name-a/forces.csv" "$tmp/$name-o/forces.csv" $col
    done
    "$exe" diff "$tmp/$name-a" "$tmp/$name-o" --columns 'theta,*_fx,*_fy,t_stop' --abs 0 --rel $TOL \
        --floor 1 -q > "$tmp/diff" 2>&1 || { echo "FAIL $name: diff"; cat "$tmp/diff"; fail=1; }
}
# the paper chain along a cycloid over the constant-F deployment time
sed -e 's/^slider_force = -40.0$//' \
    -e 's/^\[initial\]$/[drive]\nmode = motion\nmotion_profile = cycloidal\nmotion_time = 2.675\n[initial]/' \
    "$data/cases/paper.ini" | sed -e '/^\[tolerances\]/,$d' > "$tmp/cycloidal.ini"
run_pair cycloidal "$tmp/cycloidal.ini"
# the massive K0 along a quintic, with gravity, springs and dampers
sed -e 's/^slider_force = .*$/gravity_x = 2.0\ngravity_y = -9.81/' \
    -e 's/^\[initial\]$/[drive]\nmode = motion\nmotion_profile = quintic\nmotion_time = 2.0\n[initial]/' \
    -e 's/^slider_mass = .*$/&\npivot_stiffness = 2.0\npivot_free_angle = 1.0\npivot_damping = 0.05/' \
    "$data/cases/slider-mass.ini" | sed -e '/^\[tolerances\]/,$d' > "$tmp/quintic.ini"
run_pair quintic "$tmp/quintic.ini"
# the same chain driven by F(t), kinks at 0.5003 and 1.0007 s (the table beside the case)
printf 't,F\n0,-40\n0.5003,-10\n1.0007,-70\n3,-40\n' > "$tmp/F.csv"
sed -e 's/^mode = motion$/mode = table\nforce_table = F.csv/' -e '/^motion_/d' "$tmp/quintic.ini" > "$tmp/table.ini"
run_pair table "$tmp/table.ini"
[ $fail = 0 ] && echo "drive_vs_analytic: all passed"
exit $fail
