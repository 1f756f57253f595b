#!/bin/sh
# tools/regen-golden.sh [BUILD_DIR] [CASE_NAME...]
#
# Regenerates the golden regression data ON PURPOSE: for every case in
# data/cases/*.ini (or the named ones) runs the models and writes
# data/golden/<case>/analytic/ (and data/golden/<case>/ode/ at the dt in
# data/golden/ode-dt.txt when the ODE model is built), data/golden/<case>/linkage/ (the
# general IC solver, alone on units of their own): every 20th sample plus the
# stop row, tolerances.csv (per column) and summary.json of the run. Review the
# change (git diff --stat data/golden) and commit it with the reason.
# Equivalent: cmake --build BUILD_DIR --target regen-golden
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
[ $# -gt 0 ] && shift
sx=$build/cli/scissor-xval
golden_tool=$build/tests/compare/sx-golden
cd "$root"
cmake --build "$build" --target scissor-xval sx-golden >/dev/null
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
if [ $# -gt 0 ]; then cases=$*; else
  cases=$(for f in "$root"/data/cases/*.ini; do basename "$f" .ini; done)
fi
models=analytic
if "$sx" --help | grep -q '^  ode '; then models="analytic ode"; fi
ode_dt=$(cat "$root/data/golden/ode-dt.txt" 2>/dev/null || echo 2.5e-4)
failed=0
for c in $cases; do
  # units of their own ([unit.T]): the closed form and the engines refuse them; the
  # general IC solver (`scissor-xval linkage`) runs them
  # the general IC solver on every case, compact (every 100th sample) beside the closed
  # form's golden data; alone, every 20th, on units of their own
  case_models="$models linkage"
  linkage_every=100
  if grep -q '^\[unit\.' "data/cases/$c.ini"; then case_models=linkage; linkage_every=20; fi
  for m in $case_models; do
    out=$tmp/$c/$m
    dest=$root/data/golden/$c/$m
    if [ "$m" = ode ]; then set -- --dt "$ode_dt"; else set -- -q; fi
    if "$sx" "$m" "data/cases/$c.ini" -o "$out" "$@" >"$tmp/out" 2>"$tmp/err"; then
      rm -rf "$dest"
      every=20
      if [ "$m" = linkage ]; then every=$linkage_every; fi
      "$golden_tool" "$out" "$dest" --every "$every" \
        --note "Golden $m data for data/cases/$c.ini, written by tools/regen-golden.sh."
      if [ "$m" = ode ]; then echo "$ode_dt" >"$dest/dt.txt"; fi
      echo "regen-golden: $c/$m: $(wc -l <"$dest/trajectory.csv") rows"
    else
      echo "regen-golden: $c/$m: the run failed, no golden data (its test is disabled):" >&2
      sed 's/^/  /' "$tmp/err" >&2
      rm -rf "$dest"
      failed=1
    fi
  done
done
exit $failed
