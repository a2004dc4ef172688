"""Timing shared by the benchmark scripts: the best of several runs."""
from __future__ import annotations

import time


def best_of(fn, repeat: int = 5) -> float:
    """The shortest wall time, in seconds, of ``repeat`` calls of ``fn``."""
    times = []
    for _ in range(repeat):
        started = time.perf_counter()
        fn()
        times.append(time.perf_counter() - started)
    return min(times)
