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
# check_signal NAME EXPECTED SIG DELAY command...: run the command in the background,
# wait until it has installed its SIGINT/SIGTERM handler (the SIGINT bit of SigCgt in
# /proc/PID/status: a fixed sleep raced with a slow sanitizer build's start-up), wait
# DELAY more seconds, send SIG and check the exit status.
check_signal() {
    local name=$1 want=$2 sig=$3 delay=$4; shift 4
    "$@" >"$tmp/out" 2>"$tmp/err" &
    local pid=$! i
    for i in $(seq 2000); do # 20 s at most
        local cgt
        cgt=$(sed -n 's/^SigCgt:[[:space:]]*//p' "/proc/$pid/status" 2>/dev/null)
        [ -n "$cgt" ] && (( (16#$cgt >> 1) & 1 )) && break
        sleep 0.01
    done
    sleep "$delay"
    kill -s "$sig" "$pid" 2>/dev/null
    wait "$pid"
    local got=$?
    if [ "$got" != "$want" ]; then
        echo "FAIL $name: exit $got, expected $want"; cat "$tmp/err"; fail=1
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
