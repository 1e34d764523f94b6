#!/usr/bin/python3
"""What a strategy written in Python costs per control step (docs/python.md).

Runs the same configuration with the built-in pid_completion and with its Python port
(examples/pid_completion.py), interleaved, several rounds, and prints each run's wall time per
step, the difference per step (the Python call, the Step's copy, the Context's calls) and whether
the two steps.csv are byte-identical. The movement's threshold is set out of reach so that every
trial runs; learning and simulation are the same in both, so the difference is the strategy's.

    PYTHONPATH=build/release/python /usr/bin/python3 bench/python_strategy_bench.py [CONFIG] [ROUNDS]
"""
import filecmp
import os
import statistics
import sys
import tempfile
import time

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "examples"))
import alm  # noqa: E402
from pid_completion import PidCompletion  # noqa: E402

config = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "configs", "arm2.toml")
rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 5
overrides = dict(max_trials=8, arm__nmse_threshold=1e-12)
times = {"C++": [], "Python": []}
identical = True
with tempfile.TemporaryDirectory() as d:
    for k in range(rounds):
        for label, strategy in (("C++", "pid_completion"), ("Python", PidCompletion())) if k % 2 == 0 else (("Python", PidCompletion()), ("C++", "pid_completion")):
            out = os.path.join(d, f"{label}-{k}")
            t0 = time.perf_counter()
            run = alm.run(config, out, strategy=strategy, **overrides)
            times[label].append((time.perf_counter() - t0) / len(run.steps))
            steps = len(run.steps)
        identical &= filecmp.cmp(os.path.join(d, f"C++-{k}", "steps.csv"), os.path.join(d, f"Python-{k}", "steps.csv"), shallow=False)
name = os.path.basename(config)
print(f"{name}: {steps} steps a run, {rounds} rounds interleaved (median, slowest)")
for label, t in times.items():
    print(f"  {label:6s} strategy: {statistics.median(t) * 1e6:7.2f} us a step ({max(t) * 1e6:.2f})")
diff = [p - c for p, c in zip(times["Python"], times["C++"])]
print(f"  the Python strategy's cost: {statistics.median(diff) * 1e6:.2f} us a step (median of the rounds' differences; range {min(diff) * 1e6:.2f} to {max(diff) * 1e6:.2f})")
print(f"  steps.csv byte-identical in every round: {'yes' if identical else 'NO'}")
