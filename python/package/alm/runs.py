"""A run's records as one type, alm.Run: what alm.run returns and alm.load_run reads."""

import os
import tomllib
from typing import Any, Iterator, Optional, Union

import numpy as np

from . import _alm


class Run:
    """A run directory's records, on NumPy.

    dir         the run directory
    summary     summary.json as a dict (None if the run did not finish)
    complete    whether it finished
    incomplete  why it stopped (INCOMPLETE's text), or None
    config      the resolved configuration, as config.toml's text; settings: the same as a dict
    trials      trials.csv as a structured array, one field per column
    steps       steps.csv as a structured array (steps["q0"], steps["mode"], ...), read by the
                runs' own reader: integers for step, trial, trusted, setpoint and rfs, text for
                mode, floats for the rest
    choices     an adaptive curriculum's choices (family_choices.csv) as a dict of arrays, one
                entry per candidate of every trial (trial, candidate from 1, chosen, score,
                points), or None

    A Run also unpacks as (summary, steps) and answers run["summary"], run["steps"], ... as a dict.
    """

    __slots__ = ("dir", "summary", "complete", "incomplete", "config", "trials", "steps", "choices")
    _fields = ("summary", "complete", "incomplete", "config", "trials", "steps", "choices")

    dir: str
    summary: Optional[dict[str, Any]]
    complete: bool
    incomplete: Optional[str]
    config: str
    trials: Optional[np.ndarray]
    steps: np.ndarray
    choices: Optional[dict[str, np.ndarray]]

    def __init__(self, dir: Union[str, os.PathLike], summary: Optional[dict[str, Any]], complete: bool, incomplete: Optional[str], config: str,
                 trials: Optional[np.ndarray], steps: np.ndarray, choices: Optional[dict[str, np.ndarray]]) -> None:
        self.dir = os.fspath(dir)
        self.summary, self.complete, self.incomplete = summary, complete, incomplete
        self.config, self.trials, self.steps, self.choices = config, trials, steps, choices

    @property
    def settings(self) -> dict[str, Any]:
        """The resolved configuration as a dict (config.toml read by Python's TOML reader)."""
        return tomllib.loads(self.config)

    def __iter__(self) -> Iterator[Any]:
        return iter((self.summary, self.steps))

    def __getitem__(self, key: str) -> Any:
        if key not in self._fields:
            raise KeyError(key)
        return getattr(self, key)

    def keys(self) -> list[str]:
        return list(self._fields)

    def __repr__(self) -> str:
        state = "complete" if self.complete else "incomplete"
        return f"alm.Run({self.dir!r}, {state}, {len(self.steps)} steps)"


def load_run(run_dir: Union[str, os.PathLike], verify: bool = True) -> Run:
    """load_run(run_dir, verify=True) -> alm.Run: a run directory's records.

    verify: first check the run's files against its manifest (alm.verify_run); False reads a
        damaged run as it is.
    Raises FileNotFoundError for a missing directory, ValueError for one that is not a run's or
    whose files are damaged (naming the file and line), alm.DamagedRun (a ValueError) for a
    finished run whose files do not match its manifest (naming each one)."""
    return Run(run_dir, **_alm._load_run(os.fspath(run_dir), verify))


def run(config: Union[str, os.PathLike, dict[str, Any]], out_dir: Union[str, os.PathLike], **overrides: Any) -> Run:
    """run(config, out_dir, strategy=None, **overrides) -> alm.Run: one experiment, as `alm run`.

    config: a TOML file's path, or a dict of keys ({"task": "arm", "plant.engine": "ode"}).
    out_dir: the run directory (it must not exist or be empty: FileExistsError otherwise).
    strategy: a built-in strategy's name, or an alm.Strategy (a strategy written in Python; the
        records call it "python:NAME").
    overrides: keys with __ for dots (plant__mass=2.0, seed=3), applied together after the file.
    Errors: FileNotFoundError (no such file), alm.ConfigError (a ValueError) naming the key; an
    exception a Python strategy raises stops the run (INCOMPLETE says why) and is raised again."""
    given: Union[str, dict[str, Any]] = os.fspath(config) if isinstance(config, os.PathLike) else config
    _alm._run(given, os.fspath(out_dir), **overrides)
    return load_run(out_dir)
