"""The FFR engine behind the engine contract: build the floating-frame system, solve it,
report nodal coordinates (eq. 43) so that every output is defined as for the ANCF engines."""
from __future__ import annotations

import numpy as np
import scipy.linalg

from ...model.modes import bending_frequencies
from .. import profiles
from ..base import Engine, EngineRun
from .options import NAME, engine_options
from .solver import integrate, solve_static
from .system import FFRSystem


def build(mechanism, options: dict) -> FFRSystem:
    """The :class:`~.system.FFRSystem` of ``mechanism`` under the engine ``options`` (checked)."""
    merged = engine_options(options, mechanism)
    return FFRSystem(mechanism, merged["modes"], merged["stiffening"])


class FFREngine(Engine):
    """The floating frame of reference formulation (section 5 of the paper), see the package
    documentation."""

    name = NAME
    reports_velocities = True
    #: Linear modes in each body frame: small deformation only.
    large_deformation = False
    #: The geometric stiffness depends on the motion, so only the linear FFR conserves energy.
    conservative_options = {"stiffening": "none"}
    profile = profiles.FFR

    def dynamic(self, mechanism, settings, nodes, velocities: bool = False) -> EngineRun:
        """See :meth:`ancf_models.engines.base.Engine.dynamic`."""
        system = build(mechanism, settings.options)
        settings.check_jumps(mechanism.jump_times())
        run = integrate(system, settings, engine_options(settings.options)["max_newton_iterations"])
        return self._report(system, run, nodes, velocities)

    def static(self, mechanism, settings, nodes) -> EngineRun:
        """See :meth:`ancf_models.engines.base.Engine.static`."""
        system = build(mechanism, settings.options)
        path = solve_static(system, settings, engine_options(settings.options)["max_newton_iterations"])
        return self._report(system, path, nodes, False)

    def strain_energy(self, mechanism, coordinates: dict, options=None) -> np.ndarray:
        """``1/2 q^T K_ff q`` per sample (J): the modal strain energy of the bodies' deformation,
        q projected from the nodal coordinates."""
        system = build(mechanism, options or {})
        refs = mechanism.all_nodes()
        e = np.concatenate([coordinates[ref] for ref in refs], axis=1)
        return np.array([system.strain_energy(sample) for sample in e])

    def frequencies(self, mechanism, count: int = 3, options=None) -> np.ndarray:
        """Bending frequencies of the floating-frame model linearised about rest: the mass
        matrix of eq. 33 and the modal stiffness on the null space of the joints' Jacobian."""
        system = build(mechanism, options or {})
        z = system.reference()
        parts = system.state(z)
        mass = system.mass(parts)
        stiffness = np.zeros_like(mass)
        offset = 0
        for body in system.bodies:
            stiffness[offset + 3:offset + body.size, offset + 3:offset + body.size] = body.stiffness
            offset += body.size
        jac = system.constraint_jacobian(parts)
        basis = scipy.linalg.null_space(jac) if len(jac) else np.eye(system.n)
        values, vectors = scipy.linalg.eigh(basis.T @ stiffness @ basis, basis.T @ mass @ basis)
        b = np.zeros((system.size_e, system.n))
        for (_, _, bb), ps, es in zip(parts, system._p_slices, system._e_slices):
            b[es, ps] = bb
        shapes = (b @ basis @ vectors).reshape(-1, 4, len(values))
        reference = system.nodal(z)[0].reshape(-1, 4)
        return bending_frequencies(reference, np.sqrt(np.clip(values, 0.0, None)), shapes, count)

    def _report(self, system, run, nodes, velocities) -> EngineRun:
        rows = {ref: system.dofs(ref) for ref in nodes}
        coordinates = {ref: np.zeros((len(run.times), 4)) for ref in nodes}
        rates = {ref: np.zeros((len(run.times), 4)) for ref in nodes}
        for k, (z, v) in enumerate(zip(run.positions, run.velocities)):
            e, e_dot = system.nodal(z, v if velocities else None)
            for ref, dofs in rows.items():
                coordinates[ref][k] = e[dofs]
                if velocities:
                    rates[ref][k] = e_dot[dofs]
        info = dict(run.info)
        info["modes"] = {body.placed.name: body.modes for body in system.bodies}
        return EngineRun(np.asarray(run.times, dtype=float), coordinates, run.steps, run.newton_iterations,
                         run.solve_time, info, velocities=rates if velocities else None)
