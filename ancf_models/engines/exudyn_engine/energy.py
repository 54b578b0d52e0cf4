"""The strain energy of Exudyn's ``ObjectANCFCable2D`` (Gerstmayr & Irschik 2008)."""
from __future__ import annotations

import numpy as np

from ...model.kinematics import along, integrate_beams

#: Exudyn's ObjectANCFCable2D quadrature by ``useReducedOrderIntegration``:
#: (axial rule, bending rule), from its documentation.
CABLE_RULES = {0: (("gauss", 5), ("gauss", 3)), 1: (("gauss", 4), ("gauss", 2)), 2: (("lobatto", 3), ("gauss", 2))}


def cable_strain_energy(mechanism, coordinates: dict, options=None) -> np.ndarray:
    """Strain energy (J) per sample of Exudyn's cable element.

    ``1/2 integral E a eps^2 + E I K^2`` with ``eps = |r'| - 1`` and
    ``K = e3 . (r' x r'') / |r'|^2``, on the element's own quadrature
    (:data:`CABLE_RULES`, by the engine option ``reduced_integration``), so that
    its gradient is the element's elastic force.  ``coordinates``: NodeRef ->
    ``[x, y, x', y']`` per sample for every node.
    """
    axial_rule, bending_rule = CABLE_RULES[(options or {}).get("reduced_integration", 0)]

    def axial(beam, e, x, l):
        return 0.5 * beam.axial_stiffness * (np.linalg.norm(along(e, x, l, 1), axis=-1) - 1.0) ** 2

    def bending(beam, e, x, l):
        d1, d2 = along(e, x, l, 1), along(e, x, l, 2)
        curvature = (d1[..., 0] * d2[..., 1] - d1[..., 1] * d2[..., 0]) / np.sum(d1**2, axis=-1)
        return 0.5 * beam.bending_stiffness * curvature**2

    return (integrate_beams(mechanism, coordinates, axial, axial_rule)
            + integrate_beams(mechanism, coordinates, bending, bending_rule))
