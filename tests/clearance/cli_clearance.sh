#!/usr/bin/env bash
# cli_clearance.sh BIN DATA_DIR -- exit statuses and outputs of `scissor-xval clearance`.
set -u
bin=$1
data=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
check() { # check NAME EXPECTED_STATUS ACTUAL_STATUS
    if [ "$2" != "$3" ]; then echo "FAIL $1: exit $3, expected $2"; fail=1; fi
}
"$bin" clearance --help >"$tmp/help" 2>&1; check help 0 $?
grep -q "usage: scissor-xval clearance" "$tmp/help" || { echo "FAIL help text"; fail=1; }
"$bin" clearance >/dev/null 2>&1; check no-case 2 $?
"$bin" clearance "$data/cases/paper.ini" --samples x >/dev/null 2>&1; check bad-samples 2 $?
"$bin" clearance "$tmp/missing.ini" >/dev/null 2>&1; check missing-case 2 $?  # bad input in every command
"$bin" clearance "$data/cases/paper.ini" -o "$tmp/out" --samples 200 >"$tmp/stdout" 2>&1
check paper 0 $?
grep -q "usable range: theta in \[0.0160006" "$tmp/stdout" || { echo "FAIL range line"; cat "$tmp/stdout"; fail=1; }
grep -q "limited by a_1/a_2" "$tmp/stdout" || { echo "FAIL limiting pair"; fail=1; }
[ "$(head -1 "$tmp/out/clearance.csv")" = "theta,min_clearance,limiting_pair" ] || { echo "FAIL csv header"; fail=1; }
[ "$(wc -l <"$tmp/out/clearance.csv")" = 201 ] || { echo "FAIL csv rows"; fail=1; }
grep -q '"limiting_pair_min":' "$tmp/out/clearance.json" || { echo "FAIL json"; fail=1; }
ls "$tmp/out" | grep -q partial && { echo "FAIL temp file left"; fail=1; }
# a case whose theta_stop is outside the usable range warns, naming the pair
sed 's/^theta_stop = .*/theta_stop = 0.01/' "$data/cases/paper.ini" >"$tmp/stop.ini"
"$bin" clearance "$tmp/stop.ini" --no-write --samples 100 >/dev/null 2>"$tmp/stderr"
check warn 0 $?
grep -q "theta_stop = 0.01 rad is below the usable range.*a_1/a_2 interferes" "$tmp/stderr" || { echo "FAIL warning"; cat "$tmp/stderr"; fail=1; }
# along a trajectory: the analytic run of the same case; another case's run is refused
if "$bin" analytic --help >/dev/null 2>&1; then
    "$bin" analytic "$data/cases/paper.ini" -o "$tmp/an" -q; check analytic 0 $?
    "$bin" clearance "$data/cases/paper.ini" --samples 100 -o "$tmp/tr" --trajectory "$tmp/an" >"$tmp/stdout" 2>&1
    check trajectory 0 $?
    grep -q "minimum clearance 0.020958.* (a_1/a_2)" "$tmp/stdout" || { echo "FAIL trajectory line"; cat "$tmp/stdout"; fail=1; }
    grep -q '"trajectory":' "$tmp/tr/clearance.json" || { echo "FAIL trajectory json"; fail=1; }
    "$bin" clearance "$data/cases/units-1.ini" --samples 100 --no-write --trajectory "$tmp/an" >/dev/null 2>&1
    check trajectory-units 2 $?
    # the analytic run of a case stopping below the usable range: it reaches its stop,
    # and the same warning is printed and recorded in summary.json
    "$bin" analytic "$tmp/stop.ini" -o "$tmp/an-stop" -q 2>"$tmp/stderr"; check analytic-stop 0 $?
    grep -q "theta_stop = 0.01 rad is below the usable range.*a_1/a_2 interferes" "$tmp/stderr" || { echo "FAIL analytic warning"; cat "$tmp/stderr"; fail=1; }
    grep -q '"warnings":.*theta_stop = 0.01 rad is below' <(tr -d '\n' <"$tmp/an-stop/summary.json") || { echo "FAIL analytic summary warning"; fail=1; }
fi
# the clearance block of long chains: 100 units (the first version: "out of memory", a
# warning and exit 0 with no block)
sed -e 's/^units = .*/units = 100/' -e 's/^sample_interval = .*/sample_interval = 0.01/' \
    "$data/cases/paper.ini" >"$tmp/units-100.ini"
if "$bin" analytic --help >/dev/null 2>&1; then
    "$bin" analytic "$tmp/units-100.ini" -o "$tmp/an-100" -q 2>"$tmp/stderr"; check analytic-100 0 $?
    grep -q '"usable_range":' "$tmp/an-100/summary.json" || { echo "FAIL 100 units: no clearance block"; cat "$tmp/stderr"; fail=1; }
    grep -q "not computed" "$tmp/stderr" && { echo "FAIL 100 units: clearance not computed"; fail=1; }
fi
# a clearance block that cannot be computed (an allocation failure, injected) is an
# error: exit 1, nothing written; --no-clearance leaves the block out (and never computes
# it); every model command takes it
for cmd in analytic ode simbody mujoco; do
    "$bin" $cmd --help >"$tmp/help-$cmd" 2>&1 || continue
    grep -q -- "--no-clearance" "$tmp/help-$cmd" || { echo "FAIL $cmd --help: no --no-clearance"; fail=1; }
    extra=""; [ $cmd = ode ] && extra="--dt 1e-3"
    SX_CLEARANCE_FAULT=1 "$bin" $cmd "$data/cases/units-1.ini" $extra -o "$tmp/fault-$cmd" -q 2>"$tmp/stderr"
    check "$cmd-clearance-failure" 1 $?
    grep -q "clearance block not computed: out of memory" "$tmp/stderr" || { echo "FAIL $cmd: failure message"; cat "$tmp/stderr"; fail=1; }
    [ -e "$tmp/fault-$cmd" ] && { echo "FAIL $cmd: written despite the failure: $(ls "$tmp/fault-$cmd")"; fail=1; }
    SX_CLEARANCE_FAULT=1 "$bin" $cmd "$data/cases/units-1.ini" $extra -o "$tmp/noc-$cmd" --no-clearance -q 2>"$tmp/stderr"
    check "$cmd-no-clearance" 0 $?
    [ -s "$tmp/noc-$cmd/summary.json" ] || { echo "FAIL $cmd --no-clearance: no summary.json"; cat "$tmp/stderr"; fail=1; }
    grep -q '"clearance":' "$tmp/noc-$cmd/summary.json" && { echo "FAIL $cmd --no-clearance: a clearance block"; fail=1; }
    "$bin" $cmd "$data/cases/units-1.ini" $extra -o "$tmp/with-$cmd" -q 2>/dev/null; check "$cmd-with-clearance" 0 $?
    grep -q '"clearance":' "$tmp/with-$cmd/summary.json" || { echo "FAIL $cmd: no clearance block by default"; fail=1; }
done
# compare's run directories alike
if "$bin" compare --help 2>/dev/null | grep -q -- "--no-clearance"; then
    copts="--engines ode --dt 2e-3,1e-3 --no-plots --no-audit --no-probe -q"
    SX_CLEARANCE_FAULT=1 "$bin" compare "$data/cases/units-1.ini" $copts -o "$tmp/cmp-fault" >/dev/null 2>"$tmp/stderr"
    check compare-clearance-failure 1 $?
    grep -q "clearance block not computed" "$tmp/stderr" || { echo "FAIL compare: failure message"; cat "$tmp/stderr"; fail=1; }
    "$bin" compare "$data/cases/units-1.ini" $copts --no-clearance -o "$tmp/cmp-noc" >/dev/null 2>&1
    check compare-no-clearance 0 $?
    grep -q '"clearance":' "$tmp/cmp-noc/analytic/summary.json" && { echo "FAIL compare --no-clearance: a block"; fail=1; }
else
    echo "FAIL compare --help: no --no-clearance"; fail=1
fi
[ $fail = 0 ] && echo "cli_clearance: ok"
exit $fail
