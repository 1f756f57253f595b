#!/bin/bash
# scissor-xval benchmark as a user runs it (quick ladder, all four problems): benchmark.csv
# checked against independent sources (the test set's published Andrews values, A01's
# closed form by mpmath at 30 digits, Exudyn's extrapolated double four-bar position), its
# own columns recomputed, the verdict recomputed from the csv and compared with the exit
# status and benchmark.md; bad input (exit 2, one line); Ctrl-C (130, nothing
# half-written).
set -u
sx=$1
source "$(dirname "$0")/compare/check_lib.sh" # tmp, pass/fail, check
expect_error() { # expect_error NAME PATTERN ARGS...
    local name=$1 pattern=$2 out rc
    shift 2
    out=$("$sx" benchmark "$@" -o "$tmp/bad" -q 2>&1)
    rc=$?
    check "$name: exit 2 (got $rc: $out)" test "$rc" -eq 2
    check "$name: message '$pattern' (got: $out)" grep -qF -- "$pattern" <<<"$out"
    check "$name: one line (got: $out)" test "$(wc -l <<<"$out")" -eq 1
}

"$sx" benchmark --ladder quick -o "$tmp/b" >"$tmp/summary.txt" 2>"$tmp/progress.txt"
rc=$?
check "run: exit 0 or 1 (got $rc)" test $rc -le 1
for name in andrews A01 A02 double_four_bar; do
    check "run: $name's summary line" grep -q "^$name: linkage at tolerance=1e-12: " "$tmp/summary.txt"
    check "run: $name's progress lines" test "$(grep -c "^benchmark: $name linkage tolerance=" "$tmp/progress.txt")" -eq 4
done
for f in benchmark.csv benchmark.md plots/andrews.png plots/A01.png plots/A02.dat \
    plots/double_four_bar.gp results/A01_linkage_1e-12.txt results/andrews_linkage_1e-12.txt; do
    check "run: $f written" test -s "$tmp/b/$f"
done
check "run: no temporary file left" test -z "$(find "$tmp/b" -name '*.tmp*')"
check "run: results file layout (t x y, 4001 rows)" \
    test "$(awk 'NF != 3 {bad = 1} END {print NR, bad + 0}' "$tmp/b/results/A01_linkage_1e-12.txt")" = "4001 0"
python3 - "$tmp/b" "$rc" <<'PY'
import csv, math, sys
import mpmath
d, rc = sys.argv[1], int(sys.argv[2])
fails = []
def check(name, ok):
    if not ok:
        fails.append(name)
rows = list(csv.DictReader(open(d + "/benchmark.csv")))
check("header", list(rows[0].keys()) == "benchmark,model,setting,quantity,t,value,reference,abs_err,rel_err,digits,cpu_s,reference_source".split(","))
runs, independent = {}, {}
for r in rows:
    if r["reference_source"] == "independent":  # andrews' second reference
        independent.setdefault((r["benchmark"], r["setting"]), {})[r["quantity"]] = r
    else:
        runs.setdefault((r["benchmark"], r["setting"]), {})[r["quantity"]] = r
    if r["reference"] != "":  # the command's own columns, recomputed
        v, ref = float(r["value"]), float(r["reference"])
        a = abs(v - ref)
        check("abs_err " + str(r), math.isclose(float(r["abs_err"]), a, rel_tol=1e-5, abs_tol=1e-300))
        dig = -math.log10(a / abs(ref)) if a > 0 else math.inf
        check("digits " + str(r), abs(float(r["digits"]) - dig) < 1e-3 or dig == math.inf)
tight = "tolerance=1e-12"
# Andrews: the reference column is the test set's published andsoln (Ex_andrews.f)
published = {"beta": 0.1581077119629904e2, "Theta": -0.1575637105984298e2,
             "gamma": 0.4082224013073101e-1, "lambda1": 0.1991753333731910e3,
             "lambda6": 0.1161740700019673e2, "epsilon_acc": 0.9826520791458422e4}
a = runs.get(("andrews", tight), {})
for q, v in published.items():
    check("andrews reference " + q, q in a and math.isclose(float(a[q]["reference"]), v, rel_tol=1e-14))
targeted = ["beta", "Theta", "gamma", "Phi", "delta", "Omega", "epsilon"]
targeted += [q + "_rate" for q in targeted] + ["lambda%d" % k for k in range(1, 7)]
# the independent reference (the test set's equations by rk8pd): the same values at every
# rung, and within what the published reference carries of it (docs: angles 9.6 digits,
# rates 7.3, accelerations and multipliers 5.9)
ai = independent.get(("andrews", tight), {})
check("andrews independent rows", len(ai) == 30 and all(r["reference_source"] == "published" for r in a.values() if r["reference"] != ""))
names = targeted[:14] + ["%s_acc" % q for q in targeted[:7]] + targeted[14:]
for i, q in enumerate(names):
    if q in ai:
        ref, pub = float(ai[q]["reference"]), float(a[q]["reference"])
        tol = 5e-10 if i < 7 else 1e-7 if i < 14 else 2e-6
        check("andrews independent %s within %g of the published" % (q, tol), abs(ref - pub) <= tol * abs(ref))
        check("andrews independent %s the same at 1e-8" % q, ai[q]["reference"] == independent.get(("andrews", "tolerance=1e-08"), {}).get(q, {}).get("reference"))
andrews_ok = len(a) > 0 and len(ai) > 0 and min(float(a[q]["digits"]) for q in targeted) >= 10 and \
    min(float(ai[q]["digits"]) for q in targeted) >= 10
check("andrews scd_target = min digits", len(a) == 0 or abs(float(a["scd_target"]["value"]) - min(float(a[q]["digits"]) for q in targeted)) < 1e-3)
check("andrews scd_target (independent) = min digits", len(ai) == 0 or abs(float(ai["scd_target"]["value"]) - min(float(ai[q]["digits"]) for q in targeted)) < 1e-3)
# A01: the reference at t = 2000 s from the closed form, independently (mpmath, 30 digits)
mpmath.mp.dps = 30
g, L = mpmath.mpf("9.81"), 1
k = mpmath.sin(mpmath.pi / 4); m = k * k
w = mpmath.sqrt(g / L); K = mpmath.ellipk(m)
def p1(t):
    u = K - w * t
    sn, dn = mpmath.ellipfun("sn", u, m=m), mpmath.ellipfun("dn", u, m=m)
    return float(2 * k * sn * dn), float(2 * m * sn * sn - 1)
x, y = p1(mpmath.mpf(2000))
p = runs.get(("A01", tight), {})
check("A01 reference x(2000)", "x" in p and abs(float(p["x"]["reference"]) - x) < 1e-11)
check("A01 reference y(2000)", "y" in p and abs(float(p["y"]["reference"]) - y) < 1e-11)
check("A01 high precision at 1e-12", "acoruna_error" in p and float(p["acoruna_error"]["value"]) <= 1e-3)
for q in ("x", "y"):  # the last step's error cannot exceed the grid's largest
    if q in p:
        e = abs(float(p[q]["value"]) - float(p[q]["reference"])) / max(abs(float(p[q]["reference"])), 1e-3)
        check("A01 error covers t = 2000 " + q, e <= float(p["acoruna_error"]["value"]) * (1 + 1e-12))
# The double four-bar's reference at 10 s: Exudyn's Richardson extrapolation (docs)
f = runs.get(("double_four_bar", "tolerance=1e-08"), {})
check("double four-bar reference x(10)", "x" in f and abs(float(f["x"]["reference"]) - 0.3284580986) < 3e-8)
check("double four-bar reference y(10)", "y" in f and abs(float(f["y"]["reference"]) - 0.9445185427) < 3e-8)
# the verdict, recomputed from the csv
def acoruna_ok(name):
    r = runs.get((name, tight), {})
    return "acoruna_error" in r and float(r["acoruna_error"]["value"]) <= 1e-3
fb = runs.get(("double_four_bar", tight), {})
fb_ok = acoruna_ok("double_four_bar") and float(fb["energy_residual"]["value"]) < 1e-10 and \
    all(abs(float(fb[q]["value"]) - float(fb[q]["reference"])) <= 5e-9 for q in ("x", "y"))
every_rung = all((n, s) in runs for n in ("andrews", "A01", "A02", "double_four_bar") for s in ("tolerance=1e-08", tight))
verdict = andrews_ok and acoruna_ok("A01") and acoruna_ok("A02") and fb_ok and every_rung
check("exit %d = the verdict recomputed from the csv (%s)" % (rc, verdict), rc == (0 if verdict else 1))
md = open(d + "/benchmark.md").read()
check("benchmark.md's overall verdict", ("Overall verdict: holds" in md) == verdict)
check("benchmark.md lists the engines not built", md.count("not yet built from linkages") == 12)
for n in fails:
    print("FAIL:", n, file=sys.stderr)
sys.exit(1 if fails else 0)
PY
check "benchmark.csv against the references and the verdict" test $? -eq 0

expect_error "unknown problem" "unknown problem 'A03'" andrews A03
expect_error "bad ladder" "--ladder: expected quick or full, got 'medium'" --ladder medium
expect_error "bad model" "--models: unknown model 'opensim'" --models linkage,opensim
check "bad input: nothing written" test ! -e "$tmp/bad/benchmark.csv"
# --help prints the usage and runs nothing (it ran the whole benchmark before)
mkdir -p "$tmp/help"
out=$(cd "$tmp/help" && "$sx" benchmark A01 --help 2>&1)
rc=$?
check "--help: exit 0 (got $rc)" test $rc -eq 0
check "--help: the usage" grep -q "^usage: scissor-xval benchmark" <<<"$out"
check "--help: no run (got: $(tail -1 <<<"$out"))" test -z "$(ls -A "$tmp/help")"

# Ctrl-C: interrupted during the full ladder, exit 130, no file half-written, no report
"$sx" benchmark A02 A01 -o "$tmp/int" -q &
pid=$!
sleep 1
kill -INT $pid
wait $pid
rc=$?
check "interrupted: 130 (got $rc)" test $rc -eq 130
check "interrupted: no benchmark.csv/md" test ! -e "$tmp/int/benchmark.csv" -a ! -e "$tmp/int/benchmark.md"
check "interrupted: no temporary file left" test -z "$(find "$tmp/int" -name '*.tmp*')"

echo "$pass passed, $fail failed"
test $fail -eq 0
