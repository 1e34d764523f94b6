#!/usr/bin/python3
"""The report of the main job: the comparison tables of the sweeps and their figures, in one
HTML page and one Markdown page.

    alm_report.py OUT_DIR RESULTS_DIR SWEEP [SWEEP ...]

RESULTS_DIR/<sweep>/ are finished sweep directories (table.md, figures/), with seed-1 runs
plotted under <group>/seed1/figures/.
"""
import html
import os
import shutil
import sys

INTRO = {
    "particle": "The Newtonian particle from x = -6 to the goal (6, 0) over the surface of eq. 4.7 "
    "(thesis section 5.1): the confidence-triggered setpoint clouds against the thesis's random baseline.",
    "arm2": "The planar two-joint arm tracking one minimum-jerk movement (thesis section 5.2): PID "
    "completion where the bound is wide, against random flailing; threshold: nMSE on the movement <= 0.01.",
    "calibration": "The confidence bound's calibration: the fraction of errors within z sigma against the "
    "nominal Gaussian coverage, for the reference library's bound and the calibrated one; streams: noisy "
    "held-out targets; runs: the trusted steps of 50 seeds (docs/confidence.md).",
}
THESIS = {
    "particle": "Thesis (one representative run): active, one trial, 4380 samples of which 900 exploratory "
    "(9 setpoints); random baseline, 4 trials, 3760 random actions, 57 local models.",
    "arm2": "Thesis: active exploration needs fewer samples than random flailing (qualitative).",
}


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
    for sweep in sweeps:
        sd = os.path.join(results, sweep)
        table_path = os.path.join(sd, "table.md")
        if not os.path.exists(table_path):
            print(f"error: {sd}: no table.md (the sweep did not finish)", file=sys.stderr)
            return 1
        with open(table_path) as f:
            table = f.read()
        figs = []
        for root in [sd, os.path.join(sd, "figures")] + [os.path.join(sd, g, "seed1", "figures") for g in sorted(os.listdir(sd))]:
            if not os.path.isdir(root):
                continue
            for name in sorted(os.listdir(root)):
                if name.endswith(".png"):
                    rel = os.path.relpath(root, sd).replace(os.sep, "_").replace("_figures", "").replace("figures", "sweep").replace(".", "all")
                    dest = f"{sweep}-{rel}-{name}"
                    shutil.copyfile(os.path.join(root, name), os.path.join(out, dest))
                    figs.append((dest, f"{rel}: {name[:-4].replace('_', ' ')}"))
        md += [f"## {sweep}", "", INTRO.get(sweep, ""), "", table, "", THESIS.get(sweep, ""), ""]
        md += [f"![{c}]({f})" for f, c in figs] + [""]
        body += [f"<h2>{html.escape(sweep)}</h2>", f"<p>{html.escape(INTRO.get(sweep, ''))}</p>", md_table_to_html(table),
                 f"<p>{html.escape(THESIS.get(sweep, ''))}</p>"]
        body += [f'<figure><img src="{html.escape(f)}" width="560"><figcaption>{html.escape(c)}</figcaption></figure>' for f, c in figs]
    with open(os.path.join(out, "README.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    page = ("<!doctype html><html><head><meta charset='utf-8'><title>ALM report</title><style>"
            "body{font-family:sans-serif;max-width:1200px;margin:auto}table{border-collapse:collapse}"
            "td,th{border:1px solid #aaa;padding:3px 8px}figure{display:inline-block;margin:6px}</style></head><body>"
            + "\n".join(body) + "</body></html>\n")
    with open(os.path.join(out, "index.html"), "w") as f:
        f.write(page)
    print(os.path.join(out, "index.html"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
