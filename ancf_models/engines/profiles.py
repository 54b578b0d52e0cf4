"""The profiles of the package's own engines (:class:`~.profile.EngineProfile`): the one place
where a study or a report learns what it needs of ``exudyn``, ``reference`` and ``ffr``.

Each engine class sets ``profile`` to its profile here.  The step ladders, the solver
variants and the targets' limits were chosen from the measurements in docs/performance.md
(bench), docs/limits.md (stress) and docs/validation.md (the tolerances, about twice the
differences measured at :data:`~ancf_models.problems.cases.VALIDATION_STEP`).
"""
from __future__ import annotations

from ..model.specification import mechanism_of
from ..problems.cases import Tolerance
from .profile import (
    BenchFamily,
    BenchPoint,
    EngineProfile,
    StressIntegrator,
    StressSetting,
    Target,
    Timing,
    mesh_family,
    step_family,
)

# ---------------------------------------------------------------- both ANCF engines
#: The refined meshes of the ANCF engines' benchmark (every beam's elements times 2 and 4) and their
#: steps (s), down to those the pendulum's tip deflection needs for 0.1 % of its peak on 40 elements
#: (it converges at first order in the step: docs/performance.md).
_ANCF_MESHES = {2: (1e-3, 2.5e-4, 6.25e-5, 3.125e-5, 1.5625e-5),
                4: (1e-3, 2.5e-4, 6.25e-5, 1.5625e-5, 7.8125e-6, 3.90625e-6)}
_ANCF_QUICK_MESHES = {2: (1e-3,)}

# ---------------------------------------------------------------- exudyn
#: Exudyn's generalized-alpha steps (s), full and quick, of the default family and its variants.
_EXUDYN_STEPS = (2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4, 6.25e-5)
_QUICK_STEPS = (2e-3, 1e-3)
#: Exudyn option values other than the engine's defaults, each a family of its own.
_EXUDYN_VARIANTS = (("modified_newton", False), ("linear_solver", "dense"), ("reduced_integration", 1),
                    ("reduced_integration", 2))
#: The criterion the engine had before the increment criterion with the Jacobian at every step became its
#: default (docs/limits.md, "Newton's criterion"), and Exudyn's own absolute tolerance with it.
_FORCE = {"newton_residual": "force", "jacobian_update": "contraction"}
_EXUDYN_OWN = {**_FORCE, "newton_absolute_tolerance": 1e-10}
_INCREMENT = {"newton_residual": "increment", "jacobian_update": "contraction"}

EXUDYN = EngineProfile(
    bench=(step_family("exudyn GA", _EXUDYN_STEPS, _QUICK_STEPS),
           *(step_family(f"exudyn GA tol {tol:.0e}", _EXUDYN_STEPS, _QUICK_STEPS if tol == 1e-4 else (),
                         newton_tolerance=tol, variant=True) for tol in (1e-4, 1e-5, 1e-8)),
           *(step_family(f"exudyn GA {key}={value}", _EXUDYN_STEPS, _QUICK_STEPS, {key: value}, variant=True)
             for key, value in _EXUDYN_VARIANTS),
           step_family("exudyn RK44 penalty", (1e-5, 2e-5, 2.5e-5, 3.125e-5, 4e-5), (2e-5,), {"solver": "RK44"},
                       implicit=False),
           mesh_family("exudyn GA mesh", _ANCF_MESHES, _ANCF_QUICK_MESHES)),
    reference_family="exudyn GA",
    timing=Timing(overhead=True, baseline=True,
                  targets=(Target("overhead", "package run / bare SolveDynamic", 1.1),
                           Target("baseline", "baseline / package default at equal error", 1.5),
                           Target("scaling", "scaling exponent, exudyn", 1.0))),
    stress=(StressIntegrator("exudyn generalized-alpha rho 0.9"),
            StressIntegrator("exudyn generalized-alpha rho 1", {"spectral_radius": 1.0}),
            StressIntegrator("exudyn RK44 (penalty joints)", {"options": {"solver": "RK44"}}, explicit=True)),
    stiff_settings=(
        StressSetting("absolute tolerance 1e-10 (Exudyn's own)", 10, 2.5e-4, 1e-6, _EXUDYN_OWN),
        StressSetting("absolute tolerance 1e-10, Newton tolerance 1e-8", 10, 2.5e-4, 1e-8, _EXUDYN_OWN),
        StressSetting("absolute tolerance 1e-10, full Newton", 10, 2.5e-4, 1e-6,
                      {**_EXUDYN_OWN, "modified_newton": False}),
        StressSetting("scaled absolute tolerance", 10, 2.5e-4, 1e-6, _FORCE),
        StressSetting("scaled, full Newton", 10, 2.5e-4, 1e-6, {**_FORCE, "modified_newton": False}),
        StressSetting("scaled, Newton tolerance 1e-8, h 1e-4", 10, 1e-4, 1e-8, _FORCE),
        StressSetting("scaled, 160 elements", 160, 2.5e-4, 1e-6, _FORCE),
        StressSetting("increment criterion", 10, 2.5e-4, 1e-6, _INCREMENT),
        StressSetting("increment criterion, h 1e-4", 10, 1e-4, 1e-6, _INCREMENT),
        StressSetting("increment criterion, 160 elements", 160, 2.5e-4, 1e-6, _INCREMENT),
        StressSetting("increment, Jacobian every step (default)", 10, 2.5e-4, 1e-6),
        StressSetting("the default, 160 elements", 160, 2.5e-4, 1e-6)),
    tolerances={
        "pendulum": {"angle": Tolerance(absolute=5e-5), "tip_deflection": Tolerance(relative=0.015)},
        **{name: {"crank_angle": Tolerance(absolute=1e-4), "slider_x": Tolerance(absolute=1e-5),
                  "rod_midpoint_deflection": Tolerance(relative=0.005)}
           for name in ("slider-crank-eq46", "slider-crank-eq45")},
        "spin-up-beam": {"hub_angle": Tolerance(absolute=1e-8), "tip_deflection": Tolerance(relative=0.008),
                         "tip_axial_displacement": Tolerance(relative=0.009)},
        # with rigid parts: measured 1.96e-5 rad, 0.96 %; 1.0e-4 rad, 7.0e-4 rad/s, 0.48 %; 2.7e-5 rad,
        # 2.2e-6 m, 0.37 % (docs/rigid-bodies.md)
        "pendulum-tip-mass": {"angle": Tolerance(absolute=4e-5), "tip_deflection": Tolerance(relative=0.02)},
        "hub-beam": {"hub_angle": Tolerance(absolute=2e-4), "hub_rate": Tolerance(absolute=1.5e-3),
                     "tip_deflection": Tolerance(relative=0.01)},
        "slider-crank-eq45-slider-mass": {"crank_angle": Tolerance(absolute=6e-5), "slider_x": Tolerance(absolute=5e-6),
                                          "rod_midpoint_deflection": Tolerance(relative=0.008)}},
    line_style="-",
    continuum=True)

# ---------------------------------------------------------------- reference
#: ``solve_ivp`` methods and relative tolerances (full, quick); not BDF, which the engine refuses.
_IVP = (("Radau", (1e-3, 1e-4), (1e-3,)), ("LSODA", (1e-3,), ()))


def _ivp_points(rtols) -> tuple:
    """The points of a ``solve_ivp`` family at the relative tolerances ``rtols`` (absolute: 1e-3 of them)."""
    return tuple(BenchPoint(f"rtol={rtol:.0e}", None, (("atol", rtol * 1e-3), ("rtol", rtol))) for rtol in rtols)


REFERENCE = EngineProfile(
    bench=(step_family("reference GA", (2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4), _QUICK_STEPS),
           *(BenchFamily(f"reference {method}", _ivp_points(full), _ivp_points(quick), (("method", method),),
                         implicit=False) for method, full, quick in _IVP),
           mesh_family("reference GA mesh", _ANCF_MESHES, _ANCF_QUICK_MESHES)),
    reference_family="reference GA",
    timing=Timing(same_step_as="exudyn",
                  targets=(Target("same_step", "reference GA / Exudyn GA at the same step", 2.0),
                           Target("scaling", "scaling exponent, reference", 1.0))),
    stress=(StressIntegrator("reference generalized-alpha rho 0.9"),
            StressIntegrator("reference generalized-alpha rho 1", {"spectral_radius": 1.0})),
    line_style="--",
    continuum=True)

# ---------------------------------------------------------------- ffr
#: Geometric stiffening off: the paper's linear FFR.
_LINEAR = {"stiffening": "none"}


def _ffr_mesh_options(spec, elements: int) -> dict:
    """The FFR's modes on a mesh of ``elements`` elements: the specification's (its beams' fewest),
    at most the ``2 elements`` bending modes such a mesh has under a clamped frame (fewer on one to
    four elements, which the engine would otherwise reject as bad input)."""
    most = 2 * elements
    return {"modes": min([placed.beam.modes or most for placed in mechanism_of(spec).beams] + [most])}


def _more_modes(mechanism, options, factor: int = 2) -> tuple:
    """The FFR's discretisation ``factor`` times finer (an error estimate's, a benchmark point's): every
    beam's modes times ``factor`` (the options', else the beam's, else the engine's default), on
    ``factor`` times the elements so that the mesh its modes are computed on holds them."""
    from ..model.refine import refined
    from .ffr_engine.options import DEFAULT_MODES

    given = options.get("modes")
    modes = {p.name: (given.get(p.name) if isinstance(given, dict) else given) or p.beam.modes or DEFAULT_MODES
             for p in mechanism.beams}
    return refined(mechanism, factor), {**options, "modes": {name: factor * n for name, n in modes.items()}}


# The FFR lacks the ANCF mesh's high axial and bending frequencies, so its ladder reaches larger steps.
# Tolerances: with its default options (the paper's modes, geometric stiffening); its axially rigid beams
# have the foreshortening of the spin-up beam's tip but not its centrifugal stretch.
FFR = EngineProfile(
    bench=(step_family("ffr GA", (1e-2, 5e-3, 2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4), (1e-2, 2e-3)),
           step_family("ffr GA stiffening=none", (1e-2, 1e-3, 2.5e-4), (2e-3,), _LINEAR),
           mesh_family("ffr GA modes", {2: (1e-2, 2e-3, 5e-4)}, {2: (2e-3,)})),   # twice the modes
    reference_family="ffr GA",
    timing=Timing(same_step_as="exudyn"),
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
                                          "rod_midpoint_deflection": Tolerance(relative=0.021)}},
    mesh_options=_ffr_mesh_options,
    refine=_more_modes,
    line_style="-.",
    notes=("ffr GA stiffening=none (the paper's linear FFR) is measured against the FFR reference of the "
           "default options (geometric stiffening), as Exudyn's option variants against Exudyn's: its error "
           "includes the model difference between the two, which does not shrink with the step",
           "ffr in engines_same_step (ffr_ratio: FFR / Exudyn solve time at the same step, hence per step) and "
           "in scaling (the pendulum's 10 modes at every element count) is reported without a target"))
