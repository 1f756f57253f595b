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
check "trajectory header" test "$(head -1 "$tmp/paper/trajectory.csv")" = "t,theta,omega,delta"
check "hinges header starts with i_11" grep -q '^t,i_11_x,i_11_y,i_11_vx,i_11_vy,i_11_ax,i_11_ay,i_12_x' "$tmp/paper/hinges.csv"
check "forces header" grep -q '^t,k_1_fx,k_1_fy,k_1_mag,.*,j_11_mag,prism_x$' "$tmp/paper/forces.csv"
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

echo "cli_test: $pass passed, $fail failed"
test "$fail" = 0
