"""Running the ladders of the ``converge`` study as one sweep."""
from __future__ import annotations

from ...engines import engine_profile
from ...problems.ladders import Ladder
from ..sweeps import Case, run_cases


def runs(name: str, mechanism, ladder: Ladder, engines, t_end=None, sample=None, load_steps=None) -> list:
    """``(engine, mesh factor, step, Case)`` of every run of ``ladder`` on each of ``engines`` for
    the case ``name`` (its ``mechanism``; ``t_end`` and ``sample`` in s of a dynamic case,
    ``load_steps`` of a static one), the costliest runs first (so that a pool ends together).  Mesh
    factor m: the engine's discretisation m times finer (its profile's
    :meth:`~ancf_models.engines.profile.EngineProfile.discretised`; an ANCF engine's elements)."""
    out = []
    elements = sum(p.beam.elements for p in mechanism.beams)
    for engine in engines:
        for factor, step in ladder.settings():
            label = f"{name} {engine} x{factor}" + (f" h={step:g}" if step is not None else "")
            if ladder.static:
                given = dict(load_steps=load_steps, newton_tolerance=ladder.newton_tolerance)
            else:
                given = dict(t_end=t_end, step=step, sample=sample, newton_tolerance=ladder.newton_tolerance)
            mech, settings = engine_profile(engine).discretised(mechanism, factor, given)
            cost = elements * factor * (1.0 if step is None else t_end / step)
            out.append((cost, (engine, factor, step, Case(mech, engine, settings, static=ladder.static, label=label))))
    return [run for _, run in sorted(out, key=lambda c: -c[0])]


def measure(name: str, mechanism, ladder: Ladder, engines, executor=None, progress=None, journal=None,
            **run) -> dict:
    """Run the ladder on every engine; returns ``{engine: {(mesh factor, step): Result}}``."""
    planned = runs(name, mechanism, ladder, engines, **run)
    results = run_cases([case for *_, case in planned], executor, progress, journal)
    out: dict = {engine: {} for engine in engines}
    for (engine, factor, step, _), result in zip(planned, results):
        out[engine][(factor, step)] = result
    return out
