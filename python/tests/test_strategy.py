"""Strategies and curricula written in Python (alm.Strategy, alm.Curriculum) run by alm.run as the
built-in ones are: ports of pid_completion, random, max_uncertainty and the random curriculum give
steps.csv byte-identical to the C++ ones', their records name them, and their mistakes are
reported, not crashed on."""
import filecmp
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

HERE = os.path.dirname(__file__)
sys.path.insert(0, os.path.join(HERE, "..", "..", "examples"))
import alm  # noqa: E402
from max_uncertainty import MaxUncertainty  # noqa: E402
from pid_completion import PidCompletion  # noqa: E402

ROOT = os.path.join(HERE, "..", "..")
ARM2 = os.path.join(ROOT, "configs", "arm2.toml")
PARTICLE = os.path.join(ROOT, "configs", "particle.toml")


class RandomPort(alm.Strategy):
    """The thesis's random baseline (explore/src/random_baseline.cpp) in Python: the run's random
    numbers, set_state, setpoints, gives_up, and on a track task the flailing before the trials."""

    name = "random_port"

    def configure(self, config):
        r, arm, e = config["random"], config["arm"], config["explore"]
        self.every, self.spread, self.retrain = r["every"], r["std"], r["retrain_points"]
        self.flail_steps, self.flail_budget, self.eval_every = arm["flail_steps"], arm["flail_budget"], arm["eval_every"]
        self.kp, self.kd = e["completion_kp"], e["completion_kd"]

    def gathers(self, task):
        return task == "track"

    def gather(self, ctx):
        lo, hi = ctx.task_range()
        lo, hi = lo - 0.5, hi + 0.5
        n = ctx.dof
        kp = np.broadcast_to(np.asarray(self.kp, float), (n,))
        kd = np.broadcast_to(np.asarray(self.kd, float), (n,))
        integral, samples, learned, target = np.zeros(n), 0, False, np.zeros(n)
        while samples < self.flail_budget:
            if samples % self.flail_steps == 0:
                target = np.array([ctx.uniform(lo[i], hi[i]) for i in range(n)])
            e, e_rate = target - ctx.q(), -ctx.qd()
            integral = np.minimum(np.maximum(integral + ctx.dt * e, -np.inf), np.inf)
            u = kp * e + np.zeros(n) * integral + kd * e_rate
            ctx.act(u, alm.Mode.exploring, None, None, alm.Gains.high)
            samples += 1
            if samples % self.eval_every == 0 and ctx.task_learned():
                learned = True
                break
        return samples, learned

    def begin_trial(self, ctx):
        self.since = 0

    def thrust(self, ctx):
        return np.array([ctx.normal(0.0, self.spread) for _ in range(ctx.dof)])

    def step(self, ctx, step):
        if ctx.task == "reach" and self.since == self.every:
            ctx.act(self.thrust(ctx), alm.Mode.exploring, None, None, alm.Gains.low)
            self.since = 0
            return False
        ctx.act(step.command, alm.Mode.controlled, step.qdd_desired, step.p, alm.Gains.low)
        self.since += 1
        return True

    def gives_up(self):
        return True

    def end_trial(self, ctx, end):
        if ctx.task != "reach" or end not in ("stuck", "overshoot"):
            return
        q, qd = ctx.q(), ctx.qd()
        ctx.begin_setpoint()
        for _ in range(self.retrain):
            ctx.set_state(q, qd)
            ctx.act(self.thrust(ctx), alm.Mode.exploring, None, None, alm.Gains.low)
        ctx.end_setpoint()


class Failing(alm.Strategy):
    name = "failing"

    def __init__(self, after, kind="raise"):
        self.after, self.kind, self.n, self.kept = after, kind, 0, None

    def step(self, ctx, step):
        self.n += 1
        if self.n > self.after:
            if self.kind == "raise":
                raise ZeroDivisionError("the strategy's own mistake")
            if self.kind == "return":
                return "yes"
            if self.kind == "shape":
                ctx.act(np.zeros(ctx.dof + 1), alm.Mode.controlled)
        self.kept = ctx
        ctx.act(step.command, alm.Mode.controlled, step.qdd_desired, step.p)
        return True


class PythonStrategyTest(unittest.TestCase):
    def same_as_builtin(self, d, config, strategy, builtin, **overrides):
        c = alm.run(config, os.path.join(d, "c"), strategy=builtin, **overrides)
        p = alm.run(config, os.path.join(d, "p"), strategy=strategy, **overrides)
        self.assertTrue(filecmp.cmp(os.path.join(d, "c", "steps.csv"), os.path.join(d, "p", "steps.csv"), shallow=False))
        return c, p

    def test_pid_completion_port_gives_the_same_steps_byte_for_byte(self):
        for overrides in ({"seed": 2}, {"explore__completion_feedforward": True}, {"explore__completion_resume": True, "max_trials": 4}):
            with self.subTest(**overrides), tempfile.TemporaryDirectory() as d:
                c, p = self.same_as_builtin(d, ARM2, PidCompletion(), "pid_completion", **overrides)
                self.assertGreater(c.summary["samples_high_gain"], 0)  # the completion was exercised
                self.assertEqual(p.summary["strategy"], "python:pid_completion")
                self.assertEqual(list(p.trials["strategy"]), ["python:pid_completion"] * len(p.trials))
                self.assertEqual(p.settings["strategy"], "python:pid_completion")
                self.assertEqual(c.summary["samples_high_gain"], p.summary["samples_high_gain"])
                self.assertEqual(c.summary["nmse_task"], p.summary["nmse_task"])

    def test_random_port_on_both_tasks(self):
        # reach: the run's random numbers, set_state and the retraining setpoints; track: gather
        for config, overrides in ((PARTICLE, {"max_trials": 4, "random__every": 2}), (ARM2, {"arm__flail_budget": 4000})):
            with self.subTest(config=os.path.basename(config)), tempfile.TemporaryDirectory() as d:
                c, p = self.same_as_builtin(d, config, RandomPort(), "random", **overrides)
                self.assertGreater(c.summary["samples_exploration"], 0)

    def test_records_are_read_as_a_builtin_strategys(self):
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "r")
            run = alm.run(ARM2, out, strategy=PidCompletion(), max_trials=2)
            again = alm.load_run(out)
            self.assertEqual(again.summary, run.summary)
            np.testing.assert_array_equal(again.steps["tau0"], run.steps["tau0"])
            summary, steps = run  # a Run unpacks as (summary, steps)
            self.assertIs(steps, run.steps)
            self.assertEqual(run["summary"]["strategy"], "python:pid_completion")
            # the command line reads it (alm plot draws it) but cannot run it: no Python strategy to call
            alm_binary = os.environ.get("ALM_BINARY")
            if alm_binary:
                r = subprocess.run([alm_binary, "run", os.path.join(out, "config.toml"), "--out", os.path.join(d, "cli")], capture_output=True, text=True)
                self.assertNotEqual(r.returncode, 0)
                self.assertIn("python:pid_completion is a strategy written in Python", r.stderr)
                self.assertFalse(os.path.exists(os.path.join(d, "cli", "summary.json")))

    def test_a_strategys_exception_stops_the_run_and_is_raised_again(self):
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "r")
            with self.assertRaisesRegex(ZeroDivisionError, "the strategy's own mistake"):
                alm.run(ARM2, out, strategy=Failing(50), max_trials=2)
            self.assertFalse(os.path.exists(os.path.join(out, "summary.json")))
            with open(os.path.join(out, "INCOMPLETE")) as f:
                self.assertIn("ZeroDivisionError", f.read())
            self.assertFalse(alm.load_run(out).complete)
            self.assertGreaterEqual(len(alm.load_run(out).steps), 50)  # what was done is kept

    def test_misuse_is_an_error_that_says_what(self):
        with tempfile.TemporaryDirectory() as d:
            with self.assertRaisesRegex(TypeError, "must return True"):
                alm.run(ARM2, os.path.join(d, "a"), strategy=Failing(3, "return"))
            kept = Failing(10 ** 9)
            alm.run(ARM2, os.path.join(d, "b"), strategy=kept, max_trials=1)
            with self.assertRaisesRegex(RuntimeError, "belongs to a strategy call that has returned"):
                kept.kept.q()  # the Context outlives the run, but is no longer usable
            with self.assertRaisesRegex(ValueError, r"tau must have shape \(2,\)"):
                alm.run(ARM2, os.path.join(d, "c"), strategy=Failing(3, "shape"))
            bad = Failing(1)
            bad.name = "not a name"
            with self.assertRaisesRegex(ValueError, "must be a Python identifier"):
                alm.run(ARM2, os.path.join(d, "d"), strategy=bad)
            with self.assertRaisesRegex(TypeError, "alm.Strategy"):
                alm.run(ARM2, os.path.join(d, "e"), strategy=42)
            with self.assertRaisesRegex(alm.ConfigError, "strategy written in Python"):
                alm.run(ARM2, os.path.join(d, "f"), strategy="python:elsewhere")

            class ReachOnly(alm.Strategy):
                name = "reach_only"

                def supports(self, task):
                    return task == "reach"

                def step(self, ctx, step):
                    return True
            with self.assertRaisesRegex(alm.ConfigError, "cannot explore the arm task"):
                alm.run(ARM2, os.path.join(d, "g"), strategy=ReachOnly())
            self.assertFalse(os.path.exists(os.path.join(d, "g")))  # refused before anything is written


class RandomMembers(alm.Curriculum):
    """The built-in random curriculum in Python: a fresh member every trial from the practice stream."""

    name = "random_members"

    def configure(self, config, dims, seed):
        self.rng, self.dims = alm.Random(seed), dims

    def next(self, trial):
        return [self.rng.uniform() for _ in range(self.dims)]


class BadChoice(alm.Curriculum):
    name = "bad_choice"
    adaptive = True

    def __init__(self, kind):
        self.kind, self.kept = kind, None

    def configure(self, config, dims, seed):
        self.dims = dims

    def next(self, trial):
        return [0.5] * self.dims

    def choose(self, candidates, model):
        self.kept = model
        if self.kind == "index":
            return len(candidates)
        if self.kind == "scores":
            return 0, [1.0]
        if self.kind == "raise":
            raise KeyError("the curriculum's own mistake")
        return 0


FAMILY = {"family__waypoint_range": 0.3, "family__heldout": 3, "max_trials": 3}


class PythonCurriculumTest(unittest.TestCase):
    def test_ports_choose_as_the_builtin_ones_byte_for_byte(self):
        for builtin, port in (("max_uncertainty", MaxUncertainty()), ("random", RandomMembers())):
            with self.subTest(builtin), tempfile.TemporaryDirectory() as d:
                c = alm.run(ARM2, os.path.join(d, "c"), curriculum=builtin, **FAMILY)
                p = alm.run(ARM2, os.path.join(d, "p"), curriculum=port, **FAMILY)
                self.assertTrue(filecmp.cmp(os.path.join(d, "c", "steps.csv"), os.path.join(d, "p", "steps.csv"), shallow=False))
                self.assertEqual(p.settings["curriculum"], "python:" + port.name)
                self.assertEqual(p.summary["nmse_family"], c.summary["nmse_family"])
                if builtin == "max_uncertainty":  # every candidate scored as the C++ scores it, and recorded
                    self.assertTrue(filecmp.cmp(os.path.join(d, "c", "family_choices.csv"), os.path.join(d, "p", "family_choices.csv"), shallow=False))
                    chosen = p.choices["candidate"][p.choices["chosen"]]
                    self.assertGreater(len(set(chosen.tolist())), 1)  # it did choose among them

    def test_misuse_is_an_error_that_says_what(self):
        with tempfile.TemporaryDirectory() as d:
            with self.assertRaisesRegex(ValueError, "chose candidate 64 of 64"):
                alm.run(ARM2, os.path.join(d, "a"), curriculum=BadChoice("index"), **FAMILY)
            with self.assertRaisesRegex(ValueError, "gave 1 scores for 64 candidates"):
                alm.run(ARM2, os.path.join(d, "b"), curriculum=BadChoice("scores"), **FAMILY)
            with self.assertRaisesRegex(KeyError, "the curriculum's own mistake"):
                alm.run(ARM2, os.path.join(d, "c"), curriculum=BadChoice("raise"), **FAMILY)
            with open(os.path.join(d, "c", "INCOMPLETE")) as f:
                self.assertIn("KeyError", f.read())
            kept = BadChoice("fine")
            alm.run(ARM2, os.path.join(d, "e"), curriculum=kept, **FAMILY)
            with self.assertRaisesRegex(RuntimeError, "belongs to a curriculum call that has returned"):
                kept.kept.predict_batch(np.zeros((1, 6)))
            with self.assertRaisesRegex(alm.ConfigError, "curriculum written in Python"):
                alm.run(ARM2, os.path.join(d, "f"), curriculum="python:elsewhere", **FAMILY)
            with self.assertRaisesRegex(TypeError, "alm.Curriculum"):
                alm.run(ARM2, os.path.join(d, "g"), curriculum=object(), **FAMILY)


if __name__ == "__main__":
    unittest.main()
