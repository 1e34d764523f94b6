#!/usr/bin/python3
"""Batch prediction from Python against the C++ per-sample cost (docs/python.md).

Trains the cross benchmark (the stream of bench/lwpr_bench.cpp, seed 1) from Python, then times
predict_batch with confidence over the 41 x 41 test grid, repeated, and prints microseconds per
sample; compare with `lwpr_bench --benchmark_filter=predict/conf_cross`.
"""
import os
import subprocess
import sys
import time

import numpy as np

import alm

here = os.path.dirname(os.path.abspath(__file__))
binary = sys.argv[1] if len(sys.argv) > 1 else "alm"
train = subprocess.run([binary, "lwpr", "stream", "cross", "--rows", "20000", "--seed", "1"], check=True, capture_output=True, text=True).stdout
test = subprocess.run([binary, "lwpr", "stream", "cross", "--test"], check=True, capture_output=True, text=True).stdout
T = np.loadtxt(train.splitlines(), delimiter=",", comments="#")
G = np.loadtxt(test.splitlines(), delimiter=",", comments="#")
m = alm.Lwpr(2, 1, init_D=50, init_alpha=250, w_gen=0.2)
m.update_batch(T[:, :2], T[:, 2:])
X = np.ascontiguousarray(G[:, :2])
best = float("inf")
for _ in range(7):
    t0 = time.perf_counter()
    for _ in range(200):
        m.predict_batch(X)
    best = min(best, (time.perf_counter() - t0) / (200 * len(X)))
print(f"python predict_batch with confidence: {best * 1e6:.3f} us per sample ({m.num_fields()[0]} fields)")
