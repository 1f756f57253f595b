#!/usr/bin/env bash
# sweep_test.sh BIN DATA_DIR -- sweeps: 1 job, 2 jobs and 3 shards merge into the same
# table; a sweep killed half-way and restarted ends with every case once; a torn last
# line is cut and its case rerun; bad sweep files give FILE:LINE errors.
set -u
bin=$1
data=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
fail=0
check() {
    local what=$1
    shift
    if "$@"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: $what" >&2; fi
}
run() { "$@" >"$tmp/out" 2>"$tmp/err"; echo $?; }
uniq_indices() { grep -o '"index":[0-9]*' "$1" | sort | uniq | wc -l; }
all_indices() { grep -c '"index":' "$1"; }

spec=$data/sweeps/paper-force.ini
check "1 job" test "$(run "$bin" sweep "$spec" -o "$tmp/one" -q)" = 0
check "2 jobs" test "$(run "$bin" sweep "$spec" -o "$tmp/two" -j 2 -q)" = 0
for k in 1 2 3; do
    check "shard $k/3" test "$(run "$bin" sweep "$spec" -o "$tmp/shard$k" --shard $k/3 -q)" = 0
done
check "merge one" test "$(run "$bin" merge "$tmp/one" -o "$tmp/m1")" = 0
check "merge two" test "$(run "$bin" merge "$tmp/two" -o "$tmp/m2")" = 0
check "merge shards" test "$(run "$bin" merge "$tmp/shard1" "$tmp/shard2" "$tmp/shard3" -o "$tmp/m3")" = 0
check "1 job = 2 jobs (csv)" cmp -s "$tmp/m1/sweep.csv" "$tmp/m2/sweep.csv"
check "1 job = 3 shards (csv)" cmp -s "$tmp/m1/sweep.csv" "$tmp/m3/sweep.csv"
check "1 job = 3 shards (md)" cmp -s "$tmp/m1/sweep.md" "$tmp/m3/sweep.md"
check "15 rows + header" test "$(wc -l <"$tmp/m1/sweep.csv")" = 16
check "missing shard: exit 1" test "$(run "$bin" merge "$tmp/shard1" "$tmp/shard2" -o "$tmp/m4")" = 1
check "missing shard: message" grep -q "missing" "$tmp/err"
check "a rerun adds nothing" test "$(run "$bin" sweep "$spec" -o "$tmp/one" -q)" = 0
check "a rerun adds nothing (lines)" test "$(all_indices "$tmp/one/results.jsonl")" = 15

# random mode: shards draw the same values as one run
rspec=$data/sweeps/design-random.ini
check "random 1 job" test "$(run "$bin" sweep "$rspec" -o "$tmp/r1" -q)" = 0
check "random shard 1/2" test "$(run "$bin" sweep "$rspec" -o "$tmp/r2a" --shard 1/2 -q)" = 0
check "random shard 2/2" test "$(run "$bin" sweep "$rspec" -o "$tmp/r2b" --shard 2/2 -j 2 -q)" = 0
"$bin" merge "$tmp/r1" -o "$tmp/rm1" >/dev/null
"$bin" merge "$tmp/r2a" "$tmp/r2b" -o "$tmp/rm2" >/dev/null
check "random: 1 run = 2 shards" cmp -s "$tmp/rm1/sweep.csv" "$tmp/rm2/sweep.csv"

# with the ODE model and the comparison: 2 jobs = 2 shards, and every case has a verdict
ospec=$data/sweeps/ode-check.ini
if "$bin" ode --help >/dev/null 2>&1; then
    check "ode sweep, 2 jobs" test "$(run "$bin" sweep "$ospec" -o "$tmp/o1" -j 2 -q)" = 0
    check "ode sweep, shard 1/2" test "$(run "$bin" sweep "$ospec" -o "$tmp/o2" --shard 1/2 -q)" = 0
    check "ode sweep, shard 2/2" test "$(run "$bin" sweep "$ospec" -o "$tmp/o3" --shard 2/2 -q)" = 0
    "$bin" merge "$tmp/o1" -o "$tmp/om1" >/dev/null
    "$bin" merge "$tmp/o2" "$tmp/o3" -o "$tmp/om2" >/dev/null
    check "ode sweep: 2 jobs = 2 shards" cmp -s "$tmp/om1/sweep.csv" "$tmp/om2/sweep.csv"
    check "ode sweep: 6 verdicts pass" test "$(grep -c ',pass,' "$tmp/om1/sweep.csv")" = 6
fi

# killed half-way (SIGKILL, 2 jobs), then resumed: every case exactly once. The sample
# interval makes each case ~10 ms, so that the signals land while the sweep runs.
cat >"$tmp/big.ini" <<EOS
[sweep]
base = $data/cases/paper.ini
[vary]
load.slider_force = -80:-20:20
initial.theta = 2.6:3.0:10
run.sample_interval = 2e-4
EOS
"$bin" sweep "$tmp/big.ini" -o "$tmp/big" -j 2 -q >/dev/null 2>&1 &
pid=$!
for _ in $(seq 100); do
    [ -s "$tmp/big/results.jsonl" ] && [ "$(wc -l <"$tmp/big/results.jsonl")" -ge 20 ] && break
    sleep 0.05
done
kill -KILL $pid 2>/dev/null
pkill -KILL -f "sweep $tmp/big.ini" 2>/dev/null
wait $pid 2>/dev/null
partial=$(all_indices "$tmp/big/results.jsonl")
check "killed sweep is partial ($partial of 200)" test "$partial" -lt 200
printf '{"sweep":"torn' >>"$tmp/big/results.jsonl" # a torn line, as a crash mid-write would leave
check "resume exits 0" test "$(run "$bin" sweep "$tmp/big.ini" -o "$tmp/big" -j 2 -q)" = 0
check "resumed: 200 lines" test "$(all_indices "$tmp/big/results.jsonl")" = 200
check "resumed: 200 distinct cases" test "$(uniq_indices "$tmp/big/results.jsonl")" = 200
check "resumed: no torn line" test "$(grep -c torn "$tmp/big/results.jsonl")" = 0
"$bin" sweep "$tmp/big.ini" -o "$tmp/bigclean" -q >/dev/null 2>&1
"$bin" merge "$tmp/big" -o "$tmp/bm1" >/dev/null
"$bin" merge "$tmp/bigclean" -o "$tmp/bm2" >/dev/null
check "resumed = uninterrupted" cmp -s "$tmp/bm1/sweep.csv" "$tmp/bm2/sweep.csv"

# SIGTERM: stops between cases, exit 130, resumable
"$bin" sweep "$tmp/big.ini" -o "$tmp/term" -q >/dev/null 2>"$tmp/err" &
pid=$!
for _ in $(seq 200); do # until a few cases are done (not a fixed sleep)
    [ -s "$tmp/term/results.jsonl" ] && [ "$(wc -l <"$tmp/term/results.jsonl")" -ge 5 ] && break
    sleep 0.02
done
kill -TERM $pid
wait $pid
check "SIGTERM exits 130" test $? = 130
check "SIGTERM message says resume" grep -q "run again to resume" "$tmp/err"
check "SIGTERM left the sweep partial" test "$(all_indices "$tmp/term/results.jsonl")" -lt 200

# bad sweep files
printf '[sweep]\nbase = %s/cases/paper.ini\n[vary]\nload.slider_forse = 1, 2\n' "$data" >"$tmp/bad1.ini"
check "unknown key exits 2" test "$(run "$bin" sweep "$tmp/bad1.ini" -o "$tmp/x")" = 2
check "unknown key message" grep -q "^$tmp/bad1.ini:4: load.slider_forse: not a case-file key" "$tmp/err"
printf '[sweep]\nbase = %s/cases/paper.ini\n[vary]\nload.slider_force = 1, x\n' "$data" >"$tmp/bad2.ini"
check "bad value exits 2" test "$(run "$bin" sweep "$tmp/bad2.ini" -o "$tmp/x")" = 2
check "bad value message" grep -q "^$tmp/bad2.ini:4: load.slider_force: expected a comma-separated list" "$tmp/err"
printf '[sweep]\nbase = %s/cases/paper.ini\n[vary]\ninitial.theta = 1:4:3\n' "$data" >"$tmp/bad3.ini"
check "case out of range exits 2" test "$(run "$bin" sweep "$tmp/bad3.ini" -o "$tmp/x")" = 2
check "case error names the sweep case" grep -q "sweep case 2" "$tmp/err"
check "bad shard exits 2" test "$(run "$bin" sweep "$spec" --shard 4/3)" = 2
check "merge of another sweep refused" test "$(run "$bin" merge "$tmp/one" "$tmp/r1" -o "$tmp/x")" = 2
check "merge message names the other sweep" grep -q "expected results of sweep" "$tmp/err"

echo "sweep_test: $pass passed, $fail failed"
test "$fail" = 0
