#!/usr/bin/env python3
"""ODE-vs-analytic convergence over a dt ladder (a measurement, not a test).

usage: ladder.py SCISSOR_XVAL CASE [--erp E] [--cfm C | --cfm-per-dt K] [--dts 1e-3,5e-4,...]
                 [--skip-t0]

Runs `scissor-xval analytic CASE` once and `scissor-xval ode CASE --dt DT` per dt, and
prints per dt: max |theta error|, max |omega error|, worst hinge force error relative to
that joint's peak |f| (analytic), worst hinge position/velocity error, separation, the
observed order log2(e(dt)/e(dt/2)) of each, and microseconds per step. Rows are matched
by sample time; the stop rows are compared separately (t_stop difference)."""
import csv, json, math, os, subprocess, sys, tempfile

def read(path):
    with open(path) as f:
        r = csv.reader(f)
        head = next(r)
        rows = [[float(x) for x in row] for row in r]
    return head, rows

def load(d):
    return {n: read(os.path.join(d, n + ".csv")) for n in ("trajectory", "hinges", "forces")}

def main():
    exe, case = sys.argv[1], sys.argv[2]
    args = sys.argv[3:]
    extra, dts, skip_t0, cfm_per_dt = [], [1e-3 / 2**k for k in range(6)], False, None
    i = 0
    while i < len(args):
        if args[i] in ("--erp", "--cfm", "--stepper"):
            extra += [args[i], args[i + 1]]; i += 2
        elif args[i] == "--cfm-per-dt":
            cfm_per_dt = float(args[i + 1]); i += 2
        elif args[i] == "--dts":
            dts = [float(x) for x in args[i + 1].split(",")]; i += 2
        elif args[i] == "--skip-t0":
            skip_t0 = True; i += 1
        else:
            sys.exit("unknown argument " + args[i])
    tmp = tempfile.mkdtemp(prefix="sx_ladder_")
    an_dir = os.path.join(tmp, "analytic")
    subprocess.run([exe, "analytic", case, "-o", an_dir], check=True, stdout=subprocess.DEVNULL)
    an = load(an_dir)
    fh, frows = an["forces"]
    joints = [h[:-3] for h in fh[1:-1:3]]
    peak = [max(math.hypot(r[1 + 3 * j], r[2 + 3 * j]) for r in frows) for j in range(len(joints))]
    print(f"case {case}  ode {' '.join(extra)}")
    print(f"{'dt':>10} {'theta':>10} {'ord':>5} {'omega':>10} {'ord':>5} {'force/peak':>10} {'ord':>5} "
          f"{'worst':>6} {'pos':>9} {'vel':>9} {'acc':>9} {'t_stop':>9} {'sep':>9} {'us/step':>7} "
          f"{'min joint ord':>13}")
    prev = None
    for dt in dts:
        d = os.path.join(tmp, f"ode_{dt:g}")
        cfm = ["--cfm", repr(cfm_per_dt * dt)] if cfm_per_dt is not None else []
        run = subprocess.run([exe, "ode", case, "-o", d, "--dt", repr(dt)] + extra + cfm,
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if run.returncode != 0:
            print(f"{dt:10.4g} failed: {run.stderr.strip()[:150]}")
            prev = None
            continue
        od = load(d)
        summ = json.load(open(os.path.join(d, "summary.json")))
        ta, to = an["trajectory"][1], od["trajectory"][1]
        n = min(len(ta), len(to)) - 1  # grid rows common to both, without stop rows
        first = 1 if skip_t0 else 0
        e_th = max(abs(ta[k][1] - to[k][1]) for k in range(first, n))
        e_om = max(abs(ta[k][2] - to[k][2]) for k in range(first, n))
        e_tstop = abs(ta[-1][0] - to[-1][0])
        fo = od["forces"][1]
        e_f, wj, per_joint = 0.0, 0, []
        for j in range(len(joints)):
            e = max(math.hypot(frows[k][1 + 3 * j] - fo[k][1 + 3 * j], frows[k][2 + 3 * j] - fo[k][2 + 3 * j])
                    for k in range(first, n)) / peak[j]
            per_joint.append(e)
            if e > e_f:
                e_f, wj = e, j
        if prev is not None:
            orders = [math.log(pj / cj) / math.log(prev_dt / dt) for pj, cj in zip(prev_joint, per_joint)]
            jmin = min(range(len(orders)), key=lambda i: orders[i])
            joint_order = f"{orders[jmin]:5.2f} {joints[jmin]:>5}"
        else:
            joint_order = "    -      "
        prev_joint = per_joint
        ha, ho = an["hinges"][1], od["hinges"][1]
        npts = (len(ha[0]) - 1) // 6
        e_pos = e_vel = e_acc = 0.0
        for k in range(first, n):
            for p in range(npts):
                o = 1 + 6 * p
                e_pos = max(e_pos, math.hypot(ha[k][o] - ho[k][o], ha[k][o + 1] - ho[k][o + 1]))
                e_vel = max(e_vel, math.hypot(ha[k][o + 2] - ho[k][o + 2], ha[k][o + 3] - ho[k][o + 3]))
                e_acc = max(e_acc, math.hypot(ha[k][o + 4] - ho[k][o + 4], ha[k][o + 5] - ho[k][o + 5]))
        chk, steps = summ["checks"], summ["steps"]
        cur = (e_th, e_om, e_f)
        def order(i):
            if prev is None or cur[i] == 0 or prev[i] == 0:
                return "  -  "
            return f"{math.log(prev[i] / cur[i]) / math.log(prev_dt / dt):5.2f}"
        print(f"{dt:10.4g} {e_th:10.3e} {order(0)} {e_om:10.3e} {order(1)} {e_f:10.3e} {order(2)} "
              f"{joints[wj]:>6} {e_pos:9.2e} {e_vel:9.2e} {e_acc:9.2e} {e_tstop:9.2e} "
              f"{chk['max_joint_separation']:9.2e} {steps['us_per_step']:7.2f} {joint_order}")
        prev, prev_dt = cur, dt

main()
