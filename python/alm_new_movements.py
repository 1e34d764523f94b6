#!/usr/bin/python3
"""The bound on movements the learner never saw.

    alm_new_movements.py ALM_BINARY OUT_DIR [--learner lwpr|ssgp] [--set KEY=VALUE ...]
                         [--lwpr-set KEY=VALUE ...] [--ssgp-set KEY=VALUE ...] [--streams NAME ...]

Each learner (`alm fit`, LWPR and SSGP, and beside them a linear least-squares fit, the baseline) is trained on 20,000 samples of a joints-J stream, either
of one excitation trajectory (seed 1) or of five (seeds 1, 3, 4, 5, 6; 4,000 samples each, one
after the other, as a curriculum practises one movement after another), and scored on the
noise-free test rows of three trajectories it never saw (seeds 2, 7, 8) and on those of the
first one. Reported per (stream, learner, training, test): nMSE (thesis eq. 5.2), the share of
(row, output) pairs with a finite bound, and of those the share of errors within 1 sigma and
2 sigma, medians over the outputs. The targets are noise-free and the
bound is one of the noisy target, so a bound that only covers the noise is wide on the training
movement (the row "seed 1").

--learner keeps one learner; --set passes a parameter to every fit (e.g. the bound's scale on new
data, `novelty.rate=0.05`), --lwpr-set to every LWPR fit, --ssgp-set to every SSGP fit (e.g. the
fit's noise floor, `noise_std_min=0.2`). Writes OUT_DIR/table.md (and the streams, the fits' JSON lines, under OUT_DIR/work).
"""
import argparse
import json
import os
import subprocess
import sys

import numpy as np

STREAMS = {
    # stream: (inputs, outputs, LWPR's settings: those of the stream benchmarks in docs/learners.md;
    # joints-3's by joints-2's pattern)
    "joints-2": (6, 2, ["init_D=0.5", "norm_in=1,1,3,3,10,10"]),
    "joints-3": (9, 3, ["init_D=0.5", "norm_in=1,1,1,3,3,3,10,10,10"]),
    "joints-7": (21, 7, ["init_D=8"]),
    "joints-5": (15, 5, ["init_D=0.5", "norm_in=" + ",".join(["1"] * 5 + ["3"] * 5 + ["10"] * 5)]),
}
DEFAULT_STREAMS = ["joints-2", "joints-3", "joints-7"]
ONE = [1]
FIVE = [1, 3, 4, 5, 6]
NEW = [2, 7, 8]


def stream(alm, work, name, seed, rows, test=False):
    path = os.path.join(work, f"{name}-s{seed}-{'test' if test else rows}.csv")
    if not os.path.exists(path):
        args = ["--test"] if test else []
        subprocess.run([alm, "lwpr", "stream", name, "--rows", str(rows), "--seed", str(seed), *args, "--out", path], check=True)
    return path


def training(alm, work, name, seeds):
    path = os.path.join(work, f"{name}-train-{'-'.join(map(str, seeds))}.csv")
    if not os.path.exists(path):
        rows = 20000 // len(seeds)
        with open(path + ".part", "w") as out:
            for s in seeds:
                with open(stream(alm, work, name, s, rows)) as f:
                    out.writelines(line for line in f if not line.startswith("#"))
        os.replace(path + ".part", path)
    return path


def fit(alm, work, name, learner, seeds, test_seed, ssgp_sets=(), lwpr_sets=(), all_sets=()):
    n_in, n_out, sets = STREAMS[name]
    cmd = [alm, "fit", "--learner", learner, "--train", training(alm, work, name, seeds), "--test",
           stream(alm, work, name, test_seed, 20000, test=True), "--inputs", str(n_in), "--outputs", str(n_out)]
    for s in (list(sets) + list(lwpr_sets) if learner == "lwpr" else list(ssgp_sets)) + list(all_sets):
        cmd += ["--set", s]
    r = subprocess.run(cmd, check=True, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    j = json.loads(r.stdout)
    with open(os.path.join(work, "fits.jsonl"), "a") as f:
        f.write(json.dumps({"stream": name, "learner": learner, "train": seeds, "test": test_seed, **j}) + "\n")
    return j


def load_rows(path):
    return np.loadtxt(path, delimiter=",", comments="#", ndmin=2)


def fit_linear(alm, work, name, seeds, test_seed):
    """The strongest simple baseline: one linear model of the inputs and a constant, fitted to the
    same training rows by least squares (a ridge of 1e-3, as LWPR's linear prior), with its Bayesian
    predictive bound s^2 (1 + z^T P z), P = (1e-3 I + Z^T Z)^-1 and s^2 the residuals' mean square;
    scored as `alm fit` scores a learner."""
    n_in, n_out, _ = STREAMS[name]
    train = load_rows(training(alm, work, name, seeds))
    test = load_rows(stream(alm, work, name, test_seed, 20000, test=True))
    x, y = train[:, :n_in], train[:, n_in:n_in + n_out]
    z = np.hstack([x, np.ones((len(x), 1))])
    info = z.T @ z + 1e-3 * np.eye(n_in + 1)
    w = np.linalg.solve(info, z.T @ y)
    s2 = ((y - z @ w) ** 2).sum(axis=0) / (len(x) - (n_in + 1))
    zt = np.hstack([test[:, :n_in], np.ones((len(test), 1))])
    yt = test[:, n_in:n_in + n_out]
    yp = zt @ w
    lev = np.einsum("ij,ij->i", zt, np.linalg.solve(info, zt.T).T)
    sigma = np.sqrt(s2[None, :] * (1.0 + lev[:, None]))
    err = np.abs(yt - yp)
    var = yt.var(axis=0)
    j = {"nmse": [float(v) for v in ((yt - yp) ** 2).mean(axis=0) / np.where(var > 0, var, 1.0)],
         "conf_finite": 1.0,
         "coverage_1sigma": [float(v) for v in (err <= sigma).mean(axis=0)],
         "coverage_2sigma": [float(v) for v in (err <= 2 * sigma).mean(axis=0)]}
    with open(os.path.join(work, "fits.jsonl"), "a") as f:
        f.write(json.dumps({"stream": name, "learner": "linear", "train": seeds, "test": test_seed, **j}) + "\n")
    return j


def median(values, form=".2f"):
    """The median over the outputs that have a value (an output without a finite bound has none): —
    where none has."""
    v = [x for x in values if x is not None]
    return format(float(np.median(v)), form) if v else "—"


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    p.add_argument("alm", metavar="ALM_BINARY")
    p.add_argument("out", metavar="OUT_DIR")
    p.add_argument("--learner", choices=("lwpr", "ssgp", "linear"),
                   help="keep one learner (default: all three; linear: a least-squares fit, the baseline)")
    p.add_argument("--streams", nargs="+", choices=sorted(STREAMS), default=DEFAULT_STREAMS,
                   help="the streams (default: " + " ".join(DEFAULT_STREAMS) + ")")
    def key_value(option):
        return lambda s: s if "=" in s else p.error(f"{option} {s!r}: expected KEY=VALUE")
    p.add_argument("--set", dest="all_set", action="append", default=[], metavar="KEY=VALUE", type=key_value("--set"),
                   help="a parameter for every fit, e.g. novelty.rate=0.05")
    p.add_argument("--lwpr-set", action="append", default=[], metavar="KEY=VALUE", type=key_value("--lwpr-set"),
                   help="a parameter for every LWPR fit, e.g. init_D=4")
    p.add_argument("--ssgp-set", action="append", default=[], metavar="KEY=VALUE", type=key_value("--ssgp-set"),
                   help="a parameter for every SSGP fit, e.g. noise_std_min=0.2")
    a = p.parse_args(argv[1:])
    alm, out, ssgp_sets = a.alm, a.out, a.ssgp_set
    learners = [a.learner] if a.learner else ["lwpr", "ssgp", "linear"]
    work = os.path.join(out, "work")
    os.makedirs(work, exist_ok=True)
    if os.path.exists(os.path.join(work, "fits.jsonl")):
        os.remove(os.path.join(work, "fits.jsonl"))
    rows = ["| stream | learner | trained on | tested on | nMSE (median output) | bounded | within 1σ | within 2σ |", "|---|---|---|---|---|---|---|---|"]
    for name in a.streams:
        for learner in learners:
            for label, seeds in (("one trajectory", ONE), ("five trajectories", FIVE)):
                for t in [1] + NEW:
                    j = (fit_linear(alm, work, name, seeds, t) if learner == "linear" else
                         fit(alm, work, name, learner, seeds, t, ssgp_sets, a.lwpr_set, a.all_set))
                    where = "seed 1 (trained on)" if t == 1 else f"seed {t} (new)"
                    rows.append(f"| {name} | {learner.upper() if learner != 'linear' else 'linear'} | {label} | {where} | {median(j['nmse'], '.3g')} | {j['conf_finite']:.2f} | "
                                f"{median(j['coverage_1sigma'])} | {median(j['coverage_2sigma'])} |")
                    print(rows[-1], flush=True)
    with open(os.path.join(out, "table.md.part"), "w") as f:
        f.write("\n".join(rows) + "\n")
    os.replace(os.path.join(out, "table.md.part"), os.path.join(out, "table.md"))
    print(f"wrote {os.path.join(out, 'table.md')}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
