"""Tests of the Python module `bridgepound` (ctest: python_module).

Run by ctest with PYTHONPATH set to the module's build folder and two variables:
BRIDGEPOUND_CLI (the built command line) and BRIDGEPOUND_EXAMPLE (the example bridge file).
By hand:
    cd python/tests && PYTHONPATH=../../build/python BRIDGEPOUND_CLI=../../build/bridgepound \
        BRIDGEPOUND_EXAMPLE=../../examples/two-span-overcrossing.toml /usr/bin/python3 -m unittest -v
"""

import csv
import json
import math
import os
import subprocess
import tempfile
import unittest

import numpy as np

import bridgepound as bp

CLI = os.environ.get("BRIDGEPOUND_CLI", "")
EXAMPLE = os.environ.get("BRIDGEPOUND_EXAMPLE", "")
REL = 1e-12

# The example bridge as keyword arguments (examples/two-span-overcrossing.toml).
EXAMPLE_KWARGS = dict(
    title="Two-span overcrossing (illustrative values)",
    deck_mass=8.0e5,
    pier_stiffness=4.93e7,
    pier_damping_ratio=0.05,
    gap=0.025,
    abutment_stiffness=1.5e8,
    abutment_mass=2.0e5,
    restitution=0.6,
    motion="builtin:synthetic",
    scale=1.0,
    duration=10.0,
    dt=0.005,
)


def close(a, b, rel=REL):
    return a == b or abs(a - b) <= rel * max(abs(a), abs(b))


class Base(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        if not CLI or not os.path.exists(CLI):
            raise unittest.SkipTest("BRIDGEPOUND_CLI is not set to the built command line")
        if not EXAMPLE or not os.path.exists(EXAMPLE):
            raise unittest.SkipTest("BRIDGEPOUND_EXAMPLE is not set to the example bridge file")
        cls.tmp = tempfile.TemporaryDirectory(prefix="bridgepound-py-")

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def cli(self, *args, expect=0):
        p = subprocess.run([CLI, *args], capture_output=True, text=True)
        self.assertEqual(p.returncode, expect, f"{args}: {p.stdout}\n{p.stderr}")
        return p

    def assert_same(self, a, b, path="", skip=()):
        """a and b equal: the same keys, strings and integers, numbers to 1e-12 relative."""
        if isinstance(a, dict):
            self.assertIsInstance(b, dict, path)
            self.assertEqual(sorted(set(a) - set(skip)), sorted(set(b) - set(skip)), path)
            for k in a:
                if k not in skip:
                    self.assert_same(a[k], b[k], f"{path}.{k}")
        elif isinstance(a, list):
            self.assertIsInstance(b, list, path)
            self.assertEqual(len(a), len(b), path)
            for i, (x, y) in enumerate(zip(a, b)):
                self.assert_same(x, y, f"{path}[{i}]")
        elif isinstance(a, bool) or isinstance(a, str) or a is None:
            self.assertEqual(a, b, path)
        elif isinstance(a, (int, float)):
            self.assertIsInstance(b, (int, float), path)
            self.assertTrue(close(a, b), f"{path}: {a} != {b}")
        else:
            self.fail(f"{path}: unexpected {type(a)}")

    def read_csv(self, file):
        with open(file, newline="") as f:
            rows = list(csv.reader(f))
        return rows[0], rows[1:]


class SameAsCommandLine(Base):
    """The module's results equal the command line's for the same inputs."""

    def run_both(self, model, sets=(), name=None):
        out = os.path.join(self.tmp.name, name or f"model{model}")
        args = ["run", EXAMPLE, "--model", str(model), "--out", out]
        for s in sets:
            args += ["--set", s]
        self.cli(*args)
        with open(os.path.join(out, "summary.json")) as f:
            cli_summary = json.load(f)
        r = bp.run(bp.load_bridge(EXAMPLE, set=list(sets)), model)
        return out, cli_summary, r

    def test_model2_summary_history_and_events_equal_the_command_lines(self):
        out, cli_summary, r = self.run_both(2)
        self.assertEqual(r["model"], "classical-impact")
        self.assert_same(cli_summary, r["summary"], "summary")
        self.assertGreater(r["summary"]["impacts"]["count"], 0)
        # history.csv, column by column.
        header, rows = self.read_csv(os.path.join(out, "history.csv"))
        self.assertEqual(set(header), set(r["history"]))
        for j, name in enumerate(header):
            col = r["history"][name]
            self.assertEqual(col.shape, (len(rows),), name)
            for i, row in enumerate(rows):
                self.assertTrue(close(float(row[j]), float(col[i])), f"{name}[{i}]: {row[j]} != {col[i]}")
        # events.csv, row by row.
        header, rows = self.read_csv(os.path.join(out, "events.csv"))
        self.assertEqual(len(rows), len(r["events"]))
        for row, ev in zip(rows, r["events"]):
            for name, text in zip(header, row):
                if name in ("side", "kind"):
                    self.assertEqual(text, ev[name])
                else:
                    self.assertTrue(close(float(text), ev[name]), f"{name}: {text} != {ev[name]}")

    def test_models_1_and_3_equal_the_command_lines(self):
        for model, sets in ((1, ()), (3, ("abutments.equivalent_damping=2.0e6", "motion.duration=6"))):
            with self.subTest(model=model):
                _, cli_summary, r = self.run_both(model, sets, name=f"model{model}-sets")
                self.assert_same(cli_summary, r["summary"], "summary")

    def test_a_contact_law_equals_the_command_lines(self):
        out = os.path.join(self.tmp.name, "hertzdamp")
        self.cli("run", EXAMPLE, "--model", "2", "--contact", "hertzdamp", "--set", "motion.duration=4",
                 "--out", out, "--no-history")
        with open(os.path.join(out, "summary.json")) as f:
            cli_summary = json.load(f)
        r = bp.run(bp.load_bridge(EXAMPLE, set=["motion.duration=4"]), 2, history=False, contact="hertzdamp")
        self.assertEqual(r["contact"], "hertzdamp")
        for summary in (cli_summary, r["summary"]):
            del summary["contact"]["wall_time_s"]  # (the run's own time)
        self.assert_same(cli_summary, r["summary"], "summary")
        self.assertEqual(bp.run(bp.load_bridge(EXAMPLE), 1, history=False)["contact"], "classical")
        with self.assertRaises(bp.InputError):
            bp.run(bp.load_bridge(EXAMPLE), 1, contact="hertz")  # model 1 has no contact law
        with self.assertRaises(bp.InputError):
            bp.run(bp.load_bridge(EXAMPLE), 2, contact="rubber")

    def test_calibration_equals_the_command_lines(self):
        out = os.path.join(self.tmp.name, "calibration")
        self.cli("calibrate", EXAMPLE, "--out", out)
        with open(os.path.join(out, "calibration.json")) as f:
            cli_cal = json.load(f)
        c = bp.calibrate(bp.load_bridge(EXAMPLE))
        self.assert_same(cli_cal, c, "calibration", skip=("model2", "model3"))
        self.assertEqual(c["reached"], len(c["roots"]) > 0)
        for m in ("model2", "model3"):
            with open(os.path.join(out, m, "summary.json")) as f:
                self.assert_same(json.load(f), c[m]["summary"], f"{m}.summary")
            self.assertIsNotNone(c[m]["history"])

    def test_calibration_for_several_restitutions_equals_the_command_lines(self):
        out = os.path.join(self.tmp.name, "calibration-e")
        self.cli("calibrate", EXAMPLE, "--restitution", "0.4,0.8", "--duration", "5", "--out", out)
        cs = bp.calibrate(bp.load_bridge(EXAMPLE, set=["motion.duration=5"]), [0.4, 0.8])
        self.assertEqual(len(cs), 2)
        for e, c in zip(("0.40", "0.80"), cs):
            with open(os.path.join(out, "e" + e, "calibration.json")) as f:
                self.assert_same(json.load(f), c, "e" + e, skip=("model2", "model3"))
        self.assertEqual(cs[0]["restitution"], {"left": 0.4, "right": 0.4})


class KeywordBridges(Base):
    def test_keywords_give_the_example_bridge(self):
        a = bp.run(bp.load_bridge(EXAMPLE), 2, history=False)["summary"]
        b = bp.run(bp.bridge(**EXAMPLE_KWARGS), 2, history=False)["summary"]
        self.assert_same(a, b, "summary", skip=("bridge_file", "bridge"))  # (origins differ)
        self.assertEqual(b["bridge_file"], "bridgepound.bridge()")

    def test_units_sides_and_set(self):
        kw = dict(EXAMPLE_KWARGS, gap="25 mm", duration=4)
        b = bp.bridge(**kw, left_gap=0.03, right_restitution=0.5, set=["abutments.right.mass=1.5e5"])
        d = b.to_dict()
        self.assertTrue(close(d["right"]["gap_m"], 0.025))
        self.assertEqual(d["left"]["gap_m"], 0.03)
        self.assertEqual(d["right"]["restitution"], 0.5)
        self.assertEqual(d["left"]["restitution"], 0.6)
        self.assertEqual(d["right"]["mass_kg"], 1.5e5)
        self.assertEqual(d["duration_s"], 4.0)
        # NumPy scalars are numbers too.
        d = bp.bridge(**dict(EXAMPLE_KWARGS, deck_mass=np.float64(8.0e5), output_stride=np.int64(2))).to_dict()
        self.assertEqual((d["deck_mass_kg"], d["output_stride"]), (8.0e5, 2))
        # None leaves a keyword out.
        self.assertIsNone(bp.bridge(**dict(EXAMPLE_KWARGS, restitution=None)).to_dict()["left"]["restitution"])

    def test_a_yielding_pier(self):
        kw = dict(EXAMPLE_KWARGS, pier_law="bilinear", pier_yield_displacement="1 in", pier_post_yield_ratio=0.02,
                  scale=2, duration=5)
        b = bp.bridge(**kw)
        d = b.to_dict()
        self.assertEqual(d["pier_law"], "bilinear")
        self.assertTrue(close(d["pier_yield_force_N"], 4.93e7 * 0.0254))
        s = bp.run(b, 1, history=False)["summary"]
        self.assertGreater(s["pier"]["ductility"], 1.0)
        self.assertGreater(s["energy"]["plastic_J"], 0.0)
        self.assertTrue(close(s["pier"]["plastic_work_J"], s["energy"]["plastic_J"]))
        c = bp.bridge(**dict(EXAMPLE_KWARGS, abutment_stiffness=None, backfill="caltrans-sdc-2.0",
                             backwall_width="40 ft", backwall_height="6 ft", left_skew=30, duration=5))
        d = c.to_dict()
        self.assertTrue(close(d["right"]["stiffness_N_m"], 2120 * 4448.2216152605 / 0.0254))
        self.assertLess(d["left"]["stiffness_N_m"], d["right"]["stiffness_N_m"])
        with self.assertRaises(bp.InputError) as cm:
            bp.bridge(**dict(EXAMPLE_KWARGS, pier_yield_force=1e6))  # the elastic law: it could not take effect
        self.assertIn("pier.yield_force", str(cm.exception))


class Errors(Base):
    def write(self, name, text):
        path = os.path.join(self.tmp.name, name)
        with open(path, "w") as f:
            f.write(text)
        return path

    def example_with(self, old, new):
        with open(EXAMPLE) as f:
            text = f.read()
        self.assertIn(old, text)
        return text.replace(old, new, 1)

    def test_exception_classes(self):
        self.assertTrue(issubclass(bp.InputError, ValueError))
        self.assertTrue(issubclass(bp.NumericalError, RuntimeError))

    def test_bad_value_in_a_file_names_file_line_and_key(self):
        text = self.example_with("gap = 0.025 ", "gap = -0.025")
        line = next(i for i, l in enumerate(text.splitlines(), 1) if l.startswith("gap = -0.025"))
        path = self.write("bad-gap.toml", text)
        with self.assertRaises(bp.InputError) as cm:
            bp.load_bridge(path)
        e = cm.exception
        self.assertIn(f"{path}:{line}:", str(e))
        self.assertIn("abutments.gap", str(e))
        self.assertIn("-0.025", str(e))
        self.assertEqual((e.file, e.line, e.key, e.value), (path, line, "abutments.gap", "-0.025"))
        # The command line's message, word for word.
        p = self.cli("run", path, "--model", "1", "--out", os.path.join(self.tmp.name, "never"), expect=2)
        self.assertIn(f"error: {e}\n", p.stderr)

    def test_unknown_key_in_a_file(self):
        path = self.write("unknown.toml", self.example_with("[deck]\n", "[deck]\nweight = 3\n"))
        with self.assertRaises(bp.InputError) as cm:
            bp.load_bridge(path)
        self.assertIn(path, str(cm.exception))
        self.assertIn("deck.weight", str(cm.exception))

    def test_bad_set_is_the_command_lines_message(self):
        with self.assertRaises(bp.InputError) as cm:
            bp.load_bridge(EXAMPLE, set=["abutments.gap=-1"])
        self.assertIn("--set abutments.gap=-1", str(cm.exception))
        self.assertIn("abutments.gap", str(cm.exception))
        p = self.cli("run", EXAMPLE, "--model", "1", "--set", "abutments.gap=-1",
                     "--out", os.path.join(self.tmp.name, "never"), expect=2)
        self.assertIn(f"error: {cm.exception}\n", p.stderr)

    def test_missing_file(self):
        path = os.path.join(self.tmp.name, "no-such-bridge.toml")
        with self.assertRaises(bp.InputError) as cm:
            bp.load_bridge(path)
        self.assertIn(path, str(cm.exception))

    def test_keyword_errors(self):
        with self.assertRaises(bp.InputError) as cm:
            bp.bridge(**dict(EXAMPLE_KWARGS, deck_mass=-5))
        self.assertIn("bridge(deck_mass=-5)", str(cm.exception))
        self.assertIn("deck.mass", str(cm.exception))
        with self.assertRaises(bp.InputError) as cm:
            bp.bridge(**EXAMPLE_KWARGS, gapp=0.03)
        self.assertIn("gapp", str(cm.exception))
        with self.assertRaises(bp.InputError) as cm:
            bp.bridge(deck_mass=8e5)
        self.assertIn("pier.stiffness", str(cm.exception))
        self.assertIn("pier_stiffness", str(cm.exception))
        with self.assertRaises(bp.InputError) as cm:
            bp.bridge(**dict(EXAMPLE_KWARGS, gap="25 furlongs"))
        self.assertIn("abutments.gap", str(cm.exception))
        with self.assertRaises(bp.InputError) as cm:
            bp.bridge(**dict(EXAMPLE_KWARGS, integrator="euler"))
        self.assertIn("analysis.integrator", str(cm.exception))
        with self.assertRaises(ValueError):  # InputError is a ValueError
            bp.bridge(**dict(EXAMPLE_KWARGS, restitution=1.5))

    def test_missing_record_and_model_needs(self):
        b = bp.bridge(**dict(EXAMPLE_KWARGS, motion="no-such-record.at2"))
        with self.assertRaises(bp.InputError) as cm:
            bp.run(b, 1)
        self.assertIn("no-such-record.at2", str(cm.exception))
        with self.assertRaises(bp.InputError) as cm:
            bp.run(bp.bridge(**dict(EXAMPLE_KWARGS, abutment_mass=None)), 2)
        self.assertIn("mass", str(cm.exception))

    def test_bad_arguments(self):
        b = bp.load_bridge(EXAMPLE)
        with self.assertRaises(bp.InputError) as cm:
            bp.run(b, 7)
        self.assertIn("model", str(cm.exception))
        with self.assertRaises(bp.InputError):
            bp.calibrate(b, 1.5)
        with self.assertRaises(bp.InputError):
            bp.calibrate(b, scan_points=2)


class Histories(Base):
    def check(self, r, model, rows):
        h = r["history"]
        names = {"t_s", "deck_x_m", "deck_v_m_s", "deck_energy_J", "input_J", "kinetic_J", "strain_J",
                 "damping_J", "impact_dissipated_J", "deck_impact_loss_J", "equivalent_damper_J",
                 "balance_residual_J"}
        if model == 2:
            names |= {"abut_left_x_m", "abut_left_v_m_s", "abut_right_x_m", "abut_right_v_m_s"}
        self.assertEqual(set(h), names)
        for name, a in h.items():
            self.assertIsInstance(a, np.ndarray, name)
            self.assertEqual(a.dtype, np.float64, name)
            self.assertEqual(a.shape, (rows,), name)
        self.assertEqual(h["t_s"][0], 0.0)
        self.assertTrue(close(h["t_s"][-1], r["summary"]["duration_s"], 1e-9))
        self.assertTrue(np.all(np.diff(h["t_s"]) > 0))
        # The summary's peak is over every step; the history holds every stride-th.
        peak = r["summary"]["deck"]["peak_abs_displacement_m"]
        self.assertLessEqual(np.max(np.abs(h["deck_x_m"])), peak * (1 + 1e-12))
        self.assertGreater(np.max(np.abs(h["deck_x_m"])), 0.9 * peak)

    def test_shapes(self):
        b = bp.load_bridge(EXAMPLE)  # 10 s at dt = 0.005 s: 2001 rows
        for model in (1, 2):
            with self.subTest(model=model):
                self.check(bp.run(b, model), model, 2001)
        b = bp.load_bridge(EXAMPLE, set=["analysis.output_stride=10", "abutments.equivalent_damping=2e6"])
        self.check(bp.run(b, "equivalent-damper"), 3, 201)

    def test_events(self):
        r = bp.run(bp.load_bridge(EXAMPLE), 2)
        impacts = [e for e in r["events"] if e["kind"] == "impact"]
        self.assertEqual(len(impacts), r["summary"]["impacts"]["count"])
        for e in r["events"]:
            self.assertIn(e["side"], ("left", "right"))
            self.assertIsInstance(e["abut_v_before_m_s"], float)
        r1 = bp.run(bp.load_bridge(EXAMPLE), 1)
        closes = [e for e in r1["events"] if e["kind"] == "close"]
        self.assertEqual(len(closes), r1["summary"]["closures"]["left"] + r1["summary"]["closures"]["right"])
        self.assertTrue(all(e["abut_v_before_m_s"] is None for e in r1["events"]))

    def test_no_history(self):
        r = bp.run(bp.load_bridge(EXAMPLE), 2, history=False)
        self.assertIsNone(r["history"])
        self.assertTrue(math.isfinite(r["summary"]["deck"]["peak_abs_displacement_m"]))


if __name__ == "__main__":
    unittest.main()


class Interrupts(unittest.TestCase):
    """Ctrl-C during a long call raises KeyboardInterrupt once the analysis has stopped."""

    def test_ctrl_c_stops_a_long_run(self):
        import signal
        import sys
        import time
        code = (
            "import sys, time, bridgepound as bp\n"
            f"b = bp.load_bridge({EXAMPLE!r}, set=['motion.source=builtin:sine?duration=1000&dt=0.0002',"
            " 'analysis.dt=0.0002', 'motion.duration=1000'])\n"
            "print('started', flush=True)\n"
            "t0 = time.monotonic()\n"
            "try:\n"
            "    bp.run(b, 2)\n"
            "    print('finished', flush=True)\n"
            "except KeyboardInterrupt:\n"
            "    print('interrupted after %.2f s' % (time.monotonic() - t0), flush=True)\n"
            "    r = bp.run(bp.load_bridge(" + repr(EXAMPLE) + ", set=['motion.duration=1']), 1, history=False)\n"
            "    print('and runs again:', r['summary']['deck']['peak_abs_displacement_m'] > 0, flush=True)\n")
        p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True,
                             env=dict(os.environ))
        self.assertEqual(p.stdout.readline().strip(), "started")
        time.sleep(0.5)
        sent = time.monotonic()
        p.send_signal(signal.SIGINT)
        out, _ = p.communicate(timeout=30)
        waited = time.monotonic() - sent
        self.assertIn("interrupted after", out)
        self.assertIn("and runs again: True", out, "the stop request is withdrawn afterwards")
        self.assertLess(waited, 5.0)
