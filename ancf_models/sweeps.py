"""Running many simulations through a ``concurrent.futures.Executor``.

A sweep is a list of :class:`Case` (plain, picklable data).  By default the
cases run on a local process pool; any object with the Executor interface
(``submit`` returning futures) can be passed instead, e.g. a
``dask.distributed`` client's ``get_executor()`` for a cluster.
"""
from __future__ import annotations

import os
from concurrent.futures import Executor, ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from typing import Callable, Sequence

from .api import simulate, solve_static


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
