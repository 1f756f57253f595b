# engine_cli.sh -- sourced by the engines' CLI tests (cli_ENGINE_test.sh EXE DATA_DIR):
# exe, data, a temporary directory tmp (removed on exit), fail, check, $tmp/short.ini (a
# 2-unit case that ends at t_end = 0.05 s: 51 rows), check_signal, check_written, check_rows,
# finish.
set -u
exe=$1 data=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
check() { # name expected-status command...
    local name=$1 want=$2; shift 2
    "$@" >"$tmp/out" 2>"$tmp/err"
    local got=$?
    if [ "$got" != "$want" ]; then
        echo "FAIL $name: exit $got, expected $want"; cat "$tmp/err"; fail=1
    fi
}
interrupted() { # interrupted NAME SIG DELAY CMD...: SIG once CMD's handler is installed
    # (tests/signal_when_ready.py; stderr to $tmp/err): killed by SIG, as a shell sees it
    local name=$1 sig=$2 delay=$3 got; shift 3
    got=$(python3 "$(dirname "${BASH_SOURCE[0]}")/signal_when_ready.py" "$sig" "$delay" parent "$tmp/err" "$@")
    if [ "$got" != "-$(kill -l "$sig")" ]; then
        echo "FAIL $name: status $got, expected death by SIG$sig"; cat "$tmp/err"; fail=1
    fi
}
check_written() { # DIR: a run's four files, none empty
    local f
    for f in trajectory.csv hinges.csv forces.csv summary.json; do
        [ -s "$1/$f" ] || { echo "FAIL run: $f missing"; fail=1; }
    done
}
check_rows() { # DIR LINES: trajectory.csv has LINES lines (the header included)
    local got
    got=$(wc -l <"$1/trajectory.csv")
    [ "$got" = "$2" ] || { echo "FAIL rows: $got"; fail=1; }
}
finish() { # NAME: the verdict line and the exit status
    [ $fail = 0 ] && echo "$1: all passed"
    exit $fail
}
cat > "$tmp/short.ini" <<'INI'
[mechanism]
units = 2
pole_length = 0.5
pole_radius = 0.002
pole_mass = 1.0
[load]
slider_force = -40.0
[initial]
theta = 2.5
[run]
theta_stop = 0.1
t_end = 0.05
INI
