"""The FFR engine's profile (:class:`~ancf_models.engines.profile.EngineProfile`): what a study or a
report needs of it (docs/performance.md, docs/limits.md, docs/ffr.md; the tolerances are about twice
the differences from the reference engine measured at
:data:`~ancf_models.problems.cases.VALIDATION_STEP`).
"""
from __future__ import annotations

from ...model.refine import refined
from ...model.specification import mechanism_of
from ...problems.cases import Outside, Tolerance
from ..profile import (
    EngineProfile,
    StressIntegrator,
    Target,
    Timing,
    mesh_family,
    step_family,
)
from .options import DEFAULT_MODES, requested_modes
from .system import available_modes

#: Geometric stiffening off: the paper's linear FFR.
_LINEAR = {"stiffening": "none"}


def _ffr_mesh_options(spec, elements: int) -> dict:
    """The FFR's modes on a mesh of ``elements`` elements: those of a run of the specification (its
    beams' fewest, :func:`~.options.requested_modes`), at most the ``2 elements`` bending modes such a
    mesh has under a clamped frame (fewer on one to four elements, which the engine would otherwise
    reject as bad input)."""
    most = 2 * elements
    return {"modes": min([*requested_modes(spec, {}).values(), most])}


def _more_modes(spec, options, factor: int = 2) -> tuple:
    """The FFR's discretisation ``factor`` times finer (an error estimate's, a benchmark point's): every
    beam's modes in the run of ``spec`` with ``options`` (:func:`~.options.requested_modes`, else
    :data:`~.options.DEFAULT_MODES` or fewer where the beam's mesh has fewer, as the run takes them) times
    ``factor``, on ``factor`` times the elements so that the mesh its modes are computed on holds them.
    Where the finer mesh still has fewer bending modes than that (a chord frame's mesh), the beam keeps
    all it has: the finest discretisation there is of ``factor`` times the elements."""
    mechanism = mechanism_of(spec)
    asked = requested_modes(spec, options)
    has = available_modes(mechanism) if any(p.name not in asked for p in mechanism.beams) else {}
    run = {p.name: asked.get(p.name) or min(DEFAULT_MODES, has[p.name]) for p in mechanism.beams}
    finer = refined(mechanism, factor)
    most = available_modes(finer)
    return finer, {**options, "modes": {name: min(factor * n, most[name]) for name, n in run.items()}}


# The FFR lacks the ANCF mesh's high axial and bending frequencies, so its ladder reaches larger steps.
# Tolerances: with its default options (the paper's modes, geometric stiffening); its axially rigid beams
# have the foreshortening of the spin-up beam's tip but not its centrifugal stretch.
PROFILE = EngineProfile(
    bench=(step_family("ffr GA", (1e-2, 5e-3, 2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4), (1e-2, 2e-3)),
           step_family("ffr GA stiffening=none", (1e-2, 1e-3, 2.5e-4), (2e-3,), _LINEAR),
           mesh_family("ffr GA modes", {2: (1e-2, 2e-3, 5e-4)}, {2: (2e-3,)})),   # twice the modes
    reference_family="ffr GA",
    display_name="FFR",
    timing=Timing(same_step_as="exudyn",
                  targets=(Target("same_step", "ffr GA / Exudyn GA at the same step", 2.0),
                           Target("same_step", "ffr GA / reference GA at the same step", 1.0, against="reference"))),
    stress=(StressIntegrator("ffr generalized-alpha rho 0.9"),
            StressIntegrator("ffr linear rho 0.9", {"options": dict(_LINEAR)})),
    tolerances={
        "pendulum": {"angle": Tolerance(absolute=3e-4), "tip_deflection": Tolerance(relative=0.045)},
        **{name: {"crank_angle": Tolerance(absolute=crank), "slider_x": Tolerance(absolute=slider),
                  "rod_midpoint_deflection": Tolerance(relative=midpoint)}
           for name, crank, slider, midpoint in (("slider-crank-eq46", 6e-4, 8e-5, 0.01),
                                                 ("slider-crank-eq45", 4e-4, 7e-5, 0.027))},
        "spin-up-beam": {"hub_angle": Tolerance(absolute=1e-8), "tip_deflection": Tolerance(relative=0.035),
                         "tip_axial_displacement": Tolerance(relative=0.06)},
        # with rigid parts: measured 1.4e-4 rad, 5.3 %; 1.6e-3 rad, 1.7e-3 rad/s, 0.81 %; 5.8e-4 rad,
        # 5.6e-5 m, 1.0 % (docs/rigid-bodies.md)
        "pendulum-tip-mass": {"angle": Tolerance(absolute=3e-4), "tip_deflection": Tolerance(relative=0.11)},
        "hub-beam": {"hub_angle": Tolerance(absolute=3.5e-3), "hub_rate": Tolerance(absolute=3.5e-3),
                     "tip_deflection": Tolerance(relative=0.017)},
        "slider-crank-eq45-slider-mass": {"crank_angle": Tolerance(absolute=1.2e-3),
                                          "slider_x": Tolerance(absolute=1.2e-4),
                                          "rod_midpoint_deflection": Tolerance(relative=0.021)},
        # its linear modes leave their range and diverge at about 0.48 s (docs/accuracy.md)
        "flexible-pendulum": Outside("a large deformation, outside the small-deformation range of its linear "
                                     "modes (they diverge)"),
        # the tip turns by a whole circle: 1.02 rad of elastic rotation at the first load step, 0.86 L off
        "roll-up": Outside("a rotation of a whole turn, outside the small-deformation range of its linear modes")},
    mesh_options=_ffr_mesh_options,
    refine=_more_modes,
    model_check="reference",   # its linear modes approximate the nonlinear beam the ANCF engines discretise
    line_style="-.",
    notes=("ffr GA stiffening=none (the paper's linear FFR) is measured against the FFR reference of the "
           "default options (geometric stiffening), as Exudyn's option variants against Exudyn's: its error "
           "includes the model difference between the two, which does not shrink with the step",
           "ffr in engines_same_step (ffr_ratio: FFR / Exudyn solve time at the same step, hence per step) and "
           "in scaling (the pendulum's 10 modes at every element count) is reported without a target"))
