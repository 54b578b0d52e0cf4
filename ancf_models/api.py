"""``simulate``, ``solve_static`` and ``natural_frequencies``: specification -> engine -> result, with
the accuracy stated.

This is the one place where ``accuracy=`` and ``estimate_error=`` are resolved: above the plain
run (:mod:`ancf_models.engines.simulation`), which the table's choice, the refinement
(:mod:`ancf_models.accuracy.adaptive`) and the error estimate (:mod:`ancf_models.accuracy.estimate`)
call directly, never re-entering :func:`simulate`.
"""
from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from typing import Any

from .accuracy.adaptive import simulate_to_accuracy
from .accuracy.estimate import against_converged, case_of, with_converged, with_estimate
from .accuracy.indicator import beside, indicated
from .accuracy.table import requested_bounds, settings_for_accuracy, table_case
from .engines import DEFAULT_ENGINE, Engine, engine_name, simulation
from .errors import BadInput
from .model.specification import Specification, mechanism_of
from .result import Modes, Result
from .settings import StaticSettings, run_settings


def simulate(spec: Specification, engine: str | type[Engine] = DEFAULT_ENGINE, *, t_end: float | None = None,
             step: float | None = None, sample: float | None = None, spectral_radius: float | None = None,
             newton_tolerance: float | None = None, outputs: Sequence[str] | None = None,
             options: Mapping[str, Any] | None = None, velocities: bool = False,
             accuracy: float | Mapping[str, float] | None = None, all_nodes: bool = False,
             estimate_error: bool = False) -> Result:
    """Integrate a model from its initial state, 0 to ``t_end`` (s), and report its outputs.

    Parameters
    ----------
    spec : Specification
        A model (e.g. :class:`~ancf_models.problems.paper.Pendulum`), a mechanism file's model or a
        :class:`~ancf_models.model.mechanism.Mechanism`
        (:class:`~ancf_models.model.specification.Specification`).
    engine : str or type of Engine, default "exudyn"
        A registered engine's name (``"exudyn"``, ``"reference"``, ``"ffr"`` or one registered by
        another package, :func:`ancf_models.engines.registered_engines`) or an
        :class:`~ancf_models.engines.base.Engine` subclass.
    t_end, step, sample : float, optional
        End time, time step and sample interval (s); None takes the model's default
        (:class:`~ancf_models.settings.RunSettings`).
    spectral_radius, newton_tolerance : float, optional
        The integrator's spectral radius at infinity and Newton tolerance
        (:class:`~ancf_models.settings.RunSettings`); None takes the default.
    outputs : sequence of str, optional
        Names of the outputs to report (default: all of the model's).
    options : mapping, optional
        Engine-specific options (e.g. ``{"stiffening": "none", "modes": 5}`` for the FFR).
    velocities : bool, default False
        Also report the state of every node and body: ``result.coordinates`` then holds every
        node and body of the mechanism and ``result.velocities`` maps each NodeRef to its
        velocities ``[vx, vy, vx', vy']`` (m/s, 1/s), and each BodyRef to the rate of its frame
        ``[vx, vy, -w sin, w cos]``, shape (len(times), 4) (what energy needs); the engine must
        support it (as it must for an output that reads rates, e.g. an AngularVelocity).
    accuracy : float or mapping of str to float, optional
        Instead of a step and a mesh, the largest acceptable error of the outputs (or of
        ``outputs``): a fraction of each output's peak magnitude (e.g. 1e-3; at least the
        doubles' relative resolution, 2.2e-16), or a dict ``{output: absolute error}``.  On a
        benchmark's problem (any mesh) the cheapest measured setting of ``engine`` (mesh, step,
        solver settings) whose error against the converged solution plus that solution's error
        bar meets it is run (the table ``ancf_models/data/work_precision.csv``,
        :mod:`ancf_models.accuracy.table`).  Any other model is run from its defaults with
        ``estimate_error`` and refined in step and mesh until the estimate meets it, within a
        cost limit (:mod:`ancf_models.accuracy.adaptive`).  ``result.info["accuracy"]`` says what
        was chosen and why.  Not together with ``step``, ``newton_tolerance``,
        ``spectral_radius`` or ``options``.
    all_nodes : bool, default False
        Report the coordinates of every node and the frame of every body in
        ``result.coordinates`` (what pictures of the motion need), not only those the outputs read.
    estimate_error : bool, default False
        Also repeat the run at half the step and on a finer discretisation (twice the elements;
        the FFR: twice the modes), in parallel where there are free cores, and estimate each
        output's largest error from them (:func:`ancf_models.accuracy.estimate.estimate`).

    Returns
    -------
    Result
        The sample times (s) and the outputs (:class:`~ancf_models.result.Result`).
        ``result.errors`` states how far the outputs are from the beam's actual motion: the
        estimate, or, for a case with a shipped converged solution
        (:mod:`ancf_models.accuracy.converged`; the same problem on any mesh), the errors against
        it (an estimate keeps them beside it under ``errors["converged"]``); else the run's own
        indication of its time-step part (with the reference engine's chord stretch, a mesh part,
        and the FFR's shortening, a model part; no other mesh part:
        :mod:`ancf_models.accuracy.indicator`), which the other two keep beside them under
        ``errors["indicator"]``.

    Raises
    ------
    BadInput
        (:class:`~ancf_models.errors.BadInput`, a ValueError) for any bad input, checked before
        any solver runs; with ``accuracy=`` on a benchmark's problem, when no measured setting
        meets the request.
    AccuracyNotReached
        (:class:`~ancf_models.accuracy.adaptive.AccuracyNotReached`, a ValueError) when the
        refinement for ``accuracy=`` cannot meet the request within its cost limit.
    SimulationError
        (:class:`~ancf_models.errors.SimulationError`) when the run fails, is cut short or has
        non-finite values: it never returns a partial result.
    """
    given = [name for name, value in (("step", step), ("newton_tolerance", newton_tolerance),
                                      ("spectral_radius", spectral_radius), ("options", options))
             if value is not None]
    if accuracy is not None and given:
        raise BadInput(f"accuracy chooses the step and solver settings; do not also give {', '.join(given)}")
    given_mechanism = mechanism_of(spec)
    jumps = given_mechanism.jump_times()   # of the laws: the same on any mesh accuracy= chooses
    # the case whose shipped converged solution the problem has (None: none), which ``score`` reads
    record = {"accuracy": accuracy, "estimate_error": estimate_error, "case": case_of(given_mechanism)}
    accuracy_info = None
    if accuracy is not None:
        requested_bounds(spec, accuracy, outputs)
        t_end = spec.default_t_end if t_end is None else t_end
        if table_case(spec, engine_name(engine), t_end) is None:
            met = simulate_to_accuracy(spec, accuracy, engine, run_settings(spec, t_end, sample=sample),
                                       outputs=outputs, velocities=velocities, all_nodes=all_nodes, record=record)
            return dataclasses.replace(met, errors=beside(with_converged(met.errors, given_mechanism, met), met, jumps))
        spec, picked, accuracy_info = settings_for_accuracy(spec, accuracy, engine_name(engine), t_end=t_end,
                                                            sample=sample, outputs=outputs)
        step, newton_tolerance, options = picked["step"], picked.get("newton_tolerance"), picked.get("options")
    settings = run_settings(spec, t_end, step=step, sample=sample, spectral_radius=spectral_radius,
                            newton_tolerance=newton_tolerance, options=options or {})
    result = simulation.run(spec, engine, settings, outputs, velocities=velocities, all_nodes=all_nodes,
                            record=record)
    if accuracy_info is not None:
        result = dataclasses.replace(result, info={**result.info, "accuracy": accuracy_info})
    mech = mechanism_of(spec)   # of the spec accuracy= may have chosen
    if estimate_error:   # the settings the run recorded: the engine's defaults for spec in its options
        estimated = with_estimate(mech, result, result.run["settings"], list(result.outputs))
        return dataclasses.replace(estimated, errors=beside(with_converged(estimated.errors, mech, result), result,
                                                            jumps))
    found = against_converged(mech, result)
    errors = indicated(result, jumps) if found is None else beside(found, result, jumps)
    return dataclasses.replace(result, errors=errors)


def solve_static(spec: Specification, engine: str | type[Engine] = DEFAULT_ENGINE, *, load_steps: int = 10,
                 newton_tolerance: float | None = None, outputs: Sequence[str] | None = None,
                 options: Mapping[str, Any] | None = None, estimate_error: bool = False,
                 all_nodes: bool = False) -> Result:
    """Static equilibrium with loads and gravity raised in ``load_steps`` equal steps: the load path.

    Every force (N), moment (N m, counter-clockwise positive) and the gravity (m/s^2) is scaled by
    the load factor k / ``load_steps`` at step k, from the reference configuration; the joints hold
    as they are there.

    Parameters
    ----------
    spec : Specification
        A model (e.g. :class:`~ancf_models.problems.paper.Cantilever`), a mechanism file's model
        (:func:`~ancf_models.load_model`) or a mechanism; only Constant load laws and no driven
        joint are allowed (:func:`ancf_models.engines.simulation.check_static`).
    engine : str or type of Engine, default "exudyn"
        As in :func:`simulate`.
    load_steps : int, default 10
        The equal load increments.
    newton_tolerance : float, optional
        The Newton tolerance (:class:`~ancf_models.settings.StaticSettings`); None takes the default.
    outputs : sequence of str, optional
        Names of the outputs to report (default: all of the model's).
    options : mapping, optional
        Engine-specific options.
    estimate_error : bool, default False
        Also solve the load path with twice the load steps and on a finer discretisation (twice
        the elements; the FFR: twice the modes), in parallel where there are free cores, and
        estimate each output's largest error from them
        (:func:`ancf_models.accuracy.estimate.with_estimate`).
    all_nodes : bool, default False
        Report every node's and body's coordinates (pictures of the load path), not only those the
        outputs need.

    Returns
    -------
    Result
        The load path: ``times`` are the load factors 1/N .. 1 (or, when the specification
        labels its load path, :meth:`~ancf_models.model.specification.Specification.load_path`,
        the load factors times that value, ``time_label`` its label), the outputs their values at
        each; ``result.errors`` the estimate with ``estimate_error`` (with the errors against a
        shipped converged solution under ``"converged"`` where there is one), else those errors
        (None: not known).

    Raises
    ------
    BadInput
        (:class:`~ancf_models.errors.BadInput`, a ValueError) for bad input, before any solver runs.
    SimulationError
        (:class:`~ancf_models.errors.SimulationError`) when the solve fails.
    """
    settings = StaticSettings(load_steps=load_steps, options=dict(options or {}),
                              **({} if newton_tolerance is None else {"newton_tolerance": newton_tolerance}))
    mech = mechanism_of(spec)
    record = {"estimate_error": estimate_error, "case": case_of(mech)}
    result = simulation.run_static(spec, engine, settings, outputs, all_nodes=all_nodes, record=record)
    if estimate_error:   # the settings the run recorded: the engine's defaults for spec in its options
        estimated = with_estimate(mech, result, result.run["settings"], list(result.outputs), run=simulation.run_static)
        return dataclasses.replace(estimated, errors=with_converged(estimated.errors, mech, result))
    return dataclasses.replace(result, errors=against_converged(mech, result))


def natural_frequencies(spec: Specification, engine: str | type[Engine] = DEFAULT_ENGINE, *, count: int = 6,
                        about: str = "reference", spin: float | None = None, load_steps: int = 10,
                        newton_tolerance: float | None = None, options: Mapping[str, Any] | None = None) -> Modes:
    """The ``count`` lowest natural modes of a mechanism: its frequencies and mode shapes.

    The mechanism is linearised about its reference configuration (undeformed, unloaded; no
    stress, so no geometric stiffness) or about its static equilibrium under its loads and gravity
    (:func:`solve_static`: the tangent stiffness there, with the stresses' geometric stiffness),
    undamped; its joints are kept (eliminated, or the motion restricted to the null space of their
    Jacobian), so a mechanism that can move (a pin) has rigid modes at about 0.  With
    ``about="spin"`` the mechanism spins at ``spin`` about the origin: its joints to the ground and its
    loads turn with it (a clamp at the origin is a hub; a driven joint is held where its law starts),
    and it is linearised about its steady state in the spinning frame (centrifugal stiffening and
    softening, Coriolis forces), the frequencies being those seen in that frame.

    Parameters
    ----------
    spec : Specification
        A model, a mechanism file's model or a mechanism (as :func:`simulate`).
    engine : str or type of Engine, default "exudyn"
        As in :func:`simulate`; "exudyn" (Exudyn's ``ComputeODE2Eigenvalues``), "reference" (its mass
        and tangent stiffness matrices) and "ffr" (its modal matrices, ``about="reference"`` only; its
        beams do not stretch, so it has no axial modes).
    count : int, default 6
        How many modes, the lowest, at most the mechanism's coordinates.
    about : {"reference", "static", "spin"}, default "reference"
        The configuration linearised about ("spin": the reference engine only; no gravity, no rigid
        bodies).
    spin : float, optional
        With ``about="spin"``, the spin rate (rad/s, counter-clockwise about the origin).
    load_steps, newton_tolerance : optional
        The static solve's load stepping (``about="static"``; :class:`~ancf_models.settings.StaticSettings`).
    options : mapping, optional
        Engine-specific options.

    Returns
    -------
    Modes
        ``omega`` (rad/s) and ``hertz`` (Hz), ascending; ``kinds`` ("rigid", "bending", "axial");
        ``shapes``: NodeRef -> the node's displacement ``[dx, dy, dx', dy']`` in each mode, each mode
        scaled to a largest nodal displacement of 1 m, that displacement's largest component positive
        (:class:`~ancf_models.result.Modes`).

    Raises
    ------
    BadInput
        (a ValueError) for bad input before any solver runs (``count``, ``about``, an engine that
        cannot compute the modes asked for, a static equilibrium of loads that are laws of time).
    SimulationError
        When the static solve or the eigenvalue problem fails (an unstable equilibrium included).
    """
    settings = StaticSettings(load_steps=load_steps, options=dict(options or {}),
                              **({} if newton_tolerance is None else {"newton_tolerance": newton_tolerance}))
    return simulation.run_modes(spec, engine, settings, count, about, spin)
