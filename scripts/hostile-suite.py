#!/usr/bin/env python3
"""isu's own hostile suite (issue 31): several hundred bad inputs against every command, and a
classifier that says which were handled well.

    scripts/hostile-suite.py ISU_BINARY SOURCE_DIR [--python-path DIR] [--list]

With --python-path (the folder holding the built isu module), the Python module gets its own bad
inputs: a refusal is a ValueError, TypeError or FileNotFoundError whose one-line message names the
argument and says what is allowed; never a crash, a hang or another exception.
The process cases: SIGTERM, SIGINT, SIGHUP and SIGQUIT at several moments of a run that writes an
output, a file-size limit (ulimit -f), concurrent writers of one output and a closed pipe: no
temporary file is left behind, an output is either absent or whole, the file-size limit is
exit 5 with one message, and a closed pipe ends quietly by SIGPIPE, as the standard tools do.

Handled well means:
  - no signal (no crash, no abort) and no hang (each case has 60 s);
  - bad input ends in exit 2 (or 3 for a geometry the data cannot resolve), with one message line on
    standard error or standard output that names what was wrong (an option, a field or a file) and
    says what is allowed ("allowed", "expected" or "missing");
  - an input that is in fact valid ends in exit 0 with no "nan" or "inf" among the numbers printed;
  - never exit 4 (an internal error) or 5 (an output that could not be written: every output here
    goes to a fresh temporary folder).
Every case runs in a temporary folder of its own; nothing points at a device of the machine.
Exit status: 0 when every case is handled well, 1 otherwise (the mishandled ones are listed).
"""
import json
import concurrent.futures
import os
import re
import subprocess
import sys
import tempfile

ISU = os.path.abspath(sys.argv[1])
SRC = os.path.abspath(sys.argv[2])
CASES = os.path.join(SRC, "cases")

BAD_NUMBERS = ["", "nan", "inf", "-inf", "1e400", "-1e400", "0x10", "abc", "1,2", " 5", "5 ", "+-3", "1e-400", "--", "٣"]
NUMERIC_OPTIONS = {
    "budget": ["latitude", "dt"],
    "navigate": ["latitude", "dt", "duration", "output-interval", "step", "vertical-time-constant"],
    "allocate": ["latitude", "dt"],
    "caltime": ["latitude", "dt"],
    "design-plan": ["latitude", "random", "seed", "max-positions", "max-time", "total-time", "alignment-time"],
    "simulate": ["trials", "seed"],
    "simulate-calibration": ["seed", "log-rate"],
    "allan": ["start", "end", "confidence"],
    "calibrate --log {tmp}/still.txt": ["static-window", "initial-static", "min-interval", "static-threshold"],
}
# Each command's minimal valid arguments, before the bad one is added.
BASE = {
    "budget": "--orientation case1 --method level",
    "navigate": "--duration 10",
    "allocate": "--target case1.gyrocompass.azimuth=1mrad",
    "caltime": "--sensor gyro --axis vertical",
    "design-plan": "--target gyro.bias=0.05deg/h --compare none --dwell-times 60s",  # one dwell: half the design's time
    "simulate": "--trials 10",
    "simulate-calibration": "--plan {plans}/small-bias-scale-misalignment.json --out {tmp}/r.json",
    "allan": "--log {tmp}/still.txt",
    "calibrate": "--readings {tmp}/readings.json",
    "import-noise": "{tmp}/imu.yaml --out {tmp}/spec.json",
    "verify": "",
    "calibrate --log {tmp}/still.txt": "",
}
STRING_OPTIONS = {
    "budget": {"orientation": ["case5", "ypr=1,2", "ypr=a,b,c", "{tmp}/missing.json", "{tmp}/empty.json", "{tmp}/bad.json",
                               "{tmp}/notrot.json", "{tmp}"],
               "method": ["levels", "", "all,all", "mirror,mirror"],
               "spec": ["{tmp}/missing.json", "{tmp}/empty.json", "{tmp}/bad.json", "{tmp}/unknown-key.json", "{tmp}/bom.json",
                        "{tmp}", "{tmp}/array.json", "{tmp}/neg-sigma.json", "{tmp}/imu-bad.yaml"],
               "set": ["gyro.bias", "gyro.bias=", "gyro.bias=1", "gyro.bias=1m", "nope=1deg/h", "gyro.bias=nan deg/h",
                       "gyro.bias=-1deg/h", "gyro9.bias=1deg/h", "accelerometer.scale_factor=2", "gyro.misalignment=1rad"],
               "earth-rate": ["15", "15 m/s", "-15 deg/h", "1e9 deg/h", "nan deg/h"],
               "gravity": ["1", "1 deg", "100 g", "-1 g", "0 g"],
               "aids": ["omega2", "latitude,latitude", ""],
               "laboratory": ["loud", "{tmp}/missing.json", "{tmp}/bad.json", "{tmp}/gyro-noise-lab.json"],
               "spectra": ["{tmp}/missing.json", "{tmp}/bad.json", "{tmp}/unknown-key.json"],
               "bubble": ["model3", ""],
               "target": ["azimuth", "azimuth=", "azimuth=1", "azimuth=1m", "heading=1deg", "azimuth=-1deg"],
               "units": ["furlong", ""]},
    "navigate": {"orientation": ["case5", "all", "case1,case2", "{tmp}/notrot.json", "{tmp}/bad.json"],
                 "method": ["levels", "", "level,gyrocompass", "all"],
                 "initial": ["aligne", ""], "vertical": ["up", ""], "times": ["90", "-1", "abc", ""],
                 "units": ["km", ""], "spec": ["{tmp}/bad.json", "{tmp}/neg-sigma.json"], "set": ["gyro.bias=-1deg/h"]},
    "allocate": {"target": ["case1.azimuth=1mrad", "case9.level.up=1arcsec", "case1.level.up", "case1.level.up=-1arcsec", "",
                            "case1.gyrocompass.azimuth=1e-9arcsec"],
                 "weight": ["gyro.bias", "gyro.bias=-1", "gyro.bias=nan", "=1", "gyro.bias=1e9"],
                 "spec": ["{tmp}/bad.json", "{tmp}/neg-sigma.json"], "set": ["gyro.bias=-1deg/h"]},
    "caltime": {"sensor": ["laser", ""], "axis": ["diagonal"], "bubble": ["model3"], "kernel": ["fast"],
                "target": ["beta9=1", "beta1", "beta1=abc"], "plan": ["{tmp}/missing.json", "{tmp}/bad.json"],
                "spec": ["{tmp}/bad.json"], "set": ["gyro.bias=1m"]},
    "design-plan": {"target": ["gyro.bias", "gyro.nonsense=1deg/h", "gyro.bias=1m/s", "gyro.bias=-1deg/h", "gyro.bias=0deg/h",
                               "gyro9.bias=1deg/h", "=1deg/h"],
                    "budget-target": ["case9.level.up=1arcsec", "case1.mirror.up=1arcsec", "case1.level.sideways=1arcsec",
                                      "case1.level.up", "case1.level.up=-1arcsec"],
                    "noise": ["loud", "{tmp}/missing.json", "{tmp}/bad.json"],
                    "laboratory": ["loud", "{tmp}/missing.json"],
                    "table": ["{tmp}/missing.json", "{tmp}/bad.json", "{tmp}/table-axes3.json"],
                    "candidates": ["axes,sideways", ""],
                    "dwell-times": ["10h", "-1s", "abc", "1s"],
                    "turns": ["0", "1.5", "-2", "1e9"],
                    "quantization": ["maybe"],
                    "compare": ["{tmp}/missing.json"],
                    "candidate-plan": ["{tmp}/bad.json"]},
    "simulate": {"preset": ["table9-9", ""], "config": ["{tmp}/missing.json", "{tmp}/bad.json"], "shard": ["0/2", "3/2", "1/0", "a/b"],
                 "threads": ["0", "-1", "1e9", "x"]},
    "simulate-calibration": {"noise": ["loud", "{tmp}/bad.json"], "laboratory": ["loud"], "quantization": ["maybe"],
                             "truth": ["{tmp}/missing.json", "{tmp}/bad.json"], "spec": ["{tmp}/bad.json"]},
    "allan": {"channels": ["gq", "gx,gx", ""], "deviation": ["adev", "oadev,oadev", ""], "taus": ["weekly", ""],
              "log-format": ["time=h", "time=s,time=ms", "gyro=rate:furlongs", "nope=1"], "calibration": ["{tmp}/missing.json", "{tmp}/bad.json"]},
    "calibrate": {"readings": ["{tmp}/missing.json", "{tmp}/bad.json", "{tmp}/empty.json"], "noise": ["loud"], "prior": ["{tmp}/bad.json"]},
    "import-noise": {"base": ["{tmp}/missing.json", "{tmp}/bad.json"], "name": [""]},
    "verify": {"published": ["{tmp}/missing", "{tmp}/bad.json"]},
}
FILES = {
    "empty.json": "",
    "bad.json": "{\"schema\": ",
    "array.json": "[1, 2, 3]",
    "unknown-key.json": json.dumps({"schema": "isu.instrument/1", "name": "x", "wibble": 1}),
    "bom.json": "\ufeff{\"schema\": \"isu.instrument/1\", \"name\": \"bom\"}",
    "neg-sigma.json": json.dumps({"schema": "isu.instrument/1", "name": "neg", "gyro": {"one_sigma": {"bias": "-1 deg/h"}}}),
    "notrot.json": json.dumps({"T": [[1, 0, 0], [0, 1, 0], [0, 0, 2]]}),
    "imu-bad.yaml": "gyroscope_noise_density: abc\n",
    "imu.yaml": "gyroscope_noise_density: 1.7e-4\ngyroscope_random_walk: 2e-6\naccelerometer_noise_density: 1.5e-3\n"
                "accelerometer_random_walk: 3e-5\nupdate_rate: 200\n",
    "gyro-noise-lab.json": json.dumps({"schema": "isu.spectra/1", "gyro_noise": {"datasheet": {"angle_random_walk": "0.1 deg/sqrt(h)"}}}),
    "table-axes3.json": json.dumps({"table": {"axes": 3}}),
}


def still_log(path):
    import random
    rnd = random.Random(1)
    with open(path, "w") as f:
        for i in range(6000):
            f.write("%.2f %.6e %.6e %.6e %.6e %.6e %.6e\n" % (i * 0.01, rnd.gauss(0, 1e-3), rnd.gauss(0, 1e-3), rnd.gauss(0, 1e-3),
                                                           rnd.gauss(0, 1e-2), rnd.gauss(0, 1e-2), 9.8 + rnd.gauss(0, 1e-2)))


LOGS = {
    "empty.txt": "",
    "nan.txt": "0 0 0 0 0 0 9.8\n0.01 nan 0 0 0 0 9.8\n" * 1,
    "backwards.txt": "".join("%.2f 0 0 0 0 0 9.8\n" % (1.0 - 0.01 * i) for i in range(50)),
    "short.txt": "0 0 0 0 0 0 9.8\n0.01 0 0 0 0 0 9.8\n",
    "letters.txt": "t gx gy gz ax ay az\nzero one two three four five six\n",
    "fields.txt": "0 0 0 0 0 9.8\n",
    "huge.txt": "0 1e300 0 0 0 0 9.8\n0.01 1e300 0 0 0 0 9.8\n",
    "pm.txt": "0 +-2 0 0 0 0 9.8\n",
    "tiny-dt.txt": "".join("%.15f 0 0 0 0 0 9.8\n" % (1e-12 * i) for i in range(50)),
}
LOG_COMMANDS = ["allan", "calibrate"]
ENV_CASES = [
    ("ISU_MAX_INPUT_MB=abc", "budget --spec {cases}/instruments/tactical-mems.json"),
    ("ISU_MAX_INPUT_MB=0", "budget --spec {cases}/instruments/tactical-mems.json"),
    ("ISU_MAX_INPUT_MB=-5", "budget --spec {cases}/instruments/tactical-mems.json"),
    ("ISU_MAX_INPUT_MB=1e9", "budget --spec {cases}/instruments/tactical-mems.json"),
    ("ISU_MAX_LOG_MB=abc", "allan --log {tmp}/still.txt"),
    ("ISU_MAX_LOG_MB=0", "allan --log {tmp}/still.txt"),
    ("ISU_SOLVER_MODULE={tmp}/bad.json", "calibrate --readings {tmp}/readings.json"),
    ("ISU_SOLVER_MODULE={tmp}/fifo", "calibrate --readings {tmp}/readings.json"),
    ("ISU_SOLVER_MODULE={tmp}", "calibrate --readings {tmp}/readings.json"),
    ("ISU_SOLVER_MODULE={tmp}/missing.so", "calibrate --readings {tmp}/readings.json"),
]
EXTRA = [
    "report --dir {tmp}/a/../../b/rep --no-simulation --appendix none --gnuplot none --quiet",
    "report --dir {tmp}/" + "n" * 300 + " --gnuplot none",
    "report --dir {tmp}/still.txt --gnuplot none",
    "report --gnuplot {tmp}/missing-gnuplot --appendix none --dir {tmp}/r2",
    "apply-calibration --log {tmp}/still.txt --calibration {tmp}/bad.json --out {tmp}/o.txt",
    "apply-calibration --log {tmp}/still.txt --calibration {tmp}/missing.json --out {tmp}/o.txt",
    "apply-calibration --log {tmp}/still.txt --out {tmp}/o.txt",
    "calibrate --log {tmp}/still.txt --log-gyro {tmp}/still.txt",
    "calibrate --log-gyro {tmp}/still.txt --log-accel {tmp}/still.txt",
    "calibrate --readings {tmp}/readings.json --log {tmp}/still.txt",
    "simulate --merge {tmp}/bad.json {tmp}/bad.json --out {tmp}/m.json",
    "simulate --merge --out {tmp}/m.json",
    "budget --out {tmp}",
    "budget --out {tmp}/no/such/dir/out.json",
    "design-plan --target gyro.bias=0.05deg/h --target gyro.bias=0.06deg/h --compare none",
    "design-plan --max-time 2h --max-total-time 3h --target gyro.bias=0.05deg/h",
    "import-noise {tmp}/imu.yaml --yaml {tmp}/imu.yaml --out {tmp}/s.json",
    "import-noise --out {tmp}/s.json",
    "import-noise {tmp}/imu-bad.yaml --out {tmp}/s.json",
    "import-noise {tmp}/bad.json --out {tmp}/s.json",
    "nosuchcommand",
    "",
]

# The Python module's bad inputs (run when --python-path is given): each an expression.
PYTHON_CASES = [
    "isu.budget(latitude=float('nan'))",
    "isu.budget(latitude=91)",
    "isu.budget(latitude=1e400)",
    "isu.budget(orientation='case9')",
    "isu.budget(orientation='ypr=1,2')",
    "isu.budget(method='levels')",
    "isu.budget(dt_min=-1)",
    "isu.budget(dt_min=float('inf'))",
    "isu.budget(set=['gyro.bias=1m'])",
    "isu.budget(set=['gyro.bias=1deg/h', 'gyro.bias=2deg/h'])",
    "isu.budget(set=['nope=1deg/h'])",
    "isu.budget(spec='{tmp}/missing.json')",
    "isu.budget(spec='{tmp}/bad.json')",
    "isu.budget(spec={{'schema': 'isu.instrument/1', 'name': 'x', 'wibble': 1}})",
    "isu.budget(spec={{'schema': 'isu.instrument/1', 'name': 'x', 'gyro': {{'one_sigma': {{'bias': float('nan')}}}}}})",
    "isu.budget(spec=[1, 2, 3])",
    "isu.budget(spec=42)",
    "isu.budget(spec=functools.reduce(lambda d, _: {{'a': d}}, range(200), {{}}))",
    "isu.budget(spec={{'schema': 'isu.instrument/1', 'name': 'x' * 100000000}})",
    "isu.budget(target=['azimuth=-1deg'])",
    "isu.budget(target=['case1.level.up=1arcsec'] * 100000)",
    "isu.budget(set=['gyro.bias=1deg/h'] * 100000)",
    "isu.budget(earth_rate='15 m/s')",
    "isu.budget(gravity='-1 g')",
    "isu.budget(aids='omega2')",
    "isu.budget(bubble='model3')",
    "isu.budget(latitude='45')",
    "isu.caltime(dt_min=[])",
    "isu.caltime(dt_min=[float('inf')])",
    "isu.caltime(dt_min=[0.0])",
    "isu.caltime(dt_min=list(range(1, 200001)))",
    "isu.caltime(sensor='laser')",
    "isu.caltime(kernel='fast')",
    "isu.caltime(target='beta9=1')",
    "isu.calibrate()",
    "isu.calibrate(readings='{tmp}/bad.json')",
    "isu.calibrate(readings='{tmp}/missing.json')",
    "isu.calibrate(readings={{'schema': 'x'}})",
    "isu.calibrate(plan='{tmp}/missing.json')",
    "isu.calibrate(readings='{tmp}/readings.json', truth={{'gyro1.bias': 'abc'}})",
    "isu.calibrate(readings='{tmp}/readings.json', seed=-1)",
    "isu.calibrate_log(log='{tmp}/nan.txt')",
    "isu.calibrate_log(log='{tmp}/short.txt')",
    "isu.calibrate_log(log='{tmp}/missing.txt')",
    "isu.calibrate_log(log='{tmp}/still.txt', log_format='time=h')",
    "isu.calibrate_log(log='{tmp}/still.txt', log_gyro='{tmp}/still.txt')",
    "isu.calibrate_log(log='{tmp}/fifo')",
    "isu.calibrate_log(log='{tmp}/still.txt', sigma_from='guess')",
    "isu.apply_calibration(log='{tmp}/still.txt', calibration={{'x': 1}})",
    "isu.apply_calibration(log='{tmp}/still.txt')",
    "isu.simulate(trials=0)",
    "isu.simulate(trials=10**12)",
    "isu.simulate(preset='table9-9')",
    "isu.simulate(threads=0)",
    "isu.simulate(config={{'trials': 'many'}})",
    "isu.allan(log='{tmp}/nan.txt')",
    "isu.allan(log='{tmp}/still.txt', confidence=2)",
    "isu.allan(log='{tmp}/still.txt', taus='weekly')",
    "isu.allan(log='{tmp}/still.txt', deviation='adev')",
    "isu.allan(log='{tmp}/still.txt', channels='gq')",
    "isu.allan(log='{tmp}/still.txt', start_s=1e9)",
    "isu.allan(log='{tmp}/still.txt', calibration='{tmp}/bad.json')",
    "isu.import_noise('{tmp}/imu-bad.yaml')",
    "isu.import_noise('{tmp}/missing.yaml')",
    "isu.import_noise('{tmp}/imu.yaml', base='{tmp}/bad.json')",
    "isu.import_noise('{tmp}/imu.yaml', base=[1])",
    "isu.verify(published='{tmp}/missing')",
    "isu.verify(published='{tmp}')",
    "isu.design_plan()",
    "isu.design_plan(target='gyro.bias=-1deg/h')",
    "isu.design_plan(target='gyro.nonsense=1deg/h')",
    "isu.design_plan(budget_target='case9.level.up=1arcsec')",
    "isu.design_plan(target='gyro.bias=0.05deg/h', noise='loud')",
    "isu.design_plan(target='gyro.bias=0.05deg/h', laboratory='none')",
    "isu.design_plan(target='gyro.bias=0.05deg/h', max_positions=0)",
    "isu.design_plan(target='gyro.bias=0.05deg/h', max_time_s=-1)",
    "isu.design_plan(target='gyro.bias=0.05deg/h', alignment_time_s=float('nan'))",
    "isu.design_plan(target='gyro.bias=0.05deg/h', compare=['{tmp}/missing.json'])",
    "isu.design_plan(target='gyro.bias=0.05deg/h', candidates='sideways')",
    "isu.design_plan(target=['gyro.bias=0.05deg/h'] * 2000)",
    "isu.budget(latitude=[30, 45], dt_min=[5, 10, 20])",
    "isu.budget(latitude=np.array(['a', 'b']))",
]
PYTHON_VALID = [
    "isu.budget(orientation='case1', method='level')",
    "isu.caltime(dt_min=[5, 10])",
    "isu.simulate(trials=10)",
    "isu.allan(log='{tmp}/still.txt')",
    "isu.design_plan(target='gyro.bias=0.05deg/h', compare='none')",
    "isu.budget(latitude=np.array([30.0, 45.0]), orientation='case1')",
]


def cases():
    out = []
    for cmd in LOG_COMMANDS:
        for name in LOGS:
            out.append((cmd, "--log", "{tmp}/" + name))
    for env, line in ENV_CASES:
        out.append(("env", env, line))
    for line in EXTRA:
        out.append(("line", line, None))
    for cmd, opts in NUMERIC_OPTIONS.items():
        for o in opts:
            for v in BAD_NUMBERS:
                out.append((cmd, "--%s" % o, v))
    for cmd, opts in STRING_OPTIONS.items():
        for o, values in opts.items():
            for v in values:
                out.append((cmd, "--%s" % o, v))
    for cmd in BASE:
        out.append((cmd, "--no-such-option", "1"))
        out.append((cmd, "--quiet", None))  # a valid run (exit 0, no nan)
    return out


def run_case(tmp, cmd, opt, value):
    env = dict(os.environ)
    if cmd == "env":
        k, v = opt.split("=", 1)
        env[k] = v.format(tmp=tmp)
        args = [ISU] + value.format(tmp=tmp, cases=CASES).split()
    elif cmd == "line":
        args = [ISU] + opt.format(tmp=tmp, cases=CASES).split()
    else:
        base = "" if opt == "--log" else BASE[cmd].format(tmp=tmp, plans=os.path.join(CASES, "plans"))
        base_args = base.split() if base else []
        # The case's own option replaces the base's (every base option takes one value).
        if opt in base_args:
            i = base_args.index(opt)
            del base_args[i:i + 2]
        args = [ISU] + cmd.format(tmp=tmp).split() + base_args
        if opt is not None:
            args.append(opt)
            if value is not None:
                args.append(value.format(tmp=tmp))
    try:
        p = subprocess.run(args, cwd=tmp, capture_output=True, text=True, timeout=60, errors="replace", env=env)
    except subprocess.TimeoutExpired:
        return "hang", args, ""
    text = p.stdout + p.stderr
    if p.returncode < 0:
        return "signal %d" % -p.returncode, args, text
    if p.returncode in (4, 5) or p.returncode not in (0, 1, 2, 3):
        return "exit %d" % p.returncode, args, text
    if p.returncode == 0:
        if re.search(r"(?<![A-Za-z])(nan|-?inf)(?![A-Za-z])", p.stdout, re.IGNORECASE):
            return "nan printed", args, text
        return "ok", args, text
    if p.returncode == 1 and not (len(args) > 1 and args[1] == "verify"):
        return "exit 1", args, text
    if len(args) == 1:  # isu alone: its help, and exit 2 (no command)
        return ("refused well" if "usage" in text.lower() or "commands" in text.lower() else "no help"), args, text
    return judge_refusal(text, CLI_NAMES), args, text


# What a refusal must name: an option, a field, a file or a keyword.
CLI_NAMES = r"--|\.json|\.yaml|\.txt|: [a-z_0-9]+[:.]| field| key|gyro|accelerometer|case|ISU_[A-Z_]+|command|log"
PYTHON_NAMES = r"\.json|\.yaml|\.txt|[a-z_]+[:.]| field| key|gyro|accelerometer|case|log|dt_min|latitude|trials|threads|seed|set|target"


def judge_refusal(text, names):
    """A refusal is handled well when it is one line that says what is allowed and names what was wrong."""
    lines = [l for l in text.splitlines() if l.strip()]
    if len(lines) != 1:
        return "not one line"
    if not re.search(r"allowed|expected|missing|not found|no such|cannot", lines[0], re.IGNORECASE):
        return "no allowed"
    if not re.search(names, lines[0]):
        return "no name"
    return "refused well"


PYTHON_WRAPPER = """
import functools, sys
import numpy as np
import isu
try:
    {expr}
    print("OK")
except (ValueError, TypeError, FileNotFoundError) as e:
    print("REFUSED " + type(e).__name__ + " " + str(e))
"""


def run_python_case(tmp, expr, python_path):
    """One expression of the Python module; handled well as run_case says, with an exception for a refusal."""
    env = dict(os.environ, PYTHONPATH=os.path.abspath(python_path))
    code = PYTHON_WRAPPER.format(expr=expr.format(tmp=tmp))
    args = [sys.executable, "-c", code]
    try:
        p = subprocess.run(args, cwd=tmp, capture_output=True, text=True, timeout=60, errors="replace", env=env)
    except subprocess.TimeoutExpired:
        return "hang", ["python", expr], ""
    text = (p.stdout + p.stderr).strip()
    if p.returncode < 0:
        return "signal %d" % -p.returncode, ["python", expr], text
    if p.returncode != 0:
        return "python error", ["python", expr], text  # an exception of another kind, or an abort
    if text == "OK":
        return "ok", ["python", expr], text
    if not text.startswith("REFUSED "):
        return "python output", ["python", expr], text
    kind, _, message = text[len("REFUSED "):].partition(" ")
    if kind == "TypeError":  # pybind11's own: the signature that was expected, over several lines
        return ("refused well" if "incompatible" in message or "argument" in message else "no name"), ["python", expr], text
    return judge_refusal(message, PYTHON_NAMES), ["python", expr], text


def leftovers(folder):
    """The temporary files a write may have left in a folder (.isu-XXXXXXXX.tmp, .isu-tmp.PID)."""
    return [n for n in os.listdir(folder) if n.startswith(".isu-")]


def whole_json_or_absent(path):
    if not os.path.exists(path):
        return True
    try:
        with open(path, encoding="utf-8") as f:
            json.load(f)
        return True
    except ValueError:
        return False


def process_cases(root):
    """Signals mid-run, a file-size limit, concurrent writers and a closed pipe: (name, verdict, text) each."""
    import resource
    import signal
    import time
    out = []
    long_run = [ISU, "simulate", "--trials", "400000", "--threads", "1", "--quiet"]
    for sig in (signal.SIGTERM, signal.SIGINT, signal.SIGHUP, signal.SIGQUIT):
        for delay in (0.05, 0.3, 1.0):
            tmp = tempfile.mkdtemp(dir=root)
            target = os.path.join(tmp, "sim.json")
            p = subprocess.Popen(long_run + ["--out", target], cwd=tmp, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
            time.sleep(delay)
            p.send_signal(sig)
            try:
                p.communicate(timeout=60)
            except subprocess.TimeoutExpired:
                p.kill()
                out.append(("%s after %.2f s" % (sig.name, delay), "hang", ""))
                continue
            left = leftovers(tmp)
            verdict = "ok"
            if left:
                verdict = "left " + ",".join(left)
            elif not whole_json_or_absent(target):
                verdict = "half-written output"
            elif p.returncode not in (0, -sig):
                verdict = "exit %d" % p.returncode
            out.append(("%s after %.2f s" % (sig.name, delay), verdict, ""))
    # ulimit -f: the output cannot be written (exit 5, one line), nothing left behind.
    tmp = tempfile.mkdtemp(dir=root)
    target = os.path.join(tmp, "b.json")

    def small_files():
        resource.setrlimit(resource.RLIMIT_FSIZE, (4096, 4096))
    p = subprocess.run([ISU, "budget", "--quiet", "--out", target], cwd=tmp, capture_output=True, text=True, preexec_fn=small_files)
    lines = [l for l in (p.stdout + p.stderr).splitlines() if l.strip()]
    verdict = "ok"
    if p.returncode != 5:
        verdict = "exit %d" % p.returncode
    elif leftovers(tmp) or os.path.exists(target):
        verdict = "left a file"
    elif len(lines) != 1 or "b.json" not in lines[0]:
        verdict = "not one line naming the file"
    out.append(("ulimit -f 4 KiB", verdict, " | ".join(lines)))
    # Concurrent writers of one output: each exits 0, the output is one of theirs, whole.
    tmp = tempfile.mkdtemp(dir=root)
    target = os.path.join(tmp, "same.json")
    procs = [subprocess.Popen([ISU, "budget", "--quiet", "--latitude", str(10 + 10 * i), "--out", target], cwd=tmp,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE) for i in range(6)]
    codes = [q.wait(timeout=120) for q in procs]
    verdict = "ok"
    if any(codes):
        verdict = "exit %s" % codes
    elif leftovers(tmp) or not os.path.exists(target) or not whole_json_or_absent(target):
        verdict = "not one whole output"
    out.append(("six concurrent writers", verdict, ""))
    # A closed pipe: standard output read by a reader that goes away at once.
    tmp = tempfile.mkdtemp(dir=root)
    p = subprocess.Popen([ISU, "budget"], cwd=tmp, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    p.stdout.close()
    p.wait(timeout=60)
    err = p.stderr.read().decode(errors="replace")
    # Ends as the standard tools do (issue 35): quietly, by SIGPIPE's default action (or exit 0 if the
    # table fitted the pipe before the reader went), never with a message.
    quiet = p.returncode in (0, -signal.SIGPIPE) and not err.strip()
    out.append(("a closed pipe", "ok" if quiet else "exit %d" % p.returncode, err.strip()[:200]))
    return out


def main():
    all_cases = cases()
    if "--list" in sys.argv:
        for c in all_cases:
            print(c)
        return 0
    bad = []
    counts = {}
    with tempfile.TemporaryDirectory(prefix="isu-hostile-") as root:
        # Readings for calibrate and the files the cases name, made once.
        for name, text in list(FILES.items()) + list(LOGS.items()):
            with open(os.path.join(root, name), "w", encoding="utf-8") as f:
                f.write(text)
        os.mkfifo(os.path.join(root, "fifo"))  # a private node standing for a device
        still_log(os.path.join(root, "still.txt"))
        subprocess.run([ISU, "simulate-calibration", "--plan", os.path.join(CASES, "plans", "small-bias-scale-misalignment.json"),
                        "--out", os.path.join(root, "readings.json"), "--quiet"], check=True)
        def folder(name):  # a case's own folder, the shared inputs linked into it
            tmp = os.path.join(root, name)
            os.mkdir(tmp)
            for f in list(FILES) + list(LOGS) + ["still.txt", "readings.json", "fifo"]:
                os.symlink(os.path.join(root, f), os.path.join(tmp, f))
            return tmp

        # The cases are independent (each in its own folder, the shared inputs read-only): run side by
        # side, one per core, their verdicts taken in the cases' order (the sanitizer build's run of
        # them is most of its ctest time).
        workers = max(1, os.cpu_count() or 1)
        with concurrent.futures.ThreadPoolExecutor(max_workers=workers) as pool:
            cli_results = list(pool.map(lambda ic: run_case(folder("case-%d" % ic[0]), *ic[1]), enumerate(all_cases)))
        for i, (verdict, args, text) in enumerate(cli_results):
            tmp = os.path.join(root, "case-%d" % i)
            counts[verdict] = counts.get(verdict, 0) + 1
            if verdict not in ("ok", "refused well"):
                bad.append((verdict, " ".join(a if a else "''" for a in args[1:]).replace(tmp, "TMP"), text.strip().splitlines()[:2]))
        python_path = sys.argv[sys.argv.index("--python-path") + 1] if "--python-path" in sys.argv else None
        if python_path:
            exprs = PYTHON_CASES + PYTHON_VALID
            with concurrent.futures.ThreadPoolExecutor(max_workers=workers) as pool:
                py_results = list(pool.map(lambda ie: run_python_case(folder("python-%d" % ie[0]), ie[1], python_path), enumerate(exprs)))
            for expr, (verdict, args, text) in zip(exprs, py_results):
                if expr in PYTHON_VALID and verdict != "ok":
                    verdict = "valid refused" if verdict == "refused well" else verdict
                counts[verdict] = counts.get(verdict, 0) + 1
                all_cases.append(("python", expr, None))
                if verdict not in ("ok", "refused well"):
                    bad.append((verdict, "(python) " + args[1], text.splitlines()[:2]))
        for name, verdict, text in process_cases(root):
            counts[verdict] = counts.get(verdict, 0) + 1
            all_cases.append(("process", name, None))
            if verdict != "ok":
                bad.append((verdict, "(process) " + name, [text]))
    print("hostile suite: %d cases: %s" % (len(all_cases), ", ".join("%s %d" % kv for kv in sorted(counts.items()))))
    for verdict, line, text in bad:
        print("  %s: isu %s\n      %s" % (verdict, line, " | ".join(text)[:300]))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
