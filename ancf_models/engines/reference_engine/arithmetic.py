"""The arithmetic of one step of the reference engine's formulation (:mod:`ancf_models.engines.arithmetic`).

The element is the paper's eq. 14 in the chord frame (:mod:`reference_solver.element`),
without quadrature: the chord ``d`` (2 flops), ``L`` (4), ``i = d / L`` (2), the strains
``eps_c`` (9) and ``eps_b`` (6), ``A eps_c`` (24: ``eps_c[0] = 0``), ``B eps_b`` (16: two
non-zero strains), ``s`` (10), ``B eps_b + s w`` (2), the forces ``a_k i + b_k j`` (24) and
their assembly (8): :data:`CHORD_FORCE`.  Its tangent is the chord frame's geometric part
(two flops on each of its 64 entries) turned to the global frame (sixteen 2x2 blocks, two
complex products each: :data:`CHORD_TURN`): :data:`CHORD_TANGENT`; the iteration matrix
kept across steps is turned instead of formed (its stored element matrices to the current
chords: :data:`CHORD_TURN` and the assembly).

The joints are eliminated (``q = q_ref + T z``): the unknowns are the independent
coordinates, no rows; the linear solve is LAPACK's band LU (``dgbtrf``) of the engine's own
bandwidth, and each substitution also turns the right-hand side and the correction with
the nodes (``n / 2`` complex products each).  Counters: the Newton iterations,
``jacobian_evaluations``, ``jacobian_turns`` and ``jacobian_factorizations``.
"""
from __future__ import annotations

from reference_solver.assembly import System

from ...errors import BadInput
from ..arithmetic import (
    ANCF_ASSEMBLY,
    ANCF_MASS,
    LOAD,
    PER_COORDINATE,
    band_lu_flops,
    band_substitution_flops,
    counted_run,
    counters,
    evaluation,
)
from .describe import describe

#: The chord-frame element (eq. 14): the force (see the module docstring).
CHORD_FORCE = 2 + 4 + 2 + 9 + 6 + 24 + 16 + 10 + 2 + 24 + 8
#: Turning a stored element matrix to the global frame (sixteen 2x2 blocks, two complex products each).
CHORD_TURN = 16 * 2 * 6
#: The element's tangent: its geometric part and the turn.
CHORD_TANGENT = 2 * 64 + CHORD_TURN


def arithmetic(result) -> dict:
    """The count of ``result``'s formulation (:func:`~..arithmetic.evaluation`); ValueError for a
    mechanism with rows kept with multipliers (driven joints)."""
    mechanism, _ = counted_run(result)
    system = System(describe(mechanism)[0])
    if system.driven.count:
        raise BadInput("the floor counts eliminated joints, not rows kept with multipliers (driven joints)")
    n, bandwidth = system.n, system.band.bandwidth
    elements = sum(p.beam.elements for p in mechanism.beams)
    return evaluation(coordinates=n, constraints=0, elements=elements, solver="band LU", bandwidth=bandwidth,
                      residual=elements * (CHORD_FORCE + ANCF_MASS) + PER_COORDINATE * n + LOAD * len(mechanism.loads),
                      matrix=elements * (CHORD_TANGENT + ANCF_ASSEMBLY), turn=elements * (CHORD_TURN + ANCF_ASSEMBLY),
                      factorisation=band_lu_flops(n, bandwidth),
                      substitution=band_substitution_flops(n, bandwidth) + 6 * n,
                      counters=counters(result, "jacobian_evaluations", "jacobian_factorizations", "jacobian_turns"))
