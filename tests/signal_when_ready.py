#!/usr/bin/env python3
"""signal_when_ready.py SIG DELAY WHO ERRFILE CMD... -- start CMD (its own process group,
stdout discarded, stderr to ERRFILE), wait until it has installed its handler for SIG
(the SigCgt mask of /proc/PID/status; at most 120 s), wait DELAY s more, send SIG to the
process (WHO = parent) or its whole group (WHO = group, as Ctrl-C does), wait for it and
print its status as Python reports it: -N when it died of signal N (WIFSIGNALED), else
its exit code. The wait for the handler makes the test independent of the machine's
load (a fixed sleep can signal a program that has not started its run yet)."""
import os
import signal
import subprocess
import sys
import time

sig = getattr(signal, "SIG" + sys.argv[1])
delay = float(sys.argv[2])
who = sys.argv[3]
with open(sys.argv[4], "w") as err:
    p = subprocess.Popen(sys.argv[5:], stdout=subprocess.DEVNULL, stderr=err,
                         start_new_session=True)
    deadline = time.monotonic() + 120.0
    while time.monotonic() < deadline and p.poll() is None:
        try:
            with open("/proc/%d/status" % p.pid) as f:
                caught = next(int(l.split()[1], 16) for l in f if l.startswith("SigCgt:"))
        except (OSError, StopIteration):
            break
        if caught >> (int(sig) - 1) & 1:
            break
        time.sleep(0.005)
    time.sleep(delay)
    if p.poll() is None:
        if who == "group":
            os.killpg(p.pid, sig)
        else:
            p.send_signal(sig)
    print(p.wait())
