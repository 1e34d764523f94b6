"""alm_plot: every figure of a run and a sweep is written; incomplete or old directories get a clear message."""
import contextlib
import io
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
import alm  # noqa: E402
import alm_plot  # noqa: E402
import alm_plot_sweep  # noqa: E402
from test_figures import outside  # noqa: E402

CONFIGS = os.path.join(os.path.dirname(__file__), "..", "..", "configs")


def plot(d):
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = alm_plot.main(["alm_plot.py", d])
    return code, err.getvalue()


class PlotTest(unittest.TestCase):
    def test_run_figures(self):
        with tempfile.TemporaryDirectory() as d:
            for config, names in (("particle.toml", ["explored_density", "position_and_models", "learned_vs_true", "confidence_band", "nmse_over_time"]),
                                  ("arm2.toml", ["joint_trajectories", "tracking_per_trial", "torques_with_confidence", "nmse_over_time"])):
                run = os.path.join(d, config)
                alm.run(os.path.join(CONFIGS, config), run, max_trials=2)
                code, err = plot(run)
                self.assertEqual(code, 0, err)
                for n in names:
                    for ext in ("png", "svg"):
                        path = os.path.join(run, "figures", f"{n}.{ext}")
                        self.assertTrue(os.path.getsize(path) > 1000, path)

    def test_a_familys_figures_show_its_held_out_movements_and_the_threshold(self):
        with tempfile.TemporaryDirectory() as d:
            run = os.path.join(d, "family")
            summary, _ = alm.run(os.path.join(CONFIGS, "arm2.toml"), run, max_trials=2, family__waypoint_range=0.2, family__heldout=3,
                                 curriculum="random")
            code, err = plot(run)
            self.assertEqual(code, 0, err)
            for n in ("family_nmse", "family_tracking"):
                self.assertTrue(os.path.getsize(os.path.join(run, "figures", f"{n}.png")) > 1000, n)
            self.assertFalse(os.path.exists(os.path.join(run, "figures", "family_choices.png")))  # random chooses nothing
            # an adaptive curriculum's choices: a figure, and a damaged record named
            chooser = os.path.join(d, "chooser")
            alm.run(os.path.join(CONFIGS, "arm2.toml"), chooser, max_trials=2, family__waypoint_range=0.2, family__heldout=3,
                    curriculum="max_uncertainty", family__candidates=5)
            trial, candidate, chosen, score, points = alm_plot.read_choices(chooser)
            self.assertEqual(list(trial), [1] * 5 + [2] * 5)
            self.assertEqual(list(candidate), [1, 2, 3, 4, 5] * 2)
            self.assertIsNone(alm_plot.read_choices(run))  # random chooses nothing
            self.assertEqual(list(chosen).count(1), 2)
            self.assertEqual(points.shape, (10, 6))
            for t in (1, 2):
                sel = trial == t
                self.assertEqual(score[sel][chosen[sel] == 1][0], max(score[sel]))  # max_uncertainty takes the top score
            code, err = plot(chooser)
            self.assertEqual(code, 0, err)
            self.assertTrue(os.path.getsize(os.path.join(chooser, "figures", "family_choices.png")) > 1000)
            with open(os.path.join(chooser, "family_choices.csv"), "a") as f:
                f.write("3,1,0\n")
            code, err = plot(chooser)
            self.assertNotEqual(code, 0)
            self.assertIn("family_choices.csv: ", err)  # its manifest no longer matches: named, nothing drawn
            self.assertIn("not plotted", err)
            os.remove(os.path.join(chooser, "manifest.json"))  # as a run made before manifests: the reader names the line
            code, err = plot(chooser)
            self.assertNotEqual(code, 0)
            self.assertIn("family_choices.csv:12", err)
            # the sweep's family curves: the median of the runs at every sample, the threshold drawn
            runs = [summary, dict(summary, family_curve=[[p[0], 2 * p[1], p[2]] for p in summary["family_curve"]])]
            x = [0, summary["family_curve"][0][0], summary["family_curve"][-1][0] + 10]
            grid = alm_plot_sweep.family_grid(runs, x)
            self.assertTrue(all(v != v for v in grid[:, 0]))  # NaN before the first check
            self.assertAlmostEqual(grid[0, 1], summary["family_curve"][0][1])
            self.assertAlmostEqual(grid[1, 2], 2 * summary["family_curve"][-1][1])  # a run that stopped keeps its last value
            written = []
            captured = {}
            original = alm_plot_sweep.save
            alm_plot_sweep.save = lambda fig, out, name, w: captured.setdefault(name, fig)
            try:
                alm_plot_sweep.plot_family({"a": [("seed1", runs[0])], "b": [("seed1", runs[1])]}, d, written)
            finally:
                alm_plot_sweep.save = original
            ax = captured["family_curves"].axes[0]
            self.assertEqual([t.get_text() for t in ax.get_legend().get_texts()], ["a (1 seeds)", "b (1 seeds)"])
            self.assertTrue(ax.get_ylabel() and ax.get_xlabel())
            self.assertEqual(outside(captured["family_curves"]), [])  # the legend beside the curves, inside the figure
            self.assertIn(summary["family_threshold"], [line.get_ydata()[0] for line in ax.get_lines()])
            self.assertEqual(ax.get_yscale(), "log")
            alm_plot.plt.close("all")

    def test_a_sweep_whose_runs_kept_only_what_its_figures_read_is_drawn_from_the_same_numbers(self):
        binary = os.environ.get("ALM_BINARY")
        if not binary:
            self.skipTest("ALM_BINARY (the alm command) is not set")
        import numpy as np
        from alm_figures import read_steps, run_learning, run_trusted_pairs, trusted_pairs
        with tempfile.TemporaryDirectory() as d:
            arm2 = os.path.abspath(os.path.join(CONFIGS, "arm2.toml"))
            particle = os.path.abspath(os.path.join(CONFIGS, "particle.toml"))
            groups = (f'[[group]]\nname = "active"\nconfig = "{arm2}"\nset = ["max_trials=2"]\n[[group]]\nname = "always"\nconfig = "{arm2}"\n'
                      f'set = ["strategy=pid_always", "max_trials=2"]\n[[group]]\nname = "particle"\nconfig = "{particle}"\nset = ["max_trials=2"]\n')
            for name, keep in (("out", ""), ("all", 'keep_steps = "all"\n')):
                with open(os.path.join(d, f"{name}.toml"), "w") as f:
                    f.write(f"seeds = 2\n{keep}{groups}")
                subprocess.run([binary, "sweep", os.path.join(d, f"{name}.toml"), "--out", os.path.join(d, name)], check=True, capture_output=True)
            out = os.path.join(d, "out")
            for g in ("active", "always", "particle"):
                self.assertFalse(os.path.exists(os.path.join(out, g, "seed2", "steps.csv")), g)  # only what the figures read kept
                self.assertTrue(os.path.exists(os.path.join(out, g, "seed2", "visited.csv.gz")), g)
                # the calibration's trusted steps and the particle's learning curve: the same numbers as from the steps
                full = read_steps(os.path.join(d, "all", g, "seed2", "steps.csv"))
                for got, want in zip(run_trusted_pairs(os.path.join(out, g, "seed2")), trusted_pairs(full)):
                    self.assertTrue(np.array_equal(got, want), g)
            self.assertGreater(len(run_trusted_pairs(os.path.join(out, "active", "seed2"))[0]), 100)
            for got, want in zip(run_learning(os.path.join(out, "particle", "seed2")), (full["tau_before0"], full["tau0"])):
                self.assertTrue(np.array_equal(got, want, equal_nan=True))
            err = io.StringIO()
            with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
                code = alm_plot.main(["alm_plot.py", out])
            self.assertEqual(code, 0, err.getvalue())
            self.assertTrue(os.path.exists(os.path.join(out, "figures", "calibration.png")))

    def test_bad_directories_get_a_clear_message(self):
        with tempfile.TemporaryDirectory() as d:
            code, err = plot(os.path.join(d, "nowhere"))
            self.assertEqual(code, 1)
            self.assertIn("no such directory", err)
            os.makedirs(os.path.join(d, "empty"))
            code, err = plot(os.path.join(d, "empty"))
            self.assertIn("not a run directory", err)
            run = os.path.join(d, "run")
            alm.run(os.path.join(CONFIGS, "particle.toml"), run)
            os.remove(os.path.join(run, "manifest.json"))  # as older runs have none: the reader's own messages
            # an older run, without the tau_before columns
            with open(os.path.join(run, "steps.csv")) as f:
                lines = f.read().splitlines()
            header = lines[0].split(",")
            k = header.index("tau_before0")
            with open(os.path.join(run, "steps.csv"), "w") as f:
                for line in lines:
                    cells = line.split(",")
                    f.write(",".join(cells[:k] + cells[k + 1:]) + "\n")
            code, err = plot(run)
            self.assertEqual(code, 1)
            self.assertIn("older ALM", err)
            self.assertIn("not the columns of a steps.csv this ALM writes for 1 joint(s): it lacks tau_before0", err)
            # a truncated one
            with open(os.path.join(run, "steps.csv"), "w") as f:
                f.write("\n".join(lines[:50]) + "\n1,2,3\n")
            code, err = plot(run)
            self.assertEqual(code, 1)
            self.assertIn("truncated", err)


class ExampleTest(unittest.TestCase):
    def test_confidence_band_example_runs_on_a_csv(self):
        import subprocess
        import numpy as np

        with tempfile.TemporaryDirectory() as d:
            x = np.linspace(-2, 2, 800)
            np.savetxt(os.path.join(d, "data.csv"), np.column_stack([x, np.cos(x)]), delimiter=",")
            example = os.path.join(os.path.dirname(__file__), "..", "..", "examples", "confidence_band.py")
            r = subprocess.run([sys.executable, example, os.path.join(d, "data.csv"), os.path.join(d, "band.png")],
                               capture_output=True, text=True, env=dict(os.environ))
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("receptive fields", r.stdout)
            self.assertGreater(os.path.getsize(os.path.join(d, "band.png")), 5000)


class ReportTest(unittest.TestCase):
    """The report reads like a results section: rounded numbers, the thesis in a
    column beside ALM's groups, and a sentence computed from the numbers."""

    def test_results_table_rounds_adds_the_thesis_and_says_who_did_best(self):
        import alm_report

        def cell(median, q25, q75, n=10, mean=None):
            return {"n": n, "median": median, "q25": q25, "q75": q75, "mean": median if mean is None else mean, "runs": 10}

        table = {
            "active": {"first_trial_success": cell(1, 1, 1, mean=0.9), "samples_total": cell(2223.5, 1834.75, 3862.25),
                       "nmse_task": cell(0.0057123, 0.0037, 0.0082)},
            "random": {"first_trial_success": cell(0, 0, 1, mean=0.1), "samples_total": cell(4948.5, 3085.5, 6413.75),
                       "nmse_task": cell(0.55, 0.4, 0.68, n=7)},
        }
        md, sentence = alm_report.results_table("particle", table)
        self.assertIn("| samples_total | 2224 [1835, 3862] | 4948 [3086, 6414] | active 4380 |", md)
        self.assertIn("| first_trial_success | 9/10 | 1/10 |", md)
        self.assertIn("0.00571 [0.0037, 0.0082]", md)
        self.assertIn("(n = 7)", md)  # fewer runs than the group has: said
        self.assertEqual(sentence, "active does best: 9/10 runs reach the goal in one trial, in 2224 samples (median); random 1/10.")
        table["random"]["first_trial_success"] = cell(1, 1, 1, mean=0.9)
        table["random"]["samples_total"] = cell(2223.5, 2000, 2500)
        self.assertTrue(alm_report.results_table("particle", table)[1].startswith("active and random do equally well"))


    def test_the_calibration_table_gets_its_sentence(self):
        import alm_report
        md = ("| where | bound | pairs | within 1 sigma | within 2 sigma | median |\n|---|---|---|---|---|---|\n"
              "| stream | reference | 10 | 0.930 | 0.99 | 0.3 |\n| stream | calibrated | 10 | 0.716 | 0.97 | 0.6 |\n"
              "| runs | reference | 10 | 0.311 | 0.5 | 1.9 |\n| runs | calibrated | 10 | 0.520 | 0.8 | 0.4 |\n"
              "| arm | reference | 10 | 0.700 | 0.9 | 0.4 |\n| arm | calibrated | 10 | 0.800 | 0.9 | 0.4 |\n")
        self.assertEqual(alm_report.calibration_sentence(md), "The calibrated bound's 1-sigma coverage is nearer the Gaussian's 0.683 than "
                         "the reference's in 2 of 3 settings; the reference's is nearer in arm (0.700 against 0.800).")
        self.assertEqual(alm_report.calibration_sentence("| a | b |\n|---|---|\n"), "")

    def test_figures_are_numbered_with_captions_and_the_runs_figures_side_by_side(self):
        import alm_report
        with tempfile.TemporaryDirectory() as d:
            sd = os.path.join(d, "results", "particle")
            for sub in ["figures", "active/seed1/figures", "random/seed1/figures"]:
                os.makedirs(os.path.join(sd, sub))
            for f in ["figures/learning_curves.png", "active/seed1/figures/explored_density.png", "random/seed1/figures/explored_density.png"]:
                open(os.path.join(sd, f), "wb").close()
            with open(os.path.join(sd, "table.md"), "w") as f:
                f.write("| metric | active | random |\n|---|---|---|\n| trials | 1 [1, 1] | 3 [2, 4] |\n")
            self.assertEqual(alm_report.main(["alm_report.py", os.path.join(d, "report"), os.path.join(d, "results"), "particle"]), 0)
            with open(os.path.join(d, "report", "README.md")) as f:
                md = f.read()
        self.assertIn("*Figure 1: nMSE on the task against samples", md)
        self.assertIn("![active](particle-active_seed1-explored_density.png) ![random](particle-random_seed1-explored_density.png)", md)
        self.assertIn("*Figure 2: where the samples were taken in position-velocity space (thesis Fig. 5.1a); seed 1 of active, random (left to right).*", md)
        self.assertIn("- setpoints: the data clouds a run collected; for random, the thesis's retraining clouds", md)
        self.assertNotIn("qualitative", md)


class GridTest(unittest.TestCase):
    def test_the_keys_a_grid_varies_are_found_in_the_resolved_configurations(self):
        configs = {
            "a-theta_1": {"seed": 1, "theta": 1.0, "confidence": "sigma", "explore.cloud_size": 100},
            "a-theta_2": {"seed": 1, "theta": 2.0, "confidence": "sigma", "explore.cloud_size": 100},
            "a-theta_4": {"seed": 1, "theta": 4.0, "confidence": "sigma", "explore.cloud_size": 50},
            "b-theta_4": {"seed": 2, "theta": 4.0, "confidence": "interval", "explore.cloud_size": 50},
        }
        # theta has three values; cloud_size two (a comparison, not a grid); seed and text keys never
        self.assertEqual(alm_plot_sweep.grid_keys(configs), ["theta"])
        self.assertEqual(alm_plot_sweep.grid_keys({}), [])


class ReadmeTableTest(unittest.TestCase):
    """The README's result table is generated from the arm sweep's table.csv, the copy the
    repository keeps of the main job's (docs/results/arm2.csv); scripts/run checks it against
    its own results."""

    def test_the_readme_shows_the_table_its_results_give(self):
        import alm_readme
        root = os.path.join(os.path.dirname(__file__), "..", "..")
        code = alm_readme.main(["alm_readme.py", "--check", os.path.join(root, "README.md"), os.path.join(root, "docs", "results", "arm2.csv")])
        self.assertEqual(code, 0, "README.md's table is not docs/results/arm2.csv's: python/alm_readme.py README.md docs/results/arm2.csv")

    def test_other_results_give_another_table_and_bad_ones_an_error(self):
        import alm_readme
        root = os.path.join(os.path.dirname(__file__), "..", "..")
        with open(os.path.join(root, "docs", "results", "arm2.csv")) as f:
            rows = f.read().splitlines()
        with tempfile.TemporaryDirectory() as d:
            changed = os.path.join(d, "table.csv")
            with open(changed, "w") as f:  # three random runs reach the threshold now
                f.write("\n".join(r.replace("random,10,10,reached_goal,10,0,0,0,0", "random,10,10,reached_goal,10,0,0,1,0.3") for r in rows) + "\n")
            self.assertIn("| 3 of 10 |", alm_readme.render(changed))
            readme = os.path.join(d, "README.md")
            shutil.copy(os.path.join(root, "README.md"), readme)
            err = io.StringIO()
            with contextlib.redirect_stderr(err):
                self.assertEqual(alm_readme.main(["alm_readme.py", "--check", readme, changed]), 1)
            self.assertIn("+| runs reaching the threshold | 10 of 10 | 10 of 10 | 3 of 10 |", err.getvalue())
            with contextlib.redirect_stdout(io.StringIO()):
                self.assertEqual(alm_readme.main(["alm_readme.py", readme, changed]), 0)
            self.assertEqual(alm_readme.main(["alm_readme.py", "--check", readme, changed]), 0)  # rewritten
            with open(changed, "a") as f:
                f.write("random,10,10,trials\n")
            with self.assertRaisesRegex(alm_readme.ReadmeError, r"table.csv:%d: not a row" % (len(rows) + 1)):
                alm_readme.render(changed)


if __name__ == "__main__":
    unittest.main()
