#!/usr/bin/env bash
# engine_messages_test.sh BIN DATA_DIR -- what ode, simbody and mujoco say to bad input: a
# bad step or accuracy value, a bad choice (--stepper, --integrator, --settings), an ODE
# --erp below 0, a file that does not exist (case or linkage, its reader's line), each one
# line on stderr, nothing on stdout, exit 2; no operand: the line, then the usage on stderr;
# and mujoco's one line for a linkage driven in motion mode, which its tree model refuses.
set -u
bin=$1
data=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
expect() { # DESCRIPTION STATUS EXPECTED-STDERR-LINE command...
    local what=$1 want=$2 line=$3
    shift 3
    "$@" >"$tmp/out" 2>"$tmp/err"
    local got=$?
    if [ "$got" != "$want" ] || [ "$(cat "$tmp/err")" != "$line" ] || [ -s "$tmp/out" ]; then
        echo "FAIL $what: exit $got (expected $want), stderr:"; cat "$tmp/err"; fail=1
    fi
}
paper=$data/cases/paper.ini
for cmd in ode mujoco; do
    for dt in -1 0 abc 1e999 nan; do
        expect "$cmd --dt $dt" 2 "scissor-xval: --dt: expected a positive number, got '$dt'" \
            "$bin" $cmd "$paper" --dt "$dt" --no-write
    done
done
for a in -1 0 abc; do
    expect "simbody --accuracy $a" 2 "scissor-xval: --accuracy: expected a positive number, got '$a'" \
        "$bin" simbody "$paper" --accuracy "$a" --no-write
done
for a in 2 1 1e-15; do
    expect "simbody --accuracy $a" 2 "scissor-xval: --accuracy: expected a number in [1e-14, 1), got '$a'" \
        "$bin" simbody "$paper" --accuracy "$a" --no-write
done
expect "ode --stepper" 2 "scissor-xval: --stepper: expected world or quick, got 'fast'" \
    "$bin" ode "$paper" --stepper fast --no-write
expect "ode --erp" 2 "scissor-xval: --erp: expected a number >= 0, got '-0.5'" \
    "$bin" ode "$paper" --erp -0.5 --no-write
expect "ode --erp 2" 2 "scissor-xval: ode: erp: expected a number in [0, 1], got 2" \
    "$bin" ode "$paper" --erp 2 --no-write
expect "mujoco --integrator" 2 "scissor-xval: --integrator: expected rk4, euler or implicit, got 'rk45'" \
    "$bin" mujoco "$paper" --integrator rk45 --no-write
expect "mujoco --settings" 2 "scissor-xval: --settings: expected tuned or defaults, got 'fast'" \
    "$bin" mujoco "$paper" --settings fast --no-write
expect "simbody --integrator" 2 "scissor-xval: --integrator: expected rkm or cpodes, got 'rk4'" \
    "$bin" simbody "$paper" --integrator rk4 --no-write
for cmd in ode simbody mujoco; do
    expect "$cmd missing file" 2 "$tmp/none.ini: cannot open linkage file: No such file or directory" \
        "$bin" $cmd "$tmp/none.ini" --no-write
    # no operand, two operands: the line, then the whole usage on stderr
    for args in "" "$paper $paper"; do
        # shellcheck disable=SC2086
        "$bin" $cmd $args >"$tmp/out" 2>"$tmp/err"
        got=$?
        if [ $got != 2 ] || [ -s "$tmp/out" ] ||
            [ "$(head -1 "$tmp/err")" != "scissor-xval: $cmd: expected exactly one CASE file" ] ||
            ! sed -n 2p "$tmp/err" | grep -q "^usage: scissor-xval $cmd CASE|LINKAGE_FILE"; then
            echo "FAIL $cmd '$args': exit $got, stderr:"; head -3 "$tmp/err"; fail=1
        fi
    done
done
# the pendulum driven by its pin in motion mode
sed -e 's/^\[run\]/[drive]\njoint = pin\nmode = motion\nmotion_time = 0.2\n\n[run]/' \
    -e 's/^rate = 0$/rate = 0\nstop = 0/' -e 's/^t_end = 3$/t_end = 0.3/' \
    "$data/linkages/pendulum.ini" >"$tmp/driven.ini"
expect "mujoco motion-driven linkage" 2 \
    "mujoco: $tmp/driven.ini: [drive] mode = motion is not supported by this engine" \
    "$bin" mujoco "$tmp/driven.ini" --no-write
[ $fail = 0 ] && echo "engine_messages: all passed"
exit $fail
