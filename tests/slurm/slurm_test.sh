#!/usr/bin/env bash
# slurm_test.sh BIN DATA_DIR -- `sweep --slurm` on a real one-node Slurm cluster started
# here from Debian's slurm-wlm and munge (a munge key and munged on a socket in a
# temporary directory, slurmctld and slurmd for this host on unprivileged ports, a
# minimal slurm.conf with MaxArraySize=4 so that 4 shards need two arrays):
#   - the generated arrays (4 shards, 2 at once) and the merge job (afterok) give the
#     table of a local `sweep -j 2`, byte for byte (sweep.csv and sweep.md: same host);
#   - one array task cancelled while it runs (scancel JOB_TASK) leaves its shard
#     incomplete and the merge job cancelled; `sweep --slurm` again submits that shard
#     alone, only it runs again (the other shards' logs and results untouched), and the
#     merge is again identical;
#   - every daemon is stopped at the end, whatever happened (trap), and none is left.
# Exit 77 (ctest: skipped) only where the daemons cannot start, saying why.
set -u
bin=$1
data=$2
skip() {
    echo "SKIP: $*"
    exit 77
}
for tool in munged slurmctld slurmd sbatch squeue scancel scontrol sinfo; do
    command -v "$tool" >/dev/null 2>&1 ||
        skip "$tool not found: the test needs Debian's slurm-wlm and munge (scripts/setup installs them)"
done
[ "$(id -u)" = 0 ] || skip "slurmd runs jobs as root here (SlurmdUser=root): run the test as root"

source "$(dirname "$0")/../compare/check_lib.sh" # $tmp (removed at exit), check, finish
started=$(date +%s)
cl=$(mktemp -d /tmp/sx-slurm.XXXXXX)
chmod 755 "$cl"
mkdir -p "$cl/munge" "$cl/state" "$cl/spool" "$cl/log"
chmod 700 "$cl/munge"
export SLURM_CONF=$cl/slurm.conf
pids=()

# a process that has not ended (a zombie has)
alive() { [ -e "/proc/$1" ] && ! grep -q '^State:.*Z' "/proc/$1/status" 2>/dev/null; }
# stop everything this test started, whatever happened (also when a signal cut the
# first call short); then check nothing is left
ctld_pid=""
stop_cluster() {
    # (a client waits tens of seconds for a dead controller: ask only a live one)
    if [ -n "$ctld_pid" ] && alive "$ctld_pid"; then
        scancel --quiet --user=root 2>/dev/null # the jobs of this cluster (SLURM_CONF)
        for _ in $(seq 50); do
            [ -z "$(squeue -h 2>/dev/null)" ] && break
            sleep 0.1
        done
    fi
    for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
    for _ in $(seq 50); do
        left=0
        for p in "${pids[@]}"; do alive "$p" && left=1; done
        [ $left = 0 ] && break
        sleep 0.1
    done
    for p in "${pids[@]}"; do alive "$p" && kill -KILL "$p" 2>/dev/null; done
    wait "${pids[@]}" 2>/dev/null
    # job steps of this cluster (slurmstepd carries its SLURM_CONF)
    for p in $(pgrep -x slurmstepd); do
        if { tr '\0' '\n' <"/proc/$p/environ"; } 2>/dev/null | grep -qx "SLURM_CONF=$SLURM_CONF"; then
            kill -KILL "$p" 2>/dev/null
        fi
    done
}
cleanup() {
    trap '' INT TERM
    stop_cluster
    left=""
    for p in "${pids[@]}"; do alive "$p" && left="$left $p"; done
    if [ -n "$left" ]; then
        echo "FAIL: daemons still running after the test:$left"
        rm -rf "$cl" "$tmp"
        exit 1
    fi
    rm -rf "$cl" "$tmp"
}
trap cleanup EXIT
trap 'exit 130' INT TERM
# the Slurm clients, bounded (they retry a controller that is gone for a minute)
for tool in squeue scancel scontrol sinfo; do
    eval "$tool() { timeout 10 $(type -P $tool) \"\$@\"; }"
done

# two free unprivileged ports
free_port() {
    local p=$1
    while (: </dev/tcp/127.0.0.1/"$p") 2>/dev/null; do p=$((p + 1)); done
    echo "$p"
}
ctld_port=$(free_port $((20000 + $$ % 20000)))
slurmd_port=$(free_port $((ctld_port + 1)))
host=$(hostname -s)

dd if=/dev/urandom of="$cl/munge/key" bs=1024 count=1 2>/dev/null
chmod 400 "$cl/munge/key"
# the daemons in a session of their own (setsid): a Ctrl-C reaches the test, whose
# trap stops them in order, not them directly
setsid munged -F -f --socket="$cl/munge/sock" --key-file="$cl/munge/key" --pid-file="$cl/munge/pid" \
    --log-file="$cl/munge/log" --seed-file="$cl/munge/seed" 2>"$cl/munge/stderr" &
pids+=($!)
for _ in $(seq 50); do [ -S "$cl/munge/sock" ] && break; sleep 0.1; done
[ -S "$cl/munge/sock" ] || skip "munged did not start: $(tail -2 "$cl/munge/stderr" "$cl/munge/log" 2>/dev/null | tr '\n' ' ')"

cat >"$SLURM_CONF" <<EOF
ClusterName=sxtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$cl/munge/sock
StateSaveLocation=$cl/state
SlurmdSpoolDir=$cl/spool
SlurmctldPidFile=$cl/slurmctld.pid
SlurmdPidFile=$cl/slurmd.pid
SlurmctldLogFile=$cl/log/slurmctld.log
SlurmdLogFile=$cl/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
KillWait=5
MinJobAge=600
MaxArraySize=4
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
setsid slurmctld -D -i >"$cl/log/slurmctld.stderr" 2>&1 &
ctld_pid=$!
pids+=($!)
setsid slurmd -D -N "$host" >"$cl/log/slurmd.stderr" 2>&1 &
pids+=($!)
state=""
for _ in $(seq 200); do
    state=$(sinfo -h -o %T 2>/dev/null)
    [ "$state" = idle ] && break
    sleep 0.1
done
[ "$state" = idle ] || skip "the Slurm daemons did not start (node state '$state'): $(tail -3 \
    "$cl/log/slurmctld.log" "$cl/log/slurmd.log" "$cl/log/"*.stderr 2>/dev/null | tr '\n' ' ')"
echo "cluster up in $(($(date +%s) - started)) s (ports $ctld_port, $slurmd_port)"

# a small sweep with the ODE model (12 cases, 3 per shard, ~1 s each)
cat >"$tmp/sweep.ini" <<EOF
[sweep]
base = $data/cases/paper.ini
ode = true
dt = 2.5e-4
[vary]
load.slider_force = -60:-20:12
tolerances.theta_rel = 1e-5
tolerances.stop_time_abs = 1e-5
EOF
"$bin" sweep "$tmp/sweep.ini" -o "$tmp/local" -j 2 -q && "$bin" merge "$tmp/local" -o "$tmp/local" -q
check "local sweep -j 2 and merge" test -s "$tmp/local/sweep.csv"

dir="$tmp/on cluster"
slurm_args=(sweep "$tmp/sweep.ini" --slurm --shards 4 --max-concurrent 2 --array-max 4 -o "$dir")
# the commands it prints, run as typed; the array job ids after them
submit() {
    "$bin" "${slurm_args[@]}" >"$tmp/printed" 2>"$tmp/printed.err" || return 1
    sed -n 's/^  //p' "$tmp/printed" >"$tmp/submit.sh"
    timeout 30 bash -c "set -e; $(cat "$tmp/submit.sh") >\"$tmp/merge_job\"; echo \$a1 \${a2:-}" 2>"$tmp/submit.err"
}
# wait (at most $1 s) until no job is left in the queue
drain() {
    for _ in $(seq $(($1 * 10))); do
        [ -z "$(squeue -h 2>/dev/null)" ] && return 0
        sleep 0.1
    done
    echo "jobs still queued after $1 s:"
    squeue
    return 1
}
lines() { if [ -e "$1" ]; then grep -c '"index":' "$1"; else echo 0; fi; }
runs() { if [ -e "$1" ]; then grep -c '^shard [0-9]*/4: job' "$1"; else echo 0; fi; }

read -r a1 a2 < <(submit)
check "first submission: two arrays (4 shards, MaxArraySize 4)" test -n "${a2:-}"
check "first submission: commands" grep -q -- "--array=1-3%2 .* 0) &&" "$tmp/submit.sh"
check "first submission: the split array" grep -q -- "--array=1%2 .* 3) &&" "$tmp/submit.sh"
check "first submission: merge after both" grep -q -- "--dependency=afterok:\$a1:\$a2" "$tmp/submit.sh"

# cancel a task while it runs, once its shard has a record but not all three
cancelled=""
for _ in $(seq 1200); do
    for k in 1 2 3 4; do
        n=$(lines "$dir/shards/$k/results.jsonl")
        if [ "$n" -ge 1 ] && [ "$n" -lt 3 ]; then
            if [ $k -le 3 ]; then task=${a1}_$k; else task=${a2}_1; fi
            scancel "$task"
            cancelled=$k
            break 2
        fi
    done
    sleep 0.05
done
check "a task was caught running and cancelled (shard ${cancelled:-none})" test -n "$cancelled"
drain 120
check "first run: every job ended" test -z "$(squeue -h)"
check "first run: the merge job did not run (a task was cancelled)" test ! -e "$dir/sweep.csv"
check "the cancelled shard is incomplete" test "$(lines "$dir/shards/$cancelled/results.jsonl")" -lt 3
check "the throttle: ArrayTaskThrottle=2" grep -q "ArrayTaskThrottle=2" <(scontrol show job "$a1")
check "the cancelled task: CANCELLED, killed by signal 15 (ExitCode=0:15)" grep -q "ExitCode=0:15" \
    <(scontrol show job "$task" | grep -A2 "JobState=CANCELLED")
check "the cancelled sweep exited as interrupted" grep -q "interrupted: [0-9] of 3 cases of this shard done" \
    "$dir/logs/shard-$cancelled.log"
for k in 1 2 3 4; do
    [ "$k" = "$cancelled" ] && continue
    check "shard $k complete after the first run" test "$(lines "$dir/shards/$k/results.jsonl")" = 3
done
md5sum "$dir"/shards/*/results.jsonl >"$tmp/before.md5"

# resubmission: the commands name the cancelled shard alone
read -r b1 b2 < <(submit)
check "resubmission: one array" test -n "$b1" -a -z "${b2:-}"
check "resubmission: 1 of 4 shards to run" grep -q "4 shards, 1 of them to run" "$tmp/printed"
if [ "$cancelled" -le 3 ]; then want="--array=$cancelled%2 .* 0) &&"; else want="--array=1%2 .* 3) &&"; fi
check "resubmission: the array is the cancelled shard" grep -q -- "$want" "$tmp/submit.sh"
check "resubmission: one array line" test "$(grep -c -- '--array=' "$tmp/submit.sh")" = 1
drain 120
check "resubmission: every job ended" test -z "$(squeue -h)"
merge_job=$(awk '{ print $NF }' "$tmp/merge_job") # "Submitted batch job N"
check "the merge job ran (exit 0)" grep -q "ExitCode=0:0" <(scontrol show job "$merge_job")
check "merged table = local sweep -j 2 (csv)" cmp "$tmp/local/sweep.csv" "$dir/sweep.csv"
check "merged table = local sweep -j 2 (md, same host)" cmp "$tmp/local/sweep.md" "$dir/sweep.md"
check "provenance.csv: one build and machine" test "$(wc -l <"$dir/provenance.csv")" = 2
for k in 1 2 3 4; do
    if [ "$k" = "$cancelled" ]; then
        check "shard $k ran twice" test "$(runs "$dir/logs/shard-$k.log")" = 2
        check "shard $k: 3 records, no case twice" test "$(lines "$dir/shards/$k/results.jsonl")" = 3
    else
        check "shard $k ran once" test "$(runs "$dir/logs/shard-$k.log")" = 1
    fi
done
grep -v "shards/$cancelled/" "$tmp/before.md5" >"$tmp/others.md5"
check "the complete shards' results untouched" md5sum --quiet -c "$tmp/others.md5"
check "now every shard is complete" grep -q "4 shards, 0 of them to run" <("$bin" "${slurm_args[@]}")

echo "slurm test: $(($(date +%s) - started)) s; shard $cancelled cancelled and rerun alone"
if [ "$fail" != 0 ]; then # what the cluster did
    for f in "$dir"/logs/*; do echo "== $f"; cat "$f"; done
    scontrol show job | grep -E "JobId|JobState|ExitCode"
fi
stop_cluster
left=0
for p in "${pids[@]}"; do alive "$p" && left=1; done
check "no daemon left running" test $left = 0
echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
