"""Tests of the alm Python module: the LWPR learner on NumPy arrays, runs, and misuse (SSGP's: test_ssgp.py)."""
import gc
import json
import math
import os
import resource
import sys
import tempfile
import threading
import unittest

import numpy as np

import alm

CONFIGS = os.path.join(os.path.dirname(__file__), "..", "..", "configs")


def cross(x1, x2):
    return np.maximum(np.maximum(np.exp(-10 * x1 ** 2), np.exp(-50 * x2 ** 2)), 1.25 * np.exp(-5 * (x1 ** 2 + x2 ** 2)))


def cross_data(n, seed):
    rng = np.random.default_rng(seed)
    X = rng.uniform(-1, 1, size=(n, 2))
    Y = (cross(X[:, 0], X[:, 1]) + rng.uniform(-0.05, 0.05, n)).reshape(-1, 1)
    return X, Y


class LwprTest(unittest.TestCase):
    def test_learns_the_cross_and_batch_equals_single(self):
        X, Y = cross_data(8000, 1)
        a = alm.Lwpr(2, 1, init_D=50, init_alpha=250, w_gen=0.2)
        b = alm.Lwpr(2, 1, init_D=50, init_alpha=250, w_gen=0.2)
        pa = a.update_batch(X, Y)
        pb = np.array([b.update(x, y) for x, y in zip(X, Y)])
        np.testing.assert_array_equal(pa, pb)
        g = np.linspace(-1, 1, 41)
        G = np.array([[u, v] for v in g for u in g])
        truth = cross(G[:, 0], G[:, 1])
        Yp, C = a.predict_batch(G)
        self.assertEqual(Yp.shape, (41 * 41, 1))
        nmse = np.mean((Yp[:, 0] - truth) ** 2) / np.var(truth)
        self.assertLess(nmse, 0.06)
        for i in range(0, len(G), 97):
            y, c = a.predict(G[i])
            self.assertEqual(y[0], Yp[i, 0])
            self.assertEqual(c[0], C[i, 0])
        self.assertEqual(a.n_data, 8000)
        self.assertGreater(a.num_fields()[0], 10)

    def test_jacobian_matches_finite_differences(self):
        X, Y = cross_data(3000, 2)
        m = alm.Lwpr(2, 1, init_D=50)
        m.update_batch(X, Y)
        x = np.array([0.2, -0.1])
        y, J, c, Jc = m.jacobian(x, with_conf=True, cutoff=0.0)
        self.assertEqual(J.shape, (1, 2))
        for i in range(2):
            h = np.zeros(2)
            h[i] = 1e-6
            fd = (m.predict(x + h, cutoff=0.0)[0] - m.predict(x - h, cutoff=0.0)[0]) / 2e-6
            self.assertAlmostEqual(J[0, i], fd[0], places=4)

    def test_save_load_round_trips_and_fields_are_inspectable(self):
        X, Y = cross_data(2000, 3)
        m = alm.Lwpr(2, 1, init_D=30, meta=True)
        m.update_batch(X, Y)
        with tempfile.TemporaryDirectory() as d:
            for name in ("m.alm", "m.xml"):
                m.save(os.path.join(d, name))
                back = alm.Lwpr.load(os.path.join(d, name))
                np.testing.assert_array_equal(back.predict_batch(X[:200])[0], m.predict_batch(X[:200])[0])
            with self.assertRaises(FileNotFoundError):  # a missing file is that, not a ValueError
                alm.Lwpr.load(os.path.join(d, "missing.alm"))
            with open(os.path.join(d, "junk.alm"), "w") as f:
                f.write("not a model\n")
            with self.assertRaises(ValueError):
                alm.Lwpr.load(os.path.join(d, "junk.alm"))
        d = m.diagnostics()
        self.assertEqual(d["rejected_updates"], 0)
        self.assertEqual(d["conf_scale"].shape, (1,))
        self.assertGreater(d["var_y"][0], 0)
        fields = m.fields(0)
        self.assertEqual(len(fields), m.num_fields()[0])
        self.assertEqual(fields[0]["centre"].shape, (2,))
        self.assertEqual(fields[0]["metric"].shape, (2, 2))
        self.assertIn(fields[0]["pls_dim"], (1, 2))

    def test_misuse_raises_and_changes_nothing(self):
        m = alm.Lwpr(2, 1)
        m.update([0.1, 0.2], [1.0])
        before = m.predict([0.1, 0.2])
        for x, y in (([0.1], [1.0]), ([0.1, 0.2, 0.3], [1.0]), ([math.nan, 0.0], [1.0]), ([0.0, 0.0], [math.inf])):
            with self.assertRaises(ValueError):
                m.update(x, y)
        with self.assertRaises(ValueError):
            m.update_batch(np.zeros((3, 2)), np.zeros((2, 1)))
        bad = np.zeros((3, 2))
        bad[2, 1] = math.nan
        with self.assertRaises(ValueError):
            m.update_batch(bad, np.zeros((3, 1)))
        with self.assertRaises(ValueError):
            m.predict_batch(np.zeros((4, 3)))
        with self.assertRaises(ValueError):
            m.predict(np.zeros((2, 2)))
        self.assertEqual(m.n_data, 1)
        np.testing.assert_array_equal(m.predict([0.1, 0.2])[0], before[0])
        with self.assertRaises(ValueError):
            alm.Lwpr(2, 1, init_d=3)  # unknown parameter
        with self.assertRaises(ValueError):
            alm.Lwpr(2, 1, init_D=-1)
        with self.assertRaises(ValueError):
            alm.Lwpr(0, 1)
        # No silent casts, readable messages, no truncated paths
        for bad_x in (np.array([0.1 + 1j, 0.2]), np.array(["0.1", "0.2"]), [0.1, "a"]):
            with self.assertRaises(ValueError):
                m.update(bad_x, [1.0])
        with self.assertRaises(ValueError):
            m.predict_batch(np.zeros((3, 2), dtype=complex))
        self.assertEqual(m.n_data, 1)
        with self.assertRaisesRegex(ValueError, "init_D"):
            alm.Lwpr(2, 1, init_D=10 ** 400)
        with self.assertRaisesRegex(ValueError, "cutoff"):
            m.predict([0.1, 0.2], cutoff=float("nan"))
        with tempfile.TemporaryDirectory() as d:
            with self.assertRaisesRegex(ValueError, "NUL"):
                m.save(os.path.join(d, "out\0.xml"))
            self.assertEqual(os.listdir(d), [])

    def test_no_leaks_over_many_calls(self):
        m = alm.Lwpr(2, 1, init_D=50)
        X, Y = cross_data(500, 4)
        m.update_batch(X, Y)
        x = np.array([0.3, 0.3])
        refs = sys.getrefcount(x)
        for _ in range(20000):
            m.predict(x)
            m.jacobian(x, with_conf=True)
        self.assertEqual(sys.getrefcount(x), refs)
        gc.collect()
        rss0 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        for _ in range(200):
            m.predict_batch(X)
            try:
                m.update([math.nan, 0.0], [0.0])
            except ValueError:
                pass
        gc.collect()
        rss1 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        self.assertLess(rss1 - rss0, 20000)  # KiB: no growth beyond noise


class PythonFaceTest(unittest.TestCase):
    """What a Python user expects of a model and of a run directory."""

    def test_repr_params_help_and_one_dimensional_data(self):
        m = alm.Lwpr(1, 1, init_D=20, w_gen=0.3, meta=True)
        X = np.linspace(-1, 1, 200)
        m.update(np.array([0.5]), 1.0)  # one output: a number will do
        m.update_batch(X, np.sin(3 * X))  # one input and one output: (N,) will do
        self.assertRegex(repr(m), r"^alm\.Lwpr\(n_in=1, n_out=1, n_data=201, fields=\[\d+\]\)$")
        p = m.params
        self.assertEqual(p["init_D"].tolist(), [[20.0]])
        self.assertEqual(p["w_gen"], 0.3)
        self.assertIs(p["meta"], True)
        self.assertEqual(p["kernel"], "gaussian")
        self.assertIs(m.partial_fit(X[:5].reshape(-1, 1), np.sin(3 * X[:5])), m)
        for name in ("update", "update_batch", "predict", "predict_batch", "load", "save"):
            self.assertIn("(", getattr(alm.Lwpr, name).__doc__, name)  # says what it takes and returns
        self.assertIn("n_in", alm.Lwpr.__doc__)
        self.assertIn("shape", alm.Lwpr.__doc__.lower())
        with self.assertRaises(ValueError):
            alm.Lwpr(2, 1).update([0.1, 0.2], 1.0 * np.ones(2))

    def test_pickle_and_deepcopy_make_the_same_model_independent(self):
        import copy
        import pickle
        X, Y = cross_data(1500, 3)
        m = alm.Lwpr(2, 1, init_D=50, init_alpha=250, w_gen=0.2)
        m.update_batch(X, Y)
        G, _ = cross_data(100, 9)
        for other in (pickle.loads(pickle.dumps(m)), copy.deepcopy(m), copy.copy(m)):
            Yo, Co = other.predict_batch(G)
            Ym, Cm = m.predict_batch(G)
            self.assertTrue(np.array_equal(Yo, Ym))  # exact: the text format round-trips every double
            self.assertTrue(np.array_equal(Co, Cm))
            self.assertEqual(other.num_fields(), m.num_fields())
            other.update(X[0], Y[0])
            self.assertEqual(other.n_data, m.n_data + 1)  # independent
        with self.assertRaises(ValueError):
            pickle.loads(pickle.dumps(m).replace(b"n_in 2", b"n_in 9"))

    def test_load_run_and_python_worded_errors(self):
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "r")
            summary, _ = alm.run(os.path.join(CONFIGS, "particle.toml"), out, max_trials=1, max_steps=400)
            r = alm.load_run(out)
            self.assertTrue(r["complete"])
            self.assertIsNone(r["incomplete"])
            self.assertEqual(r["summary"]["samples_total"], summary["samples_total"])
            self.assertEqual(len(r["steps"]), summary["samples_total"])
            self.assertEqual(r["steps"]["mode"][0], "initial")
            self.assertEqual(r["trials"]["trial"].tolist(), [1])
            self.assertIn("[plant]", r["config"])
            self.assertIsNone(r["choices"])  # no adaptive curriculum
            self.assertEqual(alm.model_file(out), os.path.join(out, "model.alm"))
            self.assertIsNone(alm.model_file(d))  # not a run: no final model
            with self.assertRaises(FileExistsError):
                alm.run(os.path.join(CONFIGS, "particle.toml"), out)
            with self.assertRaises(FileNotFoundError):
                alm.run(os.path.join(d, "missing.toml"), os.path.join(d, "x"))
            with self.assertRaises(FileNotFoundError):
                alm.load_run(os.path.join(d, "missing"))
            with self.assertRaises(ValueError):
                alm.load_run(d)
            with self.assertRaises(FileNotFoundError):
                alm.Lwpr.load(os.path.join(d, "missing.alm"))
            with self.assertRaises(ValueError) as e:
                alm.run(os.path.join(CONFIGS, "particle.toml"), os.path.join(d, "bad"), plant__mass=-1.0)
            self.assertIn("keyword argument plant__mass", str(e.exception))
            self.assertNotIn("--set", str(e.exception))
            with self.assertRaises(ValueError) as e:
                alm.run({"theta": -1.0}, os.path.join(d, "bad2"))
            self.assertIn("config['theta']", str(e.exception))


class RunTest(unittest.TestCase):
    def test_run_and_load_run_give_one_type(self):
        with tempfile.TemporaryDirectory() as d:
            run = alm.run(os.path.join(CONFIGS, "particle.toml"), os.path.join(d, "r"), seed=2, explore__cloud_size=50)
            self.assertIsInstance(run, alm.Run)
            summary, steps = run  # as older code unpacks it
            self.assertTrue(summary["complete"])
            self.assertEqual(summary["seed"], 2)
            self.assertEqual(len(steps["q0"]), summary["samples_total"])
            self.assertIn("mode", steps.dtype.names)
            again = alm.load_run(os.path.join(d, "r"))
            self.assertIsInstance(again, alm.Run)
            self.assertEqual(again.steps.dtype, run.steps.dtype)
            self.assertEqual(again.steps.tobytes(), run.steps.tobytes())  # bit for bit (nan where a step has no value)
            self.assertEqual(run.settings["explore"]["cloud_size"], 50)
            self.assertEqual(again.keys(), ["summary", "complete", "incomplete", "config", "trials", "steps", "choices"])
            with self.assertRaises(KeyError):
                again["nothing"]
            with open(os.path.join(d, "r", "summary.json")) as f:
                self.assertEqual(json.load(f)["samples_total"], summary["samples_total"])
            with self.assertRaises(ValueError):
                alm.run(os.path.join(CONFIGS, "particle.toml"), os.path.join(d, "bad"), theta=0)
            with self.assertRaises(ValueError):
                alm.run(os.path.join(CONFIGS, "particle.toml"), os.path.join(d, "bad2"), no_such_key=1)
            summary2, _ = alm.run({"task": "particle", "seed": 4}, os.path.join(d, "dict"))
            self.assertEqual(summary2["seed"], 4)

    def test_threads_may_update_and_predict_at_once(self):
        """One thread learns while three predict, query and save: before the
        binding took a reader-writer lock this crashed the interpreter in 5 of 8 tries."""
        for attempt in range(2):
            # narrow fields: thousands of them, so the field arrays grow (and move) while others read
            m = alm.Lwpr(2, 1, init_D=3000, w_gen=0.2)
            X, Y = cross_data(8000, 20 + attempt)
            G, _ = cross_data(500, 99)
            m.update_batch(X[:200], Y[:200])
            errors, done = [], threading.Event()

            def learn():
                try:
                    for i in range(200, 8000, 200):
                        m.update_batch(X[i:i + 200], Y[i:i + 200])
                        m.update(X[i], Y[i])
                except Exception as e:  # noqa: BLE001 - reported below
                    errors.append(e)
                finally:
                    done.set()

            def ask(k):
                try:
                    with tempfile.TemporaryDirectory() as d:
                        while not done.is_set():
                            Yp, C = m.predict_batch(G)
                            if not np.all(np.isfinite(Yp)) or np.any(np.isnan(C)):
                                errors.append(AssertionError("a prediction is not finite"))
                            m.predict(G[k]); m.jacobian(G[k], with_conf=True); m.fields(0); m.diagnostics()
                            m.num_fields(); m.n_data
                            m.save(os.path.join(d, f"m{k}.alm"))
                except Exception as e:  # noqa: BLE001 - reported below
                    errors.append(e)

            threads = [threading.Thread(target=learn)] + [threading.Thread(target=ask, args=(k,)) for k in range(3)]
            for t in threads:
                t.start()
            for t in threads:
                t.join()
            self.assertEqual(errors, [])
            self.assertEqual(m.n_data, 200 + 39 * 201)
            self.assertGreater(m.num_fields()[0], 1000)


class OneDefinitionTest(unittest.TestCase):
    """Python's scores and figures use the C++ definitions: nMSE (thesis eq. 5.2), the learning
    curve of Fig. 5.3b, and steps.csv's reader."""

    def test_nmse_is_equation_5_2_computed_by_hand(self):
        rng = np.random.default_rng(4)
        truth = rng.normal(size=(500, 3)) * [1.0, 10.0, 0.1]
        pred = truth + rng.normal(scale=0.05, size=truth.shape)
        by_hand = np.mean(np.sum((truth - pred) ** 2, axis=0) / (len(truth) * np.var(truth, axis=0)))
        self.assertAlmostEqual(alm.nmse(truth, pred), by_hand, delta=1e-12 * by_hand)
        self.assertAlmostEqual(alm.nmse(truth[:, 0], pred[:, 0]), np.sum((truth[:, 0] - pred[:, 0]) ** 2) / (500 * np.var(truth[:, 0])), places=12)
        self.assertTrue(math.isnan(alm.nmse(np.ones(10), np.zeros(10))))  # a truth that does not vary
        with self.assertRaises(ValueError):
            alm.nmse(truth, pred[:, :2])

    def test_the_learning_curve_agrees_with_a_computation_by_hand(self):
        sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
        import alm_figures

        rng = np.random.default_rng(5)
        n, window = 3000, 200
        truth = np.sin(np.linspace(0, 20, n)) * 5
        pred = truth + rng.normal(scale=np.linspace(2, 0.01, n))
        pred[rng.random(n) < 0.1] = np.nan  # steps without a prediction do not count
        curve = alm_figures.running_nmse(pred, truth, window)
        var = np.var(truth)
        for i in (window, window + 1, 1234, 2 * window, n - 1):
            w = slice(i - window + 1, i + 1)
            e = (pred[w] - truth[w]) ** 2
            e = e[np.isfinite(e)]
            self.assertAlmostEqual(curve[i], np.mean(e) / var, delta=1e-9 * curve[i])
        self.assertTrue(np.all(np.isnan(curve[:window])))
        with self.assertRaises(ValueError):
            alm.running_nmse(truth, pred, 0)

    def test_steps_csv_is_read_by_the_runs_reader_and_a_damaged_row_names_its_line(self):
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "r")
            summary, _ = alm.run(os.path.join(CONFIGS, "particle.toml"), out, max_trials=1, max_steps=300)
            steps = alm.read_steps(os.path.join(out, "steps.csv"))
            self.assertEqual(len(steps), summary["samples_total"])
            self.assertEqual(steps["step"].dtype, np.int64)
            self.assertEqual(set(steps["mode"]) - {"initial", "controlled", "exploring"}, set())
            self.assertEqual(int(np.sum(steps["trusted"])), summary["trusted_steps"])
            with open(os.path.join(out, "steps.csv")) as f:
                lines = f.read().splitlines()
            lines[5] = lines[5].replace(",", ",x", 1)
            with open(os.path.join(out, "steps.csv"), "w") as f:
                f.write("\n".join(lines) + "\n")
            with self.assertRaises(ValueError) as e:
                alm.read_steps(os.path.join(out, "steps.csv"))
            self.assertIn("steps.csv:6: column trial", str(e.exception))
            with self.assertRaises(alm.DamagedRun) as e:  # the manifest names the file first
                alm.load_run(out)
            self.assertIn("steps.csv: ", str(e.exception))
            with self.assertRaises(ValueError) as e:  # read as it is, the reader names the line
                alm.load_run(out, verify=False)
            self.assertIn("steps.csv:6:", str(e.exception))
            with self.assertRaises(FileNotFoundError):
                alm.read_steps(os.path.join(d, "none.csv"))


if __name__ == "__main__":
    unittest.main()
