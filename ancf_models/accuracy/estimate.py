"""How far a run's outputs are from the beam's actual motion: :attr:`Result.errors`.

Two sources, the same form (:func:`ancf_models.result.statement` turns either into lines):

- :func:`against_converged`: a run of a case with a shipped converged solution
  (:mod:`ancf_models.accuracy.converged`; the same problem on any mesh) is compared with it:
  each output's largest error over time, with the converged solution's error bar.
- :func:`estimate`: any run is repeated at half the step (a static solve's load path: with twice
  the load steps) and on a discretisation twice as
  fine (the engine's :attr:`~ancf_models.engines.profile.EngineProfile.refine`: twice the
  elements, or a modal engine's modes doubled) and each output's largest error over time is
  estimated by Richardson's rule from the two differences, with the orders observed for the case
  by ``converge`` where there are some, else the assumed orders
  :data:`ASSUMED_STEP_ORDER` and :data:`ASSUMED_MESH_ORDER`.

``errors["outputs"][name]`` holds ``error`` (output units), ``relative`` (to the peak of
the output), and for a comparison ``bar`` (the converged solution's largest error bar),
for an estimate ``time_part``, ``mesh_part``, ``step_order``, ``mesh_order``;
``errors["source"]`` says which, ``errors["cost"]`` what it cost (s); an estimate that could
not be made (its finer discretisation cannot be made, or its runs failed or were refused) has no
outputs and says why in ``errors["unavailable"]``.
"""
from __future__ import annotations

import dataclasses
import json
import multiprocessing
import time
from concurrent.futures import FIRST_COMPLETED, wait
from functools import lru_cache
from pathlib import Path

import numpy as np

from ..engines import engine_profile, simulation
from ..errors import BadInput, SimulationError
from ..model.mechanism import Mechanism
from ..model.specification import Specification, mechanism_of
from ..problems.ladders import CONVERGE, converge_case
from ..runtime import interrupts
from ..runtime.pools import Running, local_pool, stop_pool
from ..settings import RunSettings, StaticSettings
from . import converged

#: Orders assumed where no converged study observed them: generalized-alpha's in the step, and
#: in the mesh the order observed for slope-based outputs (slower than the displacements' 4).
ASSUMED_STEP_ORDER = 2.0
ASSUMED_MESH_ORDER = 2.0
#: What the repeated run of :func:`halved` is called: a dynamic run's, a static solve's.
_HALVED = ("at half the step", "with twice the load steps")


def problem(mechanism: Mechanism) -> Mechanism:
    """``mechanism`` without its mesh (every beam on one element): two mechanisms with the same
    problem are the same continuum on different meshes (an engine's own discretisation setting is
    one of its options, never part of the mechanism)."""
    return dataclasses.replace(mechanism, beams=tuple(
        dataclasses.replace(p, beam=p.beam.meshed(1)) for p in mechanism.beams))


@lru_cache(maxsize=None)
def _shipped() -> tuple:
    """``(problem, case name)`` of every shipped converged solution whose case is a named model."""
    have = set(converged.names())
    return tuple((problem(mechanism_of(c.spec)), c.name) for c in CONVERGE
                 if c.name in have and isinstance(c.spec, Specification))


@lru_cache(maxsize=None)
def _shipped_files() -> tuple:
    """``(output names, case name)`` of every shipped converged solution whose case is read from a
    file (the four-bar's ``examples/four_bar.toml``), its outputs as its record names them."""
    have = set(converged.names())
    return tuple((tuple(json.loads((Path(converged.DATA) / f"{c.name}.json").read_text()).get("units", {})), c.name)
                 for c in CONVERGE if c.name in have and not isinstance(c.spec, Specification))


@lru_cache(maxsize=None)
def _file_problem(name: str) -> Mechanism | None:
    """The problem of the converge case ``name``, read from its file; None where the file is not
    there (an installed package without the examples)."""
    try:
        return problem(mechanism_of(converge_case(name).specification()))
    except (BadInput, OSError):
        return None


@lru_cache(maxsize=None)
def _load(name: str) -> converged.Converged:
    return converged.load(name)


def case_of(mechanism: Mechanism) -> str | None:
    """The name of the shipped converged solution of ``mechanism``'s problem, or None (also for a
    mechanism with parts at interior nodes, which no one-element beam has: the shipped cases have none).

    The same problem is recognised however it was made: a named model, or a mechanism file whose
    mechanism is a case's (the four-bar's file, wherever it is).  A case read from a file is read
    only for a mechanism with that case's outputs, so that a run of another model reads no file."""
    try:
        key = problem(mechanism)
    except ValueError:
        return None
    named = next((name for shipped, name in _shipped() if shipped == key), None)
    if named is not None:
        return named
    outputs = tuple(o.name for o in key.outputs)
    return next((name for names, name in _shipped_files() if names == outputs and _file_problem(name) == key), None)


def against_converged(mechanism: Mechanism, result) -> dict | None:
    """``result``'s errors against the converged solution of its problem (None where none is
    shipped, or the run leaves the solution's span or asks for outputs it lacks)."""
    name = case_of(mechanism)
    if name is None:
        return None
    solution = _load(name)
    if not solution.covers(result):
        return None
    found = solution.error_of(result)
    return {"source": f"the converged solution of {name}", "case": name,
            "outputs": {n: {"error": e["error"], "relative": e["relative"], "bar": e["bar"], "time": e["time"]}
                        for n, e in found.items()}}


def with_converged(errors: dict, mechanism: Mechanism, result) -> dict:
    """``errors`` (an estimate of ``result``'s) with, under ``"converged"``, ``result``'s errors
    against the converged solution of its problem where one is shipped (:func:`against_converged`):
    the measure the estimate is read against."""
    found = against_converged(mechanism, result)
    return errors if found is None else {**errors, "converged": found}


def _orders(name: str | None, engine: str, output: str) -> tuple:
    """``(step order, mesh order, observed)``: the orders ``converge`` used for ``output`` of the case
    ``name`` on ``engine`` (observed), else the assumed ones."""
    if name is not None:
        limits = _load(name).record.get("limits", {}).get(output, {})
        found = limits.get(engine)
        if found and found.get("step") and found.get("mesh"):
            return found["step"]["order_used"], found["mesh"]["order_used"], True
    return ASSUMED_STEP_ORDER, ASSUMED_MESH_ORDER, False


def estimate(mechanism: Mechanism, result, half_step, finer_mesh, cost: float, mesh_base=None, model=None) -> dict:
    """The estimated errors of ``result`` from the same run at half the step (``half_step``, a
    Result) and on the refined mesh (``finer_mesh``), which cost ``cost`` s in all.  The mesh
    part is ``finer_mesh`` against ``mesh_base`` (default ``result``): a refined mesh run at
    half the step is compared with ``half_step``.  ``model``: the same run on the engine of the
    formulation ``result``'s engine approximates (its profile's ``model_check``), or None; its
    difference from ``result`` is the model part, added whole (no refinement of the engine's own
    shrinks it; it also holds the other engine's discretisation error, so it errs high)."""
    name = case_of(mechanism)
    base = result if mesh_base is None else mesh_base
    static = isinstance(result.run.get("settings"), StaticSettings)
    out = {}
    for output, values in result.outputs.items():
        u = np.asarray(values, dtype=float)
        d_time = np.abs(_at(half_step, output, len(u)) - u)
        d_mesh = np.abs(np.asarray(finer_mesh[output]) - np.asarray(base[output], dtype=float))
        p, q, observed = _orders(name, result.engine, output)
        time_part = d_time * 2.0 ** p / (2.0 ** p - 1.0)
        mesh_part = d_mesh * 2.0 ** q / (2.0 ** q - 1.0)
        model_part = np.zeros_like(u) if model is None else np.abs(np.asarray(model[output], dtype=float) - u)
        total = time_part + mesh_part + model_part
        peak = float(np.abs(u).max())
        out[output] = {"error": float(total.max()), "relative": float(total.max() / peak) if peak else float("inf"),
                       "time_part": float(time_part.max()), "mesh_part": float(mesh_part.max()),
                       "step_order": p, "mesh_order": q, "orders": "observed" if observed else "assumed"}
        if model is not None:
            out[output]["model_part"] = float(model_part.max())
    repeated = _HALVED[static]
    how = ("on a refined mesh" if mesh_base is None else
           f"on a refined mesh {repeated} (at the run's {'load steps' if static else 'step'} it failed)")
    against = "" if model is None else f", and on the {model.engine} engine for the model error"
    run = "load path" if static else "run"
    return {"source": f"estimated (the {run} repeated {repeated} and {how}{against})", "outputs": out, "cost": cost}


def _at(result, output: str, count: int) -> np.ndarray:
    """``result[output]`` at the ``count`` samples of the run it repeats: a run at half the step has
    the run's samples; a load path with twice the load steps has the run's load factors at every
    second one (its own labels may differ: the repeat runs the mechanism, not its specification)."""
    values = np.asarray(result[output], dtype=float)
    every = len(values) // count
    return values[every - 1::every]


def halved(settings: RunSettings | StaticSettings) -> RunSettings | StaticSettings:
    """``settings`` refined in their steps: a dynamic run's at half the step, a static solve's with
    twice the load steps (its load factors include the run's)."""
    if isinstance(settings, StaticSettings):
        return dataclasses.replace(settings, load_steps=2 * settings.load_steps)
    return dataclasses.replace(settings, step=settings.step / 2)


def not_estimated(cause: str, cost: float) -> dict:
    """The errors of a run whose estimate could not be made: no outputs, the ``cause`` said."""
    return {"source": f"not estimated: {cause}", "outputs": {}, "cost": cost, "unavailable": cause}


def _run_all(jobs, run) -> list:
    """``run(mechanism, engine, settings, outputs)`` of every job ``(mechanism, engine, settings, outputs)``:
    each its Result or the SimulationError or BadInput it raised (a refined run the engine refuses: the
    run itself was accepted, so the estimate's, not the user's); in a process pool of one worker per job when
    this is the main process (a sweep's worker runs them one after the other).  SIGINT and SIGTERM
    stop the pool at once."""
    def outcome(call):
        try:
            return call()
        except (SimulationError, BadInput) as error:
            return error

    if multiprocessing.parent_process() is not None or len(jobs) == 1:
        return [outcome(lambda: run(*job)) for job in jobs]
    with interrupts.recorded():
        pool = local_pool(len(jobs), Running(len(jobs)))
        try:
            futures = [pool.submit(run, *job) for job in jobs]
            pending = set(futures)
            while pending:
                _, pending = wait(pending, timeout=0.2, return_when=FIRST_COMPLETED)
                interrupts.check()
            found = [outcome(f.result) for f in futures]
        except BaseException:
            stop_pool(pool)
            raise
        pool.shutdown()
    return found


def with_estimate(mechanism: Mechanism, result, settings: RunSettings | StaticSettings, outputs,
                  run=simulation.run):
    """``result`` with its estimated errors (:func:`estimate`): the plain run ``run``
    (:func:`ancf_models.engines.simulation.run`, or :func:`~ancf_models.engines.simulation.run_static`
    for a static solve's load path with StaticSettings; another with their signature in a test)
    repeated at half the step (a load path: with twice the load steps, :func:`halved`), on the
    engine's finer discretisation (its profile's ``refine``) and, for an engine whose profile names a
    ``model_check``, on that engine (its model error), all in parallel.  Where the finer
    discretisation fails at the run's step (a fine mesh's high modes after a jump of a load), it is
    run at half the step and compared with the half-step run; where that fails too, or the half-step
    run or the model check fails, or the engine refuses the finer discretisation or the run at half the step (BadInput
    of its own checks: the run itself was accepted), the errors say so (:func:`not_estimated`) and the
    result is otherwise unchanged: an estimate never costs the run."""
    start = time.perf_counter()
    profile = engine_profile(result.engine)
    try:
        fine, options = profile.refine(mechanism, settings.options)
    except BadInput as error:
        return dataclasses.replace(result, errors=not_estimated(
            f"the finer discretisation cannot be made ({error})", time.perf_counter() - start))
    half_step = halved(settings)
    jobs = [(mechanism, result.engine, half_step, outputs),
            (fine, result.engine, dataclasses.replace(settings, options=options), outputs)]
    if profile.model_check:   # the nonlinear formulation, at its own default options
        jobs.append((mechanism, profile.model_check, dataclasses.replace(settings, options={}), outputs))
    half, finer, *checked = _run_all(jobs, run)
    model = checked[0] if checked and not isinstance(checked[0], Exception) else None
    base = None
    if isinstance(finer, SimulationError) and not isinstance(half, Exception):
        base, (finer,) = half, _run_all([(fine, result.engine, dataclasses.replace(half_step, options=options),
                                          outputs)], run)
    cost = time.perf_counter() - start
    failed = [f"the run {what} {'was refused' if isinstance(error, BadInput) else 'failed'} ({error})"
              for what, error in ((_HALVED[isinstance(settings, StaticSettings)], half), ("on the refined mesh", finer),
                                  *((f"on the {profile.model_check} engine", c) for c in checked))
              if isinstance(error, Exception)]
    errors = (not_estimated("; ".join(failed), cost) if failed else
              estimate(mechanism, result, half, finer, cost, mesh_base=base, model=model))
    return dataclasses.replace(result, errors=errors)
