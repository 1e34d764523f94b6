#!/usr/bin/python3
"""max_uncertainty written in Python: of fresh candidates from the family, practise the one whose
desired states the model knows least, as the built-in curriculum does it
(experiment/src/curricula/max_uncertainty.cpp, without its screening option), so that a run with
either makes the same choices and gives the same steps.csv.

A candidate's score is the share of up to `states` evenly spaced desired states where the model
has no bound (sigma = inf), and between equal shares the larger mean finite sigma, added as
s / (1 + s) / (states + 1): less than one state's share.

    /usr/bin/python3 examples/max_uncertainty.py configs/arm2.toml runs/py-maxunc family.waypoint_range=0.3 [key=value ...]

Start here for a curriculum of your own: subclass alm.Curriculum, draw candidates in next(), score
them in choose() with the model's predictions.
"""

import math
import sys

import numpy as np

import alm


class MaxUncertainty(alm.Curriculum):
    name = "max_uncertainty"
    adaptive = True

    def configure(self, config, dims, seed):
        self.rng, self.dims = alm.Random(seed), dims  # the practice stream, as the built-in one draws it
        self.states = max(200, config["family"]["score_states"])

    def next(self, trial):
        return [self.rng.uniform() for _ in range(self.dims)]

    def uncertainty(self, states, model):
        if len(states) == 0:
            return 0.0
        stride = max(1, len(states) // max(1, self.states))
        _, conf = model.predict_batch(states[::stride])
        points, unknown, finite, total = len(conf), 0, 0, 0.0
        for c in conf:
            if not np.isfinite(c).all():
                unknown += 1
                continue
            total += float(np.mean(c))
            finite += 1
        mean = total / finite if finite else 0.0
        return unknown / points + (mean / (1.0 + mean)) / (points + 1)

    def choose(self, candidates, model):
        scores = [self.uncertainty(c.states, model) for c in candidates]
        best = 0
        for k, s in enumerate(scores):  # the first of the largest (NaN never wins)
            if s > scores[best] or math.isnan(scores[best]):
                best = k
        return best, scores


def main(argv):
    if len(argv) < 3:
        sys.exit(__doc__.split("\n\n")[2])
    overrides = {}
    for a in argv[3:]:
        key, _, value = a.partition("=")
        overrides[key.replace(".", "__")] = int(value) if value.lstrip("-").isdigit() else float(value)
    run = alm.run(argv[1], argv[2], curriculum=MaxUncertainty(), **overrides)
    print(f"{run.dir}: {run.summary['trials']} trials, nmse_family {run.summary.get('nmse_family')}")


if __name__ == "__main__":
    main(sys.argv)
