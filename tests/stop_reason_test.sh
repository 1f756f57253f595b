#!/usr/bin/env bash
# stop_reason_test.sh BIN DATA_DIR -- one name per stop reason (mechanism.h's
# SX_STOP_REASON_LIST), the same on stdout and in summary.json for every model, and in a
# sweep's results: paper.ini stops at theta_stop, paper-smooth.ini (motion mode) at
# motion_time, a derived case with motion_time 4 s and t_end 2 s at t_end with a
# warning on stderr and in summary.json that the profile was cut short (at theta 1.57);
# compare's run directories alike.
set -u
bin=$1
data=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
bad() { echo "FAIL $*"; fail=1; }
# the derived cases (a coarser grid keeps the runs short): the profile over 4 s cut at
# t_end = 2 s, half-way (theta = (theta0 + theta_stop)/2 = pi/2, as motion_time 20 s and
# t_end 10 s gave)
sed -e 's/^motion_time = .*/motion_time = 4/' -e 's/^t_end = .*/t_end = 2/' \
    -e 's/^sample_interval = .*/sample_interval = 0.01/' "$data/cases/paper-smooth.ini" >"$tmp/cut.ini"
sed -e 's/^sample_interval = .*/sample_interval = 0.01/' "$data/cases/paper-smooth.ini" >"$tmp/smooth.ini"
sed -e 's/^t_end = .*/t_end = 1.0/' "$data/cases/paper.ini" >"$tmp/short.ini"
reason_of() { # summary.json -> its stop reason
    sed -n 's/.*"reason":[[:space:]]*"\([a-z_]*\)".*/\1/p' "$1" | head -1
}
run() { # MODEL CASE WANT [OPTIONS...]
    local model=$1 case=$2 want=$3 name
    shift 3
    name=$(basename "$case" .ini)
    "$bin" "$model" "$case" -o "$tmp/$model-$name" "$@" >"$tmp/out" 2>"$tmp/err"
    local rc=$?
    [ $rc = 0 ] || { bad "$model $name: exit $rc"; cat "$tmp/err"; return; }
    local got
    got=$(reason_of "$tmp/$model-$name/summary.json")
    [ "$got" = "$want" ] || bad "$model $name: summary.json reason '$got', expected '$want'"
    # stdout: analytic "stopped at REASON", the engines "stop: REASON at t = ..."
    grep -Eq "(stopped at|stop:) $want( |\$)" "$tmp/out" ||
        { bad "$model $name: stdout does not say $want:"; cat "$tmp/out"; }
    if [ "$want" = t_end ] && [ "$name" = cut ]; then
        grep -q "warning: $model $case: the prescribed motion is cut short" "$tmp/err" ||
            { bad "$model $name: no cut-short warning on stderr:"; cat "$tmp/err"; }
        grep -q '"the prescribed motion is cut short' "$tmp/$model-$name/summary.json" ||
            bad "$model $name: no cut-short warning in summary.json"
        grep -Eq "theta = 1\.5707[89]" "$tmp/out" || bad "$model $name: not at theta pi/2"
    elif grep -q "cut short" "$tmp/err" "$tmp/$model-$name/summary.json"; then
        bad "$model $name: a cut-short warning where the profile completes"
    fi
}
for model in analytic ode simbody; do
    opts=()
    [ $model = ode ] && opts=(--dt 1e-3 --no-estimate)
    [ $model = simbody ] && opts=(--accuracy 1e-6)
    run $model "$data/cases/paper.ini" theta_stop "${opts[@]}"
    run $model "$tmp/smooth.ini" motion_time "${opts[@]}"
    run $model "$tmp/cut.ini" t_end "${opts[@]}"
    run $model "$tmp/short.ini" t_end "${opts[@]}"
done
run mujoco "$data/cases/paper.ini" theta_stop --dt 1e-3
run mujoco "$tmp/short.ini" t_end --dt 1e-3

# a sweep names the reasons the same way (results.jsonl's analytic stop_reason)
cat >"$tmp/sweep.ini" <<SPEC
[sweep]
base = $tmp/cut.ini
mode = zip

[vary]
drive.motion_time = 1.5, 4
SPEC
"$bin" sweep "$tmp/sweep.ini" -o "$tmp/sw" -q >/dev/null 2>"$tmp/err" || { bad "sweep failed"; cat "$tmp/err"; }
reasons=$(grep -o '"stop_reason":"[a-z_]*"' "$tmp/sw/results.jsonl" | cut -d'"' -f4 | tr '\n' ' ')
[ "$reasons" = "motion_time t_end " ] || bad "sweep stop_reason: '$reasons', expected 'motion_time t_end'"
# compare's run directories: every model's summary.json names the motion-mode end alike
"$bin" compare "$tmp/smooth.ini" --engines ode,simbody --dt 2e-3,1e-3 --ladder simbody=1e-6 \
    --no-plots --no-audit --no-probe -q -o "$tmp/cmp" >/dev/null 2>"$tmp/err" ||
    { bad "compare failed"; cat "$tmp/err"; }
for d in analytic ode-dt0.002 ode-dt0.001 simbody-acc1e-06; do
    got=$(reason_of "$tmp/cmp/$d/summary.json")
    [ "$got" = motion_time ] || bad "compare $d: summary.json reason '$got', expected motion_time"
done
[ $fail = 0 ] && echo "stop_reason: all passed"
exit $fail
