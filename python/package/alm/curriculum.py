"""Curricula written in Python: subclass alm.Curriculum and give an instance to alm.run.

    import alm

    class Widest(alm.Curriculum):
        name = "widest"                    # recorded as curriculum = "python:widest"
        adaptive = True                    # choose among fresh candidates before each trial
        def configure(self, config, dims, seed):
            self.rng, self.dims = alm.Random(seed), dims
        def next(self, trial):             # a candidate's point in the family's [0, 1]^dims
            return [self.rng.uniform() for _ in range(self.dims)]
        def choose(self, candidates, model):
            spread = [c.states[:, 0].ptp() for c in candidates]
            return max(range(len(candidates)), key=spread.__getitem__), spread

    run = alm.run("configs/arm2.toml", "runs/widest", curriculum=Widest(), family__waypoint_range=0.3)

A curriculum decides what each trial practises: a member of the configuration's [family] (its
point u in [0, 1]^dims; the family maps it to a movement and checks it as it checks the
movement). One that is not adaptive gives the point of every trial from next(trial) (None: the
configured movement); the run asks for them before the first trial. An adaptive one is asked
before each trial for family.candidates points by next(trial), is handed those the arm can follow
as alm.Candidate objects (u, states: the desired states as the model's inputs, q, qd, qdd per
row, samples), and the model as it is (an alm.ModelView: predict, predict_batch, valid during the
call), and returns the index of the one to practise, or (index, scores) to have family_choices.csv
record how it scored each; after the trial, practised(error) gives the robot's own error on it.

alm.Random(seed) is the library's generator: given the seed configure receives (the practice
stream's), it draws the points the built-in random, max_uncertainty and info_gain curricula draw.
The records say curriculum = "python:NAME"; the replay and alm plot read them as any other.
"""

from typing import Any, Optional, Sequence, Tuple, Union

from ._alm import Candidate, ModelView


class Curriculum:
    """The base of curricula written in Python; override next (and choose, when adaptive)."""

    #: the curriculum's name, a Python identifier: configurations call it "python:NAME"
    name: Optional[str] = None
    #: whether it chooses among fresh candidates before each trial (then choose is called)
    adaptive: bool = False

    def configure(self, config: dict[str, Any], dims: int, seed: int) -> None:
        """Called once before the run starts: the resolved configuration as a dict, the family's
        dimensions, and the seed of the practice stream (for alm.Random)."""

    def next(self, trial: int) -> Optional[Sequence[float]]:
        """The point trial `trial` (1, 2, ...) practises, or an adaptive curriculum's next
        candidate; None: the configured movement."""
        raise NotImplementedError(type(self).__name__ + ".next")

    def choose(self, candidates: list[Candidate], model: ModelView) -> Union[int, Tuple[int, Sequence[float]]]:
        """An adaptive curriculum's choice: the index of the candidate to practise, or (index,
        scores), one score per candidate (larger: preferred)."""
        return 0

    def practised(self, error: float) -> None:
        """After the trial that practised the last choice: the robot's own error on it (the nMSE
        of the model's predictions just before each update)."""
