#!/usr/bin/env python3
"""Whole-process timings of the isu program (docs/performance.md): the median of N runs of each
command, timed with time.perf_counter around the process, outputs into a temporary folder.

  bench/whole_process.py [--isu build/cli/isu] [--runs 15] [--only NAME ...]
"""
import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time


def commands(isu, work, source):
    plan = os.path.join(source, "cases", "plans", "standard-24-with-rotations.json")
    readings = os.path.join(work, "readings.json")
    subprocess.run([isu, "simulate-calibration", "--plan", plan, "--noise", "source", "--out", readings, "--quiet"], check=True)
    return [
        ("true", ["/bin/true"], 15),
        ("version", [isu, "--version"], 15),
        ("budget", [isu, "budget", "--out", os.path.join(work, "budget.json"), "--quiet"], 15),
        ("caltime", [isu, "caltime", "--out", os.path.join(work, "caltime.json"), "--quiet"], 15),
        ("calibrate", [isu, "calibrate", "--readings", readings, "--out", os.path.join(work, "cal.json"), "--quiet"], 15),
        ("simulate", [isu, "simulate", "--out", os.path.join(work, "sim.json"), "--quiet"], 5),
        ("verify", [isu, "verify", "--quiet"], 5),
        ("report", [isu, "report", "--dir", os.path.join(work, "report"), "--quiet"], 5),
    ] + xsens_commands(isu, work, source)


def xsens_commands(isu, work, source):
    """The table-less calibration of the real Xsens log (issue 28's goal: 0.07 s whole process), with
    its reading alone (allan over its first 40 s) beside it, when the build tree has the log unpacked."""
    xsens = os.path.join(source, "build", "test-data", "xsens-mti")
    if not os.path.isdir(xsens):
        return []
    log = ["--log-gyro", os.path.join(xsens, "xsens_gyro.txt"), "--log-accel", os.path.join(xsens, "xsens_acc.txt"),
           "--log-format", "time=s,gyro=rate:counts,accelerometer=acceleration:counts"]
    return [
        ("calibrate-xsens-log", [isu, "calibrate", *log, "--gravity", "9.81744m/s^2", "--out", os.path.join(work, "xcal.json"), "--quiet"], 15),
        ("read-xsens-log", [isu, "allan", *log, "--start", "0", "--end", "40", "--quiet"], 15),
    ]


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    source = os.path.dirname(here)
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--isu", default=os.path.join(source, "build", "cli", "isu"))
    ap.add_argument("--runs", type=int, default=0, help="runs per command (default: 15, 5 for the long ones)")
    ap.add_argument("--only", nargs="*", default=[])
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as work:
        for name, cmd, runs in commands(a.isu, work, source):
            if a.only and name not in a.only:
                continue
            times = []
            for _ in range(a.runs or runs):
                t = time.perf_counter()
                r = subprocess.run(cmd, cwd=work, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
                times.append(time.perf_counter() - t)
                if r.returncode != 0:
                    sys.exit(f"{name}: exit {r.returncode}: {r.stderr.decode()[:500]}")
            print(f"{name:10s} median {1000 * statistics.median(times):9.2f} ms  (min {1000 * min(times):.2f}, {len(times)} runs)")


if __name__ == "__main__":
    main()
