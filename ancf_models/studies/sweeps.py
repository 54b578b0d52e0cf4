"""Running many simulations through a ``concurrent.futures.Executor``.

A sweep is a list of :class:`Case` (plain, picklable data); :func:`run_cases`
raises the first failure, :func:`run_tolerant` turns failed simulations into
:class:`Outcome` records.  By default the
cases run on a local process pool; any object with the Executor interface
(``submit`` returning futures) can be passed instead, e.g. a
``dask.distributed`` client's ``get_executor()`` for a cluster.
"""
from __future__ import annotations

import os
import time
from concurrent.futures import Executor, ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from typing import Callable, Sequence

from ..api import simulate, solve_static
from ..errors import SimulationError


@dataclass(frozen=True)
class Case:
    """One run: ``spec`` on ``engine`` with ``simulate`` (or ``solve_static`` when
    ``static``) keyword arguments ``settings``; ``label`` names it in reports."""

    spec: object
    engine: str = "exudyn"
    settings: dict = field(default_factory=dict)
    static: bool = False
    label: str = ""


def run_case(case: Case):
    """Run one case in this process; returns its :class:`~ancf_models.result.Result`."""
    solve = solve_static if case.static else simulate
    return solve(case.spec, case.engine, **case.settings)


def local_pool(tasks: int) -> ProcessPoolExecutor:
    """A process pool of one worker per core, at most one per task."""
    return ProcessPoolExecutor(max_workers=max(1, min(tasks, os.cpu_count() or 1)))


def run_cases(cases: Sequence[Case], executor: Executor | None = None,
              progress: Callable | None = None) -> list:
    """Run ``cases`` and return their results in the order given.

    executor: None for a local process pool (one worker per core, at most one
        per case), or any ``concurrent.futures.Executor``-like object.
    progress: called as ``progress(done, total, case)`` as each case ends.
    Exceptions of a case (ValueError, SimulationError) propagate.
    """
    cases = list(cases)
    if executor is None:
        with local_pool(len(cases)) as pool:
            return run_cases(cases, pool, progress)
    futures = {executor.submit(run_case, case): i for i, case in enumerate(cases)}
    results = [None] * len(cases)
    for done, future in enumerate(as_completed(futures), start=1):
        index = futures[future]
        results[index] = future.result()
        if progress is not None:
            progress(done, len(cases), cases[index])
    return results


@dataclass
class Outcome:
    """What became of one case: its ``result``, or the SimulationError's ``time`` and ``cause``."""

    result: object = None
    time: float | None = None
    cause: str | None = None
    wall: float = 0.0

    @property
    def ok(self) -> bool:
        return self.result is not None

    def record(self, measure=None, **fields) -> dict:
        """A JSON record: ``fields``, ran or failed (when, why), effort, and, when it ran,
        ``measure(result)`` (a dict of metrics)."""
        r = self.result
        row = {**fields, "ok": self.ok, "time_reached": self.time, "cause": self.cause, "wall_s": round(self.wall, 3)}
        if r is not None:
            row.update(steps=r.steps, newton_iterations=r.newton_iterations, solve_s=round(r.solve_time, 3))
            if measure is not None:
                row.update(measure(r))
        return row


def _attempt(function, case) -> Outcome:
    """Run ``function(case)``; a SimulationError becomes a failed Outcome (picklable)."""
    start = time.perf_counter()
    try:
        result = function(case)
    except SimulationError as error:
        return Outcome(None, error.time, error.cause, time.perf_counter() - start)
    return Outcome(result, None, None, time.perf_counter() - start)


class _Tolerant:
    """An Executor adapter whose futures hold an :class:`Outcome` instead of raising SimulationError."""

    def __init__(self, executor):
        self.executor = executor

    def submit(self, function, *args):
        return self.executor.submit(_attempt, function, *args)


def run_tolerant(cases, executor=None, progress=None) -> list:
    """:func:`run_cases` where a failed simulation is an Outcome, not an exception.

    ``executor``: None for a local process pool; ValueError still propagates.
    """
    cases = list(cases)
    if executor is None:
        with local_pool(len(cases)) as pool:
            return run_cases(cases, _Tolerant(pool), progress)
    return run_cases(cases, _Tolerant(executor), progress)
