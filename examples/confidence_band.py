#!/usr/bin/python3
"""Notebook-style example: train LWPR from Python on a CSV and plot its confidence band.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/confidence_band.py [DATA.csv] [OUT.png]

DATA.csv: x then y per row (no header, '#' comments). Without one, a noisy sine is made, sparse on
the right: the band widens where data thin out, and is infinite (not drawn) where no field is
trusted. The youngest fields (fewer than about 100 samples) have no cross-validation error yet,
so their bound is optimistic, as in the reference LWPR library.
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import alm  # noqa: E402

# --- the data
if len(sys.argv) > 1:
    data = np.loadtxt(sys.argv[1], delimiter=",", comments="#", ndmin=2)
    X, Y = data[:, :1], data[:, 1:2]
else:
    rng = np.random.default_rng(1)
    x = np.concatenate([rng.uniform(-3, 1, 3000), rng.uniform(1, 3, 60)])
    rng.shuffle(x)
    X = x.reshape(-1, 1)
    Y = (np.sin(2 * x) + 0.1 * rng.standard_normal(len(x))).reshape(-1, 1)
out = sys.argv[2] if len(sys.argv) > 2 else "confidence_band.png"

# --- learn, online, in the order of the rows
model = alm.Lwpr(1, 1, init_D=10)
model.update_batch(X, Y)
print(f"{model.n_data} samples, {model.num_fields()[0]} receptive fields")

# --- predict with the confidence bound (one sigma) on a grid
grid = np.linspace(X.min() - 1, X.max() + 1, 500).reshape(-1, 1)
y, conf = model.predict_batch(grid)
finite = np.isfinite(conf[:, 0])
print(f"bound finite on {finite.mean():.0%} of the grid; median sigma {np.median(conf[finite, 0]):.3f}")

# --- plot
fig, ax = plt.subplots(figsize=(8, 4))
ax.plot(X[:, 0], Y[:, 0], ".", ms=2, color="#999999", label="data")
ax.fill_between(grid[:, 0], np.where(finite, y[:, 0] - conf[:, 0], np.nan), np.where(finite, y[:, 0] + conf[:, 0], np.nan),
                color="#e65a1e", alpha=0.3, label="+- sigma (infinite where no field is trusted)")
ax.plot(grid[:, 0], np.where(finite, y[:, 0], np.nan), color="#286edc", label="LWPR prediction")
ax.set_xlabel("x")
ax.set_ylabel("y")
ax.set_title("LWPR prediction and confidence band")
ax.legend()
fig.savefig(out, dpi=110, bbox_inches="tight")
print(f"figure: {out}")
