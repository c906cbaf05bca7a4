"""The Python module as a notebook user drives it: budgets, what-if sweeps, calibration time,
calibration and simulation, checked against the command line's JSON and against closed forms."""
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

import isu

SOURCE = os.environ.get("ISU_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
BINARY = os.environ.get("ISU_BINARY")
ARCSEC = math.pi / 180 / 3600


def cli_json(*args):
    """Runs the isu program with --out into a temporary file and returns its JSON."""
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "out.json")
        subprocess.run([BINARY, *args, "--quiet", "--out", out], check=True)
        with open(out) as f:
            return json.load(f)


class Budget(unittest.TestCase):
    def test_the_issue_example_returns_dicts_and_arrays(self):
        b = isu.budget(spec="chart6-10", orientation="case2", latitude=45, method="gyrocompass")
        self.assertEqual(b["schema"], "isu.budget/1")
        self.assertEqual(b["isu_version"], isu.__version__)
        (r,) = b["results"]
        self.assertEqual((r["orientation"], r["method"]), ("case2", "gyrocompass"))
        self.assertIsInstance(r["sensitivity"]["dT"], np.ndarray)
        self.assertEqual(r["sensitivity"]["dT"].shape, (9, 6))
        self.assertEqual(r["sensitivity"]["dTTt"].shape, (9, 6))
        self.assertEqual(np.asarray(r["T"]).shape, (3, 3))
        # README: case 2 gyrocompass, one-sigma east 3544.01 arcsec.
        self.assertAlmostEqual(r["one_sigma"]["cone_angles_arcsec"]["east"], 3544.01, places=2)

    @unittest.skipUnless(BINARY, "ISU_BINARY not set")
    def test_agrees_with_the_command_line(self):
        b = isu.budget(orientation=["case1", "case4"], method="all", dt_min=10, set=["gyro.bias=0.02deg/h"])
        j = cli_json("budget", "--orientation", "case1,case4", "--method", "all", "--dt", "10", "--set", "gyro.bias=0.02deg/h")
        self.assertEqual(len(b["results"]), len(j["results"]))
        for p, c in zip(b["results"], j["results"]):
            np.testing.assert_array_equal(p["sensitivity"]["dT"], np.array(c["sensitivity"]["dT"]))
            self.assertEqual(p.keys(), c.keys())
            for block in ("one_sigma", "worst_case", "quantization"):
                if block in c:
                    self.assertEqual(p[block]["total_rotation_arcsec"], c[block]["total_rotation_arcsec"])

    @unittest.skipUnless(BINARY, "ISU_BINARY not set")
    def test_a_modern_instrument_with_targets_agrees_with_the_command_line(self):
        spec = os.path.join(SOURCE, "cases", "instruments", "tactical-mems.json")
        b = isu.budget(spec=spec, orientation="case1", method="all", dt_min=10, bubble="model1", target=["azimuth=1mrad"])
        j = cli_json("budget", "--spec", spec, "--orientation", "case1", "--method", "all", "--dt", "10", "--bubble", "model1",
                     "--target", "azimuth=1mrad")
        for p, c in zip(b["results"], j["results"]):
            self.assertEqual(p.keys(), c.keys())
            if "combined" in c:
                self.assertEqual(p["combined"]["total_rotation_arcsec"], c["combined"]["total_rotation_arcsec"])
        self.assertEqual([r["met"] for r in b["targets"][0]["results"]], [r["met"] for r in j["targets"][0]["results"]])
        gyrocompass = [r for r in b["targets"][0]["results"] if r["method"] == "gyrocompass"][0]
        self.assertFalse(gyrocompass["met"])
        self.assertIn("calibration-error part alone", gyrocompass["reason"])

    def test_a_matrix_orientation(self):
        T = np.array([[0, 0, 1], [0, 1, 0], [-1, 0, 0]], dtype=float)  # a right-handed rotation
        r = isu.budget(orientation=T, method="level")["results"][0]
        np.testing.assert_allclose(r["T"], T, atol=1e-15)

    def test_what_if_sweep_grows_as_the_root_sum_of_squares(self):
        # Gyrocompass azimuth, case 1: the east gyro's bias term is bias / (Omega cos(latitude)) and
        # independent of the rest, so east^2 = rest^2 + (bias / (Omega cos 45))^2 for every bias.
        omega_cos = 15.0 * math.cos(math.radians(45))  # deg/h
        biases = [0.0, 0.01, 0.03, 0.1, 0.3, 1.0]
        east = [isu.budget(orientation="case1", method="gyrocompass", set=[f"gyro.bias={s}deg/h"])["results"][0]
                ["one_sigma"]["cone_angles_arcsec"]["east"] for s in biases]
        rest = east[0]
        for s, e in zip(biases, east):
            term = (s / omega_cos) / ARCSEC  # rad: a rate over a rate
            self.assertAlmostEqual(e, math.hypot(rest, term), delta=1e-6 * e)
        self.assertTrue(all(a < b for a, b in zip(east, east[1:])))

    def test_bad_input_raises_value_error_with_the_one_line_message(self):
        cases = [
            (dict(set=["gyro.bias=oops"]), "gyro.bias"),
            (dict(orientation="case5"), "case5"),
            (dict(method="gyr"), "gyr"),
            (dict(latitude=90, method="gyrocompass"), "latitude"),
            (dict(dt_min=-1), "dt_min"),
            (dict(spec={"gyro": {"bogus": 1}}), "bogus"),
            (dict(orientation=np.eye(2)), "3 x 3"),
            (dict(earth_rate="15 m"), "earth_rate"),
            # A dict beyond the input limit (ISU_MAX_INPUT_MB, 64 MiB) is refused before it is read.
            (dict(spec={"schema": "isu.instrument/1", "comment": "x" * (65 << 20)}), "MiB"),
        ]
        for kwargs, word in cases:
            with self.subTest(**{k: str(v) for k, v in kwargs.items()}):
                with self.assertRaises(ValueError) as e:
                    isu.budget(**kwargs)
                self.assertIn(word, str(e.exception))
                self.assertNotIn("\n", str(e.exception))


class Package(unittest.TestCase):
    """The package as pip installs it, and its message under another interpreter."""

    def test_the_tests_import_the_installed_package(self):
        prefix = os.environ.get("ISU_EXPECT_PREFIX")
        if not prefix:
            self.skipTest("run from the build tree (ISU_EXPECT_PREFIX unset)")
        self.assertTrue(isu.__file__.startswith(prefix + os.sep), isu.__file__)

    def test_a_module_built_for_another_python_says_which(self):
        here = os.path.dirname(isu.__file__)
        (built,) = [f for f in os.listdir(here) if f.startswith("_isu") and f.endswith(".so")]
        with tempfile.TemporaryDirectory() as d:
            os.mkdir(os.path.join(d, "isu"))
            with open(os.path.join(here, "__init__.py")) as f, open(os.path.join(d, "isu", "__init__.py"), "w") as g:
                g.write(f.read())
            # The same module under another interpreter's name (CPython 3.9's) is not found by this one.
            other = built.replace("cpython-%d%d" % sys.version_info[:2], "cpython-39")
            self.assertNotEqual(other, built)
            os.symlink(os.path.join(here, built), os.path.join(d, "isu", other))
            p = subprocess.run([sys.executable, "-c", "import isu"], cwd=d, capture_output=True, text=True,
                               env=dict(os.environ, PYTHONPATH=d))
        self.assertNotEqual(p.returncode, 0)
        last = p.stderr.strip().splitlines()[-1]
        self.assertIn("built for another Python", last)
        self.assertIn(other, last)
        self.assertIn("%d.%d" % sys.version_info[:2], last)


class DesignPlan(unittest.TestCase):
    def test_the_design_agrees_with_the_command_line(self):
        d = isu.design_plan(target="gyro.bias=0.05deg/h")
        self.assertEqual(d["schema"], "isu.plan-design/1")
        self.assertTrue(all(t["met"] for t in d["targets"]))
        self.assertEqual(d["plan"]["schema"], "isu.plan/1")
        if BINARY:
            with tempfile.TemporaryDirectory() as dd:
                rep = os.path.join(dd, "report.json")
                subprocess.run([BINARY, "design-plan", "--target", "gyro.bias=0.05deg/h", "--report", rep, "--quiet"], check=True)
                with open(rep) as f:
                    cli = json.load(f)
            self.assertEqual(d["total_time_s"], cli["total_time_s"])
            self.assertEqual([t["predicted"] for t in d["targets"]], [t["predicted"] for t in cli["targets"]])
            self.assertEqual([c["plan"] for c in d["comparison"]], [c["plan"] for c in cli["comparison"]])
        # The designed plan is one isu.calibrate takes: its gyro biases come out near their one-sigma.
        c = isu.calibrate(plan=dict(d["plan"]))
        sigmas = {p["name"]: p["one_sigma"] for p in c["parameters"]}
        for t in d["targets"]:
            self.assertLess(sigmas[t["name"]], 1.05 * t["target"])
        with self.assertRaises(isu.InputError) as e:
            isu.design_plan()
        self.assertIn("target", str(e.exception))


    def test_a_table_less_calibrations_weak_parameters_are_targets(self):
        # A calibration document as isu calibrate --log writes it, with one weak and one held parameter.
        cal = {"schema": "isu.calibration/1",
               "weakly_determined": [{"triad": "gyro", "name": "k_z", "design_target": "gyro3.scale_factor=100ppm"}],
               "held_at_prior": [{"triad": "gyro", "name": "g_zx", "design_target": "gyro3.misalignment_S=5arcsec"}]}
        with tempfile.TemporaryDirectory() as dd:
            path = os.path.join(dd, "cal.json")
            with open(path, "w") as f:
                json.dump(cal, f)
            d = isu.design_plan(weak_from=path, compare="none")
            self.assertEqual([t["name"] for t in d["targets"]], ["gyro3.scale_factor", "gyro3.misalignment_S"])
            self.assertTrue(all(t["met"] for t in d["targets"]))
            with self.assertRaisesRegex(isu.InputError, r"^weak_from: "):
                isu.design_plan(weak_from=os.path.join(SOURCE, "cases", "instruments", "tactical-mems.json"))

    def test_fewer_positions_than_a_gyro_has_terms_are_refused_naming_the_keyword(self):
        with self.assertRaisesRegex(isu.InputError, r"^max_positions: 13; allowed: a whole number from 14"):
            isu.design_plan(target="gyro.bias=0.05deg/h", max_positions=13)

class KeywordArrays(unittest.TestCase):
    def test_an_array_of_latitudes_is_an_array_of_budgets(self):
        lat = np.array([30.0, 45.0, 60.0])
        out = isu.budget(latitude=lat, orientation="case1", method="gyrocompass")
        self.assertEqual(out.shape, (3,))
        for phi, b in zip(lat, out):
            one = isu.budget(latitude=float(phi), orientation="case1", method="gyrocompass")
            self.assertEqual(b["results"][0]["one_sigma"]["cone_angles_arcsec"], one["results"][0]["one_sigma"]["cone_angles_arcsec"])
        east = [b["results"][0]["one_sigma"]["cone_angles_arcsec"]["east"] for b in out]
        self.assertLess(east[0], east[1])
        self.assertLess(east[1], east[2])  # the east gyro's part grows as 1 / cos(latitude)

    def test_two_arrays_broadcast_and_mismatched_ones_are_refused(self):
        out = isu.budget(latitude=np.array([[30.0], [60.0]]), dt_min=[5.0, 10.0, 20.0], orientation="case1", method="level")
        self.assertEqual(out.shape, (2, 3))
        self.assertEqual(out[1, 2]["inputs"]["dt_min"], 20.0)
        self.assertAlmostEqual(out[1, 2]["inputs"]["latitude_deg"], 60.0, places=9)
        with self.assertRaises(isu.InputError) as e:
            isu.budget(latitude=[30.0, 45.0], dt_min=[5.0, 10.0, 20.0])
        self.assertIn("broadcast", str(e.exception))


class Readme(unittest.TestCase):
    def test_the_readmes_python_example_runs_as_written(self):
        with open(os.path.join(SOURCE, "README.md"), encoding="utf-8") as f:
            readme = f.read()
        start = readme.index("```python\n", readme.index("From Python")) + len("```python\n")
        code = readme[start:readme.index("```", start)]
        cwd = os.getcwd()
        try:
            os.chdir(SOURCE)  # its paths are the checkout's
            scope = {}
            exec(compile(code, "README.md", "exec"), scope)
        finally:
            os.chdir(cwd)
        self.assertEqual(scope["b"]["results"][0]["sensitivity"]["dT"].shape, (9, 6))


class Errors(unittest.TestCase):
    """isu.InputError and isu.GeometryError are ValueErrors; a missing file is FileNotFoundError."""

    def test_each_kind_of_error_has_its_class(self):
        self.assertTrue(issubclass(isu.InputError, ValueError))
        self.assertTrue(issubclass(isu.GeometryError, ValueError))
        self.assertFalse(issubclass(isu.InputError, isu.GeometryError))
        with self.assertRaises(isu.InputError) as e:
            isu.budget(latitude=91)
        self.assertIn("latitude", str(e.exception))
        with self.assertRaises(isu.GeometryError) as e:
            isu.budget(latitude=90, method="gyrocompass")
        self.assertIn("singular", str(e.exception))
        with tempfile.TemporaryDirectory() as d:
            missing = os.path.join(d, "missing.json")
            with self.assertRaises(FileNotFoundError) as e:
                isu.budget(spec=missing)
            self.assertIn("missing.json", str(e.exception))
            with self.assertRaises(FileNotFoundError):
                isu.calibrate_log(log=os.path.join(d, "missing.txt"))
            # A file that exists but is not valid JSON is bad input, not a missing file.
            bad = os.path.join(d, "bad.json")
            with open(bad, "w") as f:
                f.write("{")
            with self.assertRaises(isu.InputError):
                isu.budget(spec=bad)


try:
    import pandas  # noqa: F401  (Debian's python3-pandas: the test command installs it)
    HAVE_PANDAS = True
except ImportError:
    HAVE_PANDAS = False


class Results(unittest.TestCase):
    """Results are dicts (isu.Result) with a short repr, an HTML table and to_frame()."""

    @classmethod
    def setUpClass(cls):
        cls.budget = isu.budget()
        cls.calibration = isu.calibrate(plan=os.path.join(SOURCE, "cases", "plans", "standard-24-with-rotations.json"))
        cls.caltime = isu.caltime(dt_min=[5, 10, 20])
        cls.simulation = isu.simulate(trials=20)

    def test_a_result_is_a_dict_shown_in_a_few_lines(self):
        for r in (self.budget, self.calibration, self.caltime, self.simulation):
            with self.subTest(schema=r["schema"]):
                self.assertIsInstance(r, dict)
                self.assertIsInstance(r, isu.Result)
                text = repr(r)
                self.assertTrue(text.startswith("isu.Result(" + r["schema"]), text)
                self.assertLessEqual(len(text.splitlines()), 14)
                self.assertLess(len(text), 1000)
                self.assertTrue(r._repr_html_().startswith("<table>"))
        # The whole budget as a dict was 27 kB of repr for one case; every key is still there.
        self.assertGreater(len(repr(dict(self.budget))), 10000)
        self.assertIn("covariance: array (60, 60)", repr(self.calibration))

    @unittest.skipUnless(HAVE_PANDAS, "pandas is not installed")
    def test_to_frame_gives_one_row_per_result_coefficient_or_data_time(self):
        b = self.budget.to_frame()
        self.assertEqual(len(b), len(self.budget["results"]))  # 4 cases x 2 methods
        self.assertEqual(len(b), 8)
        case2 = b[(b.orientation == "case2") & (b.method == "gyrocompass")].iloc[0]
        self.assertAlmostEqual(case2.one_sigma_east_arcsec, 3544.01, places=2)  # README's figure
        c = self.calibration.to_frame()
        self.assertEqual(len(c), 60)
        np.testing.assert_array_equal(c["estimate"].to_numpy(), self.calibration["estimate"])
        self.assertAlmostEqual(c.loc["gyro1.bias", "truth"], 0.5)
        t = self.caltime.to_frame()
        self.assertEqual(len(t), 3 * len(self.caltime["curves"]))
        self.assertEqual(sorted(set(t.dt_s)), [300.0, 600.0, 1200.0])
        s = self.simulation.to_frame()
        self.assertEqual(len(s), len(self.simulation["results"]))
        self.assertIn("rms_arcsec", s.columns)


class Navigate(unittest.TestCase):
    def test_the_one_sigmas_over_time_are_arrays(self):
        n = isu.navigate(duration_min=30, output_interval_s=60)
        self.assertEqual(n["schema"], "isu.navigate/1")
        self.assertEqual(n["times_s"].shape, (31,))
        self.assertEqual(n["position_one_sigma_m"]["horizontal"].shape, (31,))
        self.assertEqual(n["position_one_sigma_m"]["horizontal"][0], 0.0)
        self.assertGreater(n["final"]["horizontal_m"], 0.0)
        shares = sum(c["share"] for c in n["contributors"])
        self.assertAlmostEqual(shares, 1.0, places=9)

    @unittest.skipUnless(BINARY, "ISU_BINARY not set")
    def test_agrees_with_the_command_line(self):
        p = isu.navigate(method="level", dt_min=10, initial="independent", vertical="damped", duration_min=20)
        c = cli_json("navigate", "--method", "level", "--dt", "10", "--initial", "independent", "--vertical", "damped", "--duration", "20")
        self.assertEqual(p.keys(), c.keys())
        np.testing.assert_array_equal(p["position_one_sigma_m"]["north"], np.array(c["position_one_sigma_m"]["north"]))
        self.assertEqual([k["name"] for k in p["contributors"]], [k["name"] for k in c["contributors"]])

    @unittest.skipUnless(BINARY, "ISU_BINARY not set")
    def test_a_trajectory_agrees_with_the_command_line(self):
        legs = os.path.join(os.path.dirname(BINARY), "..", "share", "isu", "cases", "trajectories", "drive-east-and-turn.json")
        p = isu.navigate(trajectory=legs, dt_min=10)
        c = cli_json("navigate", "--trajectory", legs, "--dt", "10")
        np.testing.assert_array_equal(p["position_one_sigma_m"]["horizontal"], np.array(c["position_one_sigma_m"]["horizontal"]))
        self.assertEqual(p["inputs"]["trajectory"]["samples"], 3601)

    def test_an_array_of_durations_is_an_array_of_results(self):
        out = isu.navigate(duration_min=np.array([10, 20]), output_interval_s=60)
        self.assertEqual(out.shape, (2,))
        self.assertLess(out[0]["final"]["horizontal_m"], out[1]["final"]["horizontal_m"])

    def test_bad_input(self):
        with self.assertRaisesRegex(isu.InputError, "duration_min"):
            isu.navigate(duration_min=-1)
        with self.assertRaisesRegex(isu.InputError, "initial"):
            isu.navigate(initial="aligned-ish")
        with self.assertRaisesRegex(isu.InputError, "method"):
            isu.navigate(method="level,gyrocompass")
        with self.assertRaisesRegex(isu.InputError, "orientation"):
            isu.navigate(orientation="all")


class Allocate(unittest.TestCase):
    def test_the_allowable_spec_meets_the_target_through_the_budget(self):
        a = isu.allocate(target="all.gyrocompass.azimuth=1mrad")
        self.assertEqual(a["schema"], "isu.allocation/1")
        self.assertEqual(len(a["targets"]), 4)
        self.assertTrue(any(t["binding"] for t in a["targets"]))
        b = isu.budget(spec=a["spec"], method="gyrocompass")
        for r in b["results"]:
            self.assertLessEqual(r["one_sigma"]["azimuth_rad"], 1e-3 * (1 + 1e-3))

    @unittest.skipUnless(BINARY, "ISU_BINARY not set")
    def test_agrees_with_the_command_line(self):
        p = isu.allocate(target=["case2.gyrocompass.azimuth=20arcsec", "case2.level.up=30arcsec"], weight={"gyro.bias": 3.0})
        c = cli_json("allocate", "--target", "case2.gyrocompass.azimuth=20arcsec", "--target", "case2.level.up=30arcsec",
                     "--weight", "gyro.bias=3")
        self.assertEqual([t["allowed_one_sigma"] for t in p["terms"]], [t["allowed_one_sigma"] for t in c["terms"]])

    def test_bad_input(self):
        with self.assertRaisesRegex(isu.InputError, "target"):
            isu.allocate()
        with self.assertRaisesRegex(isu.InputError, "weight"):
            isu.allocate(target="case1.level.up=10arcsec", weight={"gyro.bias": -1.0})


class Trade(unittest.TestCase):
    def catalogue(self):
        import tempfile
        d = tempfile.mkdtemp()
        specs = os.path.join(SOURCE, "cases", "instruments")
        path = os.path.join(d, "catalogue.json")
        with open(path, "w") as f:
            json.dump({"schema": "isu.catalogue/1", "name": "small", "currency": "EUR",
                       "gyros": [{"name": "ERC", "spec": os.path.join(specs, "chart6-10.json"), "cost": 100},
                                 {"name": "RLG", "spec": os.path.join(specs, "navigation-grade-rlg.json"), "cost": 300}],
                       "accelerometers": [{"name": "ERC", "spec": os.path.join(specs, "chart6-10.json"), "cost": 50}],
                       "laboratories": [{"name": "source pier", "laboratory": "source", "cost": 0}],
                       "cost_per_hour": {"calibration": 1000, "alignment": 600}}, f)
        return path

    def test_the_cheapest_meets_the_targets_through_the_budget(self):
        t = isu.trade(self.catalogue(), target="case1.gyrocompass.azimuth=3mrad")
        self.assertEqual(t["schema"], "isu.trade/1")
        self.assertEqual(len(t["rows"]), 2)
        best = t["rows"][t["best"]["row"]]
        self.assertEqual(best["total_cost"], min(r["total_cost"] for r in t["rows"] if r["feasible"]))
        b = isu.budget(spec=t["best"]["spec"], orientation="case1", method="gyrocompass", dt_min=best["alignment_time_s"] / 60 * 1.0001)
        for r in b["results"]:
            if r["method"] == "gyrocompass":
                self.assertLessEqual(abs(r["combined"]["azimuth_rad"]), 3e-3 * (1 + 1e-3))

    @unittest.skipUnless(BINARY, "ISU_BINARY not set")
    def test_agrees_with_the_command_line(self):
        path = self.catalogue()
        p = isu.trade(path, target="case1.gyrocompass.azimuth=3mrad", weight={"gyro.bias": 2.0})
        c = cli_json("allocate", "--catalogue", path, "--target", "case1.gyrocompass.azimuth=3mrad", "--weight", "gyro.bias=2")
        self.assertEqual([r["total_cost"] for r in p["rows"]], [r["total_cost"] for r in c["rows"]])

    def test_bad_input(self):
        with self.assertRaisesRegex(isu.InputError, "target"):
            isu.trade(self.catalogue())
        with self.assertRaisesRegex(FileNotFoundError, "catalogue"):
            isu.trade("/no/such/catalogue.json", target="case1.level.up=10arcsec")
        with self.assertRaisesRegex(isu.InputError, "at_least"):
            isu.trade(self.catalogue(), target="case1.level.up=10arcsec", at_least={"gyro.bias": "1 arcsec"})
        with self.assertRaisesRegex(isu.InputError, "threads"):
            isu.trade(self.catalogue(), target="case1.level.up=10arcsec", threads=-1)


class Caltime(unittest.TestCase):
    def test_curves_with_arrays(self):
        c = isu.caltime(sensor="gyro", axis="vertical", dt_min=[5, 10, 20])
        (curve,) = c["curves"]
        self.assertEqual(curve["sensor"], "gyro")
        np.testing.assert_allclose(curve["dt_s"], [300, 600, 1200])
        q = curve["quantization"]["beta1"]
        self.assertIsInstance(q, np.ndarray)
        # Quantization (worst case) falls as 1/dt.
        np.testing.assert_allclose(q[0] / q, [1, 2, 4], rtol=1e-12)

    @unittest.skipUnless(BINARY, "ISU_BINARY not set")
    def test_agrees_with_the_command_line(self):
        c = isu.caltime(sensor="accelerometer", bubble="all", dt_min=[2, 30], target="beta4=5e-6g")
        j = cli_json("caltime", "--sensor", "accelerometer", "--bubble", "all", "--dt", "2,30", "--target", "beta4=5e-6g")
        self.assertEqual(len(c["curves"]), len(j["curves"]))
        for p, q in zip(c["curves"], j["curves"]):
            np.testing.assert_array_equal(p["noise"]["beta4"], q["noise"]["beta4"])
            self.assertEqual(p["target"]["dt_s"], q["target"]["dt_s"])
        # One document, built once in the engine: the same as --out writes, key for key.
        as_json = json.loads(json.dumps(dict(c), default=lambda a: a.tolist()))
        self.assertEqual(as_json, j)

    def test_bad_input(self):
        with self.assertRaises(ValueError) as e:
            isu.caltime(sensor="gyroscope")
        self.assertIn("sensor", str(e.exception))


class Calibrate(unittest.TestCase):
    def test_a_plan_in_estimates_and_covariance_out(self):
        plan = os.path.join(SOURCE, "cases", "plans", "standard-24-with-rotations.json")
        c = isu.calibrate(plan=plan, noise="source", seed=3)
        n = len(c["parameters"])
        self.assertEqual(c["covariance"].shape, (n, n))
        np.testing.assert_allclose(np.sqrt(np.diag(c["covariance"])), c["one_sigma"], rtol=1e-9)
        self.assertTrue(np.allclose(c["covariance"], c["covariance"].T))
        # The readings were simulated from a known truth: the errors are of the size of the
        # one-sigmas (nothing beyond five sigma over the 72 coefficients), and their scatter is
        # neither far below nor far above one.
        estimated = c["one_sigma"] > 0
        z = ((c["estimate"] - c["truth"]) / np.where(estimated, c["one_sigma"], 1))[estimated]
        self.assertGreater(z.size, 40)
        self.assertLess(np.max(np.abs(z)), 5)
        self.assertTrue(0.5 < np.sqrt(np.mean(z ** 2)) < 1.6, np.sqrt(np.mean(z ** 2)))

    @unittest.skipUnless(BINARY, "ISU_BINARY not set")
    def test_readings_file_agrees_with_the_command_line(self):
        with tempfile.TemporaryDirectory() as d:
            readings = os.path.join(d, "r.json")
            plan = os.path.join(SOURCE, "cases", "plans", "small-bias-scale-misalignment.json")
            subprocess.run([BINARY, "simulate-calibration", "--quiet", "--plan", plan, "--out", readings], check=True)
            c = isu.calibrate(readings=readings)
            j = cli_json("calibrate", "--readings", readings)
            np.testing.assert_allclose(c["estimate"], [p["estimate"] for p in j["parameters"]], rtol=0, atol=0)
            with open(readings) as f:
                as_dict = isu.calibrate(readings=json.load(f))
            np.testing.assert_array_equal(as_dict["estimate"], c["estimate"])

    def test_bad_input(self):
        with self.assertRaises(ValueError):
            isu.calibrate()
        with self.assertRaises(ValueError) as e:
            isu.calibrate(plan={"positions": []})
        self.assertNotIn("\n", str(e.exception))


class Simulate(unittest.TestCase):
    def test_a_preset_is_deterministic_for_any_thread_count(self):
        a = isu.simulate(preset="table5-1", trials=40, seed=7, threads=1)
        b = isu.simulate(preset="table5-1", trials=40, seed=7, threads=2)
        self.assertEqual(a["schema"], "isu.simulate/1")
        self.assertEqual(len(a["results"]), len(b["results"]))
        for x, y in zip(a["results"], b["results"]):
            np.testing.assert_array_equal(x["per_trial_arcsec"], y["per_trial_arcsec"])
            self.assertEqual(x["per_trial_arcsec"].shape, (40,))
            self.assertAlmostEqual(x["rms_arcsec"], float(np.sqrt(np.mean(x["per_trial_arcsec"] ** 2))), places=9)

    def test_bad_input(self):
        with self.assertRaises(ValueError):
            isu.simulate(trials=0)
        with self.assertRaises(ValueError):
            isu.simulate(preset="table9-9")


if __name__ == "__main__":
    unittest.main()


XSENS = os.environ.get("ISU_XSENS_DIR")
XSENS_FORMAT = "time=s,gyro=rate:counts,accelerometer=acceleration:counts"


@unittest.skipUnless(XSENS, "ISU_XSENS_DIR not set")
class MoreCommands(unittest.TestCase):
    """allan, import_noise and verify give what the command line gives."""

    def xsens(self):
        return dict(log_gyro=os.path.join(XSENS, "xsens_gyro.txt"), log_accel=os.path.join(XSENS, "xsens_acc.txt"),
                    log_format=XSENS_FORMAT)

    def test_allan_of_the_still_start_agrees_with_the_command_line(self):
        c = isu.calibrate_log(**self.xsens(), gravity=9.81744)
        a = isu.allan(**self.xsens(), calibration=c, end_s=51)
        self.assertEqual(a["schema"], "isu.allan/1")
        self.assertEqual([ch["channel"] for ch in a["channels"]], ["gx", "gy", "gz", "ax", "ay", "az"])
        self.assertEqual(a["spec"]["schema"], "isu.instrument/1")
        if BINARY:
            with tempfile.TemporaryDirectory() as d:
                cal = os.path.join(d, "cal.json")
                subprocess.run([BINARY, "calibrate", "--quiet", "--log-gyro", self.xsens()["log_gyro"], "--log-accel",
                                self.xsens()["log_accel"], "--log-format", XSENS_FORMAT, "--gravity", "9.81744m/s^2", "--out", cal],
                               check=True)
                j = cli_json("allan", "--log-gyro", self.xsens()["log_gyro"], "--log-accel", self.xsens()["log_accel"],
                             "--log-format", XSENS_FORMAT, "--calibration", cal, "--end", "51")
            for p, q in zip(a["channels"], j["channels"]):
                ours = [d["deviation"] for d in p["deviations"]["oadev"]]
                theirs = [d["deviation"] for d in q["deviations"]["oadev"]]
                np.testing.assert_allclose(ours, theirs, rtol=1e-9)
                self.assertEqual(sorted(p["terms"]), sorted(q["terms"]))
        # A moving log is refused, naming the still part to use.
        with self.assertRaises(isu.InputError) as e:
            isu.allan(**self.xsens())
        self.assertIn("moves from", str(e.exception))

    def test_import_noise_gives_a_spec_the_budget_reads_and_warns_of_inflated_values(self):
        with tempfile.TemporaryDirectory() as d:
            yaml = os.path.join(d, "imu.yaml")
            with open(yaml, "w") as f:
                f.write("gyroscope_noise_density: 1.7e-4\ngyroscope_random_walk: 2e-6\n"
                        "accelerometer_noise_density: 1.5e-3\naccelerometer_random_walk: 3e-5\nupdate_rate: 200\n")
            with self.assertWarns(UserWarning) as w:
                spec = isu.import_noise(yaml, name="from yaml")
            self.assertIn("rate_random_walk", str(w.warning))
            self.assertEqual((spec["schema"], spec["name"]), ("isu.instrument/1", "from yaml"))
            self.assertEqual(isu.budget(spec=spec, orientation="case1")["schema"], "isu.budget/1")
            if BINARY:
                out = os.path.join(d, "spec.json")
                subprocess.run([BINARY, "import-noise", yaml, "--name", "from yaml", "--out", out, "--quiet"], check=True,
                               capture_output=True)
                with open(out) as f:
                    self.assertEqual(json.loads(json.dumps(dict(spec))), json.load(f))
            with self.assertRaises(FileNotFoundError):
                isu.import_noise(os.path.join(d, "missing.yaml"))

    def test_verify_reproduces_the_published_numbers(self):
        v = isu.verify()
        self.assertEqual(v["schema"], "isu.verify/1")
        self.assertEqual(v["counts"]["failed"], 0)
        self.assertEqual(v["counts"]["records"], len(v["records"]))
        self.assertGreaterEqual(v["counts"]["records"], 973)
        self.assertEqual(v["counts"]["reproduce"] + v["counts"]["readings"] + v["counts"]["known_discrepancies"], v["counts"]["records"])
        self.assertGreater(v["counts"]["readings"], 0)
        if BINARY:
            p = subprocess.run([BINARY, "verify", "--json"], capture_output=True, text=True, check=True)
            cli = json.loads(p.stdout)
            self.assertEqual([r["id"] for r in v["records"]], [r["id"] for r in cli])
            self.assertEqual([r["ours"] for r in v["records"]], [r["ours"] for r in cli])
        if HAVE_PANDAS:
            self.assertEqual(len(v.to_frame()), v["counts"]["records"])


class Report(unittest.TestCase):
    def test_the_report_folder_is_the_command_lines(self):
        with tempfile.TemporaryDirectory() as d:
            mine, cli = os.path.join(d, "py", "rep"), os.path.join(d, "cli")
            r = isu.report(dir=mine, set=["gyro.bias=0.02deg/h"], dt_min=10, trials=0, gnuplot="none")
            self.assertEqual(r["schema"], "isu.report/1")
            self.assertEqual(r["dir"], mine)
            self.assertFalse(r["charts_rendered"])
            self.assertGreater(r["charts"], 10)
            # A what-if: no verification appendix unless asked for.
            self.assertEqual(r["appendix"], "none")
            self.assertEqual(r["verified_records"], 0)
            self.assertTrue(os.path.isfile(r["index_html"]))
            self.assertNotIn("pdf", r)
            if BINARY:
                subprocess.run([BINARY, "report", "--quiet", "--set", "gyro.bias=0.02deg/h", "--dt", "10", "--no-simulation",
                                "--gnuplot", "none", "--dir", cli], check=True)
                for name in ["budget.json"] + sorted(os.listdir(os.path.join(cli, "data"))):
                    path = name if name == "budget.json" else os.path.join("data", name)
                    with open(os.path.join(mine, path)) as a, open(os.path.join(cli, path)) as b:
                        self.assertEqual(a.read(), b.read(), path)
                self.assertEqual(sorted(os.listdir(os.path.join(mine, "charts"))), sorted(os.listdir(os.path.join(cli, "charts"))))
            # Run again with the built-in spec: the earlier report is replaced whole.
            with open(os.path.join(mine, "budget.json")) as f:
                before = f.read()
            again = isu.report(dir=mine, trials=0, gnuplot="none")
            self.assertEqual(again["appendix"], "verification")  # the source's own inputs
            self.assertGreaterEqual(again["verified_records"], 973)
            with open(os.path.join(mine, "budget.json")) as f:
                self.assertNotEqual(f.read(), before)
            self.assertEqual(again["charts"], r["charts"])
            self.assertEqual(sorted(os.listdir(os.path.join(d, "py"))), ["rep"])

    def test_bad_input_names_the_keyword_and_leaves_no_folder(self):
        with tempfile.TemporaryDirectory() as d:
            other = os.path.join(d, "mine")
            os.mkdir(other)
            with open(os.path.join(other, "notes.txt"), "w") as f:
                f.write("not a report")
            with self.assertRaisesRegex(isu.InputError, "^dir: .*not an earlier isu report"):
                isu.report(dir=other, trials=0, gnuplot="none")
            with self.assertRaisesRegex(isu.InputError, "^trials: "):
                isu.report(dir=os.path.join(d, "r1"), trials=-1, gnuplot="none")
            with self.assertRaisesRegex(isu.InputError, "^pdf: needs headless Chromium"):
                isu.report(dir=os.path.join(d, "r2"), trials=0, pdf=True, chromium="no-such-chromium")
            with self.assertRaisesRegex(isu.InputError, "^appendix: \"some\" is not an appendix"):
                isu.report(dir=os.path.join(d, "r5"), trials=0, gnuplot="none", appendix="some")
            with self.assertRaisesRegex(isu.InputError, "^paper: \"a5\" is not a paper"):
                isu.report(dir=os.path.join(d, "r6"), trials=0, gnuplot="none", paper="a5")
            with self.assertRaisesRegex(isu.InputError, "^calibration: given without a log"):
                isu.report(dir=os.path.join(d, "r3"), trials=0, gnuplot="none", calibration="cal.json")
            with self.assertRaises(FileNotFoundError):
                isu.report(dir=os.path.join(d, "r4"), trials=0, gnuplot="none", log=os.path.join(d, "missing.csv"))
            self.assertEqual(sorted(os.listdir(d)), ["mine"])
            self.assertEqual(os.listdir(other), ["notes.txt"])

class RawLog(unittest.TestCase):
    def xsens(self):
        return dict(log_gyro=os.path.join(XSENS, "xsens_gyro.txt"), log_accel=os.path.join(XSENS, "xsens_acc.txt"),
                    log_format=XSENS_FORMAT)

    def test_calibrate_log_gives_the_command_lines_numbers_and_a_spec(self):
        c = isu.calibrate_log(**self.xsens(), gravity="9.81744 m/s^2")
        self.assertEqual(c["schema"], "isu.calibration/1")
        self.assertEqual(c["spec"]["schema"], "isu.instrument/1")
        self.assertEqual(c["accelerometer_covariance"].shape, (9, 9))
        self.assertEqual(c["gyro_covariance"].shape, (12, 12))
        # No spec, no prior to hold at; with one, it is named (the Xsens log sees every parameter).
        self.assertIsNone(c["prior_for_unseen"])
        self.assertEqual(c["held_at_prior"], [])
        with_spec = isu.calibrate_log(**self.xsens(), gravity=9.81744, spec=os.path.join(SOURCE, "cases", "instruments", "tactical-mems.json"))
        self.assertEqual(with_spec["prior_for_unseen"], "spec")
        if BINARY:
            j = cli_json("calibrate", "--log-gyro", self.xsens()["log_gyro"], "--log-accel", self.xsens()["log_accel"],
                         "--log-format", XSENS_FORMAT, "--gravity", "9.81744m/s^2")
            for p, q in zip(c["parameters"], j["parameters"]):
                self.assertEqual(p["name"], q["name"])
                self.assertAlmostEqual(p["estimate"], q["estimate"], delta=1e-12 * max(1.0, abs(q["estimate"])))
                self.assertAlmostEqual(p["one_sigma"], q["one_sigma"], delta=1e-9 * q["one_sigma"])

    def test_apply_calibration_turns_counts_into_units(self):
        c = isu.calibrate_log(**self.xsens(), gravity=9.81744)
        a = isu.apply_calibration(**self.xsens(), calibration=c)
        self.assertEqual(a["gyro"].shape, (len(a["t"]), 3))
        # At rest (the first 40 s) the calibrated accelerometers read gravity, the gyros almost nothing.
        rest = a["t"] < a["t"][0] + 40
        g = np.linalg.norm(a["accelerometer"][rest].mean(axis=0))
        self.assertAlmostEqual(g, 9.81744, delta=0.01)
        self.assertLess(np.linalg.norm(a["gyro"][rest].mean(axis=0)), 1e-3)

    def test_bad_input(self):
        with self.assertRaises(ValueError) as e:
            isu.budget(set=["gyro.bias=0.1deg/h", "gyro.bias=0.2deg/h"])
        self.assertIn("set twice", str(e.exception))
        with self.assertRaises(ValueError) as e:
            isu.calibrate_log(**self.xsens(), sigma_from="both")
        self.assertIn("sigma_from", str(e.exception))
        with self.assertRaises(ValueError) as e:
            isu.calibrate_log(log_gyro=self.xsens()["log_gyro"], log_accel=self.xsens()["log_gyro"])
        self.assertIn("same file", str(e.exception))
