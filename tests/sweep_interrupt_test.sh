#!/usr/bin/env bash
# sweep_interrupt_test.sh BIN DATA_DIR -- an interrupted sweep resumes right: a chain of
# interrupts (SIGTERM and SIGINT, to the parent alone as a cluster's preemption sends it
# and to the whole process group as Ctrl-C does, with 2 workers and with 1, at several
# moments) and resumes ends with the merged table of an uninterrupted run, byte for
# byte (merge leaves the wall times out); every interrupted run dies of its signal (bash: 130 INT, 143 TERM) and says how
# to resume, and no case in flight is ever recorded. Then torn and stale lines: a torn
# last line, a torn line in the middle (a failed write), and a case an older version
# recorded as done although its ODE run was interrupted are each ignored with a message
# and run again.
set -u
bin=$1
data=$2
source "$(dirname "$0")/compare/check_lib.sh"
run() { "$@" >"$tmp/out" 2>"$tmp/err"; echo $?; }
lines() { if [ -f "$1" ]; then wc -l <"$1"; else echo 0; fi; }
distinct() { grep -o '"index":[0-9]*' "$1" | sort -u | wc -l; }

# 16 cases with the ODE check (the path where an interrupted ODE run was recorded as a
# result); dt 1e-3 makes a case ~0.1 s, so that every signal lands inside a case.
cat >"$tmp/spec.ini" <<EOS
[sweep]
base = $data/cases/paper.ini
ode = true
dt = 1e-3
[vary]
load.slider_force = -65, -60, -55, -50, -45, -40, -35, -30
mechanism.slider_mass = 0, 0.5
tolerances.theta_rel = 1e-3
tolerances.stop_time_abs = 1e-3
tolerances.force_rel = 1e-2
tolerances.order_min = 1.5
EOS
total=16
check "uninterrupted run exits 0" test "$(run "$bin" sweep "$tmp/spec.ini" -o "$tmp/ref" -j 2 -q)" = 0
check "uninterrupted merge exits 0" test "$(run "$bin" merge "$tmp/ref" -o "$tmp/refm" -q)" = 0
check "uninterrupted: every verdict passes" test "$(grep -c ',pass,' "$tmp/refm/sweep.csv")" = $total

# interrupt SIG WHO JOBS AHEAD DELAY: run the sweep into $tmp/chain in its own process
# group, wait until AHEAD more lines are in results.jsonl (cases finished by this run),
# sleep DELAY, send SIG to the parent (WHO = parent) or to the group (WHO = group).
set -m # background jobs get their own process group (pgid = pid)
interrupt() {
    local sig=$1 who=$2 jobs=$3 ahead=$4 delay=$5 res=$tmp/chain/results.jsonl
    local want=$(($(lines "$res") + ahead)) label="SIG$1 to the $2 (-j $3, after $4 cases + $5 s)"
    "$bin" sweep "$tmp/spec.ini" -o "$tmp/chain" -j "$jobs" -q >/dev/null 2>"$tmp/err" &
    local pid=$!
    for _ in $(seq 1000); do # until the cases are done (not a fixed sleep), 10 s at most
        [ "$(lines "$res")" -ge "$want" ] && break
        kill -0 "$pid" 2>/dev/null || break
        sleep 0.01
    done
    sleep "$delay"
    if [ "$who" = parent ]; then kill -"$sig" "$pid"; else kill -"$sig" -- -"$pid"; fi
    wait "$pid"
    local rc=$?
    local want=$((128 + $(kill -l "$sig"))) # killed by the signal (130 INT, 143 TERM)
    check "$label: exit $want (got $rc)" test "$rc" = "$want"
    check "$label: says to resume" grep -q "run again to resume" "$tmp/err"
    check "$label: sweep still partial ($(lines "$res") of $total)" test "$(lines "$res")" -lt $total
    check "$label: nothing interrupted recorded" test "$(grep -c interrupted "$res")" = 0
    check "$label: every case once" test "$(distinct "$res")" = "$(lines "$res")"
}
interrupt TERM parent 2 1 0
interrupt INT group 2 1 0.03
interrupt TERM group 2 1 0
interrupt INT parent 2 1 0.05
interrupt TERM parent 1 1 0.02
interrupt INT group 1 1 0
set +m
check "resume exits 0" test "$(run "$bin" sweep "$tmp/spec.ini" -o "$tmp/chain" -j 2 -q)" = 0
check "resumed: $total lines" test "$(lines "$tmp/chain/results.jsonl")" = $total
check "resumed: $total distinct cases" test "$(distinct "$tmp/chain/results.jsonl")" = $total
check "resumed: merge exits 0" test "$(run "$bin" merge "$tmp/chain" -o "$tmp/chainm" -q)" = 0
check "resumed = uninterrupted (sweep.csv)" cmp -s "$tmp/refm/sweep.csv" "$tmp/chainm/sweep.csv"
check "resumed = uninterrupted (sweep.md)" cmp -s "$tmp/refm/sweep.md" "$tmp/chainm/sweep.md"

# torn and stale lines, built from the uninterrupted results: case 5's line cut short
# in the middle of the file (a write that failed half-way while other workers went on),
# case 7's line torn at the end of the file, case 2's line as an older version wrote an
# interrupted ODE run (status ok, the ODE's error "interrupted by signal 15").
mkdir -p "$tmp/torn"
awk -v dir="$tmp/torn" '
    /"index":5,/ { mid = substr($0, 1, 200); next }
    /"index":7,/ { tail = substr($0, 1, 300); next }
    /"index":2,/ { sub(/"ode":\{/, "\"ode\":{\"error\":\"interrupted by signal 15 after ode-dt0.002\",");
                   sub(/"verdict":"pass"/, "\"verdict\":\"error\"") }
    { print; if (++n == 3) print mid }
    END { printf "%s", tail }' "$tmp/ref/results.jsonl" >"$tmp/torn/results.jsonl"
check "torn file built" test "$(grep -c 'interrupted by signal 15' "$tmp/torn/results.jsonl")" = 1
check "merge of the torn file exits 1" test "$(run "$bin" merge "$tmp/torn" -o "$tmp/tornm0")" = 1
check "merge names the torn middle line" grep -q "results.jsonl:4: .*ignored" "$tmp/err"
check "merge names the stale interrupted case" grep -q "case 2 .*interrupted.*ignored" "$tmp/err"
check "merge names the missing cases" grep -q "missing: 2, 5, 7" "$tmp/err"
check "resume of the torn file exits 0" test "$(run "$bin" sweep "$tmp/spec.ini" -o "$tmp/torn" -q)" = 0
check "resume says the torn last line is cut" grep -q "torn last line.*cut" "$tmp/err"
check "resume names the torn middle line" grep -q "results.jsonl:4: .*dropped" "$tmp/err"
check "resume names the stale interrupted case" grep -q "case 2 .*interrupted.*dropped" "$tmp/err"
check "resumed torn file: $total lines" test "$(lines "$tmp/torn/results.jsonl")" = $total
check "resumed torn file: $total distinct cases" test "$(distinct "$tmp/torn/results.jsonl")" = $total
check "resumed torn file: merge exits 0" test "$(run "$bin" merge "$tmp/torn" -o "$tmp/tornm" -q)" = 0
check "resumed torn file: merge has nothing to say" test ! -s "$tmp/err"
check "resumed torn file = uninterrupted (sweep.csv)" cmp -s "$tmp/refm/sweep.csv" "$tmp/tornm/sweep.csv"
check "resumed torn file = uninterrupted (sweep.md)" cmp -s "$tmp/refm/sweep.md" "$tmp/tornm/sweep.md"

echo "sweep_interrupt_test: $pass passed, $fail failed"
test "$fail" = 0
