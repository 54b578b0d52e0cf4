"""The contract between the package and an engine.

An engine forms and solves the equations of a :class:`~ancf_models.mechanism.Mechanism`
and reports absolute nodal coordinates; it knows nothing of benchmarks or of
output definitions.  To add an engine, implement :class:`Engine` and register
it in :data:`ancf_models.engines.ENGINES`.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

import numpy as np


@dataclass
class EngineRun:
    """What an engine hands back.

    times: sample times (s) of a dynamic run, or load factors of a static solve.
    coordinates: for each requested NodeRef, absolute ``[x, y, x', y']`` per
        sample, shape (len(times), 4).
    steps: time steps (or load steps) taken.
    newton_iterations: Newton iterations in total.
    solve_time: wall time (s) of the solver alone, model building excluded.
    info: further engine-specific counters (e.g. Jacobian evaluations) and,
        when velocities were asked for, ``info["velocities"]``: NodeRef ->
        ``[vx, vy, vx', vy']`` (m/s, 1/s) per sample, shape (len(times), 4).
    """

    times: np.ndarray
    coordinates: dict
    steps: int
    newton_iterations: int
    solve_time: float
    info: dict = field(default_factory=dict)


class Engine(Protocol):
    """An engine: ``name`` plus a dynamic and a static solve."""

    name: str
    #: True if ``dynamic`` accepts ``velocities=True``.
    reports_velocities: bool

    def dynamic(self, mechanism, settings, nodes, velocities: bool = False) -> EngineRun:
        """Integrate from rest in the reference configuration, 0 to ``settings.t_end``.

        ``settings`` is a :class:`~ancf_models.settings.RunSettings`; ``nodes`` the
        NodeRefs (non-negative indices) to report at ``settings.sample_times()``,
        with their velocities in ``info["velocities"]`` when ``velocities``.
        Load laws are integrated piece by piece, restarting at their jumps.
        Raises :class:`~ancf_models.errors.SimulationError` on any failure.
        """

    def static(self, mechanism, settings, nodes) -> EngineRun:
        """Static equilibrium with loads scaled by ``settings.load_factors()``.

        Reports ``nodes`` at each load step (``times`` are the load factors).
        """
