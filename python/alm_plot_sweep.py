"""A sweep directory's figures (alm plot SWEEP_DIR): every metric per group (box plots), the
learning curves, the bound's calibration per group. The helpers are alm_figures'."""
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402

from alm_figures import PlotError, verify, read_json, read_toml, run_trusted_pairs, run_learning, calibration_axes, save, column_quantiles, running_nmse, GROUP_COLOURS  # noqa: E402


# What each metric is, as its panel says it: a title and the y axis with its unit ({torque}: N for
# the particle, N m for an arm).
METRICS = {
    "trials": ("trials per run", "trials"),
    "samples_total": ("samples, all modes", "samples"),
    "samples_exploration": ("samples exploring", "samples"),
    "samples_high_gain": ("samples under high-gain PID", "samples"),
    "peak_torque": ("peak |torque| over the joints", "{torque}"),
    "n_rfs": ("receptive fields (all outputs)", "fields"),
    "nmse_task": ("nMSE on the task's states (eq. 5.2)", "nMSE"),
    "nmse_pooled": ("nMSE on every group's states of the seed", "nMSE"),
    "nmse_all": ("nMSE before each update, all steps", "nMSE"),
    "nmse_controlled": ("nMSE before each update, controlled steps", "nMSE"),
    "samples_to_threshold": ("samples until the task's nMSE threshold", "samples"),
    "first_trial_success": ("goal reached in the first trial", "fraction of runs"),
    "wall_seconds": ("wall-clock time of a run", "s"),
}


def metric_label(m, unit):
    title, label = METRICS.get(m, (m.replace("_", " "), ""))
    return title, label.format(torque=unit)


def torque_unit(summaries):
    """N for the particle's runs, N m for an arm's."""
    tasks = {s.get("task") for runs in summaries.values() for _, s in runs}
    return "N" if tasks == {"particle"} else "N m" if tasks == {"arm"} else "N or N m"


def split_constant(metrics, summaries, value):
    """The metrics that vary, and {metric: value} of those with one value in every run (said in a
    caption rather than drawn)."""
    constant = {}
    for m in metrics:
        vals = {value(s, m) for runs in summaries.values() for _, s in runs if np.isfinite(value(s, m))}
        if len(vals) == 1:
            constant[m] = vals.pop()
    return [m for m in metrics if m not in constant], constant


def caption(text, constant, unit):
    if constant:
        text += "\nthe same in every run, not drawn: " + ", ".join(f"{metric_label(m, unit)[0]} {v:g}" for m, v in constant.items())
    return text


def layout(n, most=4):
    """Columns and rows for n panels: three or four columns (fewer panels: one row), the fewest
    empty cells, then the squarest."""
    if n <= 3:
        return max(n, 1), 1
    best = None
    for cols in range(3, most + 1):
        rows = math.ceil(n / cols)
        key = (rows * cols - n, abs(rows - cols), -cols)
        if best is None or key < best[0]:
            best = (key, cols, rows)
    return best[1], best[2]


def arm_threshold(sweep_dir, summaries):
    """The arm's nMSE threshold on its movement (arm.nmse_threshold of the runs' configurations),
    when every group's runs are the arm's and share it; None otherwise."""
    found = set()
    for g, runs in summaries.items():
        if any(s.get("task") != "arm" for _, s in runs):
            return None
        p = os.path.join(sweep_dir, g, runs[0][0], "config.toml")
        if not os.path.exists(p):
            return None
        found.add(flat_config(p).get("arm.nmse_threshold"))
    return found.pop() if len(found) == 1 and None not in found else None


def flat_config(path):
    """A run's resolved config.toml as {dotted key: value}."""
    doc = read_toml(path)
    out = {}
    for k, v in doc.items():
        if isinstance(v, dict):
            out.update({f"{k}.{kk}": vv for kk, vv in v.items()})
        else:
            out[k] = v
    return out


def grid_keys(configs):
    """The numeric keys a sweep's grid varies: {group: config} -> [key, ...], those with at least
    three values across the groups (seed excluded)."""
    keys = []
    for k in sorted(set().union(*[set(c) for c in configs.values()])) if configs else []:
        if k == "seed":
            continue
        vals = [c.get(k) for c in configs.values()]
        if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in vals) and len(set(vals)) >= 3:
            keys.append(k)
    return keys


def line_name(groups):
    """What the groups of one line of a grid figure share: their name before the grid point
    ("active-theta-0.5", "active-theta-1" -> "active"); "" where they share none."""
    if len(groups) < 2:
        return ""
    prefix = os.path.commonprefix(groups)
    if all(len(g) > len(prefix) for g in groups) and "-" in prefix:
        prefix = prefix[: prefix.rindex("-")]
    return prefix.rstrip("-")


def plot_grid(sweep_dir, summaries, value, out_dir, written):
    """A grid sweep (a numeric key with three or more values): each metric against that key, one
    line per combination of the other keys, median and interquartile range over the seeds."""
    base_value = value

    def value(s, m):  # noqa: F811 - the fraction of first-trial successes, besides the summary's numbers
        if m == "first_trial_success":
            return float(bool(s.get("reached_goal")) and s.get("trials") == 1) if "reached_goal" in s else np.nan
        return base_value(s, m)

    configs = {}
    for g, runs in summaries.items():
        p = os.path.join(sweep_dir, g, runs[0][0], "config.toml")
        if os.path.exists(p):
            configs[g] = flat_config(p)
    keys = grid_keys(configs)
    if not keys:
        return
    key = keys[0]
    varying = [k for k in sorted(set().union(*[set(c) for c in configs.values()])) if k not in (key, "seed")
               and len({repr(c.get(k)) for c in configs.values()}) > 1]
    lines = {}
    for g, c in configs.items():
        lines.setdefault(tuple(repr(c.get(k)) for k in varying), []).append((c[key], g))
    metrics = [m for m in ("first_trial_success", "samples_total", "samples_to_threshold", "samples_exploration", "samples_high_gain", "nmse_task")
               if any(np.isfinite(value(s, m)) for runs in summaries.values() for _, s in runs)]
    metrics, constant = split_constant(metrics, summaries, value)
    if not metrics:
        return
    unit = torque_unit(summaries)
    cols, rows = layout(len(metrics))
    fig, axs = plt.subplots(rows, cols, figsize=(4.4 * cols, 3.4 * rows), squeeze=False)
    for j in range(len(metrics), rows * cols):
        axs[j // cols][j % cols].axis("off")
    for i, m in enumerate(metrics):
        ax = axs[i // cols][i % cols]
        for k, (label, pts) in enumerate(sorted(lines.items())):
            pts.sort()
            xs, med, lo, hi = [], [], [], []
            for x, g in pts:
                v = [value(s, m) for _, s in summaries[g] if np.isfinite(value(s, m))]
                if not v:
                    continue
                xs.append(x)
                med.append(np.median(v))
                lo.append(np.percentile(v, 25))
                hi.append(np.percentile(v, 75))
            if xs:
                name = line_name([g for _, g in pts]) or ", ".join(f"{kk}={vv}" for kk, vv in zip(varying, label)) or "all"
                colour = GROUP_COLOURS[k % len(GROUP_COLOURS)]
                ax.errorbar(xs, med, yerr=[np.subtract(med, lo), np.subtract(hi, med)], fmt="o-", color=colour, capsize=3, label=name)
        ax.set_xlabel(key)
        title, axis = metric_label(m, unit)
        ax.set_title(title, fontsize=10)
        ax.set_ylabel(axis)
        if m.startswith("nmse"):
            ax.set_yscale("log")
    # one legend for every panel, below them (on a panel it would hide its lines)
    handles, names = axs[0][0].get_legend_handles_labels()
    fig.suptitle(caption(f"the grid over {key}: median and interquartile range over the seeds", constant, unit), fontsize=11)
    legend_rows = math.ceil(len(names) / 3) if handles else 0
    if handles:
        fig.legend(handles, names, loc="lower center", ncol=min(len(names), 3), fontsize="small", frameon=False)
    fig.tight_layout(rect=(0, 0.3 * legend_rows / fig.get_figheight(), 1, 1))
    save(fig, out_dir, "metrics_vs_" + key.replace(".", "_"), written)


def family_grid(runs, x):
    """Per run (rows), its held-out family's median nMSE at the samples x: the last check at or
    before each x (the model as it was then), NaN before the first; a run that stopped keeps its
    last value (its model learns no more)."""
    grid = np.full((len(runs), len(x)), np.nan)
    for i, s in enumerate(runs):
        pts = np.array([(p[0], p[1]) for p in s["family_curve"] if p[1] is not None], dtype=float).reshape(-1, 2)
        if len(pts) == 0:
            continue
        k = np.searchsorted(pts[:, 0], x, side="right") - 1
        grid[i] = np.where(k >= 0, pts[np.maximum(k, 0), 1], np.nan)
    return grid


def plot_family(summaries, out_dir, written):
    """Held-out family nMSE against samples, per group: the median over seeds and the
    interquartile band, with the threshold that decides whether a family is learned."""
    groups = [g for g in summaries if all("family_curve" in s for _, s in summaries[g])]
    if not groups:
        return
    runs = {g: [s for _, s in summaries[g]] for g in groups}
    end = max(p[0] for g in groups for s in runs[g] for p in s["family_curve"])
    x = np.linspace(0, end, 400)
    colours = GROUP_COLOURS if len(groups) <= len(GROUP_COLOURS) else [plt.get_cmap("tab10")(k % 10) for k in range(len(groups))]
    styles = ["-", "--", ":", "-."]  # past ten groups the colours repeat: the line style tells them apart
    fig, ax = plt.subplots(figsize=(8, 4.8))
    for k, g in enumerate(groups):
        lo, med, hi = column_quantiles(family_grid(runs[g], x), (0.25, 0.5, 0.75))
        ax.plot(x, med, color=colours[k], lw=1.6, label=f"{g} ({len(runs[g])} seeds)", ls=styles[(k // 10) % len(styles)])
        ax.fill_between(x, lo, hi, color=colours[k], alpha=0.12)
    thresholds = {s.get("family_threshold") for g in groups for s in runs[g]} - {None}
    for t in sorted(thresholds):
        ax.axhline(t, color="black", lw=0.8, ls=":")
        ax.annotate(f"threshold {t:g}", (x[-1], t), ha="right", va="bottom", fontsize=8)
    ax.set_yscale("log")
    ax.set_xlabel("samples")
    ax.set_ylabel("held-out family: median nMSE (eq. 5.2)")
    ax.set_title("held-out family nMSE: median over seeds, interquartile band\n(a run that has learned the family stops: its last value is kept)", fontsize=10)
    ax.legend(fontsize="small", loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)  # beside the curves, not on them
    fig.tight_layout()
    save(fig, out_dir, "family_curves", written)


def plot_sweep(sweep_dir):
    table = os.path.join(sweep_dir, "table.csv")
    if not os.path.exists(table):
        raise PlotError(f"{sweep_dir}: no table.csv: not a finished sweep directory")
    groups = sorted(d for d in os.listdir(sweep_dir) if os.path.isdir(os.path.join(sweep_dir, d)))
    summaries = {}
    for g in groups:
        runs = []
        for r in sorted(os.listdir(os.path.join(sweep_dir, g))):
            p = os.path.join(sweep_dir, g, r, "summary.json")
            if os.path.exists(p):
                verify(os.path.join(sweep_dir, g, r))
                runs.append((r, read_json(p)))
        if runs:
            summaries[g] = runs
    if not summaries:
        raise PlotError(f"{sweep_dir}: no finished runs")
    out_dir = os.path.join(sweep_dir, "figures")
    os.makedirs(out_dir, exist_ok=True)
    written = []
    metrics = ["trials", "samples_total", "samples_exploration", "samples_high_gain", "peak_torque", "n_rfs", "nmse_task", "nmse_pooled",
               "nmse_all", "nmse_controlled", "samples_to_threshold", "wall_seconds"]

    def value(s, m):
        v = s.get(m)
        if isinstance(v, list):
            if m == "n_rfs":
                return float(sum(v))
            if m == "peak_torque":  # the largest over the joints
                return float(max(v)) if v and all(x is not None for x in v) else np.nan
            return np.nan if not v or v[-1] is None else float(v[-1])
        return np.nan if v is None or isinstance(v, bool) else float(v)

    present = [m for m in metrics if any(np.isfinite(value(s, m)) for runs in summaries.values() for _, s in runs)]
    # a metric with one value in every run of every group gets no panel: the caption says it
    present, constant = split_constant(present, summaries, value)
    unit = torque_unit(summaries)
    threshold = arm_threshold(sweep_dir, summaries)
    cols, rows = layout(len(present))
    fig, axs = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.3 * rows), squeeze=False)
    for i, m in enumerate(present):
        ax = axs[i // cols][i % cols]
        data = [[value(s, m) for _, s in summaries[g] if np.isfinite(value(s, m))] for g in summaries]
        ax.boxplot([d if d else [np.nan] for d in data], labels=list(summaries), showmeans=False)
        for k, d in enumerate(data):
            ax.plot(np.full(len(d), k + 1) + np.linspace(-0.08, 0.08, len(d)), d, "o", ms=3, color="black", alpha=0.6)
        title, axis = metric_label(m, unit)
        ax.set_title(title, fontsize=10)
        ax.set_ylabel(axis)
        if m.startswith("nmse"):
            ax.set_yscale("log")
        if m == "trials":
            ax.yaxis.set_major_locator(matplotlib.ticker.MaxNLocator(integer=True))  # trials are whole
        if m == "nmse_task" and threshold is not None:  # the threshold that decides when the arm has learned
            ax.axhline(threshold, color="#c0392b", lw=1, ls="--", label=f"threshold {threshold:g}")
            ax.legend(fontsize="small", loc="best")
        # group names side by side overlap once there are more than a few: slanted, and smaller
        ax.tick_params(axis="x", labelrotation=30 if len(summaries) > 3 else 0, labelsize=8 if len(summaries) > 5 else 10)
        for t in ax.get_xticklabels():
            t.set_horizontalalignment("right" if len(summaries) > 3 else "center")
    for j in range(len(present), rows * cols):
        axs[j // cols][j % cols].axis("off")
    fig.suptitle(caption("per group: median and interquartile range (boxes), every run (points)", constant, unit), fontsize=11)
    fig.tight_layout()
    save(fig, out_dir, "metrics", written)
    plot_grid(sweep_dir, summaries, value, out_dir, written)

    # calibration on the trusted steps, pooled over the runs of each group that decides by the
    # bound (the random baselines never consult it)
    calibration = []
    for k, g in enumerate(summaries):
        if any(s.get("strategy") == "random" for _, s in summaries[g]):
            continue
        # a run whose steps.csv the sweep removed (keep_steps) kept its trusted steps in trusted.csv.gz
        pairs = [run_trusted_pairs(os.path.join(sweep_dir, g, r)) for r, _ in summaries[g]]
        if sum(len(e) for e, _ in pairs):
            calibration.append((g, GROUP_COLOURS[k % len(GROUP_COLOURS)], np.concatenate([e for e, _ in pairs]),
                                np.concatenate([c for _, c in pairs])))
    if calibration:
        fig, ax = plt.subplots(figsize=(5.5, 5.5))
        calibration_axes(ax, calibration, "calibration on the trusted steps, all runs of each group")
        save(fig, out_dir, "calibration", written)

    plot_family(summaries, out_dir, written)

    # learning curves. The arm: nMSE on the movement (its desired states, against the truth)
    # each time it was checked, per run. The particle: nMSE of the predictions before each update.
    fig, ax = plt.subplots(figsize=(7, 4))
    if all("task_curve" in s for runs in summaries.values() for _, s in runs):
        for k, g in enumerate(summaries):
            colour = GROUP_COLOURS[k % len(GROUP_COLOURS)]
            for i, (_, s) in enumerate(summaries[g]):
                pts = np.array([p for p in s["task_curve"] if p[1] is not None], dtype=float).reshape(-1, 2)
                ax.plot(pts[:, 0], pts[:, 1], "o-" if len(pts) < 40 else "-", ms=3, color=colour, alpha=0.6, label=g if i == 0 else None)
        if threshold is not None:  # a run stops learning once it is below it
            ax.axhline(threshold, color="#c0392b", lw=1, ls="--", label=f"threshold {threshold:g}")
        ax.set_yscale("log")
        ax.set_xscale("log")
        ax.set_xlabel("samples")
        ax.set_ylabel("nMSE on the movement (eq. 5.2)")
        ax.set_title("learning curves on the task, every seed")
        ax.legend(fontsize="small", loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)  # beside the curves
        fig.tight_layout()
        save(fig, out_dir, "learning_curves", written)
        return written
    for k, g in enumerate(summaries):
        curves = []
        for r, _ in summaries[g]:
            steps = run_learning(os.path.join(sweep_dir, g, r))  # steps.csv, or the sweep's learning.csv.gz
            if steps is not None:
                curves.append(running_nmse(*steps, 200))
        if not curves:  # an arm group of a sweep mixed with the particle: only its first seed kept its steps
            continue
        n = max(len(c) for c in curves)
        grid = np.full((len(curves), n), np.nan)
        for i, c in enumerate(curves):
            grid[i, : len(c)] = c
        # a median is drawn only while at least half the runs still go on (runs end when they
        # reach the goal): past that it would be the median of a few
        alive = np.sum(~np.isnan(grid), axis=0)
        keep = alive >= max(1, (len(curves) + 1) // 2)
        last = int(np.nonzero(keep)[0].max()) + 1 if keep.any() else 0
        lo, med, hi = column_quantiles(grid[:, :last], (0.25, 0.5, 0.75))
        x = np.arange(last)
        colour = GROUP_COLOURS[k % len(GROUP_COLOURS)]
        ax.plot(x, med[:last], color=colour, label=f"{g} (median of {len(curves)})")
        ax.fill_between(x, lo[:last], hi[:last], color=colour, alpha=0.2)
        if 0 < last < n:
            ax.plot([last - 1], [med[last - 1]], "|", color=colour, ms=12)
    ax.set_yscale("log")
    ax.set_xlabel("samples (each median drawn while at least half its runs go on; |: where it stops)")
    ax.set_ylabel("nMSE over the last 200 samples")
    ax.set_title("learning curves of every group (bands: interquartile range over seeds)")
    ax.legend(fontsize="small", loc="lower right")
    save(fig, out_dir, "learning_curves", written)
    return written
