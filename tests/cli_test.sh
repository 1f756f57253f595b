#!/usr/bin/env bash
# cli_test.sh BIN DATA_DIR -- the command line: help, exit statuses, one-line errors,
# complete and atomic outputs. Prints "N passed, N failed".
set -u
bin=$1
data=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
fail=0
check() { # check DESCRIPTION CONDITION...
    local what=$1
    shift
    if "$@"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: $what" >&2; fi
}
status() { "$@" >"$tmp/out" 2>"$tmp/err"; echo $?; }

check "top-level --help exits 0" test "$(status "$bin" --help)" = 0
check "analytic --help exits 0" test "$(status "$bin" analytic --help)" = 0
check "--help mentions --method" grep -q -- "--method" "$tmp/out"
check "unknown command exits 2" test "$(status "$bin" frobnicate)" = 2
check "no case exits 2" test "$(status "$bin" analytic)" = 2

# a good run writes four complete files and no temporaries
check "paper case exits 0" test "$(status "$bin" analytic "$data/cases/paper.ini" -o "$tmp/paper")" = 0
check "summary says theta_stop" grep -q "stopped at theta_stop" "$tmp/out"
for f in trajectory.csv hinges.csv forces.csv summary.json; do
    check "$f written" test -s "$tmp/paper/$f"
done
check "no partial files left" test -z "$(find "$tmp/paper" -name '.*partial*')"
check "trajectory header" test "$(head -1 "$tmp/paper/trajectory.csv")" = "t,theta,omega,delta,drive_force"
check "hinges header starts with i_11" grep -q '^t,i_11_x,i_11_y,i_11_vx,i_11_vy,i_11_ax,i_11_ay,i_12_x' "$tmp/paper/hinges.csv"
check "forces header" grep -q '^t,k_1_fx,k_1_fy,k_1_mag,.*,j_11_mag,prism_x,base_fx,base_fy,base_mz$' "$tmp/paper/forces.csv"
check "summary.json names the stop" grep -q '"reason":[[:space:]]*"theta_stop"' "$tmp/paper/summary.json"
rows=$(wc -l <"$tmp/paper/trajectory.csv")
check "same rows in all CSVs" test "$rows" = "$(wc -l <"$tmp/paper/forces.csv")"

# bad case: one line FILE:LINE: key: ..., exit 2, nothing written
sed 's/^pole_length = .*/pole_length = -1/' "$data/cases/paper.ini" >"$tmp/bad.ini"
line=$(grep -n '^pole_length' "$tmp/bad.ini" | cut -d: -f1)
check "bad case exits 2" test "$(status "$bin" analytic "$tmp/bad.ini" -o "$tmp/bad")" = 2
check "bad case message names file, line and key" grep -q "^$tmp/bad.ini:$line: pole_length: expected a length > 0" "$tmp/err"
check "bad case message is one line" test "$(wc -l <"$tmp/err")" = 1
check "bad case writes nothing" test ! -e "$tmp/bad"
check "bad option value exits 2" test "$(status "$bin" analytic "$data/cases/paper.ini" --tolerance -3)" = 2
check "bad method exits 2" test "$(status "$bin" analytic "$data/cases/paper.ini" --method euler)" = 2

# an unwritable output: clear message, exit 1, the old results untouched
mkdir -p "$tmp/ro"
cp "$tmp/paper/trajectory.csv" "$tmp/ro/"
chmod 555 "$tmp/ro"
if [ "$(id -u)" != 0 ]; then
    check "unwritable dir exits 1" test "$(status "$bin" analytic "$data/cases/paper.ini" -o "$tmp/ro")" = 1
    check "unwritable dir message" grep -q "cannot create file" "$tmp/err"
fi
check "existing file untouched" cmp -s "$tmp/paper/trajectory.csv" "$tmp/ro/trajectory.csv"
chmod 755 "$tmp/ro"
check "output onto a file exits 1" test "$(status "$bin" analytic "$data/cases/paper.ini" -o "$tmp/bad.ini/x")" = 1

# a full disk: /dev/full as diff's --csv target. A device or FIFO is written in place,
# never replaced by the temporary file's rename.
if [ -c /dev/full ] && [ -w /dev/full ] && "$bin" diff --help >/dev/null 2>&1; then
    check "full disk exits 1" test "$(status "$bin" diff "$tmp/paper" "$tmp/paper" --csv /dev/full --quiet)" = 1
    check "full disk message" grep -q "/dev/full: write failed: No space left on device" "$tmp/err"
    check "full disk: /dev/full is still the device" test -c /dev/full
    "$bin" diff "$tmp/paper" "$tmp/paper" --csv /dev/stdout --quiet 2>"$tmp/err" | cat >"$tmp/pipe.out"
    check "--csv /dev/stdout into a pipe writes the table" grep -q "^column,file,max_abs" "$tmp/pipe.out"
    check "--csv /dev/stdout: still a link" test -L /dev/stdout
    "$bin" diff "$tmp/paper" "$tmp/paper" --csv /dev/stdout >"$tmp/redirect.out" 2>"$tmp/err"
    check "--csv /dev/stdout into a file keeps the summary" grep -q "^PASS" "$tmp/redirect.out"
    check "--csv /dev/stdout into a file adds the table" grep -q "^column,file,max_abs" "$tmp/redirect.out"
    check "--csv /dev/stdout into a file: still a link" test -L /dev/stdout
    # a link to a regular file: the file is replaced, the link kept
    ln -s "$tmp/target.csv" "$tmp/link.csv"
    echo old >"$tmp/target.csv"
    check "--csv LINK exits 0" test "$(status "$bin" diff "$tmp/paper" "$tmp/paper" --csv "$tmp/link.csv" --quiet)" = 0
    check "--csv LINK: still a link" test -L "$tmp/link.csv"
    check "--csv LINK: the target replaced" grep -q "^column,file,max_abs" "$tmp/target.csv"
fi

# numerical failure modes
sed -e 's/^slider_force = .*/slider_force = 40.0/' -e 's/^theta = .*/theta = 1.0/' \
    -e 's/^theta_stop = .*/theta_stop = 0.5/' "$data/cases/paper.ini" >"$tmp/singular.ini"
check "moving away from theta_stop into pi exits 1" \
    test "$(status "$bin" analytic "$tmp/singular.ini" -o "$tmp/singular")" = 1
check "singular message" grep -q "singular configuration (0 or pi) near t = .* before theta_stop" "$tmp/err"
check "singular run writes no result" test ! -e "$tmp/singular/trajectory.csv"
sed -e 's/^slider_force = .*/slider_force = 0.0/' -e 's/^t_end = .*/t_end = 0.05/' \
    "$data/cases/paper.ini" >"$tmp/zero.ini"
check "zero force exits 0" test "$(status "$bin" analytic "$tmp/zero.ini" -o "$tmp/zero")" = 0
check "zero force stops at t_end" grep -q "stopped at t_end" "$tmp/out"
check "zero force: theta constant" test "$(cut -d, -f2 "$tmp/zero/trajectory.csv" | sed 1d | sort -u | wc -l)" = 1
sed -e 's/^t_end = .*/t_end = 0.5/' "$data/cases/paper.ini" >"$tmp/short.ini"
check "t_end before theta_stop exits 0" test "$(status "$bin" analytic "$tmp/short.ini" -o "$tmp/short")" = 0
check "t_end stop in summary" grep -q '"reason":[[:space:]]*"t_end"' "$tmp/short/summary.json"
check "last row at t_end" test "$(tail -1 "$tmp/short/trajectory.csv" | cut -d, -f1)" = 0.5

# clearance: summary.json has the trajectory minimum; theta0 outside the usable range warns
check "summary has the clearance block" grep -q '"min_clearance"' "$tmp/paper/summary.json"
sed -e 's/^theta = .*/theta = 0.012/' "$data/cases/folding.ini" >"$tmp/tight.ini"
check "tight case still runs" test "$(status "$bin" analytic "$tmp/tight.ini" -o "$tmp/tight")" = 0
check "tight case warns naming the pair" grep -q "warning: theta0 = 0.012 rad is below the usable range .*: a_1/a_2 interferes" "$tmp/err"

# the inverse dynamics' drive as a force table (--force-table), run forward as a user
# would: theta(t) of the cycloidal motion comes back within 1e-6 rad
mkdir -p "$tmp/replay"
check "--force-table exits 0" test "$(status "$bin" analytic "$data/cases/paper-smooth.ini" -o "$tmp/smooth" --force-table "$tmp/replay/table.csv")" = 0
check "--force-table: header and one row per result row" test "$(head -1 "$tmp/replay/table.csv"),$(wc -l <"$tmp/replay/table.csv")" = "t,F,$(wc -l <"$tmp/smooth/trajectory.csv")"
sed -e 's/^mode = motion/mode = table\nforce_table = table.csv/' -e '/^motion_/d' -e 's/^theta_stop = .*/theta_stop = 0.05/' \
    -e 's/^t_end = .*/t_end = 2.675/' "$data/cases/paper-smooth.ini" >"$tmp/replay/replay.ini"
check "the table case runs" test "$(status "$bin" analytic "$tmp/replay/replay.ini" -o "$tmp/replay/run")" = 0
worst=$(paste -d, "$tmp/smooth/trajectory.csv" "$tmp/replay/run/trajectory.csv" |
    awk -F, -v n="$(head -1 "$tmp/smooth/trajectory.csv" | tr , '\n' | wc -l)" \
        'NR > 1 { d = $2 - $(n + 2); if (d < 0) d = -d; if (d > w) w = d } END { printf "%.3g", w }')
check "the table run forward: theta within 1e-6 rad (got $worst)" awk -v w="$worst" 'BEGIN { exit !(w + 0 <= 1e-6 && w != "") }'
check "--force-table under a file exits 1" test "$(status "$bin" analytic "$data/cases/paper-smooth.ini" --no-write --force-table "$tmp/replay/table.csv/t.csv")" = 1
check "--force-table error names the option" grep -q "^scissor-xval: --force-table: " "$tmp/err"

# the drive and base-wrench verdict keys are checked: a limit below the measured error fails
jqq() { jq -e "$@" >/dev/null; }
sed -e 's/^base_moment_rel = .*/base_moment_rel = 1e-9/' -e 's/^theta_rel = .*/theta_rel = 1e-5/' "$data/cases/paper-smooth.ini" >"$tmp/replay/tight.ini"
check "compare: a base_moment_rel below the error exits 1" test "$(status "$bin" compare "$tmp/replay/tight.ini" --engines ode --dt 1e-3,5e-4 --no-plots --no-audit --no-probe -q -o "$tmp/tight-cmp")" = 1
check "compare: the failing check is base_moment_rel" jqq '[.verdict.checks[] | select(.pass == false) | .name] == ["base_moment_rel"]' "$tmp/tight-cmp/errors.json"
check "compare: drive_rel is checked" jqq '[.verdict.checks[] | select(.name == "drive_rel" and .pass)] | length == 1' "$tmp/tight-cmp/errors.json"
sed -e 's/^drive_rel = .*/drive_rel = -1/' "$data/cases/paper-smooth.ini" >"$tmp/replay/neg.ini"
check "a negative drive_rel exits 2" test "$(status "$bin" analytic "$tmp/replay/neg.ini" --no-write)" = 2
check "a negative drive_rel: the message" grep -q "neg.ini:[0-9]*: drive_rel: expected a value >= 0, got -1" "$tmp/err"

handler_ready() { # handler_ready PID SIGNUM: PID has installed its handler (SigCgt mask)
    local m
    m=$(sed -n 's/^SigCgt:[[:space:]]*//p' "/proc/$1/status" 2>/dev/null)
    [ -n "$m" ] && [ $((0x$m >> ($2 - 1) & 1)) = 1 ]
}
killed_by() { # killed_by SIG SECONDS CMD... -> the child's returncode (-N: killed by N)
    python3 "$(dirname "$0")/signal_when_ready.py" "$1" "$2" parent "$tmp/err" "${@:3}"
}
# SIGINT during a run: exit 130, no file that looks complete
sed -e 's/^slider_force = .*/slider_force = 0.0/' -e 's/^t_end = .*/t_end = 500/' \
    -e 's/^theta_stop = .*/theta_stop = 3.1/' "$data/cases/paper.ini" >"$tmp/long.ini"
# (the same for ode, with the same message)
for run in "analytic $tmp/long.ini" "ode $data/cases/paper.ini --dt 1e-6"; do
    cmd=${run%% *}
    # shellcheck disable=SC2086
    "$bin" $run -o "$tmp/long-$cmd" >/dev/null 2>"$tmp/err" &
    pid=$!
    for _ in $(seq 12000); do # until its handler is installed (not a fixed sleep alone)
        handler_ready $pid 2 && break
        sleep 0.01
    done
    sleep 0.5
    kill -INT $pid
    wait $pid
    check "$cmd: SIGINT exits 130" test $? = 130
    check "$cmd: SIGINT message" grep -q "\.ini: interrupted by signal 2 at t = " "$tmp/err"
    check "$cmd: SIGINT leaves no result files" test -z "$(ls -A "$tmp/long-$cmd" 2>/dev/null)"
done
# SIGINT while the CSVs are being written (a long write: 8 units, 35k rows): the three
# are renamed into place only together at the end, so none is left
sed -e 's/^t_end = .*/t_end = 3.5\nsample_interval = 1e-4/' "$data/cases/units-8.ini" >"$tmp/long-write.ini"
"$bin" analytic "$tmp/long-write.ini" -o "$tmp/long-write" >/dev/null 2>"$tmp/err" &
pid=$!
for _ in $(seq 3000); do # until the temporary files appear (the write has begun)
    ls -A "$tmp/long-write" 2>/dev/null | grep -q partial && break
    sleep 0.01
done
kill -INT $pid
wait $pid
check "analytic: SIGINT while writing exits 130" test $? = 130
check "analytic: SIGINT while writing: message" grep -q "long-write: interrupted by signal 2: no result file written" "$tmp/err"
check "analytic: SIGINT while writing leaves no file" test -z "$(ls -A "$tmp/long-write" 2>/dev/null)"
# after its cleanup the program dies of the signal itself (default action, re-raised):
# what waitpid sees is WIFSIGNALED with that signal, not exit(130). python3's Popen
# returns -N for "killed by signal N" (WIFSIGNALED && WTERMSIG == N).
for sig in INT TERM; do
    want=-$(kill -l $sig)
    for run in "analytic $tmp/long.ini" "ode $data/cases/paper.ini --dt 1e-6" \
        "compare $data/cases/paper.ini --no-plots"; do
        cmd=${run%% *}
        # shellcheck disable=SC2086
        check "$cmd: SIG$sig: WIFSIGNALED, WTERMSIG = $((-want))" \
            test "$(killed_by $sig 0.5 "$bin" $run -o "$tmp/sig-$cmd-$sig")" = "$want"
        check "$cmd: SIG$sig: no result left" test ! -e "$tmp/sig-$cmd-$sig/summary.json" -a ! -e "$tmp/sig-$cmd-$sig/report.md"
    done
done
check "compare: SIGTERM by signal leaves no worker" test -z "$(pgrep -f -- "$tmp/sig-compare")"
check "ode: SIGTERM: killed by it" test "$(killed_by TERM 0.5 "$bin" ode "$data/cases/paper.ini" --dt 1e-6 -o "$tmp/ode-term")" = -15
check "ode: SIGTERM message" grep -q "interrupted by signal 15" "$tmp/err"

# compare: a progress line per run on stderr (-q: none); interrupted (the whole process
# group as Ctrl-C does, or the parent alone), exit 130, the worker stopped and waited
# for, the study marked incomplete and no report
check "compare -q exits 0" test "$(status "$bin" compare "$data/cases/units-1.ini" --engines ode --dt 1e-3,5e-4 --no-plots --no-audit --no-probe -q -o "$tmp/cmp-q")" = 0
check "compare -q: no progress" test ! -s "$tmp/err"
check "compare -q: complete" test -s "$tmp/cmp-q/report.md" -a ! -e "$tmp/cmp-q/.incomplete"
check "compare exits 0" test "$(status "$bin" compare "$data/cases/units-1.ini" --engines ode --dt 1e-3,5e-4 --no-plots --no-audit --no-probe -o "$tmp/cmp-p")" = 0
check "compare: progress line per run" test "$(grep -c '^compare: .* steps .* s$' "$tmp/err")" = 3
check "compare: progress names dt" grep -q '^compare: ode-dt0.0005 *dt 0.0005 s ' "$tmp/err"
for sig in INT TERM; do
    cmp="$tmp/cmp-$sig"
    want=-$(kill -l $sig)
    check "compare: SIG$sig to the group: killed by it" test "$(python3 "$(dirname "$0")/signal_when_ready.py" $sig 1 group "$tmp/err" "$bin" compare "$data/cases/paper.ini" -o "$cmp")" = $want
    check "compare: SIG$sig message" grep -q "compare .*paper.ini: .*interrupted" "$tmp/err"
    check "compare: SIG$sig leaves no report" test ! -e "$cmp/report.md"
    check "compare: SIG$sig marks the study incomplete" test -e "$cmp/.incomplete"
    check "compare: SIG$sig leaves no worker" test -z "$(pgrep -f -- "$cmp")"
done
cmp="$tmp/cmp-parent"
"$bin" compare "$data/cases/paper.ini" -o "$cmp" >/dev/null 2>"$tmp/err" &
pid=$!
for _ in $(seq 12000); do # until its SIGTERM handler is installed, then 1 s into the run
    handler_ready $pid 15 && break
    sleep 0.01
done
sleep 1
kill -TERM $pid
wait $pid
check "compare: SIGTERM to the parent alone exits 143 (killed by SIGTERM)" test $? = 143
check "compare: parent alone leaves no worker" test -z "$(pgrep -f -- "$cmp")"
check "compare: parent alone leaves no report" test ! -e "$cmp/report.md" -a -e "$cmp/.incomplete"
check "compare: the worker wrote no run" test ! -e "$cmp/ode-dt3.125e-05"

# one CLI, one set of habits: a missing case or a directory as the case is exit 2 in
# every command; every --help lists the exit statuses; the common options everywhere
for cmd in analytic ode compare clearance; do
    check "$cmd: missing case exits 2" test "$(status "$bin" $cmd "$tmp/nope.ini" -o "$tmp/nope")" = 2
    check "$cmd: directory as case exits 2" test "$(status "$bin" $cmd "$tmp" -o "$tmp/nope")" = 2
done
check "sweep: missing spec exits 2" test "$(status "$bin" sweep "$tmp/nope.ini" -o "$tmp/nope")" = 2
check "nothing written for a missing case" test ! -e "$tmp/nope"
for cmd in analytic ode compare clearance sweep merge; do
    "$bin" $cmd --help 2>&1 | tr '\n' ' ' >"$tmp/help"
    check "$cmd --help lists the exit statuses" grep -qi "exit status: 0 .*2 bad input" "$tmp/help"
    check "$cmd --help names -o/--output and -q/--quiet" grep -q -- "-o, --output DIR" "$tmp/help"
done
for cmd in analytic ode compare clearance sweep merge; do
    "$bin" $cmd --help >"$tmp/help" 2>&1
    check "$cmd --help names -q/--quiet" grep -q -- "-q, --quiet" "$tmp/help"
done
check "ode -q --no-write exits 0" test "$(status "$bin" ode "$data/cases/paper.ini" --dt 1e-3 -q --no-write --output "$tmp/ode-nw")" = 0
check "ode -q: nothing on stdout" test ! -s "$tmp/out"
check "ode --no-write: nothing written" test ! -e "$tmp/ode-nw"
check "ode --output writes" test "$(status "$bin" ode "$data/cases/paper.ini" --dt 1e-3 --output "$tmp/ode-o")" = 0
check "ode --output: summary.json" test -s "$tmp/ode-o/summary.json"
# the case file's ranges on the command line
check "--tolerance 0.5 exits 2" test "$(status "$bin" analytic "$data/cases/paper.ini" --tolerance 0.5 --no-write)" = 2
check "--tolerance message" grep -q "^scissor-xval: --tolerance: expected a tolerance in \[1e-15, 1e-3\], got 0.5" "$tmp/err"
check "--rk4-step 0.5 exits 2" test "$(status "$bin" analytic "$data/cases/paper.ini" --rk4-step 0.5 --no-write)" = 2
check "--rk4-step message" grep -q "^scissor-xval: --rk4-step: expected a step in (0, sample_interval\]" "$tmp/err"
check "--tolerance 1e-10 exits 0" test "$(status "$bin" analytic "$data/cases/paper.ini" --tolerance 1e-10 --no-write -q)" = 0
# an output that cannot be created fails before the work: a run of minutes (dt 1e-6)
# ends at once
for cmd in "ode --dt 1e-6" "compare" "analytic" "clearance"; do
    check "$cmd -o /proc/nope/x exits 1 before the work" test "$(status timeout 20 "$bin" $cmd "$data/cases/paper.ini" -o /proc/nope/x)" = 1
    check "$cmd -o /proc/nope/x message" grep -q "^scissor-xval: /proc/nope/x: cannot create directory" "$tmp/err"
done
check "sweep -o /proc/nope/x exits 1" test "$(status "$bin" sweep "$data/sweeps/paper-force.ini" -o /proc/nope/x)" = 1

# one summary.json builder per model, the same in every command: compare's analytic/
# has the analytic command's schema (clearance included); per-joint peaks, stop row,
# one key for step counts, no analytic-only settings in the ODE summary
if command -v jq >/dev/null; then
    jqe() { jq -e "$@" >/dev/null; }
    "$bin" compare "$data/cases/units-1.ini" --engines ode --dt 1e-3,5e-4 --no-plots --no-audit --no-probe -q -o "$tmp/cmp-s" >/dev/null 2>&1
    "$bin" analytic "$data/cases/units-1.ini" -q -o "$tmp/an-s" >/dev/null 2>&1
    "$bin" ode "$data/cases/units-1.ini" --dt 5e-4 -q -o "$tmp/ode-s" >/dev/null 2>&1
    # (compare_resume: compare's own block, the run's fingerprint for resuming)
    keys() { jq -c '[paths(type != "object" and type != "array") | map(tostring) | join(".")] | map(select(test("^(case|clearance|joints|wall_time_s|compare_resume)") | not)) | sort' "$1"; }
    check "compare's run summaries carry the resume block" jqe '.compare_resume.fingerprint | test("^[0-9a-f]{16}$")' "$tmp/cmp-s/ode-dt0.0005/summary.json"
    check "compare's analytic/summary.json has the analytic command's schema" test "$(keys "$tmp/cmp-s/analytic/summary.json")" = "$(keys "$tmp/an-s/summary.json")"
    check "compare's ode summary has the ode command's schema" test "$(keys "$tmp/cmp-s/ode-dt0.0005/summary.json")" = "$(keys "$tmp/ode-s/summary.json")"
    check "compare's run summaries carry the clearance block" jqe '.clearance.trajectory.min_clearance != null' "$tmp/cmp-s/ode-dt0.0005/summary.json"
    for f in "$tmp/an-s/summary.json" "$tmp/ode-s/summary.json"; do
        dir=$(dirname "$f")
        check "$(basename "$dir"): a peak row per joint" test "$(jq '.joints | length' "$f")" = "$(( $(head -1 "$dir/forces.csv" | tr ',' '\n' | grep -c '_mag$') ))"
        check "$(basename "$dir"): peak rows have magnitude, fx, fy, t, theta" jqe 'all(.joints[]; has("joint") and has("magnitude") and has("fx") and has("fy") and has("t") and has("theta"))' "$f"
        # the peak table against forces.csv itself: k_1's largest |F| and its row
        row=$(jq '.joints[] | select(.joint == "k_1") | .row' "$f")
        check "$(basename "$dir"): k_1's peak row holds its fx" test "$(sed -n "$((row + 2))p" "$dir/forces.csv" | cut -d, -f2)" = "$(jq -r '.joints[] | select(.joint == "k_1") | .fx' "$f" | xargs printf '%.17g')"
        check "$(basename "$dir"): peak_force is the table's largest" jqe '.peak_force.magnitude == ([.joints[].magnitude] | max)' "$f"
        check "$(basename "$dir"): stop row is the last row" test "$(jq '.stop.row' "$f")" = "$(( $(wc -l <"$dir/trajectory.csv") - 2 ))"
        check "$(basename "$dir"): steps.taken" jqe '.steps.taken > 0' "$f"
        check "$(basename "$dir"): warnings list" jqe '.warnings | type == "array"' "$f"
    done
    check "ode summary: no analytic-only settings" jqe '.case.run | (has("integrator") or has("tolerance") or has("rk4_step")) | not' "$tmp/ode-s/summary.json"
fi

echo "cli_test: $pass passed, $fail failed"
test "$fail" = 0
