"""A mechanism spinning at a constant rate about the origin: its steady state and its small vibrations
in the spinning frame.

In a frame turning at ``spin`` Omega (rad/s, counter-clockwise) about the global origin, the absolute
coordinates ``q`` (each pair ``(x, y)``, ``(x', y')`` turned alike, ``J`` turning a pair by 90 degrees)
obey ``M q'' + 2 Omega M J q' - Omega^2 M q = Q(q)``: the Coriolis and centrifugal forces of a constant
mass matrix that commutes with ``J``.  The joints to the ground turn with the frame (a clamp at the
origin is a hub), and so do the loads; a driven joint is held where its law starts (a driven clamp at
the hub keeps its direction in the frame, its slope's length free).  With ``q = q_ref + T z`` and ``z``
on the null space of the driven joints' rows:

- the steady state: ``F(z) + Omega^2 T^T M (q_ref + T z) = 0``, by Newton's method with the spin's
  square and the loads raised together in load steps (:func:`steady_state`);
- the small vibrations about it: ``T^T M T z'' + 2 Omega T^T M J T z' + (K - Omega^2 T^T M T) z = 0``,
  a gyroscopic problem solved in state space (:func:`spinning_modes`).

Rigid bodies and gravity (which would turn in the frame) are not supported.
"""
from __future__ import annotations

import numpy as np

from .assembly import System
from .constraints import NODE_COORDINATES
from .description import LoadStepping
from .failure import InvalidInput, SolverFailure

#: Turns one pair ``(x, y)`` by 90 degrees counter-clockwise.
_TURN = np.array([[0.0, -1.0], [1.0, 0.0]])


def _basis(system: System) -> np.ndarray:
    """The independent coordinates' basis, shape (n, r): the ghosts left out, the driven joints' rows
    (held where their laws start) kept; InvalidInput for what a spinning mechanism cannot have."""
    from scipy.linalg import null_space  # only here: importing scipy.linalg is slow (reference_solver/lapack.py)

    problem = system.problem
    if problem.bodies:
        raise InvalidInput("spin: a spinning mechanism with rigid bodies is not supported")
    if np.any(np.asarray(problem.gravity, dtype=float) != 0.0):
        raise InvalidInput("spin: gravity would turn in the spinning frame; a spinning mechanism needs none")
    free = np.flatnonzero(~system.map.ghost)
    kept = np.eye(len(free))
    if system.driven.count:
        rows = system.driven.at(0.0, system.driven.pieces(0.0, 1.0), system.n)
        rows.update(np.zeros(system.n))
        kept = null_space(rows.matrix[:, free])
    basis = np.zeros((system.n, kept.shape[1]))
    basis[free] = kept
    return basis


def _full(system: System):
    """``(M, T)``: the mass matrix of the absolute coordinates and the map ``T`` (dense)."""
    size = len(system.map.reference)
    mass = np.zeros((size, size))
    for dofs, matrix in zip(system.element_dofs, system.element_mass):
        mass[np.ix_(dofs, dofs)] += matrix
    return mass, system.map.rows(np.arange(size))


def steady_state(system: System, spin: float, settings: LoadStepping):
    """``(z, iterations)``: the steady state of ``system`` spinning at ``spin`` (rad/s), its loads at
    full value; the spin's square and the loads raised together over ``settings.load_factors``.
    Raises SolverFailure (``time`` = the load factor) when Newton's method does not converge."""
    basis = _basis(system)
    mass, t = _full(system)
    reduced = t.T @ mass @ t
    reference = t.T @ mass @ system.map.reference
    pieces = system.constant_pieces()
    z, zero, iterations = np.zeros(system.n), np.zeros(system.n), 0
    for factor in settings.load_factors:
        load, rate = system.loads_at(0.0, pieces, float(factor)), spin * spin * float(factor)
        for _ in range(int(settings.options.get("max_newton_iterations", 50))):
            f, tangent = system.forces_and_tangent(z, zero, load)
            residual = basis.T @ (f + rate * (reference + reduced @ z))
            jacobian = basis.T @ (system.band.to_dense(tangent) - rate * reduced) @ basis
            delta = basis @ np.linalg.solve(jacobian, residual)
            z += delta
            iterations += 1
            if not np.all(np.isfinite(z)):
                raise SolverFailure(float(factor), "non-finite state in the Newton iteration")
            limit = max(settings.newton_tolerance * float(np.linalg.norm(z)), 1e-14 * system.length_scale)
            if float(np.linalg.norm(delta)) <= limit:
                break
        else:
            raise SolverFailure(float(factor), "Newton did not converge to the spinning steady state")
    return z, iterations


def spinning_modes(system: System, spin: float, z):
    """``(omega, shapes)`` of the small vibrations about the steady state ``z`` spinning at ``spin``
    (rad/s), in the spinning frame: angular frequencies (rad/s, ascending; an unstable root ``s > 0``
    as ``-s``) and the mode shapes as absolute nodal displacements ``[x, y, x', y']``, shape
    (n_nodes, 4, modes), each the real part of its complex shape turned to make its largest entry real."""
    from scipy.linalg import eig  # only here: importing scipy.linalg is slow (reference_solver/lapack.py)

    basis = _basis(system)
    mass, t = _full(system)
    turn = np.kron(np.eye(len(mass) // 2), _TURN)
    m, g = (t.T @ matrix @ t for matrix in (mass, 2.0 * spin * mass @ turn))
    zero = np.zeros(system.n)
    k = system.band.to_dense(system.forces_and_tangent(np.asarray(z, dtype=float), zero, system.unloaded())[1])
    k = 0.5 * (k + k.T) - spin * spin * m
    m, g, k = (basis.T @ a @ basis for a in (m, g, k))
    n = len(m)
    inverse = np.linalg.inv(m)
    state = np.block([[np.zeros((n, n)), np.eye(n)], [-inverse @ k, -inverse @ g]])
    roots, vectors = eig(state)
    scale = max(float(np.abs(roots).max()), 1.0)
    keep = (roots.imag > 1e-9 * scale) | ((np.abs(roots.imag) <= 1e-9 * scale) & (roots.real >= 0.0))
    roots, vectors = roots[keep], vectors[:n, keep]
    omega = np.where(np.abs(roots.imag) > 1e-9 * scale, roots.imag, -roots.real)
    order = np.argsort(omega)[:n]
    omega, vectors = omega[order], vectors[:, order]
    largest = vectors[np.argmax(np.abs(vectors), axis=0), np.arange(vectors.shape[1])]
    shapes = basis @ (vectors * (np.abs(largest) / largest)).real
    full = shapes[system.map.column] * system.map.scale[:, None]
    return omega, full.reshape(-1, NODE_COORDINATES, len(omega))
