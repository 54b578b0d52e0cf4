"""The arithmetic of one step of the FFR's formulation (:mod:`ancf_models.engines.arithmetic`).

A body (section 5 of the paper) with ``k`` modes has ``3 + k`` coordinates: its frame's
position and angle and its modal amplitudes (mass-normalised modes: ``M_ff = I``, ``K_ff``
diagonal).  Its residual (:func:`body_flops`) is the mass product with its dense
``(3 + k)^2`` matrix (``2 (3 + k)^2`` flops), the two modal products that depend on the
state, ``S~^T q`` in ``M_theta_f`` and ``S~ q'`` in the quadratic velocities (``2 k^2``
each), the terms of order ``k`` (``A S_bar``, ``S_bar q``, ``M_theta_theta``, the
quadratic velocities, ``K q``, gravity: ``25 k``) and, with geometric stiffening, three
``k x k`` products and their sum (``6 k^2 + 3 k``).  Its iteration matrix combines
``(3 + k)^2`` entries (four flops each), forms the two modal blocks (``2 k^2`` each), the
stiffening's three scaled ``k x k`` matrices (``6 k^2``) and the frame's rows (``20 k``).
Each joint or load point costs ``8 k + 20`` in the residual (its position
``R + A (u_0 + Phi q)`` and its force ``Phi^T A^T f``: :data:`POINT_RESIDUAL`) and
``12 k + 20`` in the matrix (its two gradient rows and the multipliers' second
derivatives: :data:`POINT_MATRIX`), each constraint row two flops in the residual (its
violation), each coordinate four (the state update).

The joints stay rows with multipliers; the linear solve is LAPACK's dense LU (``dgetrf``)
of the ``coordinates + rows`` matrix.  Counters: the Newton iterations and
``jacobian_evaluations`` (one factorisation each; counted whole, though the FFR keeps its
stiffness part between some of them).
"""
from __future__ import annotations

import numpy as np

from ...errors import BadInput
from ..arithmetic import LOAD, band_lu_flops, band_substitution_flops, counted_run, counters, evaluation
from .system import build

#: Flops per joint or load point: ``(per mode, constant)`` in the residual and in the iteration matrix.
POINT_RESIDUAL = (8, 20)
POINT_MATRIX = (12, 20)


def body_flops(modes: int, geometric: bool) -> tuple:
    """``(residual, iteration matrix)`` flops of one body of ``modes`` modes, its points and rows apart
    (module docstring); ``geometric``: with geometric stiffening."""
    if modes < 0:
        raise BadInput(f"modes must be >= 0, got {modes}")
    k, size = modes, 3 + modes
    residual = 2 * size * size + 4 * k * k + 25 * k + (6 * k * k + 3 * k if geometric else 0)
    matrix = 4 * size * size + 4 * k * k + 20 * k + (6 * k * k if geometric else 0)
    return residual, matrix


def arithmetic(result) -> dict:
    """The count of ``result``'s formulation (:func:`~..arithmetic.evaluation`), on the modes it ran with."""
    mechanism, options = counted_run(result)
    system = build(mechanism, {**options, "modes": dict(result.info["modes"])})
    points = system.points
    owners = np.bincount(points.owner, minlength=system.nb).tolist() if points.size else [0] * system.nb
    residual = 4 * system.n + 2 * points.rows + LOAD * len(mechanism.loads)
    matrix = 0
    for body, count in zip(system.bodies, owners):
        body_residual, body_matrix = body_flops(body.modes, system.stiffening.active)
        residual += body_residual + count * (POINT_RESIDUAL[0] * body.modes + POINT_RESIDUAL[1])
        matrix += body_matrix + count * (POINT_MATRIX[0] * body.modes + POINT_MATRIX[1])
    unknowns = system.n + points.rows
    return evaluation(coordinates=system.n, constraints=points.rows, elements=sum(p.beam.elements for p in
                                                                                 mechanism.beams),
                      solver="dense LU", bandwidth=unknowns - 1, residual=residual, matrix=matrix,
                      factorisation=band_lu_flops(unknowns, unknowns - 1),
                      substitution=band_substitution_flops(unknowns, unknowns - 1),
                      counters=counters(result, "jacobian_evaluations", "jacobian_evaluations"))
