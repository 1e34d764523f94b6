#!/usr/bin/python3
"""ALM's learners beside scikit-learn's on inverse-dynamics data of ALM's own arms.

    alm_compare.py ALM_BINARY OUT_DIR [--seeds N] [--streams NAME ...] [--gp-samples N]

For each stream (joints-2, joints-3, joints-7: J-joint arms driven along excitation
trajectories; `alm lwpr stream`) and data seed s = 1..N, every model learns the same 20,000
samples — four trajectories of 5,000 (seeds s, s+10, s+20, s+30), one after the other — and is
scored on the noise-free rows of a fifth trajectory it never saw (seed s+1000, 5,000 rows):
nMSE (thesis eq. 5.2, the mean over the joints), seconds to learn (per sample), microseconds to
predict (per sample, a batch of 5,000), and, for the models that give a standard deviation, the
share of errors within 1 and 2 of them (calibrated: 0.68, 0.95).

The models: LwprRegressor (the stream benchmarks' settings: init_D and norm_in as in
docs/learners.md), SsgpRegressor (500 features), and scikit-learn's GaussianProcessRegressor
(a constant times an RBF plus white noise, fitted by maximum likelihood, on standardised inputs;
on a random subset of --gp-samples samples, 1,000 by default: its cost grows with the cube),
KNeighborsRegressor (10 neighbours weighted by distance, standardised inputs) and MLPRegressor
(two hidden layers of 128, early stopping, standardised inputs and outputs). Writes
OUT_DIR/table.md, OUT_DIR/results.csv (every fit) and OUT_DIR/compare.png.
"""
import argparse
import csv
import os
import subprocess
import sys
import time
import warnings

import numpy as np

from alm_files import save_figure, write_text

STREAMS = {
    # stream: inputs, outputs, LWPR's settings (those of the stream benchmarks)
    "joints-2": (6, 2, dict(init_D=0.5, norm_in=[1, 1, 3, 3, 10, 10])),
    "joints-3": (9, 3, dict(init_D=0.5, norm_in=[1] * 3 + [3] * 3 + [10] * 3)),
    "joints-7": (21, 7, dict(init_D=8.0)),
}
MODELS = ["ALM LWPR", "ALM SSGP", "GP (sklearn)", "k-NN (sklearn)", "MLP (sklearn)"]


def read_stream(alm, work, name, seed, rows, test=False):
    path = os.path.join(work, f"{name}-s{seed}-{'test' if test else rows}.csv")
    if not os.path.exists(path):
        args = ["--test"] if test else []
        subprocess.run([alm, "lwpr", "stream", name, "--rows", str(rows), "--seed", str(seed), *args, "--out", path + ".part"], check=True,
                       stdout=subprocess.DEVNULL)
        os.replace(path + ".part", path)
    return np.loadtxt(path, delimiter=",", comments="#")


def models(name, seed, gp_samples):
    from sklearn.compose import TransformedTargetRegressor
    from sklearn.gaussian_process import GaussianProcessRegressor
    from sklearn.gaussian_process.kernels import RBF, ConstantKernel, WhiteKernel
    from sklearn.neighbors import KNeighborsRegressor
    from sklearn.neural_network import MLPRegressor
    from sklearn.pipeline import make_pipeline
    from sklearn.preprocessing import StandardScaler

    from alm.sklearn import LwprRegressor, SsgpRegressor

    n_in, _, lwpr = STREAMS[name]
    gp = make_pipeline(StandardScaler(), GaussianProcessRegressor(ConstantKernel() * RBF(np.sqrt(n_in)) + WhiteKernel(1e-2), normalize_y=True,
                                                                    random_state=seed))
    return {
        "ALM LWPR": (LwprRegressor(**lwpr), None),
        "ALM SSGP": (SsgpRegressor(seed=seed), None),
        "GP (sklearn)": (gp, gp_samples),
        "k-NN (sklearn)": (make_pipeline(StandardScaler(), KNeighborsRegressor(n_neighbors=10, weights="distance")), None),
        "MLP (sklearn)": (TransformedTargetRegressor(make_pipeline(StandardScaler(), MLPRegressor((128, 128), early_stopping=True, random_state=seed,
                                                                                                  max_iter=300)),
                                                     transformer=StandardScaler()), None),
    }


def nmse(truth, pred):
    return float(np.mean(np.mean((truth - pred) ** 2, axis=0) / np.var(truth, axis=0)))


def predict_std(model, X):
    """(prediction, standard deviation or None)."""
    try:
        return model.predict(X, return_std=True)
    except TypeError:
        return model.predict(X), None


def run_one(alm, work, name, seed, gp_samples):
    n_in, n_out, _ = STREAMS[name]
    train = np.vstack([read_stream(alm, work, name, s, 5000) for s in (seed, seed + 10, seed + 20, seed + 30)])
    test = read_stream(alm, work, name, seed + 1000, 5000, test=True)[:5000]
    X, Y, Xt, Yt = train[:, :n_in], train[:, n_in:n_in + n_out], test[:, :n_in], test[:, n_in:n_in + n_out]
    rows = []
    for label, (model, subset) in models(name, seed, gp_samples).items():
        Xf, Yf = X, Y
        if subset is not None and subset < len(X):
            pick = np.sort(np.random.default_rng(seed).choice(len(X), subset, replace=False))
            Xf, Yf = X[pick], Y[pick]
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            t0 = time.perf_counter()
            model.fit(Xf, Yf)
            fit_s = time.perf_counter() - t0
            t0 = time.perf_counter()
            P, S = predict_std(model, Xt)
            pred_s = time.perf_counter() - t0
        P = np.asarray(P).reshape(len(Xt), n_out)
        row = dict(stream=name, seed=seed, model=label, samples=len(Xf), nmse=nmse(Yt, P), fit_us_per_sample=1e6 * fit_s / len(Xf),
                   predict_us_per_sample=1e6 * pred_s / len(Xt), within1="", within2="", finite_std="")
        if S is not None:
            S = np.asarray(S).reshape(len(Xt), -1)
            if S.shape[1] == 1 and n_out > 1:
                S = np.repeat(S, n_out, axis=1)
            ok = np.isfinite(S)
            err = np.abs(Yt - P)
            row["finite_std"] = float(ok.mean())
            if ok.any():
                row["within1"] = float(np.mean(err[ok] <= S[ok]))
                row["within2"] = float(np.mean(err[ok] <= 2 * S[ok]))
        rows.append(row)
        print(f"{name} seed {seed} {label}: nMSE {row['nmse']:.4g}, fit {row['fit_us_per_sample']:.1f} us/sample", file=sys.stderr, flush=True)
    return rows


def quartiles(v):
    v = [x for x in v if x != ""]
    if not v:
        return "—"
    q1, m, q3 = np.percentile(v, [25, 50, 75])
    return f"{m:.3g} [{q1:.3g}, {q3:.3g}]"


def table(rows, streams):
    out = ["| stream | model | nMSE on a new trajectory | learn, µs/sample | predict, µs/sample | within 1σ | within 2σ |", "|---|---|---|---|---|---|---|"]
    for name in streams:
        for label in MODELS:
            r = [x for x in rows if x["stream"] == name and x["model"] == label]
            if not r:
                continue
            out.append(f"| {name} | {label} | {quartiles([x['nmse'] for x in r])} | {quartiles([x['fit_us_per_sample'] for x in r])} | "
                       f"{quartiles([x['predict_us_per_sample'] for x in r])} | {quartiles([x['within1'] for x in r])} | {quartiles([x['within2'] for x in r])} |")
    return "\n".join(out) + "\n"


def figure(rows, streams, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2))
    fig.subplots_adjust(bottom=0.25, wspace=0.25, left=0.07, right=0.98)
    width = 0.8 / len(MODELS)
    for i, label in enumerate(MODELS):
        for ax, key in zip(axes, ("nmse", "predict_us_per_sample")):
            med, lo, hi = [], [], []
            for name in streams:
                v = [x[key] for x in rows if x["stream"] == name and x["model"] == label]
                q1, m, q3 = np.percentile(v, [25, 50, 75]) if v else (np.nan,) * 3
                med.append(m), lo.append(m - q1), hi.append(q3 - m)
            xs = np.arange(len(streams)) + (i - (len(MODELS) - 1) / 2) * width
            ax.bar(xs, med, width, yerr=[lo, hi], label=label, capsize=2)
    for ax, title, unit in zip(axes, ("nMSE on a trajectory never seen", "prediction time"), ("nMSE (thesis eq. 5.2)", "µs per sample")):
        ax.set_xticks(np.arange(len(streams)), streams)
        ax.set_yscale("log")
        ax.set_title(title)
        ax.set_ylabel(unit)
        ax.set_xlabel("stream (inverse dynamics of a J-joint arm)")
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=len(MODELS), frameon=False, fontsize=9)
    save_figure(fig, path, dpi=120)
    plt.close(fig)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("alm", help="the alm binary (for `alm lwpr stream`)")
    ap.add_argument("out", help="output directory")
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--streams", nargs="+", default=list(STREAMS), choices=list(STREAMS))
    ap.add_argument("--gp-samples", type=int, default=1000)
    a = ap.parse_args(argv)
    work = os.path.join(a.out, "work")
    os.makedirs(work, exist_ok=True)
    rows = []
    for name in a.streams:
        for seed in range(1, a.seeds + 1):
            rows += run_one(a.alm, work, name, seed, a.gp_samples)
    with open(os.path.join(a.out, "results.csv.part"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    os.replace(os.path.join(a.out, "results.csv.part"), os.path.join(a.out, "results.csv"))
    md = table(rows, a.streams)
    write_text(os.path.join(a.out, "table.md"), md)
    figure(rows, a.streams, os.path.join(a.out, "compare.png"))
    print(md)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
