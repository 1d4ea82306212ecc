"""Shared by the benchmark scripts: the best wall time of repeated calls."""

import time

import numpy as np


def timed(func, repeat=1):
    """Best wall time [s] of ``repeat`` calls, and the last result."""
    best, result = np.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        result = func()
        best = min(best, time.perf_counter() - t0)
    return best, result
