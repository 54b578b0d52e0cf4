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
  the reference configuration.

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

from .profile import EngineProfile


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
