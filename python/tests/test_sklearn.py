"""Tests of alm.sklearn: LwprRegressor and SsgpRegressor pass scikit-learn's own estimator checks,
work in Pipeline, GridSearchCV and cross_val_score, take multi-output targets, learn exactly as
the learners they wrap, pickle, and have the learners' defaults."""
import pickle
import unittest
import warnings

import numpy as np
from sklearn.base import clone
from unittest import SkipTest
from sklearn.model_selection import GridSearchCV, KFold, cross_val_score
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import StandardScaler
from sklearn.utils.estimator_checks import check_estimator

import alm
from alm.sklearn import LwprRegressor, SsgpRegressor


def arm_data(n, seed):
    """Inverse dynamics of a planar two-link arm (unit masses and lengths, point masses at the
    tips, gravity along -y): tau = M(q) qdd + C(q, qd) qd + g(q), inputs (q, qd, qdd)."""
    rng = np.random.default_rng(seed)
    q = rng.uniform(-1.5, 1.5, size=(n, 2))
    qd = rng.uniform(-2, 2, size=(n, 2))
    qdd = rng.uniform(-4, 4, size=(n, 2))
    c2, s2 = np.cos(q[:, 1]), np.sin(q[:, 1])
    m11 = 3 + 2 * c2
    m12 = 1 + c2
    h = s2 * (2 * qd[:, 0] * qd[:, 1] + qd[:, 1] ** 2)
    g1 = 9.81 * (2 * np.cos(q[:, 0]) + np.cos(q[:, 0] + q[:, 1]))
    g2 = 9.81 * np.cos(q[:, 0] + q[:, 1])
    tau1 = m11 * qdd[:, 0] + m12 * qdd[:, 1] - h + g1
    tau2 = m12 * qdd[:, 0] + qdd[:, 1] + s2 * qd[:, 0] ** 2 + g2
    return np.hstack([q, qd, qdd]), np.stack([tau1, tau2], axis=1)


def small_ssgp(**kw):
    return SsgpRegressor(features=100, init_samples=50, refit_until=200, **kw)


class EstimatorChecks(unittest.TestCase):
    def run_checks(self, estimator):
        failed, ran = [], 0
        for est, check in check_estimator(estimator, generate_only=True):
            name = getattr(check, "func", check).__name__
            try:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    check(est)
                ran += 1
            except SkipTest:
                pass
            except Exception as e:  # every other outcome is a failure, reported by name
                failed.append(f"{name}: {e!r}"[:400])
        self.assertEqual(failed, [])
        self.assertGreater(ran, 30)

    def test_lwpr_passes_check_estimator(self):
        self.run_checks(LwprRegressor())

    def test_ssgp_passes_check_estimator(self):
        self.run_checks(SsgpRegressor(features=50, init_samples=10))


class InScikitLearn(unittest.TestCase):
    def setUp(self):
        self.X, self.Y = arm_data(3000, 1)
        self.Xt, self.Yt = arm_data(1000, 2)

    # One pass over 3,000 states drawn at random in six dimensions (measured: R^2 0.69 for LWPR,
    # whose local models need the data close together, 0.999 for SSGP).
    def test_a_pipeline_learns_the_arm(self):
        for est, least in ((LwprRegressor(init_D=1.0), 0.5), (small_ssgp(), 0.95)):
            model = make_pipeline(StandardScaler(), est).fit(self.X, self.Y)
            self.assertGreater(model.score(self.Xt, self.Yt), least, type(est).__name__)
            y, s = model.predict(self.Xt, return_std=True)
            self.assertEqual(s.shape, y.shape)
            self.assertTrue(np.all(s > 0))

    def test_grid_search_and_cross_validation(self):
        search = GridSearchCV(make_pipeline(StandardScaler(), LwprRegressor()), {"lwprregressor__init_D": [0.3, 1.0, 25.0]}, cv=3)
        search.fit(self.X, self.Y[:, 0])
        # the library's default (fields a fifth of a standardised unit wide) is the worst of the three here
        self.assertIn(search.best_params_["lwprregressor__init_D"], (0.3, 1.0))
        self.assertGreater(search.best_score_, 0.5)
        scores = cross_val_score(make_pipeline(StandardScaler(), small_ssgp()), self.X, self.Y, cv=KFold(3))
        self.assertEqual(len(scores), 3)
        self.assertTrue(np.all(scores > 0.8), scores)

    def test_multi_output_and_return_std_are_the_learners_own(self):
        for est, raw in ((LwprRegressor(init_D=1.0, w_gen=0.2), alm.Lwpr(6, 2, init_D=1.0, w_gen=0.2)),
                         (small_ssgp(), alm.Ssgp(6, 2, features=100, init_samples=50, refit_until=200))):
            est.fit(self.X, self.Y)
            raw.update_batch(self.X, self.Y)
            y, s = est.predict(self.Xt, return_std=True)
            ry, rs = raw.predict_batch(self.Xt)
            self.assertEqual(y.shape, (1000, 2))
            np.testing.assert_array_equal(y, ry)
            np.testing.assert_array_equal(s, rs)
            np.testing.assert_array_equal(est.predict(self.Xt), y)
            one = clone(est).fit(self.X, self.Y[:, 1])
            y1, s1 = one.predict(self.Xt, return_std=True)
            self.assertEqual(y1.shape, (1000,))
            self.assertEqual(s1.shape, (1000,))

    def test_partial_fit_goes_on_where_fit_stopped(self):
        for make in (lambda: LwprRegressor(init_D=1.0), small_ssgp):
            whole = make().fit(self.X, self.Y)
            parts = make().partial_fit(self.X[:1200], self.Y[:1200]).partial_fit(self.X[1200:], self.Y[1200:])
            np.testing.assert_array_equal(whole.predict(self.Xt), parts.predict(self.Xt))
            refit = whole.fit(self.X[:1200], self.Y[:1200])  # fit starts afresh
            np.testing.assert_array_equal(refit.predict(self.Xt), make().fit(self.X[:1200], self.Y[:1200]).predict(self.Xt))
            with self.assertRaises(ValueError):
                parts.partial_fit(self.X[:10, :5], self.Y[:10])
            with self.assertRaises(ValueError):
                parts.partial_fit(self.X[:10], self.Y[:10, 0])

    def test_pickle_and_clone(self):
        for est in (LwprRegressor(init_D=1.0), small_ssgp()):
            est.fit(self.X, self.Y)
            back = pickle.loads(pickle.dumps(est))
            np.testing.assert_array_equal(back.predict(self.Xt), est.predict(self.Xt))
            back.partial_fit(self.Xt[:100], self.Yt[:100])
            est.partial_fit(self.Xt[:100], self.Yt[:100])
            np.testing.assert_array_equal(back.predict(self.Xt), est.predict(self.Xt))
            c = clone(est)
            self.assertEqual(c.get_params(), est.get_params())
            self.assertFalse(hasattr(c, "model_"))


class Parameters(unittest.TestCase):
    def test_defaults_are_the_learners(self):
        for est, raw in ((LwprRegressor(), alm.Lwpr(3, 1)), (SsgpRegressor(), alm.Ssgp(3, 1))):
            theirs = raw.params
            renamed = type(est)._renamed
            mine = {renamed.get(k, k): v for k, v in est.get_params().items() if k not in type(est)._not_learner}
            self.assertEqual(sorted(mine), sorted(theirs), type(est).__name__)
            for k, v in mine.items():
                if v is None:  # the learner's own, which depends on the data
                    continue
                expected = np.asarray(theirs[k], dtype=float) if not isinstance(theirs[k], str) else theirs[k]
                if k in ("init_D",):
                    expected = expected[0, 0]  # a number: that times the identity
                if k in ("init_alpha",):
                    expected = expected[0, 0]
                if isinstance(v, str):
                    self.assertEqual(v, expected, k)
                else:
                    np.testing.assert_array_equal(np.asarray(v, dtype=float), expected, err_msg=k)

    def test_parameters_reach_the_learner_and_bad_ones_are_refused(self):
        X, Y = arm_data(200, 3)
        m = LwprRegressor(w_gen=0.2, norm_in=[1, 1, 3, 3, 10, 10], kernel="bisquare").fit(X, Y)
        self.assertEqual(m.model_.params["w_gen"], 0.2)
        self.assertEqual(m.model_.params["kernel"], "bisquare")
        np.testing.assert_array_equal(m.model_.params["norm_in"], [1, 1, 3, 3, 10, 10])
        s = small_ssgp(forgetting=0.999, seed=7).fit(X, Y)
        self.assertEqual(s.model_.params["lambda"], 0.999)
        self.assertEqual(s.model_.params["seed"], 7)
        with self.assertRaisesRegex(ValueError, "w_gen"):
            LwprRegressor(w_gen=2.0).fit(X, Y)
        with self.assertRaisesRegex(ValueError, "features"):
            SsgpRegressor(features=3).fit(X, Y)
        r = LwprRegressor(norm_in=[1, 1, 3, 3, 10, 10], conf_extrapolation=4.0, linear_residual=True).fit(X, Y)
        self.assertTrue(r.model_.params["linear_residual"])
        self.assertTrue(np.all(np.isfinite(r.predict(X[:5]))))
        with self.assertRaisesRegex(ValueError, "linear_residual"):
            LwprRegressor(linear_residual=True).fit(X, Y)  # needs the linear prior of conf_extrapolation > 0
        with self.assertRaises(ValueError):
            LwprRegressor().fit(np.where(X > 1, np.nan, X), Y)


if __name__ == "__main__":
    unittest.main()


class Comparison(unittest.TestCase):
    """python/alm_compare.py end to end, one stream and one seed (the Gaussian process on 200 samples)."""

    def test_the_comparison_scores_every_model_on_the_same_rows(self):
        import os
        import subprocess
        import sys
        import tempfile

        binary = os.environ.get("ALM_BINARY", "")
        if not os.access(binary, os.X_OK):
            self.skipTest("no alm binary (ALM_BINARY)")
        script = os.path.join(os.path.dirname(__file__), "..", "alm_compare.py")
        with tempfile.TemporaryDirectory() as out:
            r = subprocess.run([sys.executable, script, binary, out, "--seeds", "1", "--streams", "joints-2", "--gp-samples", "200"],
                               capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr[-2000:])
            import csv

            with open(os.path.join(out, "results.csv")) as f:
                rows = list(csv.DictReader(f))
            self.assertEqual([x["model"] for x in rows], ["ALM LWPR", "ALM SSGP", "GP (sklearn)", "k-NN (sklearn)", "MLP (sklearn)"])
            for x in rows:
                self.assertTrue(np.isfinite(float(x["nmse"])), x)
            self.assertEqual(int(rows[2]["samples"]), 200)
            self.assertEqual(int(rows[1]["samples"]), 20000)
            self.assertLess(float(rows[1]["nmse"]), 0.01)  # SSGP learns the two-joint arm (1e-4 over 10 seeds)
            self.assertTrue(os.path.getsize(os.path.join(out, "compare.png")) > 10000)
            with open(os.path.join(out, "table.md")) as f:
                self.assertEqual(len(f.read().strip().splitlines()), 2 + 5)
