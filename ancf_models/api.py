"""``simulate`` and ``solve_static``: specification -> engine -> result."""
from __future__ import annotations

import numpy as np

from .engines import get_engine
from .errors import SimulationError
from .mechanism import Mechanism
from .outputs import required_nodes, select
from .result import Result
from .settings import RunSettings, StaticSettings


def as_mechanism(spec) -> Mechanism:
    """``spec`` itself if it is a Mechanism, else ``spec.mechanism()``."""
    if isinstance(spec, Mechanism):
        return spec
    if not hasattr(spec, "mechanism"):
        raise ValueError(f"spec must be a Mechanism or a model specification, got {type(spec).__name__}")
    return spec.mechanism()


def run_settings(spec, t_end=None, **settings) -> RunSettings:
    """RunSettings for ``spec``; ``t_end`` defaults to the model's ``default_t_end``."""
    if t_end is None:
        t_end = getattr(spec, "default_t_end", None)
        if t_end is None:
            raise ValueError("t_end must be given for a mechanism without a default_t_end")
    return RunSettings(t_end=t_end, **{k: v for k, v in settings.items() if v is not None})


def _result(mech, outputs, run, engine_name, step) -> Result:
    for ref, values in run.coordinates.items():
        if not np.all(np.isfinite(values)):
            raise SimulationError(engine_name, float(run.times[-1]), f"non-finite coordinates at node {ref}")
    values = {o.name: o.evaluate(mech, run.coordinates) for o in outputs}
    for name, v in values.items():
        if not np.all(np.isfinite(v)):
            raise SimulationError(engine_name, float(run.times[-1]), f"non-finite output {name!r}")
    return Result(times=run.times, outputs=values, units={o.name: o.unit for o in outputs},
                  coordinates=run.coordinates, engine=engine_name, step=step, steps=run.steps,
                  newton_iterations=run.newton_iterations, solve_time=run.solve_time,
                  time_label="time" if step is not None else "load_factor", info=run.info)


def simulate(spec, engine: str = "exudyn", *, t_end=None, step=None, sample=None,
             spectral_radius=None, newton_tolerance=None, outputs=None, options=None) -> Result:
    """Integrate a model from rest, 0 to ``t_end`` (s), and report its outputs.

    spec: a model specification (e.g. :class:`~ancf_models.scenarios.Pendulum`)
        or a :class:`~ancf_models.mechanism.Mechanism`.
    engine: "exudyn" or "reference".
    t_end, step, sample (s), spectral_radius, newton_tolerance: see
        :class:`~ancf_models.settings.RunSettings`; None takes the default.
    outputs: names of the outputs to report (default: all of the model's).
    options: engine-specific options (dict).
    All input is checked before any solver runs (ValueError); a failed run
    raises :class:`~ancf_models.errors.SimulationError`.
    """
    mech = as_mechanism(spec)
    chosen = select(mech, outputs)
    settings = run_settings(spec, t_end, step=step, sample=sample, spectral_radius=spectral_radius,
                            newton_tolerance=newton_tolerance, options=options or {})
    settings.check_jumps(mech.jump_times())
    solver = get_engine(engine)
    run = solver.dynamic(mech, settings, required_nodes(mech, chosen))
    return _result(mech, chosen, run, solver.name, settings.step)


def solve_static(spec, engine: str = "exudyn", *, load_steps=10, newton_tolerance=None,
                 outputs=None, options=None) -> Result:
    """Static equilibrium with loads and gravity raised in ``load_steps`` equal steps.

    Returns the load path: ``times`` are the load factors 1/N .. 1 (or, when
    the specification names a ``load_path_field``, that field's value times
    the load factor), the outputs their values at each.  Only Constant load
    laws are allowed.
    """
    mech = as_mechanism(spec)
    chosen = select(mech, outputs)
    settings = StaticSettings(load_steps=load_steps, options=options or {},
                              **({} if newton_tolerance is None else {"newton_tolerance": newton_tolerance}))
    solver = get_engine(engine)
    run = solver.static(mech, settings, required_nodes(mech, chosen))
    result = _result(mech, chosen, run, solver.name, None)
    field = getattr(spec, "load_path_field", None)
    if field is not None:
        result.times = result.times * getattr(spec, field)
        result.time_label = field
    return result
