#!/usr/bin/env bash
# sweep_slurm_script_test.sh BIN DATA_DIR -- what `sweep --slurm` writes, without a
# cluster (tests/slurm/slurm_test.sh runs it on one): the scripts run as Slurm would run
# them (SLURM_ARRAY_TASK_ID, the OFFSET argument) merge into the local table; a complete
# shard's task exits 0 at once; the commands list only incomplete shards, split where
# the shards exceed --array-max, with the %C throttle; paths absolute and quoted; bad
# options exit 2. The provenance of the records: in each line, sweep.md's header and
# provenance.csv, and merge's warning naming the field and the shards.
set -u
bin=$1
data=$2
source "$(dirname "$0")/compare/check_lib.sh"
run() { "$@" >"$tmp/out" 2>"$tmp/err"; echo $?; }
spec=$data/sweeps/paper-force.ini # 15 cases

"$bin" sweep "$spec" -o "$tmp/local" -q && "$bin" merge "$tmp/local" -o "$tmp/local" -q
dir="$tmp/it's a \$dir" # a quote, a space and a dollar sign
check "--slurm exits 0" test "$(run "$bin" sweep "$spec" --slurm --shards 5 --array-max 3 \
    --max-concurrent 2 -o "$dir")" = 0
check "--slurm: 5 to run" grep -q "15 cases in 5 shards, 5 of them to run" "$tmp/out"
check "--slurm: split into arrays of 2 (MaxArraySize 3)" test "$(grep -c -- '--array=1-2%2 ' "$tmp/out")" = 2
check "--slurm: the last array, offset 4" grep -q -- "--array=1%2 .* 4) &&" "$tmp/out"
check "--slurm: the merge after the 3 arrays" grep -q -- "--dependency=afterok:\$a1:\$a2:\$a3 " "$tmp/out"
check "--slurm: the scripts" test -s "$dir/sweep.sbatch" -a -s "$dir/merge.sbatch"
check "sweep.sbatch is sh" sh -n "$dir/sweep.sbatch"
check "merge.sbatch is sh" sh -n "$dir/merge.sbatch"
check "sweep.sbatch: the absolute program" grep -qF "bin='$(cd "$(dirname "$bin")" && pwd -P)/$(basename "$bin")'" "$dir/sweep.sbatch"
check "sweep.sbatch: --cpus-per-task = --jobs" grep -q "^#SBATCH --cpus-per-task=1$" "$dir/sweep.sbatch"
# the printed commands, as sh reads them, name the real script path
sed -n 's/^  //p' "$tmp/out" >"$tmp/submit.sh"
mkdir -p "$tmp/fakebin"
printf '#!/bin/sh\nfor a in "$@"; do printf "%%s\\n" "$a"; done >>"%s/sbatch.args"\necho 7\n' "$tmp" >"$tmp/fakebin/sbatch"
chmod +x "$tmp/fakebin/sbatch"
PATH="$tmp/fakebin:$PATH" sh "$tmp/submit.sh" >/dev/null
check "the commands pass the script's path whole" test "$(grep -cxF "$dir/sweep.sbatch" "$tmp/sbatch.args")" = 3
check "the commands: merge.sbatch after afterok:7:7:7" grep -qx -- "--dependency=afterok:7:7:7" "$tmp/sbatch.args"

# the array tasks as Slurm runs them: shard K = OFFSET + SLURM_ARRAY_TASK_ID
task() { SLURM_ARRAY_JOB_ID=7 SLURM_ARRAY_TASK_ID=$2 sh "$dir/sweep.sbatch" "$1"; }
for t in 1 2; do check "task $t, offset 0" test "$(task 0 $t >/dev/null 2>&1; echo $?)" = 0; done
check "task 1, offset 2 (shard 3)" test "$(task 2 1 >/dev/null 2>&1; echo $?)" = 0
check "shard 3's log" grep -q "^shard 3/5: job 7_1 on" "$dir/logs/shard-3.log"
check "shard 3 ran --shard 3/5" grep -q "shard 3/5, 3 of 3 cases done" "$dir/logs/shard-3.log"
check "resubmission: 2 of 5 to run" grep -q "5 shards, 2 of them to run" <("$bin" sweep "$spec" --slurm --shards 5 --array-max 3 --max-concurrent 2 -o "$dir")
"$bin" sweep "$spec" --slurm --shards 5 --array-max 3 -o "$dir" >"$tmp/again"
check "resubmission: shard 4 in the second array, shard 5 in the third" \
    test "$(grep -c -- '--array=' "$tmp/again")" = 2
check "resubmission: shard 4 = task 2 of offset 2" grep -q -- "--array=2 .* 2) &&" "$tmp/again"
check "resubmission: shard 5 = task 1 of offset 4" grep -q -- "--array=1 .* 4) &&" "$tmp/again"
check "resubmission: merge after both" grep -q -- "--dependency=afterok:\$a1:\$a2 " "$tmp/again"
task 2 2 >/dev/null 2>&1
check "task 1, offset 4 (shard 5) exits 0" test "$(task 4 1 >/dev/null 2>&1; echo $?)" = 0
cp "$dir/shards/1/results.jsonl" "$tmp/shard1.before"
check "a complete shard's task exits 0 at once" test "$(task 0 1 >/dev/null 2>&1; echo $?)" = 0
check "... and adds nothing" cmp -s "$tmp/shard1.before" "$dir/shards/1/results.jsonl"
check "... its log says so" grep -q "shard 1/5, 3 of 3 cases done" "$dir/logs/shard-1.log"
check "all complete: 0 to run" grep -q "0 of them to run" <("$bin" sweep "$spec" --slurm --shards 5 -o "$dir")
check "merge.sbatch exits 0" test "$(sh "$dir/merge.sbatch" >/dev/null 2>&1; echo $?)" = 0
check "merged = local (csv)" cmp "$tmp/local/sweep.csv" "$dir/sweep.csv"
check "merged = local (md)" cmp "$tmp/local/sweep.md" "$dir/sweep.md"
check "not an array task: exit 2" test "$(sh "$dir/sweep.sbatch" 2>/dev/null; echo $?)" = 2
check "task beyond the shards: exit 2" test "$(task 4 2 2>/dev/null; echo $?)" = 2

# bad options
check "--slurm with --shard: exit 2" test "$(run "$bin" sweep "$spec" --slurm --shard 1/2 -o "$tmp/b")" = 2
check "--shards without --slurm: exit 2" test "$(run "$bin" sweep "$spec" --shards 3 -o "$tmp/b")" = 2
check "--shards beyond the cases: exit 2" test "$(run "$bin" sweep "$spec" --slurm --shards 16 -o "$tmp/b")" = 2
check "--shards beyond the cases: message" grep -q "\-\-shards 16: expected 1 to 15" "$tmp/err"
check "--array-max 1: exit 2" test "$(run "$bin" sweep "$spec" --slurm --array-max 1 -o "$tmp/b")" = 2
check "a % in DIR: exit 2" test "$(run "$bin" sweep "$spec" --slurm -o "$tmp/50%")" = 2
check "a % in DIR: message" grep -q "may not contain" "$tmp/err"
check "default shards: one per case" grep -q "15 cases in 15 shards" <("$bin" sweep "$spec" --slurm -o "$tmp/d")

# provenance: every record, sweep.md's header, provenance.csv; mixed builds warned
check "provenance in each record" test "$(grep -c '"provenance":{"commit":"[^"]*","compiler":"[^"]*","ode":"[^"]*","simbody":"not linked","mujoco":"not linked","gsl":"[0-9.]*","libccd":"[^"]*","cpu":"[^"]*","cpu_flags":"[^"]*","host":"'"$(hostname)"'","shard":"1/1"}' "$tmp/local/results.jsonl")" = 15
check "provenance: ODE's version loaded" grep -q '"ode":"[0-9.]* (pkg-config at build; libode.so[0-9.]* loaded' "$tmp/local/results.jsonl"
check "sweep.md: the provenance table" grep -q "^| 0-14 | .* | $(hostname) |$" "$tmp/local/sweep.md"
check "provenance.csv: one group, shard 1/1" test "$(sed -n 2p "$tmp/local/provenance.csv" | cut -d, -f1-2)" = "0-14,1/1"
engines="$(dirname "$bin")/scissor-xval-engines"
if [ -x "$engines" ]; then
    "$engines" sweep "$spec" -o "$tmp/e2" --shard 2/3 -q
    "$bin" sweep "$spec" -o "$tmp/e1" --shard 1/3 -q
    "$bin" sweep "$spec" -o "$tmp/e3" --shard 3/3 -q
    check "the engine build: Simbody's and MuJoCo's versions" grep -q '"simbody":"[0-9.]*","mujoco":"[0-9.]*"' "$tmp/e2/results.jsonl"
    check "mixed builds: merge exits 0" test "$(run "$bin" merge "$tmp/e1" "$tmp/e2" "$tmp/e3" -o "$tmp/em")" = 0
    check "mixed builds: the table is the same" cmp "$tmp/local/sweep.csv" "$tmp/em/sweep.csv"
    check "mixed builds: the warning names the field and shards" grep -q "the shards differ in mujoco: 'not linked' (shards 1/3, 3/3: .*); '[0-9.]*' (shard 2/3: .*e2/results.jsonl)" "$tmp/err"
    check "mixed builds: sweep.md says so" grep -q "come from 2 different builds or machines: they differ in simbody, mujoco" "$tmp/em/sweep.md"
    check "mixed builds: provenance.csv by group" test "$(wc -l <"$tmp/em/provenance.csv")" = 3
fi
# records of the same case from different hosts are not a conflict
sed 's/"host":"[^"]*"/"host":"elsewhere"/' "$tmp/local/results.jsonl" >"$tmp/other-host.jsonl"
check "another host's records of the same cases merge" test "$(run "$bin" merge "$tmp/local" "$tmp/other-host.jsonl" -o "$tmp/oh")" = 0
# records of an older scissor-xval (no provenance) are named as such
sed 's/,"provenance":{[^}]*}//' "$tmp/local/results.jsonl" >"$tmp/old.jsonl"
"$bin" merge "$tmp/old.jsonl" -o "$tmp/old" -q
check "old records: not recorded" grep -q "^| 0-14 | not recorded |" "$tmp/old/sweep.md"
check "old records: the same table" cmp "$tmp/local/sweep.csv" "$tmp/old/sweep.csv"

# 300 hosts (a cluster's nodes): 254 groups named, the rest lumped as "various"
printf '[sweep]\nbase = %s/cases/paper.ini\n[vary]\nload.slider_force = -80:-20:20\ninitial.theta = 2.6:3.0:15\n' "$data" >"$tmp/hosts.ini"
"$bin" sweep "$tmp/hosts.ini" -o "$tmp/h" -j 2 -q
"$bin" merge "$tmp/h" -o "$tmp/h" -q
# node N for case N-1: the records in index order first (-j 2 appends them as they end)
jq -c -s 'sort_by(.index)[]' "$tmp/h/results.jsonl" |
    awk '{ sub(/"host":"[^"]*"/, "\"host\":\"node" NR "\""); print }' >"$tmp/hosts.jsonl"
check "300 hosts: merge exits 0" test "$(run "$bin" merge "$tmp/hosts.jsonl" -o "$tmp/hm")" = 0
check "300 hosts: the same table" cmp "$tmp/h/sweep.csv" "$tmp/hm/sweep.csv"
check "300 hosts: 255 groups" test "$(($(wc -l <"$tmp/hm/provenance.csv") - 1))" = 255
check "300 hosts: the last lumped" grep -q '^254-299,1/1,.*,various (more than 255 builds or machines)$' "$tmp/hm/provenance.csv"
check "300 hosts: the warning lists 8" grep -q "'node8' (shard 1/1: .*); and 247 more$" "$tmp/err"

echo "sweep_slurm_script_test: $pass passed, $fail failed"
test "$fail" = 0
