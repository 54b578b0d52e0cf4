"""Running many simulations through a ``concurrent.futures.Executor``.

A sweep is a list of :class:`Case` (plain, picklable data); :func:`run_cases`
raises the first failure, :func:`run_tolerant` turns failed simulations into
:class:`Outcome` records.  By default the
cases run on a local process pool; any object with the Executor interface
(``submit`` returning futures) can be passed instead, e.g. a
``dask.distributed`` client's ``get_executor()`` for a cluster.

Faults and interrupts (:func:`sweep`, which both use):

- A worker process that dies (a crash inside Exudyn, a kill, out of memory)
  costs only the case it was running: on a local pool the cases the broken
  pool lost are run again on a new one, those that were running when it broke
  one at a time, so that the case that kills its worker is known; it is then
  reported as failed with the cause (:data:`WORKER_DIED`), and the others
  finish.  On a dask cluster the scheduler does the same (``KilledWorker``).
- A stop signal (Ctrl-C's SIGINT, or SIGTERM) stops a local pool within
  :data:`POLL` s: the signal is only recorded by its handler
  (:mod:`ancf_models.runtime.interrupts`), the wait loop notices it, cancels what has
  not started and terminates the workers from the main thread, and the sweep
  raises :class:`~ancf_models.runtime.interrupts.Interrupted`.  Local workers die with
  their parent however it ends (:mod:`.pools`).
- With a :class:`~.journal.Journal`, each finished case is written to a file as
  it ends; a sweep given the same journal again (``--resume``) repeats none of them.
"""
from __future__ import annotations

import time
from concurrent.futures import FIRST_COMPLETED, BrokenExecutor, Executor, wait
from dataclasses import dataclass, field
from typing import Any, Callable, Protocol, Sequence

from ..api import simulate, solve_static
from ..engines import DEFAULT_ENGINE, Engine
from ..errors import SimulationError
from ..model.specification import Specification
from ..model.values import Value
from ..result import Result
from ..runtime import interrupts
from ..runtime.journal import Journal
from ..runtime.pools import WORKER_DIED, Running, WorkerDied, exit_cause, local_pool, stop_pool, tracked

__all__ = ["Case", "Journal", "Outcome", "POLL", "WORKER_DIED", "WorkerDied", "attempt_case", "run_case",
           "run_cases", "run_tolerant", "sweep", "values_or_raise"]

#: Seconds between two looks at the stop signals while a sweep waits for its cases.
POLL = 0.2


class Case(Value):
    """One run: ``spec`` (a :class:`~ancf_models.model.specification.Specification`) on ``engine``
    (a registered name or an Engine subclass) with ``simulate`` (or ``solve_static`` when
    ``static``) keyword arguments ``settings``; ``label`` names it in reports."""

    spec: Specification
    engine: str | type[Engine] = DEFAULT_ENGINE
    settings: dict = field(default_factory=dict)
    static: bool = False
    label: str = ""


class Item(Protocol):
    """What :func:`values_or_raise` reads of an item of a sweep (a :class:`Case`, a timed task):
    the engine it runs and the label that names it (empty: its ``repr`` does)."""

    @property
    def engine(self) -> str | type[Engine]: ...

    @property
    def label(self) -> str: ...


def run_case(case: Case):
    """Run one case in this process; returns its :class:`~ancf_models.result.Result`."""
    solve = solve_static if case.static else simulate
    return solve(case.spec, case.engine, **case.settings)


def _completed(futures):
    """``futures`` as they complete, like :func:`concurrent.futures.as_completed`; raises
    :class:`~ancf_models.runtime.interrupts.Interrupted` within :data:`POLL` s of a stop signal."""
    pending = set(futures)
    while pending:
        interrupts.check()
        done, pending = wait(pending, timeout=POLL, return_when=FIRST_COMPLETED)
        interrupts.check()
        yield from done


def _is_death(error) -> bool:
    """Whether ``error`` from a future means that the worker running it died."""
    return isinstance(error, (BrokenExecutor, WorkerDied)) or type(error).__name__ == "KilledWorker"


def _keys(function: Callable, items: list) -> list:
    """The journal's key of each of ``items`` (:meth:`Journal.key`), equal items told apart by their
    occurrence."""
    seen: dict = {}
    keys = []
    for item in items:
        text = repr(item)
        keys.append(Journal.key(function, item, seen.get(text, 0)))
        seen[text] = seen.get(text, 0) + 1
    return keys


def sweep(function: Callable, items: Sequence, executor: Executor | None = None, progress: Callable | None = None,
          journal: Journal | None = None, workers: int | None = None) -> list:
    """``function(item)`` for every item, in parallel; returns ``(value, error)`` per item, in order
    (``error`` None, or the exception it raised, or :class:`WorkerDied`).

    executor: None for local process pools of ``workers`` processes (default one
    per core) that survive dying workers, or any Executor-like object.
    progress: ``progress(done, total, item)`` as each item ends.  journal: items
    it holds are not run again; each item that ends is added to it, with its value
    or its dead worker (an item that raised is run again: it may be fixed by
    then).  SIGINT and SIGTERM stop the sweep within :data:`POLL` s
    (:class:`~ancf_models.runtime.interrupts.Interrupted`, a KeyboardInterrupt).
    """
    items = list(items)
    out: list[tuple[Any, BaseException | None]] = [(None, None)] * len(items)
    keys = _keys(function, items) if journal is not None else []
    todo = []
    for i in range(len(items)):
        if journal is not None and keys[i] in journal.done:
            out[i] = (journal.done[keys[i]], None)
        else:
            todo.append(i)
    count = [len(items) - len(todo)]

    def finish(i, value, error):
        """Record the end of item ``i``."""
        if isinstance(error, WorkerDied):
            interrupts.check()   # workers killed by the stop signal itself did not die of their case
        out[i] = (value, error)
        if journal is not None and (error is None or isinstance(error, WorkerDied)):
            journal.add(keys[i], value if error is None else error)
        count[0] += 1
        if progress is not None:
            progress(count[0], len(items), items[i])

    with interrupts.recorded():
        if executor is None:
            _run_local(function, items, todo, finish, workers)
        else:
            _run_on(executor, function, items, todo, finish)
    return [(None, value) if isinstance(value, Exception) and error is None else (value, error)
            for value, error in out]


def _run_on(executor, function, items, todo, finish) -> None:
    """Run the items ``todo`` on a given executor; an interrupt cancels what has not started."""
    futures = {executor.submit(function, items[i]): i for i in todo}
    try:
        for future in _completed(futures):
            try:
                value = future.result()
            except Exception as error:   # noqa: BLE001 - kept per item, raised by the caller
                finish(futures[future], None, WorkerDied(f"{WORKER_DIED} ({type(error).__name__}: {error})")
                       if _is_death(error) else error)
            else:
                finish(futures[future], value, None)
    except BaseException:
        for future in futures:
            future.cancel()
        raise


def _run_local(function, items, todo, finish, workers) -> None:
    """Run the items ``todo`` on local pools: after a pool breaks, the items it was running run
    one at a time (a pool breaking then names its item), the others on a new pool.  A pool that
    breaks because a stop signal killed its workers too is not mistaken for dying workers."""
    suspects, todo, running = set(), list(todo), Running(len(items))
    while todo:
        alone = [i for i in todo if i in suspects][:1]
        batch = alone or [i for i in todo if i not in suspects]
        pool = local_pool(len(batch), running, 1 if alone else workers)
        broken = False
        try:
            futures = {pool.submit(tracked, function, items[i], i): i for i in batch}
            processes = list(pool._processes.values())
            for future in _completed(futures):
                i = futures[future]
                try:
                    value = future.result()
                except BrokenExecutor:
                    broken = True
                    continue
                except Exception as error:   # noqa: BLE001 - kept per item, raised by the caller
                    finish(i, None, error)
                else:
                    finish(i, value, None)
                todo.remove(i)
            pool.shutdown(wait=True)
            interrupts.check()
        except BaseException:
            stop_pool(pool)
            raise
        if not broken:
            continue
        lost = running.items() & set(todo)
        running.clear()
        if alone:
            finish(alone[0], None, WorkerDied(exit_cause(processes[0].exitcode if processes else None)))
            todo.remove(alone[0])
        else:
            suspects |= lost or set(batch) & set(todo)


def values_or_raise(pairs, items: Sequence[Item]) -> list:
    """The values of ``pairs`` (from :func:`sweep` over ``items``); raises the first item's error,
    a dead worker as a SimulationError of its item's engine."""
    for (value, error), item in zip(pairs, items):
        if isinstance(error, WorkerDied):
            engine = item.engine if isinstance(item.engine, str) else item.engine.name
            raise SimulationError(engine, 0.0, f"{error.cause}; case {item.label or item!r}")
        if error is not None:
            raise error
    return [value for value, _ in pairs]


def run_cases(cases: Sequence[Case], executor: Executor | None = None,
              progress: Callable | None = None, journal: Journal | None = None) -> list:
    """Run ``cases`` and return their results in the order given.

    - ``executor``: None for a local process pool (one worker per core, at most one
      per case), or any ``concurrent.futures.Executor``-like object.
    - ``progress``: called as ``progress(done, total, case)`` as each case ends.
    - ``journal``: a :class:`Journal` of finished cases, to resume an interrupted sweep.

    Exceptions of a case (ValueError, SimulationError; a dead worker as a
    SimulationError) propagate, after the other cases have finished.
    """
    cases = list(cases)
    return values_or_raise(sweep(run_case, cases, executor, progress, journal), cases)


@dataclass(eq=False)   # holds a Result: compared by identity
class Outcome:
    """What became of one case: its ``result``, or the SimulationError's ``time`` and ``cause``."""

    result: Result | None = None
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


def attempt_case(case: Case) -> Outcome:
    """:func:`run_case` with a SimulationError turned into a failed :class:`Outcome`."""
    return _attempt(run_case, case)


def run_tolerant(cases, executor=None, progress=None, journal: Journal | None = None) -> list:
    """:func:`run_cases` where a failed simulation is an Outcome, not an exception, and so is a
    case whose worker process died (time 0, cause :data:`WORKER_DIED` and how).

    ``executor``: None for a local process pool; ValueError still propagates.
    """
    cases = list(cases)
    pairs = sweep(attempt_case, cases, executor, progress, journal)
    pairs = [(Outcome(None, 0.0, error.cause), None) if isinstance(error, WorkerDied) else (value, error)
             for value, error in pairs]
    return values_or_raise(pairs, cases)
