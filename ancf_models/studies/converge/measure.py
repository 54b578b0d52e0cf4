"""Running the ladders of the ``converge`` study as one sweep."""
from __future__ import annotations

from ...engines import engine_profile
from ...problems.ladders import Ladder
from ..sweeps import Case, run_cases

#: For ordering the runs only: the steps per simulated second of an adaptive engine's run on a case's own
#: mesh (an explicit integrator's, limited by the mesh's highest frequency), taken to grow with the mesh
#: factor squared, each step's cost with the factor (the order of the measured costs: docs/accuracy.md).
ADAPTIVE_STEPS_PER_SECOND = 1e5


def runs(name: str, mechanism, ladder: Ladder, engines, t_end=None, sample=None, load_steps=None) -> list:
    """``(engine, mesh factor, time rung, Case)`` of every run of ``ladder`` on each of ``engines`` for
    the case ``name`` (its ``mechanism``; ``t_end`` and ``sample`` in s of a dynamic case,
    ``load_steps`` of a static one), the costliest runs first (so that a pool ends together).  Mesh
    factor m: the engine's discretisation m times finer (its profile's
    :meth:`~ancf_models.engines.profile.EngineProfile.discretised`; an ANCF engine's elements); time
    rung: a step (s), or a relative tolerance on an adaptive engine (:func:`adaptive_rungs`), None static."""
    out = []
    elements = sum(p.beam.elements for p in mechanism.beams)
    for engine in engines:
        profile = engine_profile(engine)
        adaptive = profile.adaptive if adaptive_rungs(ladder, engine) else None
        for factor, rung in ladder.settings(adaptive is not None):
            if ladder.static:
                given = dict(load_steps=load_steps, newton_tolerance=ladder.newton_tolerance)
                label, cost = "", float(factor)
            elif adaptive is not None:   # its own step control
                given = dict(t_end=t_end, sample=sample, options=adaptive(rung))
                label, cost = f" rtol={rung:g}", factor ** 3 * ADAPTIVE_STEPS_PER_SECOND * t_end
            else:
                given = dict(t_end=t_end, step=rung, sample=sample, newton_tolerance=ladder.newton_tolerance)
                label, cost = f" h={rung:g}", factor * t_end / rung
            mech, settings = profile.discretised(mechanism, factor, given)
            case = Case(mech, engine, settings, static=ladder.static, label=f"{name} {engine} x{factor}{label}")
            out.append((elements * cost, (engine, factor, rung, case)))
    return [run for _, run in sorted(out, key=lambda c: -c[0])]


def adaptive_rungs(ladder: Ladder, engine: str) -> bool:
    """Whether ``engine``'s time ladder of ``ladder`` is in tolerances (it has an adaptive integrator and
    the ladder tolerances), not steps."""
    return bool(ladder.tolerances) and engine_profile(engine).adaptive is not None


def measure(name: str, mechanism, ladder: Ladder, engines, executor=None, progress=None, journal=None,
            **run) -> dict:
    """Run the ladder on every engine; returns ``{engine: {(mesh factor, time rung): Result}}``."""
    planned = runs(name, mechanism, ladder, engines, **run)
    results = run_cases([case for *_, case in planned], executor, progress, journal)
    out: dict = {engine: {} for engine in engines}
    for (engine, factor, step, _), result in zip(planned, results):
        out[engine][(factor, step)] = result
    return out
