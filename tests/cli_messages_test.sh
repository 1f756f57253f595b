#!/usr/bin/env bash
# cli_messages_test.sh BIN DATA_DIR -- the one-line messages of every command: an unknown
# option or a missing value is one line naming the command and pointing to its --help
# (exit 2, not the whole help), and an engine's refusal is prefixed by its name once.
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
[ $fail = 0 ] && echo "cli_messages: all passed"
exit $fail
