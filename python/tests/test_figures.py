"""Every figure alm plot and the main job draw, opened as matplotlib objects and checked: labelled
axes, legends, nothing drawn outside the figure (apart from test_plot.py, which checks that the
figures are written and what bad directories get)."""
import os
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
import alm  # noqa: E402
import alm_plot  # noqa: E402
import alm_plot_sweep  # noqa: E402

CONFIGS = os.path.join(os.path.dirname(__file__), "..", "..", "configs")


def captured_figures(module, call):
    """Every figure `module` saves during call(), by name (its matplotlib objects, not files)."""
    figs = {}
    original = module.save

    def keep(fig, out, name, written):
        figs[name] = fig
        written.append(name)
    module.save = keep
    try:
        call()
    finally:
        module.save = original
    return figs


def outside(fig):
    """How far (inches) what the figure draws (titles, labels, the ticks shown, legends) reaches
    beyond its edges: left, bottom, right, top; all <= 0 when nothing is clipped."""
    fig.canvas.draw()
    tight = fig.get_tightbbox(fig.canvas.get_renderer())
    w, h = fig.get_size_inches()
    over = [round(-tight.x0, 2), round(-tight.y0, 2), round(tight.x1 - w, 2), round(tight.y1 - h, 2)]
    return [o for o in over if o > 0.02]


class FigureQualityTest(unittest.TestCase):
    """Every figure alm plot draws, opened as matplotlib objects: labelled axes (units where there
    are any), the group names in legends, nothing drawn outside the figure, no panel for a metric
    that is the same in every run, the threshold drawn where it decides."""

    def sweep(self, d, name, text):
        binary = os.environ.get("ALM_BINARY")
        if not binary:
            self.skipTest("ALM_BINARY (the alm command) is not set")
        path = os.path.join(d, name + ".toml")
        with open(path, "w") as f:
            f.write(text)
        out = os.path.join(d, name)
        subprocess.run([binary, "sweep", path, "--out", out], check=True, capture_output=True)
        return out

    def check_axes(self, name, fig):
        for ax in fig.axes:
            if not ax.axison or not (ax.lines or ax.collections or ax.patches or ax.images):
                continue
            self.assertTrue(ax.get_ylabel().strip(), f"{name}: a panel without a y label ({ax.get_title()!r})")
            self.assertNotIn(ax.get_title(), alm_plot_sweep.METRICS, f"{name}: a panel titled by its key")
        self.assertEqual(outside(fig), [], f"{name}: drawn outside the figure")

    def test_the_calibration_studys_figure(self):
        """python/alm_calibration.py's figure, the main job's, on errors of known calibration: a
        Gaussian error with sigma the truth (on the diagonal) against one with half its sigma."""
        import numpy as np
        sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
        import alm_calibration
        rng = np.random.default_rng(1)
        sig = rng.uniform(0.5, 2.0, 4000)
        err = np.abs(rng.normal(0.0, sig))
        titles = ["cross stream, noisy held-out targets", "joints-2 stream, noisy held-out targets",
                  "particle, trusted steps (all seeds of the sweep)", "arm, trusted steps (all seeds of the sweep)"]
        panels = [(t, {"reference": (err, sig / 2), "calibrated": (err, sig)}) for t in titles]
        fig, rows = alm_calibration.figure(panels)
        self.check_axes("calibration", fig)
        self.assertEqual(len(fig.axes), 4)
        for ax, t in zip(fig.axes, titles):
            self.assertEqual(ax.get_title(), t)
            self.assertTrue(ax.get_xlabel().strip())
            legend = [x.get_text() for x in ax.get_legend().get_texts()]
            self.assertEqual(legend[0], "calibrated (diagonal)")
            self.assertTrue(legend[1].startswith("reference: ") and legend[2].startswith("calibrated: "), legend)
        # the table: the calibrated bound's Gaussian coverage, the halved one's far below
        calibrated = [r for r in rows if "| calibrated |" in r][0].split("|")
        self.assertAlmostEqual(float(calibrated[4]), 0.683, delta=0.03)
        self.assertAlmostEqual(float(calibrated[5]), 0.954, delta=0.02)
        reference = [r for r in rows if "| reference |" in r][0].split("|")
        self.assertLess(float(reference[4]), 0.45)
        alm_plot.plt.close("all")

    def test_a_familys_run_figures(self):
        with tempfile.TemporaryDirectory() as d:
            chooser = os.path.join(d, "chooser")
            alm.run(os.path.join(CONFIGS, "arm2.toml"), chooser, max_trials=2, family__waypoint_range=0.2, family__heldout=3,
                    curriculum="max_uncertainty", family__candidates=5)
            figs = captured_figures(alm_plot, lambda: alm_plot.plot_run(chooser))
            for n in ("family_nmse", "family_tracking", "family_choices"):
                self.assertIn(n, figs)
            for name, fig in figs.items():
                with self.subTest(figure=name):
                    self.check_axes(name, fig)
            # the choices: the trials' colour bar in whole trials, the uniform draws' line in the legend
            choices = figs["family_choices"]
            bar = [ax for ax in choices.axes if ax.get_ylabel() == "trial"][0]
            ticks = [t for t in bar.get_yticks() if bar.get_ylim()[0] <= t <= bar.get_ylim()[1]]
            self.assertTrue(ticks and all(float(t).is_integer() for t in ticks), ticks)
            spread = [ax for ax in choices.axes if ax.get_xlabel() == "trial"][0]
            self.assertIn("uniform draws, on average", [t.get_text() for t in spread.get_legend().get_texts()])
            alm_plot.plt.close("all")

    def test_every_sweep_and_run_figure(self):
        arm2 = os.path.abspath(os.path.join(CONFIGS, "arm2.toml"))
        particle = os.path.abspath(os.path.join(CONFIGS, "particle.toml"))
        particle_random = os.path.abspath(os.path.join(CONFIGS, "particle-random.toml"))
        with tempfile.TemporaryDirectory() as d:
            arm = self.sweep(d, "arm", f'seeds = 2\n[[group]]\nname = "active"\nconfig = "{arm2}"\nset = ["max_trials=3"]\n'
                                       f'[[group]]\nname = "always"\nconfig = "{arm2}"\nset = ["strategy=pid_always", "max_trials=2"]\n')
            part = self.sweep(d, "particle", f'seeds = 2\n[[group]]\nname = "active"\nconfig = "{particle}"\nset = ["max_trials=2"]\n'
                                             f'[[group]]\nname = "random"\nconfig = "{particle_random}"\nset = ["max_trials=2"]\n')
            grid = self.sweep(d, "grid", f'seeds = 2\n[[group]]\nname = "active"\nconfig = "{particle}"\nset = ["max_trials=2"]\n'
                                         f'[[group]]\nname = "random"\nconfig = "{particle_random}"\nset = ["max_trials=2"]\n[grid]\ntheta = [0.5, 1.0, 2.0]\n')
            arm_figs = captured_figures(alm_plot_sweep, lambda: alm_plot_sweep.plot_sweep(arm))
            part_figs = captured_figures(alm_plot_sweep, lambda: alm_plot_sweep.plot_sweep(part))
            grid_figs = captured_figures(alm_plot_sweep, lambda: alm_plot_sweep.plot_sweep(grid))
            run_figs = {}
            for run in (os.path.join(arm, "active", "seed1"), os.path.join(part, "active", "seed1")):
                run_figs.update({f"{os.path.basename(os.path.dirname(os.path.dirname(run)))}/{k}": v
                                 for k, v in captured_figures(alm_plot, lambda: alm_plot.plot_run(run)).items()})
            for name, fig in {**{"arm/" + k: v for k, v in arm_figs.items()}, **{"particle/" + k: v for k, v in part_figs.items()},
                              **{"grid/" + k: v for k, v in grid_figs.items()}, **run_figs}.items():
                with self.subTest(figure=name):
                    self.check_axes(name, fig)
            self.assertIn("metrics_vs_theta", grid_figs)
            self.assertGreaterEqual(len(run_figs), 6)
            # the particle never uses high gains: no panel for it, the caption says so
            titles = [ax.get_title() for ax in part_figs["metrics"].axes]
            self.assertNotIn("samples under high-gain PID", titles)
            self.assertIn("samples under high-gain PID 0", part_figs["metrics"]._suptitle.get_text())
            # the arm's threshold on the task's nMSE and on its learning curves
            nmse = [ax for ax in arm_figs["metrics"].axes if ax.get_title().startswith("nMSE on the task")][0]
            self.assertIn("threshold 0.01", [t.get_text() for t in nmse.get_legend().get_texts()])
            curves = arm_figs["learning_curves"].axes[0]
            self.assertEqual([t.get_text() for t in curves.get_legend().get_texts()], ["active", "always", "threshold 0.01"])
            # the grid's legend: the groups' names, not their override strings
            legend = grid_figs["metrics_vs_theta"].legends[0]
            self.assertEqual(sorted(t.get_text() for t in legend.get_texts()), ["active", "random"])
            # a layout without large empty areas: at most one empty cell of the panel grid
            for name, fig in (("arm", arm_figs["metrics"]), ("particle", part_figs["metrics"])):
                empty = [ax for ax in fig.axes if not ax.axison]
                self.assertLessEqual(len(empty), 1, name)
            alm_plot.plt.close("all")


if __name__ == "__main__":
    unittest.main()
