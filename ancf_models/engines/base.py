"""The contract between the package and an engine.

An engine forms and solves the equations of a
:class:`~ancf_models.model.mechanism.Mechanism` and reports absolute nodal
coordinates; it knows nothing of benchmarks or of output definitions
(:mod:`ancf_models.model.outputs` turns the coordinates into outputs, the
same way for every engine).  What an engine can report is declared here:

- :meth:`Engine.dynamic`: nodal coordinates at the sample times of a run from
  rest, and their velocities when :attr:`Engine.reports_velocities`;
- :meth:`Engine.static`: nodal coordinates along a load path;
- :meth:`Engine.strain_energy`: the strain energy of its own element for given
  nodal coordinates (energy checks add the kinetic and gravity energies,
  which every engine shares);
- :meth:`Engine.frequencies`: the lowest bending frequencies linearised about
  the reference configuration;
- :meth:`Engine.modes` (optional): every natural mode, linearised about the
  reference configuration or a static equilibrium, joints kept;
- :meth:`Engine.arithmetic` (optional): the floating-point operations one time step of a
  run needs by the engine's formulation (:mod:`ancf_models.engines.arithmetic`).

The contract is kept in this class, as SciPy's ``OdeSolver.step`` wraps ``_step_impl``: the
package calls the concrete :meth:`Engine.run` and :meth:`Engine.run_static`, which call the
engine's own :meth:`Engine.dynamic` and :meth:`Engine.static` and check what every engine must
return (every sample reached, every node asked for reported, finite values); an engine's own
failure (any exception but :class:`~ancf_models.errors.BadInput`, which its option checks raise,
and :class:`~ancf_models.errors.SimulationError`) is raised as a SimulationError naming it, so
that an internal error is never taken for bad input.

What the studies need to know of an engine (its benchmark families, stress
integrators, validation tolerances, line style) is its :attr:`Engine.profile`.

To add an engine: a subclass of :class:`Engine` with a profile, registered by one
line in :data:`ancf_models.engines.ENGINES` (this package) or through the entry-point
group ``ancf_models.engines`` (another package); the contract tests
(``tests/test_engine_contract.py``) then run on it (docs/architecture.md).
"""
from __future__ import annotations

import abc
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from ..errors import BadInput, SimulationError
from ..model.modes import RIGID_FRACTION
from .profile import EngineProfile

#: The longest part of an internal error's message that a SimulationError quotes (characters).
CAUSE_SHOWN = 200


@dataclass(eq=False)   # holds arrays: compared by identity
class EngineRun:
    """What an engine hands back.

    - ``times``: sample times (s) of a dynamic run, or load factors of a static solve.
    - ``coordinates``: for each requested NodeRef, absolute ``[x, y, x', y']`` per
      sample, shape (len(times), 4).
    - ``steps``: time steps (or load steps) taken.
    - ``newton_iterations``: Newton iterations in total.
    - ``solve_time``: wall time (s) of the solver alone, model building excluded.
    - ``info``: further engine-specific counters (e.g. Jacobian evaluations).
    - ``velocities``: when they were asked for, NodeRef -> ``[vx, vy, vx', vy']``
      (m/s, 1/s) per sample, shape (len(times), 4), for each requested NodeRef;
      else None.
    """

    times: np.ndarray
    coordinates: dict
    steps: int
    newton_iterations: int
    solve_time: float
    info: dict = field(default_factory=dict)
    velocities: dict | None = None


#: What a linearisation is about: the reference configuration (undeformed, unloaded), the static
#: equilibrium under the mechanism's loads and gravity, or the steady state spinning at a constant rate
#: about the origin (in the spinning frame).
ABOUT = ("reference", "static", "spin")


@dataclass(eq=False)   # holds arrays: compared by identity
class EngineModes:
    """An engine's natural modes of a mechanism.

    - ``omega``: angular frequencies (rad/s), ascending, shape (modes,); rigid modes at about 0, and a
      negative eigenvalue ``-w^2`` of the linearised equations (an unstable equilibrium, or round-off
      about a rigid mode) as ``-w``.
    - ``shapes``: each mode as displacements ``[dx, dy, dx', dy']`` of every node of
      ``mechanism.all_nodes()`` (m, and slope changes), any scale, shape (n_nodes, 4, modes).
    - ``configuration``: the nodes' absolute coordinates ``[x, y, x', y']`` the mechanism was
      linearised about, shape (n_nodes, 4).
    - ``info``: engine-specific counters (e.g. the static solve's Newton iterations).
    """

    omega: np.ndarray
    shapes: np.ndarray
    configuration: np.ndarray
    info: dict = field(default_factory=dict)


class Engine(abc.ABC):
    """An engine: a ``name``, its capabilities, its profile and the four methods below."""

    #: The name it is registered under (and reports failures with).
    name: ClassVar[str] = ""
    #: True if :meth:`dynamic` accepts ``velocities=True``.
    reports_velocities: ClassVar[bool] = False
    #: True if the engine's kinematics hold for large deformation (the elastica);
    #: False for a formulation of small deformation (linear modes).
    large_deformation: ClassVar[bool] = True
    #: True if its beams stretch (slopes change length); False for axially rigid ones.
    axial_deformation: ClassVar[bool] = True
    #: Options under which the engine's undamped equations conserve energy (an energy
    #: check runs with them).
    conservative_options: ClassVar[dict] = {}
    #: What the studies need to know of it (:class:`~.profile.EngineProfile`); an engine
    #: without one runs, but no study takes it.
    profile: ClassVar[EngineProfile | None] = None

    @abc.abstractmethod
    def dynamic(self, mechanism, settings, nodes, velocities: bool = False) -> EngineRun:
        """Integrate from rest in the reference configuration, 0 to ``settings.t_end``.

        ``settings`` is a :class:`~ancf_models.settings.RunSettings` (its
        ``options`` are this engine's, checked here: an unknown name or value
        raises ValueError); ``nodes`` the NodeRefs (non-negative indices) to
        report at ``settings.sample_times()``, with their velocities in
        :attr:`EngineRun.velocities` when ``velocities``.  Load laws are integrated
        piece by piece, restarting at their jumps.  Raises
        :class:`~ancf_models.errors.SimulationError` on any failure.
        """

    @abc.abstractmethod
    def static(self, mechanism, settings, nodes) -> EngineRun:
        """Static equilibrium with loads scaled by ``settings.load_factors()``
        (a :class:`~ancf_models.settings.StaticSettings`).

        Reports ``nodes`` at each load step (``times`` are the load factors).
        """

    @abc.abstractmethod
    def strain_energy(self, mechanism, coordinates: dict, options=None) -> np.ndarray:
        """Strain energy (J) per sample of this engine's element.

        ``coordinates``: NodeRef -> absolute ``[x, y, x', y']`` per sample, shape
        (samples, 4), for every node of ``mechanism``; ``options`` the engine
        options the run used (some change the element, e.g. its quadrature).
        """

    @abc.abstractmethod
    def frequencies(self, mechanism, count: int = 3, options=None) -> np.ndarray:
        """The ``count`` lowest bending angular frequencies (rad/s) of ``mechanism``
        linearised about its undeformed, unloaded reference configuration, joints
        kept (:func:`ancf_models.model.modes.bending_frequencies` says which modes
        are bending modes)."""

    def modes(self, mechanism, about: str, settings, spin: float = 0.0) -> EngineModes:
        """Every natural mode of ``mechanism`` linearised about ``about`` (:data:`ABOUT`: its reference
        configuration; its static equilibrium under its loads and gravity, solved with ``settings``,
        a :class:`~ancf_models.settings.StaticSettings`, whose options are this engine's; or, in a
        frame spinning at ``spin`` rad/s counter-clockwise about the origin, its steady state there),
        the joints kept (their constraints eliminated or on the null space of their Jacobian).  An
        engine without it refuses with BadInput naming itself (the default), and so does one without
        the ``about`` asked for."""
        raise BadInput(f"engine: {self.name!r} does not compute natural modes; use another engine")

    def arithmetic(self, result) -> dict | None:
        """The sizes of the problem that ``result`` (a :class:`~ancf_models.result.Result` of this
        engine's dynamic run) solved and the flops of one evaluation of each part of its steps, with
        the run's counters (:func:`ancf_models.engines.arithmetic.evaluation`); ValueError for a run the count does not
        cover.  None (the default): the engine does not count its formulation."""
        return None

    def run_options(self, spec, options) -> dict:
        """The engine options of a run of the specification ``spec`` given ``options``: ``options``
        with the engine's own defaults for ``spec`` filled in (default: ``options`` unchanged; the
        FFR: the modes of each beam, :data:`~ancf_models.engines.ffr_engine.options.PAPER_MODES`).
        The plain run (:mod:`ancf_models.engines.simulation`) runs and records these, so that a run
        of the mechanism alone with the recorded settings is the same run."""
        return dict(options)

    # ------------------------------------------------------------ the contract, kept for every engine
    def run(self, mechanism, settings, nodes, velocities: bool = False) -> EngineRun:
        """:meth:`dynamic`, checked: every sample of ``settings.sample_times()`` reached, the
        coordinates (and, with ``velocities``, the velocities) of every node of ``nodes`` reported
        with finite values; else :class:`~ancf_models.errors.SimulationError`.  Any exception of
        the engine's own but BadInput and SimulationError is raised as a SimulationError
        ("internal error: ...")."""
        run = self._guarded(self.dynamic, mechanism, settings, nodes, **({"velocities": True} if velocities else {}))
        self._check(run, settings.sample_times(), nodes, velocities)
        return run

    def run_static(self, mechanism, settings, nodes) -> EngineRun:
        """:meth:`static`, checked as :meth:`run` checks :meth:`dynamic` (every load factor of
        ``settings.load_factors()`` reached, finite coordinates of every node of ``nodes``)."""
        run = self._guarded(self.static, mechanism, settings, nodes)
        self._check(run, settings.load_factors(), nodes, False)
        return run

    def natural_modes(self, mechanism, about: str, settings, spin: float = 0.0) -> EngineModes:
        """:meth:`modes`, checked: ``about`` one of :data:`ABOUT` (BadInput before anything runs);
        finite, ascending frequencies and finite shapes of every node; no negative frequency below
        round-off (:data:`~ancf_models.model.modes.RIGID_FRACTION` of the largest: an unstable
        configuration); else :class:`~ancf_models.errors.SimulationError` (an engine's own failure
        raised as one).  Negative frequencies within round-off are reported as 0."""
        if about not in ABOUT:
            raise BadInput(f"about must be one of {', '.join(map(repr, ABOUT))}, got {about!r}")
        found = self._guarded(self.modes, mechanism, about, settings, **({"spin": spin} if about == "spin" else {}))
        omega, shapes = np.asarray(found.omega, dtype=float), np.asarray(found.shapes, dtype=float)
        nodes = len(mechanism.all_nodes())
        if omega.ndim != 1 or shapes.shape != (nodes, 4, len(omega)):
            raise SimulationError(self.name, None, f"modes of shape {shapes.shape} for {len(omega)} frequencies, "
                                  f"expected {(nodes, 4, len(omega))}")
        if not (np.all(np.isfinite(omega)) and np.all(np.isfinite(shapes))):
            raise SimulationError(self.name, None, "non-finite natural frequencies or mode shapes")
        if np.any(np.diff(omega) < 0):
            raise SimulationError(self.name, None, "natural frequencies not ascending")
        unstable = int(np.sum(omega < -RIGID_FRACTION * np.abs(omega).max())) if len(omega) else 0
        if unstable:
            raise SimulationError(self.name, None, f"the configuration is unstable: the linearised equations have "
                                  f"{unstable} negative eigenvalue(s), the lowest {-omega[0] ** 2:.4g} (rad/s)^2")
        return EngineModes(np.clip(omega, 0.0, None), shapes, np.asarray(found.configuration, dtype=float),
                           dict(found.info))

    def _guarded(self, method, *args, **kwargs):
        """``method(*args, **kwargs)``, an exception that is neither bad input nor a SimulationError
        (a ValueError of a NumPy, SciPy or Exudyn routine, a TypeError, a MemoryError, ...) raised as
        a SimulationError naming it."""
        try:
            return method(*args, **kwargs)
        except (BadInput, SimulationError, KeyboardInterrupt):
            raise
        except Exception as cause:  # noqa: BLE001 - any other failure inside an engine is a failed simulation
            text = " ".join(str(cause).split())
            shown = text[:CAUSE_SHOWN] + "..." if len(text) > CAUSE_SHOWN else text
            raise SimulationError(self.name, None, f"internal error: {type(cause).__name__}: {shown}") from cause

    def _check(self, run: EngineRun, expected_times: np.ndarray, nodes, velocities: bool) -> None:
        """SimulationError unless ``run`` reached every expected time with finite values of every node."""
        times = np.asarray(run.times, dtype=float)
        reached = float(times[-1]) if len(times) else 0.0
        if times.shape != expected_times.shape or not np.allclose(
                times, expected_times, rtol=0.0, atol=1e-9 * max(1.0, abs(expected_times[-1]))):
            raise SimulationError(self.name, reached, f"run cut short: {len(times)} samples reported "
                                  f"to t = {reached:g} instead of {len(expected_times)} to {expected_times[-1]:g}")
        fields = [("coordinates", run.coordinates)] + ([("velocities", run.velocities)] if velocities else [])
        for label, table in fields:
            if table is None or set(table) != set(nodes):
                raise SimulationError(self.name, reached, f"the engine did not report the {label} of every node "
                                      f"asked for")
            for ref, values in table.items():
                values = np.asarray(values)
                if values.shape != (len(times), 4):
                    raise SimulationError(self.name, reached, f"{label} of node {ref} have shape {values.shape}, "
                                          f"expected {(len(times), 4)}")
                if not np.all(np.isfinite(values)):
                    raise SimulationError(self.name, first_bad(times, values), f"non-finite {label} at node {ref}")


def first_bad(times, values) -> float:
    """The first of ``times`` at which ``values`` (one row per time) is not finite."""
    bad = ~np.isfinite(np.asarray(values, dtype=float).reshape(len(times), -1)).all(axis=1)
    return float(times[np.argmax(bad)])
