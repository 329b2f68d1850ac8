"""Repetitions, interleaved across the compared methods, summarised as median and spread."""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np


def interleaved(
    methods: dict[str, Callable[[], object]], *, repeats: int, warmup: int = 1
) -> dict[str, list[float]]:
    """Time each method ``repeats`` times, round-robin, so load changes hit all of them alike.

    The order rotates by one every round, so each method follows each other equally often
    (a run can slow the one after it: caches, memory to fault in, threads still spinning).

    Returns:
        Seconds per call, by method.
    """
    for _ in range(warmup):
        for method in methods.values():
            method()
    names = list(methods)
    times: dict[str, list[float]] = {name: [] for name in names}
    for round_ in range(repeats):
        shift = round_ % len(names)
        for name in names[shift:] + names[:shift]:
            start = time.perf_counter()
            methods[name]()
            times[name].append(time.perf_counter() - start)
    return times


def summary(seconds: list[float], *, per: float, scale: float) -> dict[str, float | int]:
    """Median, quartiles, min and max of ``seconds / per * scale`` (e.g. us per step)."""
    values = np.asarray(seconds) / per * scale
    q25, median, q75 = np.percentile(values, [25, 50, 75])
    return {
        "median": float(median),
        "q25": float(q25),
        "q75": float(q75),
        "min": float(values.min()),
        "max": float(values.max()),
        "repeats": int(values.size),
    }
