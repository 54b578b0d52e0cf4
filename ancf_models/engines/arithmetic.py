"""The arithmetic of one time step by an engine's formulation: what every engine's count shares.

An engine that counts its formulation (:meth:`~.base.Engine.arithmetic`) returns, for a
:class:`~ancf_models.result.Result` of a dynamic run, the sizes of the problem it solved and
the floating-point operations (flops) of one evaluation of each part of a step, with the
counters the run reported (:func:`counters`).  ``ancf_models.studies.bench.floor`` multiplies
them into the floor of a step and sets it beside the measured time.

What is counted
---------------
A multiplication, an addition, a division and a square root count one flop each; a
multiply-add two; a complex multiplication six.  What a run forms once (a constant mass
matrix, modal invariants, shape-function values at the Gauss points) costs nothing per
step.  The parts of a step:

- **residual**, once per Newton iteration: the generalized-alpha state update from the
  unknowns (``z = z_b + beta' x``, ``v = v_b + gamma' x``), gravity and ``M x - F``
  (:data:`PER_COORDINATE`), the mass product, the elastic forces, each load (:data:`LOAD`)
  and the constraints;
- **iteration matrix** (``M + beta' K + gamma' C``), once per evaluation the run reports:
  the tangents, and two flops per entry to scale and add them;
- **solve**: the LU of the iteration matrix once per factorisation, and one forward and
  back substitution per Newton iteration, for the linear solver the engine uses: a band
  (:func:`band_lu_flops`, a dense matrix being the band as wide as itself) or a sparse
  pattern (:func:`elimination_flops`).  No pivoting is counted (partial pivoting can widen
  a band's upper part to twice).

The result, plain data (:func:`evaluation`): ``coordinates``, ``constraints`` (rows with
multipliers), ``unknowns`` (the iteration matrix's size), ``elements``, ``solver`` and
``bandwidth`` (None for a sparse pattern); the flops of one ``residual``, ``matrix``,
``turn`` (an iteration matrix updated rather than formed, 0 where none is),
``factorisation`` and ``substitution``; and ``counters``, the run's totals.  These are
counts of the formulation, not of any code: a floor, not a prediction.
"""
from __future__ import annotations

import numpy as np

from ..errors import BadInput
from ..model.specification import mechanism_of

#: Flops of a load (its law and its force or moment on a node) per residual.
LOAD = 10
#: Flops per coordinate and residual: the state update (two multiply-adds), gravity and ``M x - F`` (one each).
PER_COORDINATE = 6
#: An ANCF element's mass product ``(m_e (x) I_2) a_e`` (two 4x4 products, 64) and its assembly (8).
ANCF_MASS = 2 * 2 * 4 * 4 + 8
#: An ANCF element's 64 entries of ``M + beta' K`` scaled and added.
ANCF_ASSEMBLY = 2 * 8 * 8


def band_lu_flops(n: int, bandwidth: int) -> int:
    """Flops of the LU factorisation without pivoting of an ``n x n`` band matrix with ``bandwidth``
    entries on either side of the diagonal: at pivot ``k``, ``l = min(bandwidth, n - 1 - k)``
    multipliers (a division each) and an ``l x l`` update (a multiply-add each).  A dense matrix
    is the band ``n - 1``: ``2/3 n^3 - 1/2 n^2 - 1/6 n``."""
    _check_band(n, bandwidth)
    below = np.minimum(bandwidth, n - 1 - np.arange(n))
    return int(np.sum(below + 2 * below * below))


def band_substitution_flops(n: int, bandwidth: int) -> int:
    """Flops of one forward and back substitution with the factors of :func:`band_lu_flops`: a
    multiply-add per entry of either factor off the diagonal, a division per row."""
    _check_band(n, bandwidth)
    below = np.minimum(bandwidth, n - 1 - np.arange(n))
    return int(np.sum(4 * below + 1))


def _check_band(n: int, bandwidth: int) -> None:
    """ValueError unless ``n >= 1`` and ``0 <= bandwidth <= n - 1``."""
    if n < 1 or not 0 <= bandwidth <= n - 1:
        raise BadInput(f"a band matrix needs n >= 1 and 0 <= bandwidth <= n - 1, got n = {n}, bandwidth = {bandwidth}")


def elimination_flops(n: int, groups) -> tuple:
    """``(factorisation, substitution)`` flops of the LU without pivoting of an ``n x n`` matrix of
    symmetric pattern: ``groups`` are sets of indices whose entries couple each other (an element's
    coordinates; a constraint row with the coordinates it touches).  It is eliminated in
    minimum-degree order (ties by index), as sparse solvers' fill-reducing orderings approximate,
    with its fill: a pivot with ``d`` uneliminated neighbours costs ``d + 2 d^2`` (the count of
    :func:`band_lu_flops`) and ``4 d + 1`` in the substitutions."""
    neighbours: list[set] = [set() for _ in range(n)]
    for group in groups:
        group = set(group)
        if not group <= set(range(n)):
            raise BadInput(f"a group's indices must lie in 0 .. {n - 1}, got {sorted(group)}")
        for i in group:
            neighbours[i] |= group - {i}
    left, factorisation, substitution = set(range(n)), 0, 0
    while left:
        pivot = min(left, key=lambda i: (len(neighbours[i]), i))
        near = neighbours[pivot]
        d = len(near)
        factorisation += d + 2 * d * d
        substitution += 4 * d + 1
        for i in near:
            neighbours[i] |= near - {i}
            neighbours[i].discard(pivot)
        left.discard(pivot)
    return factorisation, substitution


def counted_run(result) -> tuple:
    """``(mechanism, options)`` of ``result``, a dynamic run (``simulate``) of a mechanism of beams
    alone; ValueError otherwise (the counts have no rigid bodies or point masses)."""
    if result.run.get("function") != "simulate":
        raise BadInput(f"the floor counts the steps of a dynamic run (simulate), not of {result.run.get('function')!r}")
    mechanism = mechanism_of(result.run["specification"])
    if mechanism.bodies or mechanism.point_masses:
        raise BadInput("the floor counts mechanisms of beams only (no rigid bodies, no point masses)")
    return mechanism, dict(result.run["settings"].options)


def counters(result, matrices: str, factorisations: str, turns: str | None = None) -> dict:
    """The run's counters in total: ``residuals`` and ``substitutions`` (its Newton iterations: one
    residual and one solve each), ``matrices``, ``turns`` and ``factorisations``, read from
    ``result.info`` under the engine's keys given; ValueError if the run is no generalized-alpha run
    with them (an explicit or ``solve_ivp`` method)."""
    info, newton = result.info, result.newton_iterations
    method = info.get("method", info.get("solver"))
    keys = [k for k in (matrices, factorisations, turns) if k is not None]
    if not newton or method != "generalized-alpha" or any(k not in info for k in keys):
        raise BadInput(f"the floor counts generalized-alpha runs with Newton's counters; this {result.engine} run "
                       f"({method}) reports none")
    return {"residuals": newton, "matrices": int(info[matrices]), "turns": int(info[turns]) if turns else 0,
            "factorisations": int(info[factorisations]), "substitutions": newton}


def evaluation(*, coordinates: int, constraints: int, elements: int, solver: str, bandwidth: int | None,
               residual: int, matrix: int, factorisation: int, substitution: int, counters: dict,
               turn: int = 0) -> dict:
    """An engine's count as plain data (module docstring); ``unknowns`` is ``coordinates + constraints``."""
    return {"coordinates": coordinates, "constraints": constraints, "unknowns": coordinates + constraints,
            "elements": elements, "solver": solver, "bandwidth": bandwidth, "residual": residual, "matrix": matrix,
            "turn": turn, "factorisation": factorisation, "substitution": substitution, "counters": counters}
