#!/usr/bin/env bash
# external_test.sh BIN CASES_DIR -- compare --external with another tool's results
# a foreign-style directory made here from one of our ODE runs (columns
# dropped and reordered, an extra column, comments, a 0.5 ms grid against the case's
# 1 ms, cut short, no summary.json: no stop flag, no cost): its errors in
# errors-mytool.csv and engines.csv against a direct computation on the common times
# (awk), the n/a quantities, the notes in report.md; a run on a coarser 1.5 ms grid:
# compared at its own times with the reference resampled there, against the analytic
# solution sampled at 1.5 ms by the solver itself; bad directories: exit 2, one line
# naming the file. A run that flags its stop row and cost in a summary.json of its own:
# the stop instants compared, its cost in work-precision.csv.
set -u
bin=$1
cases=$2
source "$(dirname "$0")/check_lib.sh"
csv() { csv_value "$@"; }
case=$cases/units-1.ini
with_sample() { sed "s/^\[run\]\$/[run]\nsample_interval = $1/" "$case"; }

# max |A_col - B_col| over A's rows but the last (its stop row) at times B has (to 1e-9 s),
# up to time END; cols: COLA:COLB pairs (header names) of FILE_A and FILE_B.
maxdiff() {
    awk -F, -v end="$3" -v cols="$4" '
        function key(t) { return sprintf("%.9f", t) }
        /^[ \t]*#/ { next }
        !(FILENAME in seen) { seen[FILENAME] = 1; for (i = 1; i <= NF; i++) { n = $i; gsub(/[ \t]/, "", n); col[FILENAME, n] = i }; next }
        FILENAME == ARGV[1] { ta[++na] = $(col[FILENAME, "t"]); line[na] = $0; next }
        { B[key($(col[FILENAME, "t"]))] = $0 }
        END {
            m = split(cols, pc, " "); worst = 0; rows = 0
            for (k = 1; k < na; k++) {
                if (ta[k] + 0 > end + 1e-9 || !(key(ta[k]) in B)) continue
                split(line[k], a, ","); split(B[key(ta[k])], b, ","); rows++
                for (j = 1; j <= m; j++) {
                    split(pc[j], ab, ":")
                    d = a[col[ARGV[1], ab[1]]] - b[col[ARGV[2], ab[2]]]; if (d < 0) d = -d
                    if (d > worst) worst = d
                }
            }
            printf "%.17g %d\n", worst, rows
        }' "$1" "$2"
}

# --- the foreign run: ODE dt 5e-4 sampled every 0.5 ms, cut at t = 0.4 s
with_sample 0.0005 >"$tmp/fine.ini"
"$bin" ode "$tmp/fine.ini" -o "$tmp/fine" --dt 5e-4 -q >/dev/null 2>&1
check "the 0.5 ms run exists" test -f "$tmp/fine/hinges.csv"
f=$tmp/mytool
mkdir -p "$f"
awk -F, 'NR == 1 { print "# written by mytool 0.3"; print " theta , t , delta , energy"; next }
         $1 > 0.4 { exit } NR == 50 { print "# a comment between rows" }
         { printf "%s, %s,%s,1.5\n", $2, $1, $4 }' "$tmp/fine/trajectory.csv" >"$f/trajectory.csv"
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; print "t,i_12_y,i_12_x"; next }
         $1 > 0.4 { exit } { print $1 "," $c["i_12_y"] "," $c["i_12_x"] }' \
    "$tmp/fine/hinges.csv" >"$f/hinges.csv"
out=$tmp/cmp
"$bin" compare "$case" -o "$out" --engines ode --dt 2e-3,1e-3 --external "$f" --label mytool \
    --no-plots --no-probe --no-audit -q >"$tmp/stdout" 2>"$tmp/stderr"
rc=$?
# cut short at 0.4 s without a stop flag: the reference rows after it were not compared,
# and the verdict says so (before: the study passed on what it had)
check "foreign run cut short: exit 1 (got $rc)" test $rc = 1
check "foreign run cut short: the external_span check fails" \
    grep -q "external_span .*reference rows after its end t = 0.4" "$tmp/stdout"
e=$out/errors-mytool.csv
read -r want rows <<<"$(maxdiff "$out/analytic/trajectory.csv" "$f/trajectory.csv" 0.4 theta:theta)"
check "foreign run: compared on 0.4 s of the 1 ms grid ($rows rows)" test "$rows" = 401
check "theta_max_abs $(csv "$e" theta_max_abs 1) = direct $want" near "$(csv "$e" theta_max_abs 1)" "$want" 1e-12
check "theta error > 0 (an ODE run)" ge "$(csv "$e" theta_max_abs 1)" 1e-7
read -r want rows <<<"$(maxdiff "$out/analytic/hinges.csv" "$f/hinges.csv" 0.4 "i_12_x:i_12_x i_12_y:i_12_y")"
check "position_max_abs $(csv "$e" position_max_abs 1) = direct $want (i_12 alone)" \
    near "$(csv "$e" position_max_abs 1)" "$want" 1e-12
for q in omega_max_abs velocity_max_abs force_max_abs force_rel drive_force_max_abs stop_time_err theta_stop_err; do
    check "$q: n/a (absent, no stop flag)" test "$(csv "$e" $q 1)" = n/a
done
read -r want rows <<<"$(maxdiff "$out/ode-dt0.001/trajectory.csv" "$f/trajectory.csv" 0.4 theta:theta)"
check "engines.csv: ode vs mytool theta $(csv "$out/engines.csv" theta_abs 1) = direct $want" \
    near "$(csv "$out/engines.csv" theta_abs 1)" "$want" 1e-12
check "engines.csv: its stop-time difference n/a" test "$(csv "$out/engines.csv" stop_time_diff 1)" = n/a
wp=$out/work-precision.csv
check "work-precision.csv: mytool's row, no cost" \
    test "$(csv "$wp" engine 3),$(csv "$wp" wall_s 3),$(csv "$wp" steps 3)" = "mytool,n/a,n/a"
left=$(awk -F, 'NR > 1 && $1 > 0.4 + 1e-9 { n++ } END { print n - 1 }' "$out/analytic/trajectory.csv")
r=$out/report.md
check "report: resampled, $left reference times left out" \
    grep -q "resampled onto the reference's 401 sample times inside its span by GSL's cubic spline (as \`diff --interpolate\`); $left reference times outside the run's span left out" "$r"
check "report: the extra column" grep -q 'Extra columns (no name of ours, not compared): trajectory.csv: energy\.' "$r"
check "report: the columns it lacks, by file" grep -q 'Columns it does not have (n/a, not compared): trajectory.csv: omega drive_force; hinges.csv: 28 of 30 columns, all but i_12_x i_12_y; forces.csv: all 13 columns\.' "$r"
check "report: the absent quantities" grep -q 'Absent (n/a in every table): omega, velocity, acceleration, force,' "$r"
check "report: no stop flag" grep -q 'Stop row: none flagged' "$r"
check "report: no cost" grep -q '| mytool (external) | n/a | n/a | n/a |' "$r"
check "report: the resampling estimate beside theta's error" grep -q '^| theta (rad) | [0-9.e+-]* | [0-9.e+-]* | [0-9.e+-]* | n/a |$' "$r"

# --- the same run whole, its stop row and cost flagged in a summary.json of its own
g=$tmp/flagged
mkdir -p "$g"
awk -F, 'NR == 1 { print "t,theta"; next } { print $1 "," $2 }' "$tmp/fine/trajectory.csv" >"$g/trajectory.csv"
tl=$(tail -1 "$g/trajectory.csv" | cut -d, -f1)
printf '{"stop": {"t": %s}, "wall_time_s": {"solve": 0.25}, "steps": {"taken": 900}}\n' "$tl" >"$g/summary.json"
"$bin" compare "$case" -o "$tmp/flag" --engines ode --dt 2e-3,1e-3 --external "$g" --label flagged \
    --no-plots --no-probe --no-audit -q >/dev/null 2>"$tmp/stderr"
check "flagged: exit 0 (got $?)" test $? = 0
ts=$(tail -1 "$tmp/flag/analytic/trajectory.csv" | cut -d, -f1)
want=$(awk -v a="$tl" -v b="$ts" 'BEGIN { printf "%.17g", a - b }')
check "flagged: stop_time_err $(csv "$tmp/flag/errors-flagged.csv" stop_time_err 1) = $want" \
    near "$(csv "$tmp/flag/errors-flagged.csv" stop_time_err 1)" "$want" 1e-15
check "flagged: its stop theta compared" test "$(csv "$tmp/flag/errors-flagged.csv" theta_stop_err 1)" != n/a
check "flagged: its cost from its summary.json" \
    test "$(csv "$tmp/flag/work-precision.csv" wall_s 3),$(csv "$tmp/flag/work-precision.csv" steps 3)" = "0.25,900"
check "flagged: report says so" grep -q 'Stop row: its last row (t = [0-9.]* s) is flagged' "$tmp/flag/report.md"

# --- a coarser grid (1.5 ms) with our stop row: the reference resampled onto its times
with_sample 0.0015 >"$tmp/grid.ini"
"$bin" ode "$tmp/grid.ini" -o "$tmp/grid" --dt 5e-4 -q >/dev/null 2>&1
"$bin" analytic "$tmp/grid.ini" -o "$tmp/ref15" -q >/dev/null 2>&1
"$bin" compare "$case" -o "$tmp/coarse" --engines ode --dt 2e-3,1e-3 --external "$tmp/grid" \
    --no-plots --no-probe --no-audit -q >/dev/null 2>"$tmp/stderr"
rc=$?
check "coarse grid: exit 0 (got $rc)" test $rc = 0
e=$tmp/coarse/errors-grid.csv
read -r want rows <<<"$(maxdiff "$tmp/ref15/trajectory.csv" "$tmp/grid/trajectory.csv" 9 theta:theta)"
check "coarse: $rows common rows" ge "$rows" 290
# (the stop rows: both at theta_stop, their theta difference ~0). The resampled reference
# is off by 1.1e-8 rad near the stop, where the spline ends: within the resampling
# estimate report.md gives beside it (9.8e-8).
check "coarse: theta_max_abs $(csv "$e" theta_max_abs 1) = against the 1.5 ms analytic run $want" \
    near "$(csv "$e" theta_max_abs 1)" "$want" 1e-7
check "coarse: theta error > 0" ge "$(csv "$e" theta_max_abs 1)" 1e-7
check "coarse: its stop row compared" test "$(csv "$e" stop_time_err 1)" != n/a
check "coarse: report says so" grep -q 'Grid: coarser than the reference' "$tmp/coarse/report.md"

# --- bad directories: exit 2, one line naming the file
bad() {
    local what=$1 want=$2 dir=$3
    "$bin" compare "$case" -o "$tmp/bad" --engines ode --dt 2e-3 --external "$dir" --no-plots \
        -q >/dev/null 2>"$tmp/stderr"
    local rc=$?
    check "$what: exit 2 (got $rc)" test $rc = 2
    check "$what: message '$want'" grep -q -- "$want" "$tmp/stderr"
    check "$what: one line" test "$(wc -l <"$tmp/stderr")" = 1
}
mkdir -p "$tmp/empty"
bad "not a result directory" "--external $tmp/empty: no trajectory.csv in it" "$tmp/empty"
echo x >"$tmp/afile"
bad "a file" "--external $tmp/afile: not a directory" "$tmp/afile"
bad "no such directory" "--external $tmp/nosuch: No such file or directory" "$tmp/nosuch"
check "no such directory: reported before the reference run (no run directory)" \
    test ! -e "$tmp/bad/analytic"
check "no such directory: no ':0:' in the message" test -z "$(grep ':0:' "$tmp/stderr")"
mkdir -p "$tmp/unread/trajectory.csv"
bad "unreadable" "$tmp/unread/trajectory.csv" "$tmp/unread"
cp -r "$f" "$tmp/misspelt"
sed -i '1s/i_12_x/i_12_vz/' "$tmp/misspelt/hinges.csv"
bad "a misspelt column" "$tmp/misspelt/hinges.csv:1: column 'i_12_vz'" "$tmp/misspelt"
cp -r "$f" "$tmp/two"
sed -i '1s/i_12_x/k_2_x/' "$tmp/two/hinges.csv"
bad "another unit count" "--external $tmp/two: 2 units, the case has 1 ($tmp/two/hinges.csv names k_2)" "$tmp/two"
# a run with the columns of some units only (here unit 1 of a 2-unit case): compared on
# what it has, never refused as "1 unit"
sed 's/^units = 1$/units = 2/' "$case" >"$tmp/two-units.ini"
"$bin" compare "$tmp/two-units.ini" -o "$tmp/partial" --engines ode --dt 2e-3 --external "$f" \
    --label partial --no-plots -q >"$tmp/stdout" 2>"$tmp/stderr"
rc=$?
# read and compared (cut at 0.4 s as above: its one failed check is external_span)
check "some units' columns: exit 1 (got $rc; $(head -c 200 "$tmp/stderr"))" test $rc = 1
check "some units' columns: only external_span fails" \
    grep -q "failed: external_span [0-9]* > 0 (reference rows after its end t = 0.4 s)\$" "$tmp/stdout"
check "some units' columns: its theta compared" test "$(csv "$tmp/partial/errors-partial.csv" theta_max_abs 1)" != n/a
echo "external_test: $pass passed, $fail failed"
test $fail = 0
