"""The plain run: a specification on an engine at given settings -> :class:`~ancf_models.result.Result`.

No accuracy is chosen and no error estimated here: :func:`ancf_models.simulate` resolves
``accuracy=`` and ``estimate_error=`` above this (:mod:`ancf_models.accuracy`), and the
estimates and the refinement run :func:`run` itself, never ``simulate``.  Every input is
checked before the engine runs (:class:`~ancf_models.errors.BadInput`); what the engine
returns is checked by :meth:`~ancf_models.engines.base.Engine.run`.
"""
from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np

from ..errors import BadInput, SimulationError
from ..model import checks
from ..model.input_limits import MAX_VALUES
from ..model.joints import Clamp, Slider
from ..model.laws import Constant
from ..model.mechanism import Moment, PointForce
from ..model.modes import mode_kinds
from ..model.outputs import evaluate_outputs, rate_outputs, required_nodes, select
from ..model.specification import Specification, mechanism_of
from ..result import Modes, Result
from ..settings import RunSettings, StaticSettings
from . import Engine, get_engine
from .base import ABOUT, first_bad


def _outputs(mech, outputs, run, engine_name: str) -> dict:
    """The values of ``outputs`` from the run's coordinates (and velocities); SimulationError at a
    non-finite one."""
    values = evaluate_outputs(mech, outputs, run.coordinates, run.velocities)
    for name, v in values.items():
        if not np.all(np.isfinite(v)):
            raise SimulationError(engine_name, first_bad(run.times, v), f"non-finite output {name!r}")
    return values


def _with_options(solver: Engine, spec: Specification, settings):
    """``settings`` with the engine options of :meth:`~.base.Engine.run_options`."""
    options = solver.run_options(spec, settings.options)
    return settings if options == settings.options else dataclasses.replace(settings, options=options)


def run(spec: Specification, engine: str | type[Engine], settings: RunSettings, outputs: Sequence[str] | None = None,
        velocities: bool = False, all_nodes: bool = False, record: dict | None = None) -> Result:
    """``spec`` integrated on ``engine`` with ``settings`` (see :func:`ancf_models.simulate` for
    ``outputs``, ``velocities`` and ``all_nodes``); ``record``: further entries of the Result's
    ``run`` record.  The engine's options are those of :meth:`~.base.Engine.run_options` (its
    defaults for ``spec`` filled in), and so are those the Result records.  The Result has no
    ``errors``."""
    mech = mechanism_of(spec)
    chosen = select(mech, outputs)
    settings.check_jumps(mech.jump_times())
    solver = get_engine(engine)
    settings = _with_options(solver, spec, settings)
    nodes = mech.all_states() if all_nodes or velocities else required_nodes(mech, chosen)
    rates = velocities or bool(rate_outputs(chosen))
    if rates and not solver.reports_velocities:
        why = "velocities" if velocities else f"outputs {rate_outputs(chosen)}"
        raise BadInput(f"{why}: engine {checks.shown(engine)} cannot report nodal velocities")
    values = len(settings.sample_times()) * len(nodes) * 4 * (2 if rates else 1)
    if values > MAX_VALUES:
        raise BadInput(f"sample: the run would report {values:.3g} values (samples x nodes x coordinates), "
                       f"at most {MAX_VALUES:.0e}; sample less often")
    found = solver.run(mech, settings, nodes, velocities=rates)
    return Result(times=found.times, outputs=_outputs(mech, chosen, found, solver.name),
                  units={o.name: o.unit for o in chosen}, coordinates=found.coordinates, engine=solver.name,
                  step=settings.step, steps=found.steps, newton_iterations=found.newton_iterations,
                  solve_time=found.solve_time, info=dict(found.info),
                  run={"function": "simulate", "engine": solver.name, "specification": spec, "settings": settings,
                       "outputs": [o.name for o in chosen], "velocities": velocities, **(record or {})},
                  velocities=found.velocities if velocities else None)


def check_constant_loads(mech) -> None:
    """BadInput unless every load's law of ``mech`` is Constant (raised along a load path)."""
    for k, load in enumerate(mech.loads):
        if isinstance(load, (Moment, PointForce)) and not isinstance(load.law, Constant):
            raise BadInput(f"loads[{k}].law: a static solve needs a Constant law (raised along the load path), "
                           f"got {checks.shown(load.law)}")


def check_static(mech) -> None:
    """BadInput unless ``mech`` has a static equilibrium to solve for: every load's law Constant (it
    is raised along the load path), no driven joint (a law of time, which a static solve has not)."""
    check_constant_loads(mech)
    for k, joint in enumerate(mech.joints):
        if isinstance(joint, (Clamp, Slider)) and joint.driven:
            field = "angle" if isinstance(joint, Clamp) else "position"
            raise BadInput(f"joints[{k}].{field}: a static solve has no driven joint (a law of time); leave the "
                           f"law out to hold the joint where it is")


def run_static(spec: Specification, engine: str | type[Engine], settings: StaticSettings,
               outputs: Sequence[str] | None = None, all_nodes: bool = False, record: dict | None = None) -> Result:
    """The static load path of ``spec`` on ``engine`` with ``settings`` (see
    :func:`ancf_models.solve_static` for ``outputs`` and ``all_nodes``; ``record``: further entries
    of the Result's ``run`` record).  The Result has no ``errors``."""
    mech = mechanism_of(spec)
    check_static(mech)
    chosen = select(mech, outputs)
    if rate_outputs(chosen):
        raise BadInput(f"outputs: {rate_outputs(chosen)} read rates, which a static solve does not have; "
                       f"choose others with outputs=")
    solver = get_engine(engine)
    settings = _with_options(solver, spec, settings)
    nodes = mech.all_states() if all_nodes else required_nodes(mech, chosen)
    found = solver.run_static(mech, settings, nodes)
    label, scale = spec.load_path() or ("load_factor", 1.0)
    return Result(times=found.times * scale, outputs=_outputs(mech, chosen, found, solver.name),
                  units={o.name: o.unit for o in chosen}, coordinates=found.coordinates, engine=solver.name,
                  step=None, steps=found.steps, newton_iterations=found.newton_iterations,
                  solve_time=found.solve_time, time_label=label, info=dict(found.info),
                  run={"function": "solve_static", "engine": solver.name, "specification": spec,
                       "settings": settings, "outputs": [o.name for o in chosen], **(record or {})})


def _check_spin(mech, spin) -> float:
    """``spin`` (rad/s) checked for a spinning steady state of ``mech``: a finite number; no gravity
    (it would turn in the spinning frame), no rigid body, Constant loads."""
    if spin is None:
        raise BadInput("spin: about 'spin' needs the spin rate (rad/s), e.g. spin=6.0 (--about spin=6.0)")
    spin = checks.real("spin", spin)
    if any(mech.gravity):
        raise BadInput(f"gravity: a spinning mechanism's steady state has no gravity (it would turn in the "
                       f"spinning frame), got {checks.shown(mech.gravity)}")
    if mech.bodies:
        raise BadInput("bodies: a spinning mechanism with rigid bodies is not supported; leave them out")
    check_constant_loads(mech)
    return spin


def run_modes(spec: Specification, engine: str | type[Engine], settings: StaticSettings, count: int,
              about: str = "reference", spin: float | None = None) -> Modes:
    """The ``count`` lowest natural modes of ``spec`` on ``engine`` linearised ``about`` its reference
    configuration, its static equilibrium or its steady state spinning at ``spin`` rad/s (solved with
    ``settings``; see :func:`ancf_models.natural_frequencies`), each shape scaled to a largest nodal
    displacement of 1 m and signed so that that displacement's largest component is positive."""
    mech = mechanism_of(spec)
    coordinates = 4 * len(mech.all_nodes()) + 3 * len(mech.bodies)
    count = checks.integer_at_least("count", count, 1)
    if count > coordinates:
        raise BadInput(f"count must be at most {coordinates} (the mechanism's coordinates), got {count}")
    checks.one_of("about", about, ABOUT)
    if about == "static":
        check_static(mech)
    rate = _check_spin(mech, spin) if about == "spin" else 0.0
    solver = get_engine(engine)
    settings = _with_options(solver, spec, settings)
    found = solver.natural_modes(mech, about, settings, rate)
    if len(found.omega) < count:
        raise BadInput(f"count: the mechanism has only {len(found.omega)} natural modes on engine "
                       f"{solver.name!r}, got {count}")
    omega, shapes = found.omega[:count], found.shapes[:, :, :count].copy()
    for k in range(count):
        moved = shapes[:, :2, k]
        node = int(np.argmax(np.hypot(moved[:, 0], moved[:, 1])))
        largest = moved[node, int(np.argmax(np.abs(moved[node])))]
        if largest != 0.0:
            shapes[:, :, k] /= np.hypot(*moved[node]) * np.sign(largest)
    refs = mech.all_nodes()
    return Modes(omega=omega, kinds=mode_kinds(found.configuration, found.omega, found.shapes)[:count],
                 shapes={ref: shapes[i].T for i, ref in enumerate(refs)},
                 configuration={ref: found.configuration[i] for i, ref in enumerate(refs)},
                 engine=solver.name, about=about, spin=rate, info=dict(found.info),
                 run={"function": "natural_frequencies", "engine": solver.name, "specification": spec,
                      "settings": settings, "count": count, "about": about, "spin": rate})
