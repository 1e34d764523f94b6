"""What ALM's figures share: steps.csv as arrays (the runs' own reader), the nMSE learning curve
(ALM's C++ definition), the bound's calibration curves, the colours, and saving a figure as PNG
and SVG. Used by alm_plot.py, alm_plot_sweep.py and alm_calibration.py."""
import os
import sys
import statistics

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from alm_files import save_figure  # noqa: E402

MODE_COLOURS = {"initial": "#787878", "controlled": "#286edc", "exploring": "#e65a1e"}
# one per sweep group: the first four ALM's own, then the rest of matplotlib's tab10, so that a
# sweep of up to twelve groups (every arm strategy) never draws two in one colour
GROUP_COLOURS = ["#286edc", "#e65a1e", "#2ca02c", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf", "#d62728", "#1b1b1b", "#aec7e8"]


class PlotError(Exception):
    pass


def import_alm():
    """The alm package: where Python finds it (installed, or PYTHONPATH as `alm plot` sets it), else
    the one built in this source tree (build/release/python)."""
    try:
        import alm
    except ModuleNotFoundError:
        built = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "build", "release", "python")
        if not os.path.isdir(os.path.join(built, "alm")):
            raise
        sys.path.insert(0, built)
        import alm
    return alm


def verify(run_dir):
    """Checks a run's files against its manifest (alm.verify_run): a file that does not match is a
    PlotError naming it, and nothing is drawn from the run."""
    alm = import_alm()
    try:
        alm.verify_run(run_dir)
    except alm.DamagedRun as e:
        raise PlotError(str(e).split(" (alm.load_run")[0] + ": not plotted") from None


def read_json(path):
    """A JSON file (a run's summary.json) as Python; one that does not parse is a PlotError naming
    the file, its line and column."""
    import json
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except json.JSONDecodeError as e:
        raise PlotError(f"{path}:{e.lineno}: not readable JSON ({e.msg}, column {e.colno})") from None
    except UnicodeDecodeError as e:
        raise PlotError(f"{path}: not UTF-8 text (byte {e.start})") from None


def read_toml(path):
    """A TOML file (a run's config.toml) as a dict; one that does not parse is a PlotError naming
    the file and what tomllib says (its line and column)."""
    import tomllib
    try:
        with open(path, "rb") as f:
            return tomllib.load(f)
    except tomllib.TOMLDecodeError as e:
        raise PlotError(f"{path}: not readable TOML ({e})") from None


def read_steps(path):
    """A run's steps.csv as a dict of NumPy arrays (one per column), read by the runs' own reader
    (alm.read_steps); a damaged or older file is a PlotError naming it."""
    alm = import_alm()

    try:
        table = alm.read_steps(path)
    except (ValueError, FileNotFoundError) as e:
        raise PlotError(str(e)) from None
    return {name: (table[name] if name == "mode" else table[name].astype(float)) for name in table.dtype.names}


# Calibration: the observed fraction of |error| <= z sigma against the nominal Gaussian coverage
# of z sigma, at these nominal levels.
NOMINAL = np.linspace(0.02, 0.99, 60)
NOMINAL_Z = np.array([statistics.NormalDist().inv_cdf((1 + p) / 2) for p in NOMINAL])


def coverage_curve(err, sigma):
    return np.array([np.mean(err <= z * sigma) for z in NOMINAL_Z])


def trusted_pairs(s):
    """(|true error|, sigma) of the trusted steps of a run, every joint; empty if none."""
    if "trusted" not in s:
        return np.array([]), np.array([])
    sel = s["trusted"] == 1
    dof = sum(1 for k in s if k.startswith("tau_true"))
    err = np.concatenate([np.abs(s[f"tau_true{d}"][sel] - s[f"tau_predicted{d}"][sel]) for d in range(dof)])
    sig = np.concatenate([s[f"conf{d}"][sel] for d in range(dof)])
    return err, sig


def digest_file(run_dir, name):
    """The path of a digest a sweep kept of a run whose steps.csv it removed (NAME.csv.gz, or
    NAME.csv from before they were compressed), or None."""
    for f in (f"{name}.csv.gz", f"{name}.csv"):
        if os.path.exists(os.path.join(run_dir, f)):
            return os.path.join(run_dir, f)
    return None


def read_digest(path, groups):
    """A digest a sweep keeps of a run whose steps.csv it removed (trusted.csv.gz,
    learning.csv.gz): {column: array}, the columns of each group in `groups` (tau_true, ...) for
    every joint. A file that is not one is a PlotError naming it and its line."""
    import gzip
    import zlib
    try:
        with open(path, "rb") as f:
            data = f.read()
        text = (gzip.decompress(data) if data[:2] == b"\x1f\x8b" else data).decode("utf-8")
    except (OSError, EOFError, UnicodeDecodeError, zlib.error, gzip.BadGzipFile) as e:
        raise PlotError(f"{path}: not readable ({e})") from None
    lines = text.splitlines()
    header = lines[0].split(",") if lines else []
    rows = [line.split(",") for line in lines[1:]]
    missing = [g for g in groups if f"{g}0" not in header]
    if missing:
        raise PlotError(f"{path}:1: no {', '.join(g + '0' for g in missing)} column: not a digest of a run's steps")
    for k, row in enumerate(rows):
        if len(row) != len(header):
            raise PlotError(f"{path}:{k + 2}: {len(row)} columns where the header has {len(header)}")
    try:
        table = np.array(rows, dtype=float).reshape(len(rows), len(header))
    except ValueError as e:
        raise PlotError(f"{path}: a value that is not a number ({e})") from None
    return {name: table[:, i] for i, name in enumerate(header)}


def run_trusted_pairs(run_dir):
    """(|true error|, sigma) of a run's trusted steps, every joint: from its steps.csv, or, where a
    sweep kept only what its figures read, its trusted.csv.gz (the same numbers); empty where it has
    neither (no trusted step, or a strategy that never consults the bound)."""
    steps = os.path.join(run_dir, "steps.csv")
    digest = digest_file(run_dir, "trusted")
    if os.path.exists(steps) or not (digest or digest_file(run_dir, "visited")):
        return trusted_pairs(read_steps(steps))  # a run with none of them: read_steps names what is missing
    if not digest:
        return np.array([]), np.array([])
    d = read_digest(digest, ("tau_true", "tau_predicted", "conf"))
    dof = sum(1 for k in d if k.startswith("tau_true"))
    err = np.concatenate([np.abs(d[f"tau_true{j}"] - d[f"tau_predicted{j}"]) for j in range(dof)])
    sig = np.concatenate([d[f"conf{j}"] for j in range(dof)])
    return err, sig


def run_learning(run_dir):
    """(tau_before0, tau0) of every step of a run: from its steps.csv, or its learning.csv.gz where a
    sweep kept only what its figures read; None for an arm run a sweep compacted (its learning
    curves are in its summary, task_curve)."""
    steps = os.path.join(run_dir, "steps.csv")
    digest = digest_file(run_dir, "learning")
    if not os.path.exists(steps) and not digest and digest_file(run_dir, "visited"):
        return None
    if os.path.exists(steps) or not digest:
        s = read_steps(steps)
        return s["tau_before0"], s["tau0"]
    d = read_digest(digest, ("tau_before", "tau"))
    return d["tau_before0"], d["tau0"]


def calibration_axes(ax, curves, title):
    """curves: [(label, colour, err, sigma)]."""
    ax.plot([0, 1], [0, 1], color="#999999", lw=1, ls="--", label="calibrated (diagonal)")
    for label, colour, err, sig in curves:
        c1, c2 = np.mean(err <= sig), np.mean(err <= 2 * sig)
        ax.plot(NOMINAL, coverage_curve(err, sig), color=colour, label=f"{label}: {c1:.2f} within 1 sigma, {c2:.2f} within 2")
    for p in (0.6827, 0.9545):
        ax.axvline(p, color="#cccccc", lw=0.8)
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    ax.set_aspect("equal")
    ax.set_xlabel("nominal coverage of z sigma (Gaussian)")
    ax.set_ylabel("observed fraction with |error| <= z sigma")
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=7, loc="lower right")


def save(fig, out_dir, name, written):
    for ext in ("png", "svg"):
        path = os.path.join(out_dir, f"{name}.{ext}")
        save_figure(fig, path, dpi=110, bbox_inches="tight")
        written.append(path)
    plt.close(fig)


def column_quantiles(grid, qs):
    """Per column of grid (runs x samples), the quantiles qs of its finite entries (NaN where a
    column has none), as np.nanpercentile's linear interpolation, but vectorised: sorting puts the
    NaNs last, and each column's k finite values are the first k."""
    if grid.shape[1] == 0:
        return [np.zeros(0) for _ in qs]
    s = np.sort(grid, axis=0)
    k = np.sum(~np.isnan(grid), axis=0)
    out = []
    cols = np.arange(grid.shape[1])
    for q in qs:
        pos = q * np.maximum(k - 1, 0)
        i = np.floor(pos).astype(int)
        j = np.minimum(i + 1, np.maximum(k - 1, 0))
        with np.errstate(invalid="ignore"):
            v = s[i, cols] + (pos - i) * (s[j, cols] - s[i, cols])
        v[k == 0] = np.nan
        out.append(v)
    return out


def running_nmse(pred, truth, window):
    """nMSE (thesis eq. 5.2) of the predictions over a sliding window of samples: ALM's one
    definition in C++ (alm.running_nmse, the live view's too)."""
    import alm  # the module built beside this script

    return alm.running_nmse(np.asarray(truth, dtype=float), np.asarray(pred, dtype=float), window)
