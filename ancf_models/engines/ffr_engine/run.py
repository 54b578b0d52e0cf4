"""The FFR engine behind the engine contract: build the floating-frame system, solve it,
report nodal coordinates (eq. 43) so that every output is defined as for the ANCF engines."""
from __future__ import annotations

import numpy as np
import scipy.linalg

from ...errors import BadInput
from ...model.modes import bending_frequencies
from ...model.refs import NodeRef
from ...settings import StaticSettings
from ..base import Engine, EngineModes, EngineRun
from . import arithmetic
from .options import NAME, SMALL_ROTATION, engine_options, run_options
from .profile import PROFILE
from .solver import integrate, solve_static
from .system import build


class FFREngine(Engine):
    """The floating frame of reference formulation (section 5 of the paper), see the package
    documentation."""

    name = NAME
    reports_velocities = True
    #: Linear modes in each body frame: small deformation only.
    large_deformation = False
    #: Bending modes only: the beams do not stretch (they shorten as they bend).
    axial_deformation = False
    #: The geometric stiffness depends on the motion, so only the linear FFR conserves energy.
    conservative_options = {"stiffening": "none"}
    profile = PROFILE

    def arithmetic(self, result) -> dict:
        """See :meth:`ancf_models.engines.base.Engine.arithmetic`; the count:
        :mod:`ancf_models.engines.ffr_engine.arithmetic`."""
        return arithmetic.arithmetic(result)

    def run_options(self, spec, options) -> dict:
        """See :meth:`ancf_models.engines.base.Engine.run_options`: every beam's modes
        (:func:`.options.run_options`)."""
        return run_options(spec, options)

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
        return system.strain_energy([np.concatenate([coordinates[NodeRef(b.name, i)]
                                                     for i in range(b.beam.elements + 1)], axis=1)
                                     for b in mechanism.beams])

    def frequencies(self, mechanism, count: int = 3, options=None) -> np.ndarray:
        """Bending frequencies of the floating-frame model linearised about rest (:meth:`modes`)."""
        found = self.modes(mechanism, "reference", StaticSettings(options=dict(options or {})))
        return bending_frequencies(found.configuration, found.omega, found.shapes, count)

    def modes(self, mechanism, about: str, settings, spin: float = 0.0) -> EngineModes:
        """See :meth:`ancf_models.engines.base.Engine.modes`: the floating-frame model linearised about
        rest, the mass matrix of eq. 33 and the modal stiffness on the null space of the joints'
        Jacobian.  Only about the reference configuration: about a static equilibrium the geometric
        stiffness of the stresses would be needed, which the modal model does not form (BadInput)."""
        if about != "reference":
            raise BadInput(f"about: engine {NAME!r} computes natural modes about the reference configuration "
                           f"only, got {about!r}; use the {'reference' if about == 'spin' else 'exudyn or reference'} "
                           f"engine")
        system = build(mechanism, settings.options)
        z = system.reference()
        mass, stiffness = np.zeros((system.n, system.n)), np.zeros((system.n, system.n))
        nodal = []
        for b, body in enumerate(system.bodies):
            rows = system.body_slices(b)
            p = body.reference_coordinates()
            mass[np.ix_(rows, rows)] = body.mass_by_invariants(p)
            stiffness[np.ix_(rows[3:], rows[3:])] = body.stiffness
            jacobian = np.zeros((4 * body.nodes, system.n))
            jacobian[:, rows] = body.jacobian(p)
            nodal.append(jacobian)
        points = system.points
        jac = points.gradient(points.jacobian(z))
        basis = scipy.linalg.null_space(jac) if len(jac) else np.eye(system.n)
        values, vectors = scipy.linalg.eigh(basis.T @ stiffness @ basis, basis.T @ mass @ basis)
        beams = len(mechanism.beams)   # the beams' nodes (the rigid bodies' frames left out)
        shapes = (np.concatenate(nodal[:beams]) @ basis @ vectors).reshape(-1, 4, len(values))
        reference = np.concatenate([body.coordinates(body.reference_coordinates()) for body in system.bodies[:beams]])
        return EngineModes(np.sign(values) * np.sqrt(np.abs(values)), shapes, reference.reshape(-1, 4))

    def _report(self, system, run, nodes, velocities) -> EngineRun:
        coordinates, rates = system.nodal(run.positions, run.velocities if velocities else None)
        table, speeds = {}, {}
        for ref in nodes:
            b, dofs = system.dofs(ref)
            table[ref] = coordinates[b][:, dofs]
            if velocities:
                speeds[ref] = rates[b][:, dofs]
        info = dict(run.info)
        info["modes"] = {body.name: body.modes for body in system.bodies[:len(system.mechanism.beams)]}
        rotations = system.largest_rotations(run.positions)
        info["small_deformation"] = system.small_deformation(rotations, run.times, SMALL_ROTATION)
        shortening = system.shortening(rotations, run.times)
        if shortening is not None:
            info["shortening"] = shortening
        return EngineRun(np.asarray(run.times, dtype=float), table, run.steps, run.newton_iterations,
                         run.solve_time, info, velocities=speeds if velocities else None)
