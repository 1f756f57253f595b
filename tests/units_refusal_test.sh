#!/usr/bin/env bash
# units_refusal_test.sh BIN DATA_DIR WITH_ODE WITH_SIMBODY WITH_MUJOCO -- a case whose units
# differ ([unit.T]) is refused by every command that builds only equal units (analytic,
# clearance): exit 2, one line "FILE:LINE: [unit.T] KEY: ..." naming the key's line and
# pointing to `scissor-xval linkage` (clearance: saying it places equal units only), and no
# output directory left behind. ODE, Simbody and MuJoCo build such a case from its linkage
# and run it (exit 0, trajectory.csv with the units' own angles). A case that restates the
# defaults in [unit.T] runs as before.
set -u
bin=$1
data=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
boom=$data/cases/tapered-boom.ini
arch=$data/cases/scissor-arch.ini
refused() { # DESCRIPTION EXPECTED-STDERR-LINE command...
    local what=$1 line=$2
    shift 2
    "$@" >"$tmp/out" 2>"$tmp/err"
    local got=$?
    if [ "$got" != 2 ] || [ "$(cat "$tmp/err")" != "$line" ] || [ -e "$tmp/o" ]; then
        echo "FAIL $what: exit $got (expected 2), stderr:"; cat "$tmp/err"
        [ -e "$tmp/o" ] && echo "  and $tmp/o was created"
        fail=1
    fi
    rm -rf "$tmp/o"
}
equal_msg() { # MODEL FILE LINE UNIT KEY
    echo "$2:$3: [unit.$4] $5: $1 models equal units (identical poles pivoted at their middles) and this unit differs; run this case with \`scissor-xval linkage $2\`"
}
models="analytic"
# simbody builds units of their own from the case's linkage: both run, with the units'
# own angles in trajectory.csv (their figures: tests/simbody/test_simbody_linkage.c)
if [ "$4" = ON ]; then
    for f in "$boom" "$arch"; do
        "$bin" simbody "$f" -q -o "$tmp/s" >"$tmp/out" 2>"$tmp/err"
        got=$?
        if [ "$got" != 0 ] || [ -s "$tmp/err" ] || ! head -1 "$tmp/s/trajectory.csv" | grep -q ',theta_2,' ||
            [ ! -s "$tmp/s/summary.json" ]; then
            echo "FAIL simbody $f: exit $got (expected 0, no stderr, theta_2 in trajectory.csv), stderr:"
            cat "$tmp/err"; fail=1
        fi
        rm -rf "$tmp/s"
    done
fi
for m in $models; do
    name=$m
    [ "$m" = analytic ] && name="analytic (the closed form)"
    refused "$m tapered boom" "$(equal_msg "$name" "$boom" 18 2 a_left)" "$bin" "$m" "$boom" -o "$tmp/o"
    refused "$m arch" "$(equal_msg "$name" "$arch" 18 1 a_left)" "$bin" "$m" "$arch" -o "$tmp/o"
done
if [ "$5" = ON ]; then # built from the case's linkage
    for c in "$boom" "$arch"; do
        "$bin" mujoco "$c" -q -o "$tmp/o" >"$tmp/out" 2>"$tmp/err"
        got=$?
        if [ "$got" != 0 ] || ! head -1 "$tmp/o/trajectory.csv" | grep -q ',theta_2,'; then
            echo "FAIL mujoco $c: exit $got (expected 0 and theta_2 in trajectory.csv), stderr:"
            cat "$tmp/err"; fail=1
        fi
        rm -rf "$tmp/o"
    done
fi
refused "clearance arch" \
    "$arch:18: [unit.1] a_left: clearance places the solids of equal units only (identical poles pivoted at their middles); units of their own are not checked for clearance yet" \
    "$bin" clearance "$arch" -o "$tmp/o"
# a mass of its own only (unit 3's b pole), found on its own line
sed -e '/^\[load\]/i [unit.3]\nb_mass = 1.5\n' "$data/cases/paper.ini" >"$tmp/heavy.ini"
line=$(grep -n '^b_mass' "$tmp/heavy.ini" | cut -d: -f1)
refused "analytic heavy pole" "$(equal_msg "analytic (the closed form)" "$tmp/heavy.ini" "$line" 3 b_mass)" \
    "$bin" analytic "$tmp/heavy.ini" -o "$tmp/o"
# compare takes the general IC solver as its reference on such a case (compare.linkage)
# and ODE named with --engines runs it from its linkage (the force probe not run)
if [ "$3" = ON ]; then
    "$bin" compare "$arch" -q -o "$tmp/o" --engines ode --no-plots >"$tmp/out" 2>"$tmp/err"
    got=$?
    if [ "$got" != 0 ] || ! grep -q ',ode-dt0.001,' "$tmp/o/errors.csv" ||
        ! grep -q 'Force probe: not run: .*units of their own' "$tmp/out"; then
        echo "FAIL compare arch --engines ode: exit $got, stderr:"; cat "$tmp/err"; fail=1
    fi
    rm -rf "$tmp/o"
fi
# restated defaults: the same run, byte for byte, as the case without the section
sed -e '/^\[load\]/i [unit.2]\na_left = 0.25\nb_mass = 1.0\n' "$data/cases/paper.ini" >"$tmp/restated.ini"
"$bin" analytic "$data/cases/paper.ini" -q -o "$tmp/plain" --no-clearance &&
    "$bin" analytic "$tmp/restated.ini" -q -o "$tmp/restated" --no-clearance ||
    { echo "FAIL restated defaults: the run failed"; fail=1; }
for f in trajectory.csv hinges.csv forces.csv; do
    cmp -s "$tmp/plain/$f" "$tmp/restated/$f" || { echo "FAIL restated defaults: $f differs"; fail=1; }
done
# ODE builds a case with units of their own as its linkage (odesim/README.md): it runs,
# with the units' own angles in trajectory.csv and the linkage's files beside analytic's
if [ "$3" = ON ]; then
    for c in "$boom" "$arch"; do
        rm -rf "$tmp/o"
        if ! "$bin" ode "$c" -q -o "$tmp/o" 2>"$tmp/err" ||
            ! head -1 "$tmp/o/trajectory.csv" | grep -q ',theta_2,' ||
            [ ! -s "$tmp/o/reactions.csv" ] || [ ! -s "$tmp/o/summary.json" ]; then
            echo "FAIL ode $c: did not run as its linkage:"; cat "$tmp/err"; fail=1
        fi
    done
    rm -rf "$tmp/o"
fi
exit $fail
