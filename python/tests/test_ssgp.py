"""Tests of the alm Python module's sparse-spectrum GP learner (alm.Ssgp): the same calls as alm.Lwpr."""
import os
import tempfile
import unittest

import numpy as np

import alm

from test_alm import cross, cross_data


class SsgpTest(unittest.TestCase):
    """alm.Ssgp: the same calls as alm.Lwpr on the sparse-spectrum GP."""

    def test_learns_the_cross_batch_equals_single_and_round_trips(self):
        X, Y = cross_data(3000, 2)
        a = alm.Ssgp(2, 1, features=300)
        b = alm.Ssgp(2, 1, features=300)
        pa = a.update_batch(X, Y)
        pb = np.array([b.update(x, y) for x, y in zip(X, Y)])
        np.testing.assert_array_equal(pa, pb)
        g = np.linspace(-1, 1, 21)
        G = np.array([[u, v] for v in g for u in g])
        truth = cross(G[:, 0], G[:, 1])
        Yp, S = a.predict_batch(G)
        self.assertEqual(Yp.shape, (21 * 21, 1))
        self.assertLess(np.mean((Yp[:, 0] - truth) ** 2) / np.var(truth), 0.3)
        self.assertTrue(np.all(np.isfinite(S)) and np.all(S > 0))
        y, s = a.predict(G[5])
        self.assertEqual(y[0], Yp[5, 0])
        self.assertEqual(s[0], S[5, 0])
        self.assertEqual(a.n_data, 3000)
        d = a.diagnostics()
        self.assertTrue(d["started"])
        self.assertEqual(len(d["length_scales"]), 2)
        self.assertEqual(a.params["features"], 300)
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "m.ssgp")
            a.save(path)
            c = alm.Ssgp.load(path)
        np.testing.assert_array_equal(c.predict_batch(G)[1], S)
        import copy
        import pickle
        for other in (pickle.loads(pickle.dumps(a)), copy.deepcopy(a)):
            np.testing.assert_array_equal(other.predict_batch(G)[0], Yp)
            other.update(X[0], Y[0])
            np.testing.assert_array_equal(a.predict_batch(G)[0], Yp)  # the original is independent

    def test_jacobian_matches_finite_differences(self):
        X, Y = cross_data(1000, 2)
        m = alm.Ssgp(2, 1, features=200)
        m.update_batch(X, Y)
        x = np.array([0.2, -0.1])
        y, J, s, Js = m.jacobian(x, with_conf=True)
        self.assertEqual(J.shape, (1, 2))
        self.assertEqual(Js.shape, (1, 2))
        np.testing.assert_array_equal(y, m.predict(x)[0])
        for i in range(2):
            h = np.zeros(2)
            h[i] = 1e-6
            up, down = m.predict(x + h), m.predict(x - h)
            self.assertAlmostEqual(J[0, i], (up[0] - down[0])[0] / 2e-6, places=4)
            self.assertAlmostEqual(Js[0, i], (up[1] - down[1])[0] / 2e-6, places=4)
        self.assertEqual(len(m.jacobian(x)), 2)
        self.assertEqual(m.params["refit_until"], 25600)

    def test_misuse_raises_and_changes_nothing(self):
        with self.assertRaisesRegex(ValueError, "'features' must be even"):
            alm.Ssgp(2, 1, features=7)
        with self.assertRaisesRegex(ValueError, "no parameter 'width'"):
            alm.Ssgp(2, 1, width=1)
        m = alm.Ssgp(2, 1, features=50, init_samples=10)
        X, Y = cross_data(100, 3)
        m.update_batch(X, Y)
        before = m.predict_batch(X)
        with self.assertRaisesRegex(ValueError, "x must have shape"):
            m.update([1.0, 2.0, 3.0], [1.0])
        bad = X.copy()
        bad[7, 1] = np.nan
        with self.assertRaisesRegex(ValueError, "X row 7 is not finite"):
            m.update_batch(bad, Y)
        np.testing.assert_array_equal(m.predict_batch(X)[0], before[0])
        self.assertEqual(m.n_data, 100)
        with self.assertRaises(FileNotFoundError):
            alm.Ssgp.load("/nonexistent/m.ssgp")
        with tempfile.NamedTemporaryFile("w", suffix=".ssgp", delete=False) as f:
            f.write("alm-ssgp 1\nn_in 2\n")
        try:
            with self.assertRaisesRegex(ValueError, ":3: the file ends"):
                alm.Ssgp.load(f.name)
        finally:
            os.remove(f.name)


if __name__ == "__main__":
    unittest.main()


class NoveltyTest(unittest.TestCase):
    """novelty(x): both learners tell a query away from what they learned from one near it."""

    def test_novelty_is_small_on_the_data_and_large_off_it(self):
        rng = np.random.default_rng(4)
        X = np.column_stack([rng.uniform(-1, 1, 2000), np.zeros(2000)])  # the inputs on a line
        Y = np.sin(2 * X[:, 0])
        for m in (alm.Ssgp(2, 1, features=200), alm.Lwpr(2, 1, init_D=4)):
            self.assertEqual(m.novelty([0.0, 0.0])[0], 1.0)  # nothing learned yet
            m.update_batch(X, Y)
            on, off = m.novelty([0.3, 0.0]), m.novelty([0.3, 0.4])
            self.assertEqual(on.shape, (1,))
            self.assertTrue(0.0 <= on[0] < off[0] <= 1.0, (type(m).__name__, on, off))
            with self.assertRaises(ValueError):
                m.novelty([0.3])
