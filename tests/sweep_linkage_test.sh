#!/usr/bin/env bash
# sweep_linkage_test.sh BIN DATA_DIR -- a sweep runs the general IC solver when its
# [sweep] models list names it (models = linkage): every case's record has a "linkage"
# object whose errors against the closed form (an independent derivation, run on the same
# case) are at rounding (theta <= 1e-12 rad, joint force <= 1e-10 of its peak, stop time
# <= 1e-12 s); merge gives sweep.csv the linkage_* columns, the same with 1 job and 2;
# a sweep without it has none (its table unchanged); a model of no name is FILE:LINE.
set -u
bin=$1
data=$2
source "$(dirname "$0")/compare/check_lib.sh"
run() { "$@" >"$tmp/out" 2>"$tmp/err"; echo $?; }

cat >"$tmp/lk.ini" <<INI
; the paper's chain with 1, 2 and 4 units under two forces, the general solver beside
[sweep]
base = $data/cases/paper.ini
mode = grid
models = linkage

[vary]
mechanism.units = 1, 2, 4
load.slider_force = -60, -30
INI
check "models = linkage: exit 0" test "$(run "$bin" sweep "$tmp/lk.ini" -o "$tmp/one" -q)" = 0
[ -s "$tmp/one/results.jsonl" ] || cat "$tmp/out" "$tmp/err" >&2
check "6 records" test "$(grep -c '"linkage":{' "$tmp/one/results.jsonl")" = 6
check "2 jobs: exit 0" test "$(run "$bin" sweep "$tmp/lk.ini" -o "$tmp/two" -j 2 -q)" = 0
check "merge: exit 0" test "$(run "$bin" merge "$tmp/one" -o "$tmp/m1")" = 0
check "merge 2 jobs: exit 0" test "$(run "$bin" merge "$tmp/two" -o "$tmp/m2")" = 0
check "1 job = 2 jobs (csv)" cmp -s "$tmp/m1/sweep.csv" "$tmp/m2/sweep.csv"
check "sweep.csv: linkage columns" \
    grep -q ',linkage_t_stop,linkage_stop_time_err,linkage_theta_err,linkage_omega_rel,linkage_force_rel,linkage_force_where,linkage_energy_residual,verdict,error$' "$tmp/m1/sweep.csv"
for r in 1 2 3 4 5 6; do
    th=$(csv_value "$tmp/m1/sweep.csv" linkage_theta_err $r)
    fr=$(csv_value "$tmp/m1/sweep.csv" linkage_force_rel $r)
    ts=$(csv_value "$tmp/m1/sweep.csv" linkage_stop_time_err $r)
    check "case $r: linkage theta error $th <= 1e-12 rad" le "${th#-}" 1e-12
    check "case $r: linkage force error $fr <= 1e-10 of peak" le "$fr" 1e-10
    check "case $r: linkage stop time error $ts within 1e-12 s" near "$ts" 0 1e-12
done
# without models: the table has no linkage columns
check "paper-force: exit 0" test "$(run "$bin" sweep "$data/sweeps/paper-force.ini" -o "$tmp/plain" -q)" = 0
run "$bin" merge "$tmp/plain" -o "$tmp/mp" >/dev/null
check "without models: no linkage columns" eval "! grep -q linkage_ $tmp/mp/sweep.csv"
check "without models: no linkage object" eval "! grep -q '\"linkage\"' $tmp/plain/results.jsonl"
# a model of no name
sed 's/^models = linkage$/models = linkage, simbdy/' "$tmp/lk.ini" >"$tmp/bad.ini"
check "models = simbdy: exit 2" test "$(run "$bin" sweep "$tmp/bad.ini" -o "$tmp/bad")" = 2
check "models = simbdy: FILE:LINE message" \
    grep -q "bad.ini:5: models: expected a list of analytic, ode, linkage, got 'simbdy'" "$tmp/err"

echo "sweep_linkage: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
