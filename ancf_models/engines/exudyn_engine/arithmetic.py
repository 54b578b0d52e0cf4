"""The arithmetic of one step of the Exudyn engine's formulation (:mod:`ancf_models.engines.arithmetic`).

Exudyn's ``ObjectANCFCable2D`` integrates the axial and bending virtual work of eq. 14
by Gauss quadrature (:data:`~.energy.CABLE_RULES`: 5 and 3 points, or 4 and 2 with
``reduced_integration`` 1).  At an axial point, ``r' = sum_k h'_k e_k`` (16 flops),
``|r'|`` (4), ``eps = |r'| - 1`` (1), ``N = w E a eps / |r'|`` (3), ``N r'`` (2) and
the force ``h'_k N r'`` added to the four nodal pairs (16): :data:`AXIAL_FORCE`; its
tangent needs ``r'`` and ``|r'|`` (20), the 2x2 material and geometric matrix ``D``
(11) and the sixteen 2x2 blocks ``h'_i h'_j D`` (9 each): :data:`AXIAL_TANGENT`.  At a
bending point, ``r'`` and ``r''`` (32), ``r' x r''`` and ``|r'|^2`` (6),
``K = r' x r'' / |r'|^2`` (1), ``M = w E I K`` (2), the gradients ``dK/dr'`` (7) and
``dK/dr''`` (2), ``M`` times them (4) and the force
``h'_k M dK/dr' + h''_k M dK/dr''`` on the four pairs (32): :data:`BENDING_FORCE`; its
tangent needs the same kinematics (48), the 4x4 matrix ``EI w g g^T + M d^2K`` in
``(r', r'')`` (64) and sixteen blocks of four scalar products and four 2x2 matrices
scaled and added (36 each): :data:`BENDING_TANGENT`.  An element's force is assembled
into the global vector (8), its tangent with the mass (:data:`~..arithmetic.ANCF_ASSEMBLY`).

The coordinates are 4 per node, every beam's nodes apart (:mod:`.build`); each joint is
coordinate constraints, one row per constrained coordinate with its multiplier, whose
forces ``C_q^T lambda`` and violations cost two flops per coordinate a row touches.  The
linear solve is a sparse LU of the ``coordinates + rows`` matrix
(:func:`~..arithmetic.elimination_flops` of its pattern).  Counters: Exudyn's Newton
iterations and ``jacobians`` (one factorisation each).
"""
from __future__ import annotations

import numpy as np

from ...errors import BadInput
from ...model.joints import Clamp, Pin, PinToGround, Slider
from ..arithmetic import (
    ANCF_ASSEMBLY,
    ANCF_MASS,
    LOAD,
    PER_COORDINATE,
    counted_run,
    counters,
    elimination_flops,
    evaluation,
)
from .energy import CABLE_RULES

#: One axial Gauss point of the cable element: the force, and the tangent (see the module docstring).
AXIAL_FORCE = 16 + 4 + 1 + 3 + 2 + 16
AXIAL_TANGENT = 16 + 4 + 11 + 16 * 9
#: One bending Gauss point: the force, and the tangent.
BENDING_FORCE = 32 + 6 + 1 + 2 + 7 + 2 + 4 + 32
BENDING_TANGENT = 48 + 64 + 16 * 36


def cable_flops(reduced_integration: int = 0) -> tuple:
    """``(force, tangent)`` flops of one cable element at ``reduced_integration`` 0 or 1 (Gauss rules;
    ValueError otherwise), the force with its assembly."""
    if reduced_integration not in (0, 1):
        raise BadInput(f"the floor counts the cable element's Gauss rules (reduced_integration 0 or 1), "
                       f"got {reduced_integration!r}")
    (_, axial), (_, bending) = CABLE_RULES[reduced_integration]
    return axial * AXIAL_FORCE + bending * BENDING_FORCE + 8, axial * AXIAL_TANGENT + bending * BENDING_TANGENT


def constraint_rows(mechanism, offsets: dict) -> list:
    """The coordinates each constraint row of ``mechanism``'s joints touches (tuples of indices), with
    beam name -> index of its first coordinate ``offsets``; ValueError for a joint that is no
    coordinate constraint (a driven joint)."""

    def coordinate(node, c: int) -> int:
        """The index of coordinate ``c`` of the node ``node`` (a NodeRef: the mechanism has no bodies)."""
        return offsets[node.beam] + 4 * (node.index % (mechanism.beam(node.beam).beam.elements + 1)) + c

    rows: list[tuple[int, ...]] = []
    for joint in mechanism.joints:
        if isinstance(joint, PinToGround):
            rows += [(coordinate(joint.node, c),) for c in range(2)]
        elif isinstance(joint, Pin):
            rows += [(coordinate(joint.node_a, c), coordinate(joint.node_b, c)) for c in range(2)]
        elif isinstance(joint, Clamp) and not joint.driven:
            rows += [(coordinate(joint.node, c),) for c in range(4)]
        elif isinstance(joint, Slider) and not joint.driven:
            rows.append(tuple(coordinate(joint.node, int(c)) for c in np.flatnonzero(np.abs(joint.normal) > 1e-15)))
        else:
            raise BadInput(f"the floor counts coordinate constraints, not a {type(joint).__name__} "
                           f"{'driven by a law' if isinstance(joint, (Clamp, Slider)) else 'joint'}")
    return rows


def arithmetic(result) -> dict:
    """The count of ``result``'s formulation (:func:`~..arithmetic.evaluation`)."""
    mechanism, options = counted_run(result)
    force, tangent = cable_flops(options.get("reduced_integration", 0))
    offsets, n = {}, 0
    for placed in mechanism.beams:
        offsets[placed.name] = n
        n += 4 * (placed.beam.elements + 1)
    rows = constraint_rows(mechanism, offsets)
    elements = sum(p.beam.elements for p in mechanism.beams)
    groups: list = [range(offsets[p.name] + 4 * e, offsets[p.name] + 4 * e + 8)
                    for p in mechanism.beams for e in range(p.beam.elements)]
    groups += [(n + r, *touched) for r, touched in enumerate(rows)]
    factorisation, substitution = elimination_flops(n + len(rows), groups)
    residual = (elements * (force + ANCF_MASS) + PER_COORDINATE * n + LOAD * len(mechanism.loads)
                + 2 * sum(len(touched) for touched in rows))
    return evaluation(coordinates=n, constraints=len(rows), elements=elements, solver="sparse LU", bandwidth=None,
                      residual=residual, matrix=elements * (tangent + ANCF_ASSEMBLY), factorisation=factorisation,
                      substitution=substitution, counters=counters(result, "jacobians", "jacobians"))
