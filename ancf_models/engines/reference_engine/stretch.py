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

from ...model.kinematics import along, quadrature


def chord_stretch(mechanism, nodes: dict, times: np.ndarray) -> dict | None:
    """The stretch of the mechanism's beams the paper's element leaves (see the module) from the
    absolute coordinates ``[x, y, x', y']`` of each beam's nodes (beam name -> (samples, nodes, 4))
    at ``times`` (s): ``{"stretch": m, "time": s, "lever": m}``, the largest total and when, and the
    shortest beam's length; None for a mechanism without beams."""
    if not mechanism.beams:
        return None
    points, weights = quadrature("gauss", 3)   # exact: (j . r')^2 is of degree 4 along the element
    total = np.zeros(len(times))
    for placed in mechanism.beams:
        node = nodes[placed.name]
        e, length = np.concatenate([node[:, :-1], node[:, 1:]], axis=2), placed.beam.element_length
        chord = e[..., 4:6] - e[..., 0:2]
        normal = np.stack([-chord[..., 1], chord[..., 0]], axis=-1) / np.linalg.norm(chord, axis=-1, keepdims=True)
        strain = sum(w * 0.5 * np.einsum("...i,...i->...", normal, along(e, x, length, 1)) ** 2
                     for x, w in zip(points, weights))
        total += length * strain.sum(axis=1)
    worst = int(np.argmax(total))
    return {"stretch": float(total[worst]), "time": float(times[worst]),
            "lever": float(min(placed.beam.length for placed in mechanism.beams))}
