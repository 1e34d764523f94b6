#!/usr/bin/python3
"""The report of the main job: the comparison tables of the sweeps and their figures, in one
HTML page and one Markdown page.

    alm_report.py OUT_DIR RESULTS_DIR SWEEP [SWEEP ...]

RESULTS_DIR/<sweep>/ are finished sweep directories (table.md, figures/), with seed-1 runs
plotted under <group>/seed1/figures/.
"""
import html
import os
import sys

from alm_files import copy_file, write_text

INTRO = {
    "particle": "The Newtonian particle from x = -6 to the goal (6, 0) over the surface of eq. 4.7 "
    "(thesis section 5.1): the confidence-triggered setpoint clouds against the thesis's random baseline, with the "
    "reference library's bound, and the shifting setpoint algorithm of section 4.1.1.",
    "arm2": "The planar two-joint arm tracking one minimum-jerk movement (thesis section 5.2): PID "
    "completion where the bound is wide, against random flailing; threshold: nMSE on the movement <= 0.01.",
    "calibration": "The confidence bound's calibration: the fraction of errors within z sigma against the "
    "nominal Gaussian coverage, for the reference library's bound and the calibrated one; streams: noisy "
    "held-out targets; runs: the trusted steps of 50 seeds (docs/confidence.md).",
}
THESIS = {
    "particle": "Thesis (one representative run): active, one trial, 4380 samples of which 900 exploratory "
    "(9 setpoints); random baseline, 4 trials, 3760 random actions, 57 local models.",
    "arm2": "Thesis: the text we work from ends before the arm's results (section 5.2); its abstract says the "
    "algorithm \"is shown to be superior to simpler exploration schemes such as random flailing of the robot arm\", "
    "without a number to set beside ALM's.",
}
# What a metric means where its name alone could mislead, under the results table.
NOTES = {
    "particle": ["setpoints: the data clouds a run collected; for random, the thesis's retraining clouds of 100 random "
                 "points where a trial stuck or overshot (section 5.1), not setpoints of the confidence rule; "
                 "for shifting-setpoint, the stages of its plan where it explored.",
                 "samples_exploration: samples not taken by the task's controller (clouds and, for random, the action "
                 "after every third controlled one).",
                 "nmse_task: on the desired states of the movement to the goal; nmse_pooled: on the states every group "
                 "visited, pooled (the same states for all)."],
    "arm2": ["samples_high_gain: samples under high-gain PID (completion from a setpoint for active; every sample of "
             "random flailing, which needs a stiff controller to stay in the workspace).",
             "setpoints (full table): where a trial switched to PID completion; random has none.",
             "nmse_task: on the desired states of the movement; nmse_pooled: on the states every group visited, pooled."],
}
# What each figure shows, by the name alm plot gives it.
CAPTIONS = {
    "calibration": "fraction of the errors within z sigma of the bound against a Gaussian's (the diagonal): above it the "
                   "bound is too wide, below it too narrow",
    "learning_curves": "nMSE on the task against samples, median and interquartile range over the runs (a median ends "
                       "where fewer than half the runs go on)",
    "metrics": "the main metrics of every run, a box per group",
    "confidence_band": "the learned model with its bound along the path (thesis Fig. 5.3a)",
    "explored_density": "where the samples were taken in position-velocity space (thesis Fig. 5.1a)",
    "learned_vs_true": "the learned inverse dynamics at zero acceleration beside the true one (thesis Fig. 5.2)",
    "nmse_over_time": "nMSE of the model's prediction of each sample before learning it (thesis Fig. 5.3b)",
    "position_and_models": "position and number of local models over time (thesis Fig. 5.1b)",
    "joint_trajectories": "desired and actual joint angles along the movement, per trial",
    "torques_with_confidence": "torque predicted with its bound against the torque applied, last trial",
    "tracking_per_trial": "tracking error and model error per trial",
}


def caption(name):
    if name.startswith("metrics_vs_"):
        return f"the main metrics against {name[len('metrics_vs_'):]}, median and interquartile range over the seeds"
    return CAPTIONS.get(name, name.replace("_", " "))


# The thesis's numbers, per sweep and metric, for the column beside ALM's (one representative run
# each in the thesis; "—" where it reports none).
THESIS_COLUMN = {
    "particle": {"first_trial_success": "active: yes; random: no", "trials": "active 1, random 4", "samples_total": "active 4380",
                 "samples_exploration": "active 900 (random: 3760 random actions)", "setpoints": "active 9", "n_rfs": "random 57"},
    "arm2": {"samples_to_threshold": "active superior to random flailing (abstract; no number)"},
}
# What each results table shows (the full table follows it).
RESULT_METRICS = {
    "particle": ["first_trial_success", "trials", "samples_total", "samples_exploration", "setpoints", "n_rfs", "nmse_task", "nmse_pooled",
                 "peak_torque"],
    "arm2": ["samples_to_threshold", "samples_total", "samples_high_gain", "peak_torque", "nmse_task", "nmse_pooled", "tracking_rmse", "n_rfs"],
}


def rounded(v):
    """As the sweep's table.md: whole numbers from 100 on, three significant digits below."""
    if v != v or v in (float("inf"), float("-inf")):
        return "—"
    return f"{v:.0f}" if abs(v) >= 100 else f"{v:.3g}"


def read_table_csv(path):
    import csv
    rows = {}
    with open(path) as f:
        for r in csv.DictReader(f):
            def num(k):
                try:
                    return float(r[k])
                except (TypeError, ValueError):
                    return float("nan")
            rows.setdefault(r["group"], {})[r["metric"]] = {"n": int(r["n"] or 0), "median": num("median"), "q25": num("q25"), "q75": num("q75"),
                                                            "mean": num("mean"), "runs": int(r["runs"])}
    return rows


def results_table(sweep, table):
    """The sweep's main metrics, ALM's groups beside the thesis, and one sentence that says what
    the numbers say (computed from them, not written by hand)."""
    groups = list(table)
    metrics = [m for m in RESULT_METRICS.get(sweep, []) if any(table[g].get(m, {}).get("n", 0) for g in groups)]
    thesis = THESIS_COLUMN.get(sweep, {})
    header = ["metric"] + groups + (["thesis"] if thesis else [])
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for m in metrics:
        cells = [m]
        for g in groups:
            c = table[g].get(m)
            if not c or c["n"] == 0:
                cells.append("—")
            elif m in ("first_trial_success", "reached_goal"):
                cells.append(f"{round(c['mean'] * c['n'])}/{c['n']}")
            else:
                cells.append(f"{rounded(c['median'])} [{rounded(c['q25'])}, {rounded(c['q75'])}]" + (f" (n = {c['n']})" if c["n"] < c["runs"] else ""))
        if thesis:
            cells.append(thesis.get(m, "—"))
        lines.append("| " + " | ".join(cells) + " |")
    # the conclusion: who needs the fewest samples to what the task asks, among those that get there most often
    key = "samples_to_threshold" if sweep.startswith("arm") else "samples_total"
    reached = {g: table[g].get("first_trial_success" if not sweep.startswith("arm") else "samples_to_threshold", {}) for g in groups}
    count = {g: (round(r["mean"] * r["n"]) if not sweep.startswith("arm") else r.get("n", 0)) if r else 0 for g, r in reached.items()}
    best = max(count.values()) if count else 0
    contenders = [g for g in groups if count[g] == best and table[g].get(key, {}).get("n", 0)]
    sentence = ""
    if contenders:
        fewest = min(table[g][key]["median"] for g in contenders)
        wins = [g for g in contenders if table[g][key]["median"] == fewest]
        runs = table[wins[0]].get(key, {}).get("runs", 0)
        what = "reach the goal in one trial" if not sweep.startswith("arm") else "reach the threshold"
        others = ", ".join(f"{g} {count[g]}/{table[g].get(key, {}).get('runs', runs)}" for g in groups if g not in wins)
        who = wins[0] + " does best" if len(wins) == 1 else " and ".join(wins) + " do equally well"
        sentence = (f"{who}: {count[wins[0]]}/{runs} runs {what}, in {rounded(fewest)} samples (median)" + (f"; {others}" if others else "") + ".")
    return "\n".join(lines), sentence


def calibration_sentence(md):
    """Which bound's 1-sigma coverage is nearer the Gaussian's 0.683, setting by setting, from the
    calibration table (columns: where, bound, pairs, within 1 sigma, ...)."""
    rows = [[c.strip() for c in r.strip().strip("|").split("|")] for r in md.splitlines() if r.startswith("|")][2:]
    by_where = {}
    for r in rows:
        try:
            by_where.setdefault(r[0], {})[r[1]] = float(r[3])
        except (IndexError, ValueError):
            continue
    pairs = {w: b for w, b in by_where.items() if "reference" in b and "calibrated" in b}
    if not pairs:
        return ""
    nearer = [w for w, b in pairs.items() if abs(b["calibrated"] - 0.683) < abs(b["reference"] - 0.683)]
    losses = [f"{w} ({b['reference']:.3f} against {b['calibrated']:.3f})" for w, b in pairs.items() if w not in nearer]
    return (f"The calibrated bound's 1-sigma coverage is nearer the Gaussian's 0.683 than the reference's in {len(nearer)} of "
            f"{len(pairs)} settings" + (f"; the reference's is nearer in {'; '.join(losses)}" if losses else "") + ".")


def md_table_to_html(md):
    rows = [r for r in md.splitlines() if r.startswith("|")]
    out = ["<table>"]
    for i, r in enumerate(rows):
        if set(r.replace("|", "").strip()) <= set("-"):
            continue
        cells = [c.strip() for c in r.strip("|").split("|")]
        tag = "th" if i == 0 else "td"
        out.append("<tr>" + "".join(f"<{tag}>{html.escape(c)}</{tag}>" for c in cells) + "</tr>")
    out.append("</table>")
    return "\n".join(out)


def main(argv):
    if len(argv) < 4:
        print("usage: alm_report.py OUT_DIR RESULTS_DIR SWEEP [SWEEP ...]", file=sys.stderr)
        return 2
    out, results, sweeps = argv[1], argv[2], argv[3:]
    os.makedirs(out, exist_ok=True)
    intro = ("Active exploration against random baselines and against the reference library's bound, seeds 1-10, "
             "median [interquartile range]; the bound's calibration over 50 seeds.")
    md = ["# ALM report", "", intro, ""]
    body = ["<h1>ALM report</h1>", f"<p>{html.escape(intro)}</p>"]
    figure = 0
    for sweep in sweeps:
        sd = os.path.join(results, sweep)
        table_path = os.path.join(sd, "table.md")
        if not os.path.exists(table_path):
            print(f"error: {sd}: no table.md (the sweep did not finish)", file=sys.stderr)
            return 1
        with open(table_path) as f:
            table = f.read()
        # the sweep's own figures, then the seed-1 runs' figures side by side by kind
        sweep_figs, run_figs = [], {}
        for root in [sd, os.path.join(sd, "figures")] + [os.path.join(sd, g, "seed1", "figures") for g in sorted(os.listdir(sd))]:
            if not os.path.isdir(root):
                continue
            for name in sorted(os.listdir(root)):
                if name.endswith(".png"):
                    rel = os.path.relpath(root, sd).replace(os.sep, "_").replace("_figures", "").replace("figures", "sweep").replace(".", "all")
                    dest = f"{sweep}-{rel}-{name}"
                    copy_file(os.path.join(root, name), os.path.join(out, dest))
                    if rel.endswith("_seed1"):
                        run_figs.setdefault(name[:-4], []).append((dest, rel[:-len("_seed1")]))
                    else:
                        sweep_figs.append((dest, name[:-4]))
        summary_table, sentence = ("", "")
        if sweep in RESULT_METRICS and os.path.exists(os.path.join(sd, "table.csv")):
            summary_table, sentence = results_table(sweep, read_table_csv(os.path.join(sd, "table.csv")))
        notes = NOTES.get(sweep, [])
        md += [f"## {sweep}", "", INTRO.get(sweep, ""), ""]
        body += [f"<h2>{html.escape(sweep)}</h2>", f"<p>{html.escape(INTRO.get(sweep, ''))}</p>"]
        if summary_table:
            md += [summary_table, "", f"**{sentence}**" if sentence else ""]
            body += [md_table_to_html(summary_table), f"<p><b>{html.escape(sentence)}</b></p>"]
        else:
            sentence = calibration_sentence(table) if sweep == "calibration" else ""
            md += [table, "", f"**{sentence}**" if sentence else ""]
            body += [md_table_to_html(table), f"<p><b>{html.escape(sentence)}</b></p>" if sentence else ""]
        md += [""] + [f"- {n}" for n in notes] + ["", THESIS.get(sweep, ""), ""]
        body += ["<ul>" + "".join(f"<li>{html.escape(n)}</li>" for n in notes) + "</ul>" if notes else "",
                 f"<p>{html.escape(THESIS.get(sweep, ''))}</p>"]
        for dest, name in sweep_figs:
            figure += 1
            text = f"Figure {figure}: {caption(name)} ({'all runs' if sweep != 'calibration' else 'streams and runs'})."
            md += [f"![{name}]({dest})", "", f"*{text}*", ""]
            body += [f'<figure><img src="{html.escape(dest)}" width="560"><figcaption>{html.escape(text)}</figcaption></figure>']
        if run_figs:
            md += ["### Seed 1 of each group", ""]
            body += ["<h3>Seed 1 of each group</h3>"]
        for name, figs in run_figs.items():
            figure += 1
            text = f"Figure {figure}: {caption(name)}; seed 1 of " + ", ".join(g for _, g in figs) + " (left to right)."
            md += [" ".join(f"![{g}]({dest})" for dest, g in figs), "", f"*{text}*", ""]
            body += ["<figure>" + "".join(f'<img src="{html.escape(dest)}" width="{max(280, 1120 // len(figs))}">' for dest, _ in figs)
                     + f"<figcaption>{html.escape(text)}</figcaption></figure>"]
        if summary_table:
            md += ["### Every metric", "", table, ""]
            body += [f"<details><summary>every metric</summary>{md_table_to_html(table)}</details>"]
    write_text(os.path.join(out, "README.md"), "\n".join(md) + "\n")
    page = ("<!doctype html><html><head><meta charset='utf-8'><title>ALM report</title><style>"
            "body{font-family:sans-serif;max-width:1200px;margin:auto}table{border-collapse:collapse}"
            "td,th{border:1px solid #aaa;padding:3px 8px}figure{display:inline-block;margin:6px}</style></head><body>"
            + "\n".join(body) + "</body></html>\n")
    write_text(os.path.join(out, "index.html"), page)
    print(os.path.join(out, "index.html"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
