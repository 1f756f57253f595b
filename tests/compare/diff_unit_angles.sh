#!/usr/bin/env bash
# diff_unit_angles.sh BIN CASES_DIR -- `scissor-xval diff` holds the units' own angles
# (trajectory.csv's theta_2..theta_N, omega_2..omega_N of a case with units of their own,
# docs/model.md) as columns of their own, with theta's and omega's tolerances:
# - two runs of the tapered boom (general IC solver): identical ones pass without
#   --allow-missing and the table lists theta_2..theta_4, omega_2..omega_4;
# - theta_3 0.01 rad off on one row fails on theta_3 alone (exit 1); omega_4 1e-3 off
#   fails on omega_4;
# - a copy without the unit angles (a tool that does not write them) lacks them: the diff
#   fails and names them (trajectory.csv: 6 of 10 columns ...), --allow-missing passes;
# - --csv lists them; --subset against a decimated copy and --interpolate keep them;
# - runs of equal units have no such columns: their diff is unchanged and --columns
#   theta_2 matches no column (exit 2).
set -u
bin=$1
cases=$2
source "$(dirname "$0")/check_lib.sh"

run() { # run EXPECTED_EXIT NAME ARGS...: output in $tmp/out, $tmp/err
    local want=$1 name=$2
    shift 2
    "$bin" diff "$@" >"$tmp/out" 2>"$tmp/err"
    local rc=$?
    check "$name: exit $rc, expected $want" test $rc = "$want"
    [ $rc = "$want" ] || cat "$tmp/out" "$tmp/err" >&2
}
# copy_run SRC DST: a copy of a result directory (the three CSVs and summary.json)
copy_run() { mkdir -p "$2" && cp "$1"/trajectory.csv "$1"/hinges.csv "$1"/forces.csv "$1"/summary.json "$2"/; }
# set_value DIR COLUMN ROW DELTA: trajectory.csv's COLUMN on data row ROW plus DELTA
set_value() {
    awk -F, -v OFS=, -v c="$2" -v r="$3" -v d="$4" \
        'NR == 1 { for (i = 1; i <= NF; i++) if ($i == c) k = i }
         NR == r + 1 { $k = sprintf("%.17g", $k + d) } { print }' \
        "$1/trajectory.csv" >"$1/t.tmp" && mv "$1/t.tmp" "$1/trajectory.csv"
}

b=$tmp/boom
"$bin" linkage "$cases/tapered-boom.ini" -o "$b" -q >/dev/null
check "the boom's trajectory.csv has theta_2 .. omega_4" \
    grep -q '^t,theta,omega,delta,drive_force,theta_2,theta_3,theta_4,omega_2,omega_3,omega_4$' "$b/trajectory.csv"

# --- identical runs pass, the unit angles compared
copy_run "$b" "$tmp/same"
run 0 "identical runs" "$b" "$tmp/same" --top 200
for c in theta_2 theta_3 theta_4 omega_2 omega_3 omega_4; do
    check "identical runs: $c compared" grep -q "^$c " "$tmp/out"
done
check "identical runs: nothing missing" eval "! grep -q 'not compared\|missing' $tmp/out"

# --- theta_3 0.01 rad off on one row fails, on theta_3
copy_run "$b" "$tmp/theta3"
set_value "$tmp/theta3" theta_3 200 0.01
run 1 "theta_3 0.01 rad off" "$b" "$tmp/theta3"
check "theta_3 off: the summary says 1 column failed" grep -q "^FAIL: 1 of .* columns out of tolerance" "$tmp/out"
check "theta_3 off: theta_3 is the failing column" grep -q "^theta_3 *FAIL " "$tmp/out"
ratio_ok=$(grep -c "^theta_2 *ok " "$tmp/out")
check "theta_3 off: theta_2 still ok (listed with --top)" test "$ratio_ok" -le 1
run 0 "theta_3 off, deselected" "$b" "$tmp/theta3" --columns 'theta,theta_2,theta_4,omega*,*_x'
# --- omega_4 off fails on omega_4
copy_run "$b" "$tmp/omega4"
set_value "$tmp/omega4" omega_4 100 1e-3
run 1 "omega_4 1e-3 rad/s off" "$b" "$tmp/omega4"
check "omega_4 off: omega_4 is the failing column" grep -q "^omega_4 *FAIL " "$tmp/out"

# --- a run without the unit angles lacks them
copy_run "$b" "$tmp/plain"
cut -d, -f1-5 "$b/trajectory.csv" >"$tmp/plain/trajectory.csv"
run 1 "a run without the unit angles" "$b" "$tmp/plain"
check "without the unit angles: named as missing" \
    grep -q "missing in $tmp/plain: trajectory.csv: 6 of 10 columns, all but theta omega delta drive_force (not compared)" "$tmp/out"
run 0 "without the unit angles, --allow-missing" "$b" "$tmp/plain" --allow-missing

# --- --csv lists them; --subset against a decimated copy; --interpolate
run 0 "--csv" "$b" "$tmp/same" --csv "$tmp/diff.csv"
check "--csv: a theta_3 row" grep -q '^theta_3,trajectory.csv,' "$tmp/diff.csv"
mkdir -p "$tmp/dec"
for f in trajectory hinges forces; do
    awk 'NR == 1 || NR % 20 == 2 { print; last = NR; next } { line = $0 } END { if (last != NR) print line }' \
        "$b/$f.csv" >"$tmp/dec/$f.csv"
done
cp "$b/summary.json" "$tmp/dec/"
run 0 "--subset against a decimated copy" "$b" "$tmp/dec" --subset --top 200
check "--subset: theta_4 compared" grep -q "^theta_4 " "$tmp/out"
set_value "$tmp/dec" theta_4 3 0.01
run 1 "--subset, theta_4 off" "$b" "$tmp/dec" --subset
run 1 "--interpolate, theta_4 off" "$b" "$tmp/dec" --interpolate
check "--interpolate: theta_4 fails" grep -q "^theta_4 *FAIL " "$tmp/out"

# --- equal units: no unit-angle columns
p=$tmp/paper
"$bin" analytic "$cases/paper.ini" -o "$p" -q >/dev/null
run 0 "equal units" "$p" "$p"
check "equal units: no theta_2 column" eval "! grep -q '^theta_2 ' $tmp/out"
run 2 "equal units, --columns theta_2" "$p" "$p" --columns theta_2
check "equal units, --columns theta_2: matches no column" grep -q "'theta_2' matches no column" "$tmp/err"

echo "diff_unit_angles: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
