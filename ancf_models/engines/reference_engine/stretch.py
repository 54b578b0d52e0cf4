"""The mesh part the paper's element indicates of itself: the stretch its chord-frame strains leave.

The paper's element (eq. 12) measures the axial strain as ``u_l'``, the derivative of the axial
displacement in the frame of its chord, and so leaves out the ``1/2 v_l'^2`` of the arc's own
strain: an element bent at the length its chord holds has an arc longer by
``integral of 1/2 v_l'^2 dx``, with ``v_l' = j . r'`` (``j`` the unit normal of the chord), and
the points beyond it move along the beam by the sum of those stretches.  ``v_l'`` is of the order
of the element's length times its curvature, so the stretch falls as the element's length
squared: the element's mesh convergence of order 2 (Exudyn's cable, whose axial strain is that of
its arc, converges at order 4; docs/accuracy.md).  The total over every element of every beam, at
the sample where it is largest, is the displacement (m) the mesh leaves at most in a position; over
the shortest beam's length, the rotation (rad) it leaves at most in an angle
(:mod:`ancf_models.accuracy.indicator`; docs/honesty.md compares it with the mesh part of the
thorough estimate).
"""
from __future__ import annotations

import numpy as np

from ...model.kinematics import along, integrate_beams


def _stretch_density(beam, e: np.ndarray, xi: float, length: float) -> np.ndarray:
    """``1/2 (j . r')^2`` at ``xi`` of elements ``e`` (..., 8): the strain the chord frame leaves out."""
    chord = e[..., 4:6] - e[..., 0:2]
    normal = np.stack([-chord[..., 1], chord[..., 0]], axis=-1) / np.linalg.norm(chord, axis=-1, keepdims=True)
    return 0.5 * np.einsum("...i,...i->...", normal, along(e, xi, length, 1)) ** 2


def chord_stretch(mechanism, coordinates: dict, times: np.ndarray) -> dict | None:
    """The stretch of the mechanism's beams the paper's element leaves (see the module) from the
    absolute coordinates of every node (NodeRef -> (samples, 4)) at ``times`` (s):
    ``{"stretch": m, "time": s, "lever": m}``, the largest total and when, and the shortest beam's
    length; None for a mechanism without beams."""
    if not mechanism.beams:
        return None
    total = integrate_beams(mechanism, coordinates, _stretch_density, ("gauss", 3))
    worst = int(np.argmax(total))
    return {"stretch": float(total[worst]), "time": float(times[worst]),
            "lever": float(min(placed.beam.length for placed in mechanism.beams))}
