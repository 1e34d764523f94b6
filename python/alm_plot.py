#!/usr/bin/python3
"""Figures of a run directory or a sweep directory (thesis Figs. 5.1-5.3), as PNG and SVG.

    alm_plot.py RUN_DIR       explored space, position and fields over time, learned vs true
                              model, its confidence band, nMSE over time; arm: joint
                              trajectories per trial, tracking error, torques with +-sigma;
                              both: the bound's calibration on the trusted steps
    alm_plot.py SWEEP_DIR     every metric per group (box plots); learning curves; calibration
                              per group (alm_plot_sweep.py)

Uses Debian's matplotlib (Agg) and the alm module (for the model and the true dynamics).
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.colors  # noqa: E402
import matplotlib.ticker  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from alm_plot_sweep import plot_sweep  # noqa: E402
from alm_figures import MODE_COLOURS, PlotError, verify, read_json, read_steps, trusted_pairs, calibration_axes, save, running_nmse  # noqa: E402,F401


def plot_run(run_dir):
    import alm  # the module built beside this script

    for f in ("steps.csv", "config.toml"):
        if not os.path.exists(os.path.join(run_dir, f)):
            raise PlotError(f"{run_dir}: no {f}: not a run directory")
    verify(run_dir)  # a file that does not match the run's manifest is named, and nothing drawn
    if os.path.exists(os.path.join(run_dir, "INCOMPLETE")):
        print(f"note: {run_dir} is marked INCOMPLETE; plotting what was recorded", file=sys.stderr)
    s = read_steps(os.path.join(run_dir, "steps.csv"))
    model_path = alm.model_file(run_dir)
    config = os.path.join(run_dir, "config.toml")
    summary = {}
    if os.path.exists(os.path.join(run_dir, "summary.json")):
        summary = read_json(os.path.join(run_dir, "summary.json"))
    dof = sum(1 for k in s if k.startswith("q") and k[1:].isdigit())
    out_dir = os.path.join(run_dir, "figures")
    os.makedirs(out_dir, exist_ok=True)
    written = []
    mode = s["mode"]
    samples = np.arange(len(mode))

    # nMSE over time, all samples vs controlled ones (Fig. 5.3b): the model's prediction for each
    # sample before learning it, against the torque that was applied
    fig, ax = plt.subplots(figsize=(7, 4))
    for d in range(dof):
        pred, truth = s[f"tau_before{d}"], s[f"tau{d}"]
        all_n = running_nmse(pred, truth, 200)
        # controlled actions: the window runs over the controlled samples only
        sel = mode == "controlled"
        ctrl_n = running_nmse(pred[sel], truth[sel], 200)
        # one line style per joint (solid, dashed, dotted, ...), the colour says all or controlled
        style = ["-", "--", ":", "-."][d % 4]
        ax.plot(samples, all_n, style, color="#444444", label=f"all actions (joint {d + 1})" if dof > 1 else "all actions")
        ax.plot(samples[sel], ctrl_n, style, color=MODE_COLOURS["controlled"], label=f"controlled actions (joint {d + 1})" if dof > 1 else "controlled actions")
    ax.set_yscale("log")
    ax.set_xlabel("sample")
    ax.set_ylabel("nMSE over the last 200 samples (eq. 5.2)")
    ax.set_title("nMSE of the model's predictions before each update (Fig. 5.3b)")
    ax.legend()
    save(fig, out_dir, "nmse_over_time", written)

    # calibration of the bound where the controller trusted it: the true error at the state and
    # desired acceleration it asked about, against the bound it got
    err, sig = trusted_pairs(s)
    if len(err):
        fig, ax = plt.subplots(figsize=(5, 5))
        calibration_axes(ax, [("this run", MODE_COLOURS["controlled"], err, sig)],
                         f"calibration on the {int(np.sum(s['trusted'] == 1))} trusted steps")
        save(fig, out_dir, "calibration", written)

    if dof == 1:
        x, v = s["q0"], s["qd0"]
        # explored position-velocity density (Figs. 5.1a, 5.5, 5.6)
        fig, ax = plt.subplots(figsize=(7, 4.5))
        # log colours: the clouds put hundreds of samples on one setpoint state
        h = ax.hist2d(x, v, bins=[80, 50], cmap="Greys", cmin=1, norm=matplotlib.colors.LogNorm())
        fig.colorbar(h[3], ax=ax, label="samples")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("xdot (m/s)")
        ax.set_title("explored position-velocity space (Fig. 5.1a)")
        save(fig, out_dir, "explored_density", written)

        # position and number of local models over time, exploration shaded (Fig. 5.1b)
        fig, ax = plt.subplots(figsize=(8, 4))
        ax.plot(samples, x, color="black", lw=1, label="position x")
        expl = mode == "exploring"
        ax.fill_between(samples, x.min() - 1, x.max() + 1, where=expl, color=MODE_COLOURS["exploring"], alpha=0.25, lw=0, label="exploring")
        ax.fill_between(samples, x.min() - 1, x.max() + 1, where=mode == "initial", color=MODE_COLOURS["initial"], alpha=0.25, lw=0, label="initial cloud")
        ax.set_xlabel("sample")
        ax.set_ylabel("x (m)")
        ax2 = ax.twinx()
        ax2.plot(samples, s["rfs"], color=MODE_COLOURS["controlled"], label="local models")
        ax2.set_ylabel("receptive fields")
        lines = ax.get_legend_handles_labels()[0] + ax2.get_legend_handles_labels()[0]
        ax.legend(lines, [l.get_label() for l in lines], loc="upper left")
        ax.set_title("position and local models over time (Fig. 5.1b)")
        save(fig, out_dir, "position_and_models", written)

        if model_path:
            m = (alm.Ssgp if model_path.endswith(".ssgp") else alm.Lwpr).load(model_path)
            xs = np.linspace(-8, 8, 400)
            X = np.column_stack([xs, np.zeros_like(xs), np.zeros_like(xs)])
            Y, C = m.predict_batch(X)
            truth = alm.true_inverse_dynamics(config, xs.reshape(-1, 1), np.zeros((len(xs), 1)), np.zeros((len(xs), 1)))[:, 0]
            finite = np.isfinite(C[:, 0])
            # learned vs true (Fig. 5.2)
            fig, axs = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
            axs[0].plot(xs, np.where(finite, Y[:, 0], np.nan), color=MODE_COLOURS["controlled"], label="learned g(x, 0, 0)")
            axs[0].set_title("learned model after the run (Fig. 5.2a)")
            axs[1].plot(xs, truth, color="black", label="true g(x, 0, 0), eq. 5.1")
            axs[1].set_title("true inverse dynamics (Fig. 5.2b)")
            for a in axs:
                a.set_xlabel("x (m)")
                a.set_ylabel("u (N)")
                a.legend()
            fig.tight_layout()
            save(fig, out_dir, "learned_vs_true", written)
            # confidence band (Fig. 5.3a)
            fig, ax = plt.subplots(figsize=(7, 4))
            ax.fill_between(xs, np.where(finite, Y[:, 0] - C[:, 0], np.nan), np.where(finite, Y[:, 0] + C[:, 0], np.nan),
                            color=MODE_COLOURS["exploring"], alpha=0.3, label="+- sigma (the model's bound), finite where data support it")
            ax.plot(xs, np.where(finite, Y[:, 0], np.nan), color=MODE_COLOURS["controlled"], label="learned g(x, 0, 0)")
            ax.plot(xs, truth, color="black", lw=1, label="true g")
            ax.set_xlabel("x (m)")
            ax.set_ylabel("u (N)")
            ax.set_title("confidence bounds around the learned model (Fig. 5.3a)")
            ax.legend()
            save(fig, out_dir, "confidence_band", written)
    else:
        trials = s["trial"]
        # desired vs actual joint trajectories per trial
        fig, axs = plt.subplots(dof, 1, figsize=(9, 2.6 * dof), sharex=True)
        for d in range(dof):
            for t in np.unique(trials):
                sel = (trials == t) & np.isfinite(s[f"qdd_desired{d}"])
                if sel.sum() < 2:
                    continue
                axs[d].plot(np.arange(sel.sum()) * 1.0, s[f"q{d}"][sel], lw=1, label=f"trial {int(t)}")
            axs[d].set_ylabel(f"q{d + 1} (rad)")
        axs[0].set_title("joint angles along the movement, per trial")
        axs[-1].set_xlabel("step of the trial")
        axs[0].legend(fontsize=7, ncol=4)
        save(fig, out_dir, "joint_trajectories", written)
        # tracking error per trial
        if summary.get("tracking_rmse"):
            fig, ax = plt.subplots(figsize=(6, 3.5))
            rm = [np.nan if r is None else r for r in summary["tracking_rmse"]]
            ax.plot(np.arange(1, len(rm) + 1), rm, "o-", color=MODE_COLOURS["controlled"], label="tracking RMSE")
            nm = [np.nan if r is None else r for r in summary.get("nmse_task", [])]
            ax2 = ax.twinx()
            ax2.semilogy(np.arange(1, len(nm) + 1), nm, "s--", color="black", label="nMSE on the movement")
            ax.set_xlabel("trial")
            ax.xaxis.set_major_locator(matplotlib.ticker.MaxNLocator(integer=True))  # trials are whole
            ax.set_ylabel("tracking RMSE (rad)")
            ax2.set_ylabel("nMSE on the movement")
            ax.set_title("tracking error and model error per trial")
            lines = ax.get_legend_handles_labels()[0] + ax2.get_legend_handles_labels()[0]
            ax.legend(lines, [l.get_label() for l in lines])
            fig.tight_layout()  # the right axis's label inside the figure
            save(fig, out_dir, "tracking_per_trial", written)
        # torque prediction vs truth with +-sigma, last trial's controlled part
        last = trials == trials.max()
        fig, axs = plt.subplots(dof, 1, figsize=(9, 2.6 * dof), sharex=True)
        for d in range(dof):
            t = np.arange(last.sum())
            pred, conf = s[f"tau_predicted{d}"][last], s[f"conf{d}"][last]
            ok = np.isfinite(conf)
            axs[d].fill_between(t, np.where(ok, pred - conf, np.nan), np.where(ok, pred + conf, np.nan), color=MODE_COLOURS["exploring"], alpha=0.3, label="+- sigma")
            axs[d].plot(t, np.where(ok, pred, np.nan), color=MODE_COLOURS["controlled"], label="predicted tau")
            axs[d].plot(t, s[f"tau{d}"][last], color="black", lw=1, label="applied tau")
            axs[d].set_ylabel(f"tau{d + 1} (N m)")
        axs[0].set_title(f"torque predicted by the model vs applied, trial {int(trials.max())}")
        axs[-1].set_xlabel("step of the trial")
        axs[0].legend(fontsize=8)
        save(fig, out_dir, "torques_with_confidence", written)
    if summary.get("family_curve"):
        plot_run_family(run_dir, summary, dof, out_dir, written)
    return written


def plot_run_family(run_dir, summary, dof, out_dir, written):
    """A run judged on a movement family: the held-out movements' median and worst nMSE after
    each check, and the first held-out movement followed with the learned model, the true one and
    the PD alone (family_tracking.csv)."""
    pts = np.array([[np.nan if v is None else v for v in p] for p in summary["family_curve"]], dtype=float).reshape(-1, 3)
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(pts[:, 0], pts[:, 1], "o-", ms=3, color=MODE_COLOURS["controlled"], label="median over the held-out movements")
    ax.plot(pts[:, 0], pts[:, 2], "s--", ms=3, color="black", label="worst held-out movement")
    for key, label in (("family_threshold", "median"), ("family_worst_threshold", "worst")):
        if summary.get(key) is not None:
            ax.axhline(summary[key], color="grey", lw=0.8, ls=":")
            ax.annotate(f"{label} threshold {summary[key]:g}", (pts[-1, 0], summary[key]), ha="right", va="bottom", fontsize=8)
    ax.set_yscale("log")
    ax.set_xlabel("samples")
    ax.set_ylabel("nMSE on held-out movements (eq. 5.2)")
    ax.set_title(f"the family, never practised ({summary.get('curriculum', '')} curriculum)")
    ax.legend(fontsize=8)
    save(fig, out_dir, "family_nmse", written)
    path = os.path.join(run_dir, "family_tracking.csv")
    if not os.path.exists(path):
        return
    try:
        t = np.genfromtxt(path, delimiter=",", names=True)
    except ValueError as e:  # numpy names the line, not the file
        raise PlotError(f"{path}: {' '.join(str(e).split())}") from None
    fig, axs = plt.subplots(dof, 1, figsize=(9, 2.4 * dof), sharex=True, squeeze=False)
    laws = (("q_desired", "desired", "black", "-"), ("q_learned", "learned model + low-gain PD", MODE_COLOURS["controlled"], "-"),
            ("q_true", "true model + low-gain PD", "#2ca02c", "--"), ("q_pid", "high-gain PD alone", MODE_COLOURS["exploring"], ":"))
    for d in range(dof):
        ax = axs[d][0]
        for col, label, colour, style in laws:
            ax.plot(t["t"], t[f"{col}{d}"], style, color=colour, lw=1.2, label=label)
        ax.set_ylabel(f"q{d + 1} (rad)")
    rmse = [summary.get("tracking_family", [None])[-1], summary.get("tracking_family_true"), summary.get("tracking_family_pid")]
    text = ", ".join(f"{n} {v * 1000:.3g} mrad" for n, v in zip(("learned", "true", "PD"), rmse) if v is not None)
    axs[0][0].set_title(f"the first held-out movement, followed on a twin (median RMSE over the held-out set: {text})", fontsize=9)
    axs[-1][0].set_xlabel("t (s)")
    axs[0][0].legend(fontsize=7, ncol=2)
    save(fig, out_dir, "family_tracking", written)
    plot_run_choices(run_dir, summary, out_dir, written)


def read_choices(run_dir):
    """family_choices.csv as (trial, candidate, chosen, score, points (n x d)), read by the runs' own
    reader (alm.load_run); None where the run has none; a damaged file is a PlotError naming it."""
    import alm  # the module built beside this script

    try:
        c = alm.load_run(run_dir)["choices"]
    except (ValueError, FileNotFoundError) as e:
        raise PlotError(str(e)) from None
    if c is None:
        return None
    return c["trial"], c["candidate"], c["chosen"].astype(int), c["score"], c["points"]


def plot_run_choices(run_dir, summary, out_dir, written):
    """An adaptive curriculum's choices: where in the family each trial's chosen member lies,
    among its candidates (the family's first two parameters, [0, 1] each), and how far the chosen
    one is from the family's edge against its candidates' spread (uniform draws: 0.25 on average)."""
    choices = read_choices(run_dir)
    if choices is None:
        return
    trial, _, chosen, _, points = choices
    edge = np.min(np.minimum(points, 1 - points), axis=1) if points.shape[1] == 1 else np.mean(np.minimum(points, 1 - points), axis=1)
    trials = np.unique(trial)
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    pick = chosen == 1
    a.scatter(points[~pick, 0], points[~pick, 1] if points.shape[1] > 1 else np.zeros((~pick).sum()), s=6, color="0.8", label="candidates")
    sc = a.scatter(points[pick, 0], points[pick, 1] if points.shape[1] > 1 else np.zeros(pick.sum()), s=28, c=trial[pick], cmap="viridis",
                   edgecolors="black", linewidths=0.4, label="chosen (colour: trial)")
    bar = fig.colorbar(sc, ax=a, label="trial")
    bar.locator = matplotlib.ticker.MaxNLocator(integer=True)  # trials are whole numbers
    bar.update_ticks()
    a.set_xlim(0, 1)
    a.set_ylim(0, 1)
    a.set_xlabel("family parameter 1 (0-1 over its range)")
    a.set_ylabel("family parameter 2 (0-1 over its range)" if points.shape[1] > 1 else "")
    a.set_title(f"{summary.get('curriculum', '')}: each trial's choice among its candidates", fontsize=9)
    a.legend(fontsize=7, loc="upper right")
    spread = [edge[trial == t] for t in trials]
    b.boxplot(spread, positions=trials, widths=0.6, showfliers=False)
    b.plot(trials, [edge[(trial == t) & pick][0] for t in trials], "o-", color="#d62728", ms=4, label="the one chosen")
    b.axhline(0.25, color="grey", lw=0.8, ls=":", label="uniform draws, on average")  # in the legend: a text on the line covered the boxes
    ticks = trials[:: max(1, len(trials) // 10)]
    b.set_xticks(ticks, [str(t) for t in ticks])
    b.set_xlabel("trial")
    b.set_ylabel("mean distance to the family's edge")
    b.set_title("how central the candidates (boxes) and the chosen member are", fontsize=9)
    b.legend(fontsize=7)
    fig.tight_layout()
    save(fig, out_dir, "family_choices", written)


def main(argv):
    if len(argv) != 2:
        print("usage: alm plot RUN_OR_SWEEP_DIR", file=sys.stderr)
        return 2
    d = argv[1]
    try:
        if not os.path.isdir(d):
            raise PlotError(f"{d}: no such directory")
        if os.path.exists(os.path.join(d, "table.csv")):
            written = plot_sweep(d)
        else:
            written = plot_run(d)
    except PlotError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    for p in written:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
