"""Strategies written in Python: subclass alm.Strategy and give an instance to alm.run.

    import alm

    class Hold(alm.Strategy):
        name = "hold"                      # recorded as strategy = "python:hold"
        def supports(self, task: str) -> bool:
            return task == "track"
        def step(self, ctx, step):         # one control step
            ctx.act(step.command, alm.Mode.controlled, step.qdd_desired, step.p, alm.Gains.low)
            return True                    # it acted on the task (False: it explored)

    run = alm.run("configs/arm2.toml", "runs/hold", strategy=Hold())

The run calls the methods below exactly where it calls a built-in strategy's (the explorer
interface of alm/explore/explorer.hpp, thesis chapter 4): configure once the configuration is
resolved, gather (a phase before the trials, where gathers says so), then per trial begin_trial,
step at every control step, end_trial. `ctx` (an alm.Context) is what the strategy may do: read
the state, ask the model, act, put a simulated plant into a state, draw the run's seeded random
numbers, open and close setpoints; it is valid only during the call it is given to. `step` (an
alm.Step) holds the state, the desired acceleration, the tracking error, the model's prediction
and bound (step.p) and the task's model-based command.

A strategy's steps are recorded, scored and replayed as a built-in one's: steps.csv, trials.csv,
summary.json and config.toml say strategy = "python:NAME". `alm run` cannot run such a
configuration on its own (it has no Python strategy to call) and says so.
"""

from typing import Any, Optional, Tuple

from ._alm import Context, Step


class Strategy:
    """The base of strategies written in Python; override step (and what else you need)."""

    #: the strategy's name, a Python identifier: configurations call it "python:NAME"
    name: Optional[str] = None

    def configure(self, config: dict[str, Any]) -> None:
        """Called once before the run starts, with its resolved configuration as a dict (what
        config.toml holds: config["explore"]["completion_kp"], config["theta"], ...)."""

    def supports(self, task):
        """Whether the strategy can explore a task of this kind: "reach" or "track"."""
        return True

    def gathers(self, task: str) -> bool:
        """Whether it gathers data in a phase of its own before the trials (then one trial follows)."""
        return False

    def gather(self, ctx: Context) -> Optional[Tuple[int, bool]]:
        """That phase: returns (samples, learned) or None."""
        return None

    def begin_trial(self, ctx: Context) -> None:
        """Before each trial."""

    def step(self, ctx: Context, step: Step) -> bool:
        """One control step: act once with ctx.act (or more while exploring); return True when
        it acted on the task (a controlled step), False when it explored instead."""
        raise NotImplementedError(type(self).__name__ + ".step")

    def gives_up(self) -> bool:
        """Reach tasks: whether a trial ends when the plant stalls or overshoots the goal."""
        return False

    def end_trial(self, ctx: Context, end: str) -> None:
        """After a trial that ended with `end` (goal, stuck, overshoot, step_limit, tracked, continue)."""
