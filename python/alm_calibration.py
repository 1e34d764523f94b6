#!/usr/bin/python3
"""Calibration of the confidence bound, the reference's against the calibrated one.

    alm_calibration.py ALM_BINARY OUT_DIR [RESULTS_DIR]

Streams: trains LWPR on the cross stream (2 -> 1) and the joints-2 stream (6 -> 2), 20,000
samples, seed 1, with either bound, and scores 2,000 noisy held-out samples. Runs: with
RESULTS_DIR, the trusted steps of every run of the sweeps RESULTS_DIR/particle-50 and
RESULTS_DIR/arm2-50 (groups `active`, calibrated, and `active-reference`), pooled per group: the
true error at the state and desired acceleration the controller asked about, against the bound
it got there.

Writes OUT_DIR/table.md and OUT_DIR/calibration.png/.svg: observed against nominal coverage,
|error| <= z sigma with z the Gaussian quantile of the nominal level (a calibrated bound lies on
the diagonal).
"""
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from alm_files import save_figure, write_text  # noqa: E402
from alm_figures import PlotError, calibration_axes, digest_file, read_steps, run_trusted_pairs, trusted_pairs  # noqa: E402

BOUNDS = [("reference", "#e65a1e"), ("calibrated", "#286edc")]
STREAMS = {
    "cross": (2, 1, ["init_D=50", "init_alpha=250", "w_gen=0.2"]),
    "joints-2": (6, 2, ["init_D=0.5", "norm_in=1,1,3,3,10,10"]),
}


class CalibrationError(Exception):
    pass


def stream_errors(alm, work, name, bound):
    n_in, n_out, sets = STREAMS[name]
    train = os.path.join(work, f"{name}-train.csv")
    held = os.path.join(work, f"{name}-held-out.csv")
    for args, path in (([], train), (["--held-out"], held)):
        if not os.path.exists(path):
            subprocess.run([alm, "lwpr", "stream", name, "--rows", "20000", "--seed", "1", *args, "--out", path], check=True)
    pred = os.path.join(work, f"{name}-{bound}-predictions.csv")
    cmd = [alm, "lwpr", "fit", "--train", train, "--test", held, "--inputs", str(n_in), "--outputs", str(n_out),
           "--predictions", pred, "--set", f"confidence_model={bound}"]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    p = np.loadtxt(pred, delimiter=",", comments="#", ndmin=2)
    h = np.loadtxt(held, delimiter=",", comments="#", ndmin=2)
    err = np.abs(p[:, :n_out] - h[:, n_in:])
    sig = p[:, n_out:2 * n_out]
    ok = np.isfinite(sig)
    return err[ok], sig[ok]


def trusted_errors(sweep_dir, group):
    """Pooled (|true error|, sigma) of the trusted steps of every run of a sweep group."""
    gdir = os.path.join(sweep_dir, group)
    if not os.path.isdir(gdir):
        raise CalibrationError(f"{gdir}: no such sweep group")
    pairs = []
    for run in sorted(os.listdir(gdir)):
        path = os.path.join(gdir, run, "steps.csv")
        if os.path.exists(path):
            s = read_steps(path)
            if "trusted" not in s:
                raise CalibrationError(f"{path}: no 'trusted' column: made by an older ALM; run the sweep again")
            pairs.append(trusted_pairs(s))
        elif digest_file(os.path.join(gdir, run), "trusted"):  # the sweep kept only its trusted steps
            pairs.append(run_trusted_pairs(os.path.join(gdir, run)))
    if not sum(len(e) for e, _ in pairs):
        raise CalibrationError(f"{gdir}: no trusted steps")
    return np.concatenate([e for e, _ in pairs]), np.concatenate([c for _, c in pairs])


def figure(panels):
    """The figure (a panel per place: observed against nominal coverage, either bound) and the
    table's rows, of panels [(title, {bound: (|error|, sigma)})]."""
    fig, axs = plt.subplots(1, len(panels), figsize=(4.4 * len(panels), 4.6), squeeze=False)
    rows = ["| where | bound | pairs | within 1 sigma | within 2 sigma | median abs(error) / sigma |", "|---|---|---|---|---|---|"]
    for ax, (title, data) in zip(axs[0], panels):
        calibration_axes(ax, [(b, colour, *data[b]) for b, colour in BOUNDS], title)
        for bound, _ in BOUNDS:
            err, sig = data[bound]
            with np.errstate(divide="ignore", invalid="ignore"):
                ratio = np.where(sig > 0, err / sig, np.inf)
            rows.append(f"| {title} | {bound} | {len(err)} | {np.mean(err <= sig):.3f} | {np.mean(err <= 2 * sig):.3f} | {np.median(ratio):.2f} |")
    fig.suptitle("calibration of the confidence bound: fraction of errors within z sigma")
    fig.tight_layout()
    return fig, rows


def main(argv):
    if len(argv) not in (3, 4):
        print(__doc__, file=sys.stderr)
        return 2
    alm, out = argv[1], argv[2]
    results = argv[3] if len(argv) == 4 else None
    os.makedirs(out, exist_ok=True)
    panels = []  # (title, {bound: (err, sigma)})
    try:
        for name in STREAMS:
            panels.append((f"{name} stream, noisy held-out targets", {b: stream_errors(alm, out, name, b) for b, _ in BOUNDS}))
        if results:
            for sweep, title in (("particle-50", "particle, trusted steps"), ("arm2-50", "arm, trusted steps")):
                sd = os.path.join(results, sweep)
                panels.append((f"{title} (all seeds of the sweep)",
                               {"reference": trusted_errors(sd, "active-reference"), "calibrated": trusted_errors(sd, "active")}))
    except (CalibrationError, PlotError, subprocess.CalledProcessError, OSError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 1

    fig, rows = figure(panels)
    for ext in ("png", "svg"):
        save_figure(fig, os.path.join(out, f"calibration.{ext}"), dpi=110, bbox_inches="tight")
    write_text(os.path.join(out, "table.md"), "\n".join(rows) + "\n")
    print("\n".join(rows))
    print(os.path.join(out, "calibration.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
