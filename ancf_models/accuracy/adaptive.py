"""``simulate(accuracy=...)`` where no measurement answers: the step and the mesh refined until
the error estimate meets the request.

For a model whose problem is no benchmark's (another mechanism, changed parameters), a longer
span or an engine the work-precision table does not hold (:func:`ancf_models.accuracy.table.table_case`):

1. run it at its defaults (its own mesh, its default step) with ``estimate_error``
   (:mod:`ancf_models.accuracy.estimate`: the run repeated at half the step and on the engine's twice finer
   discretisation, each output's largest error split into a time part and a mesh part);
2. while some requested output's estimated error exceeds its limit, go to the setting that
   brings each part under half the limit by the estimated orders: the step halved ``k`` times
   and the discretisation refined by ``2^j`` (the engine's profile's ``refine``: elements, or
   a modal engine's modes), ``k`` and ``j`` the fewest that do it.  An order observed between
   two tries replaces the estimate's where it is slower.  Each new setting is run with its
   estimate again: the estimate is checked, never extrapolated to the answer;
3. stop when the estimate meets every limit (the run is returned, ``info["accuracy"]["met"]``
   True), or before a setting whose predicted cost (the first run's, times the elements and the
   steps) would take the total cost past :data:`COST_LIMIT` times the first run's, estimate
   included, or after :data:`MAX_TRIES` tries: then :class:`AccuracyNotReached` (a ValueError)
   is raised, naming the best estimate reached, with that run attached.

Costs are the runs' solve times plus their estimates' (s).  An estimate is an estimate: over
the named cases it lies within a factor 3 of the error against the converged solution in most
settings (docs/accuracy.md), so a request met this way is met to about that factor.
"""
from __future__ import annotations

import dataclasses
import math

from ..engines import engine_profile, simulation
from ..model.specification import mechanism_of
from .estimate import with_estimate
from .table import requested_bounds

#: The largest total cost of every run made, estimates included, over that of the first run with its estimate.
COST_LIMIT = 100.0
#: The most settings tried.
MAX_TRIES = 8
#: Observed orders are kept within these bounds (a lucky cancellation is not trusted).
ORDER_RANGE = (0.5, 4.0)
#: The halvings (or doublings) that stand for "beyond any cost limit": 2^64 times the first run's cost.
BEYOND = 64


class AccuracyNotReached(ValueError):
    """``accuracy=`` could not be met within the cost limit: ``result`` is the run whose estimate came
    closest (with its estimate, ``result.errors``), ``tries`` what each setting tried gave."""

    def __init__(self, message: str, result, tries: list):
        super().__init__(message)
        self.result = result
        self.tries = tries


def _cost(result) -> float:
    """What a run with its estimate cost (s): its solve time and its estimate's."""
    return result.solve_time + result.errors["cost"]


def _excess(result, limits: dict, relative: bool) -> dict:
    """Each requested output's estimated error over its limit (<= 1: met; inf: not estimated)."""
    out = result.errors["outputs"]
    return {n: (out[n]["relative"] if relative else out[n]["error"]) / limits[n] if n in out else math.inf
            for n in limits}


def _parts(result, limits: dict, relative: bool) -> dict:
    """Per requested output: its time and mesh parts over its limit, and the estimate's orders."""
    out = {}
    for n, limit in limits.items():
        e = result.errors["outputs"][n]
        if relative:   # the limit in the output's unit: times its peak (no error at all: no part either)
            limit *= e["error"] / e["relative"] if e["relative"] else math.inf
        share = (lambda part: part / limit) if limit else (lambda part: math.inf)
        out[n] = (share(e["time_part"]), share(e["mesh_part"]), e["step_order"], e["mesh_order"])
    return out


def _observed(before: float, after: float, ratio: float, assumed: float) -> float:
    """The order of a part that went from ``before`` to ``after`` over a refinement ``ratio`` (> 1),
    kept in :data:`ORDER_RANGE` and never above ``assumed``; ``assumed`` where it cannot be told."""
    if ratio <= 1 or before <= 0 or after <= 0:
        return assumed
    low, high = ORDER_RANGE
    return min(assumed, max(low, min(high, math.log(before / after) / math.log(ratio))))


def _halvings(part: float, order: float) -> int:
    """How many halvings bring a part (over its limit) under 1/2 at ``order``; :data:`BEYOND` for a
    part no refinement brings there (infinite: a limit so small that the part over it overflows)."""
    if not math.isfinite(part):
        return BEYOND
    return 0 if part <= 0.5 else min(BEYOND, math.ceil(math.log2(2.0 * part) / order - 1e-9))


def _next(tries: list, limits: dict, relative: bool) -> tuple:
    """``(step halvings, mesh doublings)`` from the first setting, for the try after the last of
    ``tries`` (each ``(k, j, result)``)."""
    k, j, result = tries[-1]
    parts = _parts(result, limits, relative)
    previous = tries[-2] if len(tries) > 1 else None
    dk, dj = 0, 0
    for n, (time_part, mesh_part, p, q) in parts.items():
        if previous is not None:
            old = _parts(previous[2], {n: limits[n]}, relative)[n]
            p = _observed(old[0], time_part, 2.0 ** (k - previous[0]), p)
            q = _observed(old[1], mesh_part, 2.0 ** (j - previous[1]), q)
        dk, dj = max(dk, _halvings(time_part, p)), max(dj, _halvings(mesh_part, q))
    if dk == dj == 0:   # both parts under half the limit yet their sum over it: cannot happen, but refine both
        dk, dj = 1, 1
    return k + dk, j + dj


def simulate_to_accuracy(spec, accuracy, engine, first, *, outputs, velocities, all_nodes, record):
    """The plain run (:func:`ancf_models.engines.simulation.run`) of ``spec`` on ``engine`` with its
    error estimate (:func:`~.estimate.with_estimate`), refined in step and mesh until the estimate
    meets ``accuracy`` (see the module), from the settings ``first`` (a
    :class:`~ancf_models.settings.RunSettings`: its span, sample interval and step); ``outputs``,
    ``velocities``, ``all_nodes`` and ``record`` as for that run.  Returns the run that meets it, with
    ``info["accuracy"]``: the request, ``met``, the chosen step (s) and mesh factor, every try and the
    cost (s) against the limit.  Raises :class:`AccuracyNotReached` when it cannot."""
    limits, relative = requested_bounds(spec, accuracy, outputs)
    profile = engine_profile(engine)

    def attempt(k: int, j: int):
        model, options = (spec, {}) if j == 0 else profile.refine(spec, {}, 2 ** j)
        settings = dataclasses.replace(first, step=first.step / 2 ** k, options=options)
        result = simulation.run(model, engine, settings, outputs, velocities=velocities, all_nodes=all_nodes,
                                record=record)
        return with_estimate(mechanism_of(model), result, result.run["settings"], list(result.outputs))

    tries = [(0, 0, attempt(0, 0))]
    first_cost = _cost(tries[0][2])
    budget, spent = COST_LIMIT * first_cost, first_cost

    def tried() -> list:
        """What each try gave: its step (s), mesh factor, cost (s) and largest estimate over its limit."""
        return [{"step": first.step / 2 ** k, "mesh": 2 ** j, "cost": _cost(r),
                 "excess": max(_excess(r, limits, relative).values())} for k, j, r in tries]

    def unchecked(k: int, j: int, result) -> None:
        """Raise AccuracyNotReached where the estimate of the try ``(k, j)`` could not be made."""
        if "unavailable" in result.errors:
            raise AccuracyNotReached(
                f"accuracy {accuracy!r}: cannot be checked: the error estimate of the run at h = "
                f"{first.step / 2 ** k:g} s on the mesh x{2 ** j} was not made ({result.errors['unavailable']}); "
                f"give step= and the mesh yourself", result, tried())

    unchecked(0, 0, tries[0][2])
    while max(_excess(tries[-1][2], limits, relative).values()) > 1.0:
        k, j = _next(tries, limits, relative)
        predicted = first_cost * 2 ** (k + j)
        best = min(tries, key=lambda t: max(_excess(t[2], limits, relative).values()))
        if len(tries) >= MAX_TRIES or spent + predicted > budget:
            worst = max(_excess(best[2], limits, relative).items(), key=lambda item: item[1])
            raise AccuracyNotReached(
                f"accuracy {accuracy!r}: not reached within the cost limit ({COST_LIMIT:g} x the first run's "
                f"{first_cost:.3g} s, estimate included): the best setting tried, h = {first.step / 2 ** best[0]:g} s "
                f"on the mesh x{2 ** best[1]}, leaves {worst[0]} at {worst[1]:.3g} times its limit by its error "
                f"estimate; the next, h = {first.step / 2 ** k:g} s on the mesh x{2 ** j}, would cost about "
                f"{predicted:.3g} s more ({spent:.3g} s spent); give step= and the mesh yourself",
                best[2], tried())
        tries.append((k, j, attempt(k, j)))
        spent += _cost(tries[-1][2])
        unchecked(*tries[-1])
    k, j, result = tries[-1]
    info = {"requested": accuracy, "method": "estimated", "met": True, "relative": relative,
            "step": first.step / 2 ** k, "mesh": 2 ** j, "tries": tried(), "cost": spent, "cost_limit": budget,
            "estimated": {n: result.errors["outputs"][n]["relative" if relative else "error"] for n in limits}}
    return dataclasses.replace(result, info={**result.info, "accuracy": info})
