"""The floor beside every time: the arithmetic one time step needs by its formulation.

A run's time per step (s) is set beside the floating-point operations (flops) its
formulation needs for that step, counted from the sizes of the run's own problem
(coordinates, elements, Gauss points, constraint rows, modes) and multiplied by the
counters the run reports (Newton iterations, iteration matrices, factorisations per
step).  :func:`step_floor` does it for a :class:`~ancf_models.result.Result` of the
``exudyn``, ``reference`` or ``ffr`` engine; :func:`attainable_rate` measures the
rate (flops/s) at which this machine does dense arithmetic, so that the floor reads
in seconds too (:func:`floor_time`).

What is counted
---------------
A multiplication, an addition, a division and a square root count one flop each; a
multiply-add two; a complex multiplication six.  Constants that a run forms once (the
constant mass matrix, the modal invariants, the Hermite values at the Gauss points)
cost nothing per step.  One step costs

- **residual**: ``residuals x`` the residual's flops: the state update from the
  unknowns (``z = z_b + beta' x``, ``v = v_b + gamma' x``: 4 per coordinate), the mass
  product, the elastic forces, gravity (one per coordinate), each load
  (:data:`LOAD`) and the constraints;
- **iteration matrix**: ``matrices x`` its flops (``M + beta' K + gamma' C``: the
  tangents and two flops per entry to scale and add them), and, on the reference
  engine, ``turns x`` the flops of turning the stored element matrices to the current
  chords (:data:`CHORD_TURN`);
- **solve**: ``factorisations x`` the LU's flops plus ``substitutions x`` those of
  the forward and back substitution, for the linear solver the engine uses: Exudyn's
  sparse LU (:func:`elimination_flops`: Gaussian elimination of the matrix's pattern
  in minimum-degree order, as the fill-reducing orderings of sparse solvers
  approximate), the reference engine's band LU (``dgbtrf``, :func:`band_lu_flops`)
  and the FFR's dense LU (``dgetrf``: a band as wide as the matrix, ``2/3 n^3``).  No
  pivoting is counted (partial pivoting can widen a band's upper part to twice).

The counters are the run's: residuals and substitutions are its Newton iterations
(one residual and one solve per iteration; the reference engine's iterations that
refresh the matrix evaluate the forces with it); iteration matrices are Exudyn's
``jacobians``, the reference engine's ``jacobian_evaluations`` (and
``jacobian_turns``), the FFR's ``jacobian_evaluations`` (counted whole, though the FFR
keeps its stiffness part between some of them); factorisations are one per matrix
(the reference engine's ``jacobian_factorizations``).  The FFR's and the reference
engine's force evaluations outside Newton (consistent accelerations at a segment's
start) are not counted.

Per element and per Gauss point
-------------------------------
Exudyn's ``ObjectANCFCable2D`` integrates the axial and bending virtual work by Gauss
quadrature (:data:`~ancf_models.engines.exudyn_engine.energy.CABLE_RULES`: 5 and 3
points, or 4 and 2 with ``reduced_integration`` 1).  At an axial point,
``r' = sum_k h'_k e_k`` (16), ``|r'|`` (4), ``eps = |r'| - 1`` (1),
``N = w E a eps / |r'|`` (3), ``N r'`` (2) and the force ``h'_k N r'`` added to the
four nodal pairs (16): :data:`AXIAL_FORCE`; its tangent needs ``r'``, ``|r'|`` (20),
the 2x2 material and geometric matrix ``D`` (11) and the sixteen 2x2 blocks
``h'_i h'_j D`` (9 each): :data:`AXIAL_TANGENT`.  At a bending point, ``r'`` and
``r''`` (32), ``r' x r''`` and ``|r'|^2`` (6), ``K = r' x r'' / |r'|^2`` (1),
``M = w E I K`` (2), the gradients ``dK/dr'`` (7) and ``dK/dr''`` (2), ``M`` times
them (4) and the force ``h'_k M dK/dr' + h''_k M dK/dr''`` on the four pairs (32):
:data:`BENDING_FORCE`; its tangent needs the same kinematics (48), the 4x4 matrix of
``EI w g g^T + M d^2K`` in ``(r', r'')`` (64) and sixteen blocks, each four scalar
products and four 2x2 matrices scaled and added (36): :data:`BENDING_TANGENT`.

The reference engine's element (the paper's eq. 14 in the chord frame,
:mod:`reference_solver.element`) needs no quadrature: the chord ``d`` (2), ``L``
(4), ``i = d / L`` (2), the strains ``eps_c`` (9) and ``eps_b`` (6), ``A eps_c``
(24: ``eps_c[0] = 0``), ``B eps_b`` (16: two non-zero strains), ``s`` (10),
``B eps_b + s w`` (2), the forces ``a_k i + b_k j`` (24) and their assembly (8):
:data:`CHORD_FORCE`; its tangent is the chord frame's geometric part (two flops on
each of the 64 entries), turned to the global frame (sixteen 2x2 blocks, two complex
multiplications each: 192): :data:`CHORD_TANGENT`, and a turn of a stored element
matrix the rotation alone (:data:`CHORD_TURN`).  The mass product of an ANCF element
is ``m_e (x) I_2`` times its accelerations, two 4x4 products and the assembly:
:data:`ANCF_MASS` (72).  A matrix's assembly is two flops per element entry
(:data:`ANCF_ASSEMBLY`: ``M + beta' K``).

The FFR body (section 5 of the paper) with ``k`` modes has ``3 + k`` coordinates
(frame position and angle, modal amplitudes; mass-normalised modes, so ``M_ff = I``
and ``K_ff`` diagonal).  Its residual (:func:`ffr_body_flops`) is the mass product
with the dense ``(3 + k)^2`` matrix (``2 (3 + k)^2``), the two modal products that
depend on the state, ``S~^T q`` in ``M_theta_f`` and ``S~ q'`` in the quadratic
velocities (``2 k^2`` each), ``O(k)`` terms (``A S_bar``, ``S_bar q``,
``M_theta_theta``, the quadratic velocities, ``K q``, gravity: ``25 k``) and, with
geometric stiffening, three ``k x k`` products and their sum (``6 k^2 + 3 k``).  Its
iteration matrix combines ``(3 + k)^2`` entries (four flops each), forms the two modal
blocks (``2 k^2`` each), the stiffening's three scaled ``k x k`` matrices (``6 k^2``)
and the frame rows (``20 k``).  Each joint or load point costs ``8 k + 20`` in the
residual (its position ``R + A (u_0 + Phi q)`` and its force ``Phi^T A^T f``) and
``12 k + 20`` in the matrix (its two gradient rows and the multipliers' second
derivatives), and each constraint row two flops (its violation).

These counts are of the formulation, not of any code: they are a floor (no code can
do less arithmetic by the same formulation and Newton counters, to within the
conventions above), not a prediction.  Measured floors and times: docs/performance.md.
"""
from __future__ import annotations

import time

import numpy as np

from ...engines.exudyn_engine.energy import CABLE_RULES
from ...errors import BadInput
from ...model.joints import Clamp, Pin, PinToGround, Slider
from ...model.specification import mechanism_of

#: Flops of a load (its law and its force or moment on the node) per residual.
LOAD = 10
#: Flops per coordinate of the generalized-alpha state update (two multiply-adds), gravity and ``M x - F`` (one each).
PER_COORDINATE = 6
#: An ANCF element's mass product ``(m_e (x) I_2) a_e`` (two 4x4 products) and its assembly (8).
ANCF_MASS = 2 * 2 * 4 * 4 + 8
#: An ANCF element's 64 entries of ``M + beta' K`` scaled and added.
ANCF_ASSEMBLY = 2 * 8 * 8
#: One axial Gauss point of the cable element: the force (see the module docstring).
AXIAL_FORCE = 16 + 4 + 1 + 3 + 2 + 16
#: One axial Gauss point: the tangent.
AXIAL_TANGENT = 16 + 4 + 11 + 16 * 9
#: One bending Gauss point: the force.
BENDING_FORCE = 32 + 6 + 1 + 2 + 7 + 2 + 4 + 32
#: One bending Gauss point: the tangent.
BENDING_TANGENT = 48 + 64 + 16 * 36
#: The reference engine's chord-frame element (eq. 14): the force.
CHORD_FORCE = 2 + 4 + 2 + 9 + 6 + 24 + 16 + 10 + 2 + 24 + 8
#: Turning a stored chord-frame element matrix to the global frame (16 blocks, two complex products each).
CHORD_TURN = 16 * 2 * 6
#: The chord-frame element's tangent: its geometric part and the turn.
CHORD_TANGENT = 2 * 64 + CHORD_TURN
#: FFR flops per joint or load point: in the residual, and in the iteration matrix (per mode, constant).
FFR_POINT_RESIDUAL = (8, 20)
FFR_POINT_MATRIX = (12, 20)
#: The engines whose formulations are counted.
ENGINES = ("exudyn", "reference", "ffr")
#: The parts of a step, in the order they are reported.
PARTS = ("residual", "iteration_matrix", "solve")


# ---------------------------------------------------------------- linear algebra
def band_lu_flops(n: int, bandwidth: int) -> int:
    """Flops of the LU factorisation without pivoting of an ``n x n`` band matrix with ``bandwidth``
    entries on either side of the diagonal: at pivot ``k``, ``l = min(bandwidth, n - 1 - k)``
    multipliers (one division each) and an ``l x l`` update (a multiply-add each).  A dense matrix
    is the band ``n - 1`` (``2/3 n^3 - 1/2 n^2 - 1/6 n``)."""
    _check_band(n, bandwidth)
    below = np.minimum(bandwidth, n - 1 - np.arange(n))
    return int(np.sum(below + 2 * below * below))


def band_substitution_flops(n: int, bandwidth: int) -> int:
    """Flops of one forward and back substitution with the LU factors of :func:`band_lu_flops`:
    a multiply-add per entry of either factor off the diagonal, a division per row."""
    _check_band(n, bandwidth)
    below = np.minimum(bandwidth, n - 1 - np.arange(n))
    return int(np.sum(4 * below + 1))


def _check_band(n: int, bandwidth: int) -> None:
    if n < 1 or not 0 <= bandwidth <= n - 1:
        raise BadInput(f"a band matrix needs n >= 1 and 0 <= bandwidth <= n - 1, got n = {n}, bandwidth = {bandwidth}")


def elimination_flops(n: int, groups) -> tuple:
    """``(factorisation, substitution)`` flops of the LU without pivoting of an ``n x n`` matrix with
    a symmetric pattern: ``groups`` are sets of indices whose entries couple each other (an element's
    coordinates; a constraint row with the coordinates it touches).  Eliminated in minimum-degree order
    (ties by index) with its fill: a pivot with ``d`` uneliminated neighbours costs ``d + 2 d^2``
    (:func:`band_lu_flops`' count) and ``4 d + 1`` in the substitutions."""
    neighbours: list[set] = [set() for _ in range(n)]
    for group in groups:
        group = set(group)
        if not group <= set(range(n)):
            raise BadInput(f"a group's indices must lie in 0 .. {n - 1}, got {sorted(group)}")
        for i in group:
            neighbours[i] |= group - {i}
    left, factor, substitution = set(range(n)), 0, 0
    while left:
        pivot = min(left, key=lambda i: (len(neighbours[i]), i))
        near = neighbours[pivot]
        d = len(near)
        factor += d + 2 * d * d
        substitution += 4 * d + 1
        for i in near:
            neighbours[i] |= near - {i}
            neighbours[i].discard(pivot)
        left.discard(pivot)
    return factor, substitution


# ---------------------------------------------------------------- per element and body
def cable_flops(reduced_integration: int = 0) -> tuple:
    """``(force, tangent)`` flops of one Exudyn cable element (its Gauss points, module docstring) at
    ``reduced_integration`` 0 or 1 (Gauss rules; ValueError otherwise)."""
    if reduced_integration not in (0, 1):
        raise BadInput(f"the floor counts Exudyn's Gauss rules (reduced_integration 0 or 1), "
                       f"got {reduced_integration!r}")
    (_, axial), (_, bending) = CABLE_RULES[reduced_integration]
    force = axial * AXIAL_FORCE + bending * BENDING_FORCE + 8   # and its assembly into the global vector
    return force, axial * AXIAL_TANGENT + bending * BENDING_TANGENT


def ffr_body_flops(modes: int, geometric: bool) -> tuple:
    """``(residual, iteration matrix)`` flops of one FFR body of ``modes`` modes, its points and
    constraint rows apart (module docstring); ``geometric``: with geometric stiffening."""
    if modes < 0:
        raise BadInput(f"modes must be >= 0, got {modes}")
    k, size = modes, 3 + modes
    residual = 2 * size * size + 4 * k * k + 25 * k + (6 * k * k + 3 * k if geometric else 0)
    matrix = 4 * size * size + 4 * k * k + 20 * k + (6 * k * k if geometric else 0)
    return residual, matrix


# ---------------------------------------------------------------- per evaluation, per engine
def evaluation_flops(result) -> dict:
    """The sizes of the problem ``result`` (a :class:`~ancf_models.result.Result` of a dynamic run
    of one of :data:`ENGINES`) solved, and the flops of one evaluation of each part: ``residual``,
    ``matrix`` (an iteration matrix), ``turn`` (the reference engine's turned matrix, else 0),
    ``factorisation`` and ``substitution``; ``solver`` names the LU counted and ``unknowns``
    the size of the matrix it factorises."""
    run = result.run
    if result.engine not in ENGINES:
        raise BadInput(f"the floor counts the formulations of {', '.join(ENGINES)}, not {result.engine!r}")
    if run.get("function") != "simulate":
        raise BadInput(f"the floor counts the steps of a dynamic run (simulate), not of {run.get('function')!r}")
    mechanism = mechanism_of(run["specification"])
    if mechanism.bodies or mechanism.point_masses:
        raise BadInput("the floor counts mechanisms of beams only (no rigid bodies, no point masses)")
    options = dict(run["settings"].options)
    return _FORMULATIONS[result.engine](mechanism, options, result.info)


def _exudyn(mechanism, options, info) -> dict:
    """Exudyn: every beam's nodes apart, its joints as coordinate constraints, sparse LU."""
    force, tangent = cable_flops(options.get("reduced_integration", 0))
    offsets, n = {}, 0
    for placed in mechanism.beams:
        offsets[placed.name] = n
        n += 4 * (placed.beam.elements + 1)

    def coordinate(node, c: int) -> int:
        """Exudyn's index of coordinate ``c`` of the node ``node`` (a NodeRef: no bodies here)."""
        nodes = mechanism.beam(node.beam).beam.elements + 1
        return offsets[node.beam] + 4 * (node.index % nodes) + c

    rows: list[tuple[int, ...]] = []   # the coordinates each constraint row touches
    for joint in mechanism.joints:
        if isinstance(joint, PinToGround):
            rows += [(coordinate(joint.node, c),) for c in range(2)]
        elif isinstance(joint, Clamp) and not joint.driven:
            rows += [(coordinate(joint.node, c),) for c in range(4)]
        elif isinstance(joint, Pin):
            rows += [(coordinate(joint.node_a, c), coordinate(joint.node_b, c)) for c in range(2)]
        elif isinstance(joint, Slider) and not joint.driven:
            rows.append(tuple(coordinate(joint.node, int(c)) for c in np.flatnonzero(np.abs(joint.normal) > 1e-15)))
        else:
            raise BadInput(f"the floor counts Exudyn's coordinate constraints, not a {type(joint).__name__} "
                           f"{'driven ' if getattr(joint, 'driven', False) else ''}joint")
    elements = sum(p.beam.elements for p in mechanism.beams)
    groups: list = [range(offsets[p.name] + 4 * e, offsets[p.name] + 4 * e + 8)
              for p in mechanism.beams for e in range(p.beam.elements)]
    groups += [(n + r, *touched) for r, touched in enumerate(rows)]
    touching = sum(len(t) for t in rows)
    factorisation, substitution = elimination_flops(n + len(rows), groups)
    return {"coordinates": n, "constraints": len(rows), "unknowns": n + len(rows), "elements": elements,
            "solver": "sparse LU", "bandwidth": None,
            "residual": (elements * (force + ANCF_MASS) + PER_COORDINATE * n + LOAD * len(mechanism.loads)
                         + 2 * touching),
            "matrix": elements * (tangent + ANCF_ASSEMBLY), "turn": 0,
            "factorisation": factorisation, "substitution": substitution}


def _reference(mechanism, options, info) -> dict:
    """The reference engine: joints eliminated (``q = q_ref + T z``), band LU of its own bandwidth."""
    from reference_solver.assembly import System

    from ...engines.reference_engine.describe import describe

    system = System(describe(mechanism)[0])
    if system.driven.count:
        raise BadInput("the floor counts the reference engine's eliminated joints, not rows kept with multipliers "
                       "(driven joints)")
    n, bandwidth = system.n, system.band.bandwidth
    elements = sum(p.beam.elements for p in mechanism.beams)
    return {"coordinates": n, "constraints": 0, "unknowns": n, "elements": elements,
            "solver": "band LU", "bandwidth": bandwidth,
            "residual": elements * (CHORD_FORCE + ANCF_MASS) + PER_COORDINATE * n + LOAD * len(mechanism.loads),
            "matrix": elements * (CHORD_TANGENT + ANCF_ASSEMBLY), "turn": elements * (CHORD_TURN + ANCF_ASSEMBLY),
            # the iteration matrix kept across steps is turned with the nodes: the right-hand side and the
            # correction each multiplied by n / 2 complex numbers (6 flops each)
            "factorisation": band_lu_flops(n, bandwidth),
            "substitution": band_substitution_flops(n, bandwidth) + 6 * n}


def _ffr(mechanism, options, info) -> dict:
    """The FFR: frames and modes, its joints' rows with multipliers, dense LU."""
    from ...engines.ffr_engine.options import engine_options
    from ...engines.ffr_engine.run import build

    options = {**options, "modes": dict(info["modes"])}
    geometric = engine_options(options, mechanism)["stiffening"] == "geometric"
    system = build(mechanism, options)
    points = system.points
    owners = np.bincount(points.owner, minlength=system.nb) if points.size else np.zeros(system.nb, dtype=int)
    residual = matrix = 0
    for body, count in zip(system.bodies, owners.tolist()):
        body_residual, body_matrix = ffr_body_flops(body.modes, geometric)
        residual += body_residual + count * (FFR_POINT_RESIDUAL[0] * body.modes + FFR_POINT_RESIDUAL[1])
        matrix += body_matrix + count * (FFR_POINT_MATRIX[0] * body.modes + FFR_POINT_MATRIX[1])
    unknowns = system.n + points.rows
    residual += 4 * system.n + 2 * points.rows + LOAD * len(mechanism.loads)
    return {"coordinates": system.n, "constraints": points.rows, "unknowns": unknowns,
            "elements": sum(p.beam.elements for p in mechanism.beams), "solver": "dense LU",
            "bandwidth": unknowns - 1, "residual": residual, "matrix": matrix, "turn": 0,
            "factorisation": band_lu_flops(unknowns, unknowns - 1),
            "substitution": band_substitution_flops(unknowns, unknowns - 1)}


_FORMULATIONS = {"exudyn": _exudyn, "reference": _reference, "ffr": _ffr}


def counters(result) -> dict:
    """The run's counters of each part, in total: ``residuals``, ``matrices``, ``turns``,
    ``factorisations``, ``substitutions`` (module docstring); ValueError if the run reports none
    (a run without Newton iterations: an explicit or ``solve_ivp`` method)."""
    info, newton = result.info, result.newton_iterations
    keys = {"exudyn": ("jacobians", None, "jacobians"),
            "reference": ("jacobian_evaluations", "jacobian_turns", "jacobian_factorizations"),
            "ffr": ("jacobian_evaluations", None, "jacobian_evaluations")}[result.engine]
    method = info.get("method", info.get("solver"))
    if not newton or method != "generalized-alpha" or any(k is not None and k not in info for k in keys):
        raise BadInput(f"the floor counts generalized-alpha runs with Newton's counters; this {result.engine} run "
                       f"({method}) reports none")
    matrices, turns, factorisations = (int(info[k]) if k is not None else 0 for k in keys)
    return {"residuals": newton, "matrices": matrices, "turns": turns, "factorisations": factorisations,
            "substitutions": newton}


def step_floor(result) -> dict:
    """The floor of one step of ``result`` (a dynamic run of one of :data:`ENGINES`): the sizes and
    per-evaluation flops (:func:`evaluation_flops`), the counters per step (:func:`counters` over
    ``result.steps``) and the flops per step of each of :data:`PARTS` and in ``total``."""
    if result.steps < 1:
        raise BadInput(f"the floor is per step; the run took {result.steps} steps")
    sizes = evaluation_flops(result)
    per_step = {name: value / result.steps for name, value in counters(result).items()}
    flops = {"residual": per_step["residuals"] * sizes["residual"],
             "iteration_matrix": per_step["matrices"] * sizes["matrix"] + per_step["turns"] * sizes["turn"],
             "solve": per_step["factorisations"] * sizes["factorisation"]
             + per_step["substitutions"] * sizes["substitution"]}
    return {"engine": result.engine, **sizes, "per_step": per_step, "flops": flops, "total": sum(flops.values())}


# ---------------------------------------------------------------- the machine's rate
def attainable_rate(size: int = 64, products: int = 20, rounds: int = 5) -> float:
    """This machine's attainable rate of dense arithmetic (flops/s): the fastest of ``rounds`` batches
    of ``products`` NumPy products of two ``size x size`` matrices (``2 size^3`` flops each; at 64,
    0.5 Mflop a product, NumPy's call overhead is below a few per cent of it).  The engines' small
    matrices and element loops do not reach it, so a floor time from it is a lower bound."""
    if size < 1 or products < 1 or rounds < 1:
        raise BadInput(f"size, products and rounds must be >= 1, got {size}, {products}, {rounds}")
    rng = np.random.default_rng(0)
    a, b = rng.standard_normal((size, size)), rng.standard_normal((size, size))
    out = np.empty((size, size))
    best = float("inf")
    for _ in range(rounds):
        start = time.perf_counter()
        for _ in range(products):
            np.dot(a, b, out=out)
        best = min(best, time.perf_counter() - start)
    return 2.0 * size**3 * products / best


def floor_time(flops: float, rate: float) -> float:
    """The time (s) of ``flops`` at ``rate`` (flops/s)."""
    if not rate > 0:
        raise BadInput(f"rate must be positive (flops/s), got {rate!r}")
    return flops / rate
