#!/usr/bin/env bash
# drives_test.sh BIN DATA -- `scissor-xval drives` on a chain of six units under gravity
# (data/examples/units-6-gravity.ini) against the direct runs: `scissor-xval analytic` on the
# case and on a case file written here by hand for each profile ([drive] mode = motion,
# the same travel in the first run's t_stop, read from its summary.json). Per drive: the
# end time, the end speed, the largest hinge force and its joint, each joint's peak (from
# summary.json's joints), the drive force's range, the base peaks (1e-9). The envelope
# against an awk binning of the direct runs' forces.csv and trajectory.csv (k_1, j_11:
# the largest over the drives per theta bin, and the drive that sets it); --time; the
# bad inputs (exit 2, one line).
set -u
bin=$1
data=$2
source "$(dirname "$0")/check_lib.sh"
case6=$data/../examples/units-6-gravity.ini
"$bin" drives "$case6" -o "$tmp/d" --no-plots -q --theta-bins 10 >"$tmp/out" 2>"$tmp/err"
check "drives exit 0" test $? = 0
"$bin" analytic "$case6" -o "$tmp/constant" -q --no-clearance
T=$(python3 -c "import json,sys; print(repr(json.load(open(sys.argv[1]))['stop']['t']))" "$tmp/constant/summary.json")
for p in cycloidal quintic; do
    { sed '/^\[load\]/,/^$/{/^slider_force/d}' "$case6"
      printf '\n[drive]\nmode = motion\nmotion_profile = %s\nmotion_time = %s\n' "$p" "$T"; } >"$tmp/$p.ini"
    "$bin" analytic "$tmp/$p.ini" -o "$tmp/$p" -q --no-clearance
    check "direct $p run" test -s "$tmp/$p/summary.json"
done
t=$tmp/d/drives.csv
val() { awk -F, -v d="$1" -v c="$2" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == c) k = i }
                                     $1 == d && $3 == "analytic" { print $k }' "$t"; }
# one line per check that fails: drives.csv and joints.csv against each direct run's
# summary.json (1e-9 relative; times 1e-12 s)
python3 - "$tmp" >"$tmp/checks" <<'PY'
import csv, json, sys
tmp = sys.argv[1]
runs = {(r["drive"], r["model"]): r for r in csv.DictReader(open(tmp + "/d/drives.csv"))}
joints = {(r["drive"], r["joint"]): r for r in csv.DictReader(open(tmp + "/d/joints.csv")) if r["model"] == "analytic"}
def near(a, b, tol):
    return abs(float(a) - b) <= tol * max(abs(b), 1.0)
n = 0
for d in ("constant", "cycloidal", "quintic"):
    s = json.load(open("%s/%s/summary.json" % (tmp, d)))
    r = runs[(d, "analytic")]
    pairs = [("t_end", s["stop"]["t"]), ("omega_end", s["stop"]["omega"]),
             ("peak_hinge_force", s["peak_force"]["magnitude"]),
             ("drive_force_min", s["drive_force"]["min"]["value"]),
             ("drive_force_max", s["drive_force"]["max"]["value"]),
             ("peak_base_force", s["base"]["force"]["value"]),
             ("peak_base_moment", abs(s["base"]["mz"]["value"]))]
    for col, want in pairs:
        n += 1
        if not near(r[col], want, 1e-9):
            print("%s: %s %s, the direct run's %r" % (d, col, r[col], want))
    n += 1
    if r["peak_hinge_joint"] != s["peak_force"]["joint"]:
        print("%s: joint %s, the direct run's %s" % (d, r["peak_hinge_joint"], s["peak_force"]["joint"]))
    for j in s["joints"]:
        jr = joints[(d, j["joint"])]
        n += 1
        if not (near(jr["peak_force"], j["magnitude"], 1e-9) and near(jr["t"], j["t"], 1e-12)
                and near(jr["theta"], j["theta"], 1e-9)):
            print("%s: %s peak %s at %s, the direct run's %r at %r" % (d, j["joint"], jr["peak_force"], jr["t"], j["magnitude"], j["t"]))
print("checked", n)
PY
check "drives.csv, joints.csv = the direct runs ($(tail -1 "$tmp/checks"); $(head -3 "$tmp/checks" | tr '\n' ' '))" test "$(cat "$tmp/checks")" = "checked 78"
check "cycloidal lower than constant" awk -v r="$(val cycloidal peak_hinge_ratio)" 'BEGIN { exit !(r > 0 && r < 0.5) }'

# the envelope of k_1 (joint 1) and j_11 (the last): awk's binning of the direct runs
lo=0.1; hi=3.041592653589793
for j in k_1 j_11; do
    for d in constant cycloidal quintic; do
        awk -F, -v j="${j}_mag" -v d=$d -v lo=$lo -v hi=$hi -v n=10 '
            FNR == 1 { file++ }
            file == 1 && FNR > 1 { th[FNR] = $2; next }
            file == 2 && FNR == 1 { for (i = 1; i <= NF; i++) if ($i == j) k = i; next }
            file == 2 { b = int((th[FNR] - lo) / ((hi - lo) / n)); if (b < 0) b = 0; if (b >= n) b = n - 1
                        if (!(b in m) || $k + 0 > m[b]) m[b] = $k + 0 }
            END { for (b = 0; b < n; b++) printf "%d,%s,%.10g\n", b, d, m[b] }' \
            "$tmp/$d/trajectory.csv" "$tmp/$d/forces.csv"
    done | sort -t, -k1,1n -k3,3g | awk -F, '{ best[$1] = $3; who[$1] = $2 } END { for (b in best) printf "%d %s %s\n", b, who[b], best[b] }' | sort -n >"$tmp/env-$j"
    awk -F, -v j=$j 'NR > 1 && $1 == "analytic" && $2 == j { print $4, $8, $7 }' "$tmp/d/envelope.csv" >"$tmp/ours-$j"
    check "$j: 10 bins" test "$(wc -l <"$tmp/ours-$j")" = 10
    check "$j: envelope = the direct runs' binned maximum, and who sets it" \
        awk 'NR == FNR { w[$1] = $2; v[$1] = $3; next }
             { d = $3 - v[$1]; if (d < 0) d = -d; if (w[$1] != $2 || d > 1e-9 * v[$1]) bad++ }
             END { exit bad > 0 }' "$tmp/env-$j" "$tmp/ours-$j"
done
check "envelope-runs.csv: 3 drives x 18 joints x 10 bins" test "$(($(wc -l <"$tmp/d/envelope-runs.csv") - 1))" = 540

# `scissor-xval envelope` over the comparison's run directories: drives' envelope.csv
"$bin" envelope "$tmp/d/runs/analytic-constant" "$tmp/d/runs/analytic-cycloidal" \
    "$tmp/d/runs/analytic-quintic" -o "$tmp/env" --theta-bins 10 -q
check "envelope: written" test -s "$tmp/env/envelope.csv"
check "envelope over the runs = drives' envelope.csv (every joint and bin, and who sets it)" \
    awk -F, 'NR == FNR { if (FNR > 1 && $1 == "analytic") { v[$2, $4] = $7; w[$2, $4] = $8 }; next }
             FNR > 1 { n = split($7, p, "/"); who = p[n]; sub(/^analytic-/, "", who)
                       if (v[$1, $3] != $6 || w[$1, $3] != who) bad++; rows++ }
             END { exit !(rows == 180 && bad == 0) }' "$tmp/d/envelope.csv" "$tmp/env/envelope.csv"
"$bin" envelope "$tmp/d/runs/analytic-constant" "$tmp/constant" "$data/paper.ini" -o "$tmp/env2" 2>"$tmp/e"
check "envelope: a case file is no result directory: exit 2" test $? = 2
check "envelope: one line naming it" test "$(grep -c "paper.ini" "$tmp/e")" = 1
# --time: the profiles take the time asked for
"$bin" drives "$case6" -o "$tmp/d2" --no-plots -q --time 3 --profiles quintic
check "--time 3: quintic ends at 3 s" near "$(awk -F, '$1 == "quintic" { print $6 }' "$tmp/d2/drives.csv")" 3 1e-12
check "--profiles quintic: two drives" test "$(($(wc -l <"$tmp/d2/drives.csv") - 1))" = 2
# a case whose own drive is a profile: it is the first, not run twice
"$bin" drives "$data/paper-smooth.ini" -o "$tmp/d3" --no-plots -q
check "paper-smooth: cycloidal (the case's), quintic" test "$(awk -F, 'NR > 1 { printf "%s ", $1 }' "$tmp/d3/drives.csv")" = "cycloidal quintic "
# bad input: exit 2, one line
for args in "--time -1" "--engines bogus" "--profiles cycloidal,cycloidal" "--theta-bins 0" "--engines ode=x"; do
    "$bin" drives "$case6" -o "$tmp/bad" $args >/dev/null 2>"$tmp/e"
    rc=$?
    check "$args: exit 2 (got $rc)" test $rc = 2
    check "$args: one line" test "$(wc -l <"$tmp/e")" = 1
done
"$bin" drives "$data/nonexistent.ini" -o "$tmp/bad" >/dev/null 2>&1
check "missing case: exit 2" test $? = 2
echo "drives: $pass passed, $fail failed"
test "$fail" = 0
