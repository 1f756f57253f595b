#!/usr/bin/env bash
# cli_messages_test.sh BIN DATA_DIR -- the one-line messages of every command: an unknown
# option or a missing value is one line naming the command and pointing to its --help
# (exit 2, not the whole help), an engine's refusal is prefixed by its name once, and
# ode's peak-force warning and --dt advice; what ode, simbody and mujoco say to a bad step
# or accuracy value, a bad choice (--stepper, --integrator, --settings), an ODE --erp out
# of range, a file that does not exist (its reader's line), no operand (the line, then the
# usage), and mujoco's line for a linkage driven in motion mode, which it refuses.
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
for cmd in analytic ode simbody mujoco clearance compare sweep merge; do
    expect "$cmd --foo" 2 "scissor-xval $cmd: unknown option '--foo'; see 'scissor-xval $cmd --help'" \
        "$bin" "$cmd" --foo "$data/cases/paper.ini"
    expect "$cmd -Z" 2 "scissor-xval $cmd: unknown option '-Z'; see 'scissor-xval $cmd --help'" \
        "$bin" "$cmd" -Z "$data/cases/paper.ini"
    expect "$cmd --quiet=1" 2 \
        "scissor-xval $cmd: no value expected for option '--quiet=1'; see 'scissor-xval $cmd --help'" \
        "$bin" "$cmd" "$data/cases/paper.ini" --quiet=1
    expect "$cmd -o" 2 "scissor-xval $cmd: missing value for option '-o'; see 'scissor-xval $cmd --help'" \
        "$bin" "$cmd" "$data/cases/paper.ini" -o
done
expect "ode --dt" 2 "scissor-xval ode: missing value for option '--dt'; see 'scissor-xval ode --help'" \
    "$bin" ode "$data/cases/paper.ini" --dt

# an engine that cannot model the case: its name once ("mujoco: mujoco: ..." before)
expect "mujoco refuses motion mode" 2 \
    "scissor-xval: $data/cases/paper-smooth.ini: mujoco: [drive] mode = motion is not supported by this engine" \
    "$bin" mujoco "$data/cases/paper-smooth.ini" --no-write
expect "compare --engines mujoco refuses motion mode" 2 \
    "scissor-xval: compare $data/cases/paper-smooth.ini: mujoco: [drive] mode = motion is not supported by this engine" \
    "$bin" compare "$data/cases/paper-smooth.ini" --engines mujoco -q -o "$tmp/cmp"
# ode's advice: the same --dt from every coarse run (0.5 s suggested 0.005 s and 0.3 s
# 0.001 s before), and a run whose estimated peak-force error is above 1 % says so (at
# 0.005 s 4.4 %, on the safe side: the stop row, an ODE state at theta_stop, is 0.1 % off;
# odesim/README.md "Peak-force error")
suggestion() { # DT -> the suggested --dt of `ode --dt DT`
    "$bin" ode "$data/cases/paper.ini" --no-write -q --dt "$1" 2>&1 |
        sed -n 's/.*--dt \([0-9.e-]*\) should do.*/\1/p' | head -1
}
for dt in 0.5 0.3 0.1 0.01 0.005; do
    got=$(suggestion $dt)
    [ "$got" = 0.002 ] || { echo "FAIL ode --dt $dt suggests '$got', expected 0.002"; fail=1; }
done
"$bin" ode "$data/cases/paper.ini" -o "$tmp/o5" -q --dt 0.005 2>"$tmp/err"
grep -q "warning: ode .*: estimated peak-force error 4.4 % of the peak (8876.01 N" "$tmp/err" ||
    { echo "FAIL ode --dt 0.005: no peak-force warning:"; cat "$tmp/err"; fail=1; }
grep -q '"rel_error":[[:space:]]*0.04[34]' "$tmp/o5/summary.json" &&
    grep -q '"estimated peak-force error 4.4 %' "$tmp/o5/summary.json" ||
    { echo "FAIL ode --dt 0.005: summary.json lacks the estimate"; fail=1; }
"$bin" ode "$data/cases/paper.ini" --no-write --dt 0.001 >"$tmp/out" 2>"$tmp/err"
[ ! -s "$tmp/err" ] && grep -q "peak-force error: estimated 0.0016 %" "$tmp/out" ||
    { echo "FAIL ode --dt 0.001: expected no warning and the estimate on stdout"; fail=1; }

# the engine commands (engine_command.c): one line on stderr, nothing on stdout, exit 2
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
[ $fail = 0 ] && echo "cli_messages: all passed"
exit $fail
