"""``simulate`` and ``solve_static``: specification -> engine -> result."""
from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from .engines import DEFAULT_ENGINE, Engine, engine_name, get_engine
from .errors import SimulationError
from .model import checks
from .model.input_limits import MAX_VALUES
from .model.outputs import evaluate_outputs, needs_velocities, required_nodes, select
from .model.specification import Specification, mechanism_of
from .result import Result
from .settings import RunSettings, StaticSettings


def run_settings(spec: Specification, t_end: float | None = None, **settings) -> RunSettings:
    """RunSettings for ``spec``; ``t_end`` defaults to the model's ``default_t_end``, and the
    step and sample interval to its ``default_step`` and ``default_sample`` where it has them
    (else the package's defaults)."""
    if t_end is None:
        t_end = spec.default_t_end
        if t_end is None:
            raise ValueError("t_end must be given for a mechanism without a default_t_end")
    defaults = {"step": spec.default_step, "sample": spec.default_sample}
    for name, default in defaults.items():
        if settings.get(name) is None and default is not None:
            settings[name] = default
    return RunSettings(t_end=t_end, **{k: v for k, v in settings.items() if v is not None})


def _first_bad(times, values) -> float:
    """The first of ``times`` at which ``values`` (one row per time) is not finite."""
    bad = ~np.isfinite(np.asarray(values, dtype=float).reshape(len(times), -1)).all(axis=1)
    return float(times[np.argmax(bad)])


def _check_run(run, engine_name, expected_times, nodes, velocities) -> None:
    """Raise SimulationError unless ``run`` reached every expected time with finite values.

    Engines check their own solvers; this is the engine-independent guarantee
    that no result comes from a shortened run or holds NaN or inf.
    """
    times = np.asarray(run.times, dtype=float)
    reached = float(times[-1]) if len(times) else 0.0
    if times.shape != expected_times.shape or not np.allclose(times, expected_times, rtol=0.0,
                                                                   atol=1e-9 * max(1.0, abs(expected_times[-1]))):
        raise SimulationError(engine_name, reached, f"run cut short: {len(times)} samples reported "
                              f"to t = {reached:g} instead of {len(expected_times)} to {expected_times[-1]:g}")
    fields = [("coordinates", run.coordinates)] + ([("velocities", run.velocities)] if velocities else [])
    for label, table in fields:
        if table is None or set(table) != set(nodes):
            raise SimulationError(engine_name, reached,
                                  f"the engine did not report the {label} of every node asked for")
        for ref, values in table.items():
            values = np.asarray(values)
            if values.shape != (len(times), 4):
                raise SimulationError(engine_name, reached, f"{label} of node {ref} have shape {values.shape}, "
                                      f"expected {(len(times), 4)}")
            if not np.all(np.isfinite(values)):
                raise SimulationError(engine_name, _first_bad(times, values), f"non-finite {label} at node {ref}")


def _solve(engine, method: str, *args, **kwargs):
    """``engine.<method>(*args, **kwargs)``; an exception that is not the package's own (a
    ValueError raised by a NumPy, SciPy or Exudyn routine, a TypeError, a MemoryError, ...) is
    raised as a SimulationError naming it, so that an engine's internal failure is never taken
    for bad input.  A ValueError that the package's own code raised is bad input and passes."""
    cause: Exception
    try:
        return getattr(engine, method)(*args, **kwargs)
    except (SimulationError, KeyboardInterrupt):
        raise
    except ValueError as error:
        if _raised_by_the_package(error):
            raise
        cause = error
    except Exception as error:  # noqa: BLE001 - any failure inside an engine is a failed simulation
        cause = error
    text = " ".join(str(cause).split())
    raise SimulationError(engine.name, None, f"internal error: {type(cause).__name__}: "
                          f"{text[:200] + '...' if len(text) > 200 else text}") from cause


def _raised_by_the_package(error: BaseException) -> bool:
    """Whether the innermost frame of ``error``'s traceback is a ``raise`` statement in the package
    (``ancf_models`` or ``reference_solver``), not a library call or a library's own code."""
    tb = error.__traceback__
    if tb is None:
        return False
    while tb.tb_next is not None:
        tb = tb.tb_next
    module = tb.tb_frame.f_globals.get("__name__", "")
    if module.split(".")[0] not in ("ancf_models", "reference_solver"):
        return False
    import dis  # only here: on the way to an error

    code = tb.tb_frame.f_code.co_code
    raises = {dis.opmap[name] for name in ("RAISE_VARARGS", "RERAISE") if name in dis.opmap}
    return tb.tb_lasti < len(code) and code[tb.tb_lasti] in raises


def _outputs(mech, outputs, run, engine_name) -> dict:
    """The values of ``outputs`` from the run's coordinates (and velocities); SimulationError at a
    non-finite one."""
    values = evaluate_outputs(mech, outputs, run.coordinates, run.velocities)
    for name, v in values.items():
        if not np.all(np.isfinite(v)):
            raise SimulationError(engine_name, _first_bad(run.times, v), f"non-finite output {name!r}")
    return values


def simulate(spec: Specification, engine: str | type[Engine] = DEFAULT_ENGINE, *, t_end: float | None = None,
             step: float | None = None, sample: float | None = None, spectral_radius: float | None = None,
             newton_tolerance: float | None = None, outputs: Sequence[str] | None = None,
             options: Mapping[str, Any] | None = None, velocities: bool = False,
             accuracy: float | Mapping[str, float] | None = None, all_nodes: bool = False,
             estimate_error: bool = False) -> Result:
    """Integrate a model from its initial state, 0 to ``t_end`` (s), and report its outputs.

    - ``spec``: a :class:`~ancf_models.model.specification.Specification`: a model (e.g.
      :class:`~ancf_models.problems.paper.Pendulum`), a mechanism file's model or a
      :class:`~ancf_models.model.mechanism.Mechanism`.
    - ``engine``: a registered engine's name (``"exudyn"``, the default, ``"reference"``, ``"ffr"``
      or one registered by another package, :func:`ancf_models.engines.registered_engines`)
      or an :class:`~ancf_models.engines.base.Engine` subclass.
    - ``t_end``, ``step``, ``sample`` (s), ``spectral_radius``, ``newton_tolerance``: see
      :class:`~ancf_models.settings.RunSettings`; None takes the default.
    - ``outputs``: names of the outputs to report (default: all of the model's).
    - ``options``: engine-specific options (dict).
    - ``velocities``: also report the state of every node and body: ``result.coordinates``
      then holds every node and body of the mechanism and ``result.velocities``
      maps each NodeRef to its velocities ``[vx, vy, vx', vy']`` (m/s, 1/s),
      and each BodyRef to the rate of its frame ``[vx, vy, -w sin, w cos]``,
      shape (len(times), 4) (what energy needs); the engine must support it
      (as it must for an output that reads rates, e.g. an AngularVelocity).
    - ``all_nodes``: report the coordinates of every node and the frame of every body in
      ``result.coordinates`` (what pictures of the motion need), not only those the
      outputs read.
    - ``accuracy``: instead of a step and a mesh, the largest acceptable error of the outputs (or
      of ``outputs``): a fraction of each output's peak magnitude (e.g. 1e-3), or a dict
      ``{output: absolute error}``.  On a benchmark's problem (any mesh) the cheapest measured
      setting of ``engine`` (mesh, step, solver settings) whose error against the converged
      solution plus that solution's error bar meets it is run (the table
      ``ancf_models/data/work_precision.csv``, :mod:`ancf_models.accuracy.table`; ValueError before
      running when none does).  Any other model is run from its defaults with
      ``estimate_error`` and refined in step and mesh until the estimate meets it, within a
      cost limit (:mod:`ancf_models.accuracy.adaptive`; :class:`~ancf_models.accuracy.adaptive.AccuracyNotReached`,
      a ValueError, when it cannot).  ``result.info["accuracy"]`` says what was chosen and why.
      Not together with step, newton_tolerance, spectral_radius or options.
    - ``estimate_error``: also repeat the run at half the step and on a finer discretisation (twice
      the elements; the FFR: twice the modes), in parallel where there are free cores, and
      estimate each output's largest error from them (:func:`ancf_models.accuracy.estimate.estimate`).

    ``result.errors`` states how far the outputs are from the beam's actual motion: the estimate,
    or, for a case with a shipped converged solution (:mod:`ancf_models.accuracy.converged`; the same
    problem on any mesh), the errors against it; None: not known.
    All input is checked before any solver runs (ValueError); a failed run,
    a run cut short or one with non-finite values raises
    :class:`~ancf_models.errors.SimulationError`, never returns.
    """
    mech = mechanism_of(spec)
    chosen = select(mech, outputs)
    accuracy_info = None
    if accuracy is not None:
        given = [name for name, value in (("step", step), ("newton_tolerance", newton_tolerance),
                                          ("spectral_radius", spectral_radius), ("options", options))
                 if value is not None]
        if given:
            raise ValueError(f"accuracy chooses the step and solver settings; do not also give {', '.join(given)}")
        from .accuracy.table import limits_of, settings_for_accuracy, table_case

        limits_of(spec, accuracy, outputs)
        t_end = spec.default_t_end if t_end is None else t_end
        if table_case(spec, engine_name(engine), t_end) is None:
            from .accuracy.adaptive import simulate_to_accuracy

            return simulate_to_accuracy(spec, accuracy, engine, run_settings(spec, t_end, sample=sample),
                                        outputs=outputs, velocities=velocities, all_nodes=all_nodes, run=simulate)
        spec, picked, accuracy_info = settings_for_accuracy(spec, accuracy, engine_name(engine), t_end=t_end,
                                                            sample=sample, outputs=outputs)
        step, newton_tolerance, options = picked["step"], picked.get("newton_tolerance"), picked.get("options")
        mech = mechanism_of(spec)
        chosen = select(mech, outputs)
    settings = run_settings(spec, t_end, step=step, sample=sample, spectral_radius=spectral_radius,
                            newton_tolerance=newton_tolerance, options=options or {})
    settings.check_jumps(mech.jump_times())
    solver = get_engine(engine)
    nodes = mech.all_states() if all_nodes or velocities else required_nodes(mech, chosen)
    rates = velocities or needs_velocities(chosen)
    if rates and not solver.reports_velocities:
        why = "velocities" if velocities else f"outputs {[o.name for o in chosen if getattr(o, 'uses_velocities', 0)]}"
        raise ValueError(f"{why}: engine {checks.shown(engine)} cannot report nodal velocities")
    values = len(settings.sample_times()) * len(nodes) * 4 * (2 if rates else 1)
    if values > MAX_VALUES:
        raise ValueError(f"sample: the run would report {values:.3g} values (samples x nodes x coordinates), "
                         f"at most {MAX_VALUES:.0e}; sample less often")
    if rates:
        run = _solve(solver, "dynamic", mech, settings, nodes, velocities=True)
    else:
        run = _solve(solver, "dynamic", mech, settings, nodes)
    _check_run(run, solver.name, settings.sample_times(), nodes, rates)
    result = Result(times=run.times, outputs=_outputs(mech, chosen, run, solver.name),
                  units={o.name: o.unit for o in chosen}, coordinates=run.coordinates, engine=solver.name,
                  step=settings.step, steps=run.steps, newton_iterations=run.newton_iterations,
                  solve_time=run.solve_time,
                  info={**run.info, **({"accuracy": accuracy_info} if accuracy_info is not None else {})},
                  run={"function": "simulate", "engine": solver.name, "specification": spec, "settings": settings,
                       "outputs": [o.name for o in chosen], "velocities": velocities, "accuracy": accuracy,
                       "estimate_error": estimate_error},
                    velocities=run.velocities if velocities else None)
    from .accuracy import estimate

    if estimate_error:
        return estimate.with_estimate(mech, result, settings, [o.name for o in chosen], simulate)
    return dataclasses.replace(result, errors=estimate.against_converged(mech, result))


def solve_static(spec: Specification, engine: str | type[Engine] = DEFAULT_ENGINE, *, load_steps: int = 10,
                 newton_tolerance: float | None = None, outputs: Sequence[str] | None = None,
                 options: Mapping[str, Any] | None = None) -> Result:
    """Static equilibrium with loads and gravity raised in ``load_steps`` equal steps.

    Returns the load path: ``times`` are the load factors 1/N .. 1 (or, when
    the specification labels its load path, :meth:`~ancf_models.model.specification.Specification.load_path`,
    the load factors times that value, ``time_label`` its label), the outputs their values at each.
    Only Constant load laws are allowed.  ``engine`` as in :func:`simulate`.
    """
    mech = mechanism_of(spec)
    chosen = select(mech, outputs)
    if needs_velocities(chosen):
        raise ValueError(f"outputs: {[o.name for o in chosen if getattr(o, 'uses_velocities', 0)]} read rates, "
                         f"which a static solve does not have; choose others with outputs=")
    settings = StaticSettings(load_steps=load_steps, options=dict(options or {}),
                              **({} if newton_tolerance is None else {"newton_tolerance": newton_tolerance}))
    solver = get_engine(engine)
    nodes = required_nodes(mech, chosen)
    run = _solve(solver, "static", mech, settings, nodes)
    _check_run(run, solver.name, settings.load_factors(), nodes, False)
    label, scale = spec.load_path() or ("load_factor", 1.0)
    result = Result(times=run.times * scale, outputs=_outputs(mech, chosen, run, solver.name),
                  units={o.name: o.unit for o in chosen}, coordinates=run.coordinates, engine=solver.name,
                  step=None, steps=run.steps, newton_iterations=run.newton_iterations, solve_time=run.solve_time,
                  time_label=label, info=run.info,
                    run={"function": "solve_static", "engine": solver.name, "specification": spec,
                         "settings": settings, "outputs": [o.name for o in chosen]})
    from .accuracy import estimate

    return dataclasses.replace(result, errors=estimate.against_converged(mech, result))
