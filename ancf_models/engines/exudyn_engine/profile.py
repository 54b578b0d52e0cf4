"""The Exudyn engine's profile (:class:`~ancf_models.engines.profile.EngineProfile`): what a study or
a report needs of it.  The step ladders, the solver variants and the targets' limits were chosen from
the measurements in docs/performance.md (bench) and docs/limits.md (stress); the tolerances are about
twice the differences from the reference engine measured at
:data:`~ancf_models.problems.cases.VALIDATION_STEP` (docs/validation.md).
"""
from __future__ import annotations

from pathlib import Path

from ...problems.cases import Tolerance
from ..profile import (
    ANCF_MESHES,
    ANCF_QUICK_MESHES,
    QUICK_STEPS,
    EngineProfile,
    StressIntegrator,
    StressSetting,
    Target,
    Timing,
    mesh_family,
    step_family,
)

#: Exudyn's generalized-alpha steps (s) of the default family and its variants (quick: :data:`~..profile.QUICK_STEPS`).
_EXUDYN_STEPS = (2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4, 6.25e-5)
#: Exudyn option values other than the engine's defaults, each a family of its own.
_EXUDYN_VARIANTS = (("modified_newton", False), ("linear_solver", "dense"), ("reduced_integration", 1),
                    ("reduced_integration", 2))
#: Exudyn's own criterion (the engine's default before the increment criterion with the Jacobian at every
#: step; now what the default "auto" picks on soft beams at moderate steps, docs/limits.md, "Newton's
#: criterion"), and Exudyn's own absolute tolerance with it.  On the very stiff beams of ``stiff_settings``
#: (E >= 1e12 N/m^2) "auto" is always the increment criterion with the Jacobian at every step, so the
#: rows with no options are that criterion.
_FORCE = {"newton_residual": "force", "jacobian_update": "contraction"}
_EXUDYN_OWN = {**_FORCE, "newton_absolute_tolerance": 1e-10}
_INCREMENT = {"newton_residual": "increment", "jacobian_update": "contraction"}

PROFILE = EngineProfile(
    bench=(step_family("exudyn GA", _EXUDYN_STEPS, QUICK_STEPS),
           *(step_family(f"exudyn GA tol {tol:.0e}", _EXUDYN_STEPS, QUICK_STEPS if tol == 1e-4 else (),
                         newton_tolerance=tol, variant=True) for tol in (1e-4, 1e-5, 1e-8)),
           *(step_family(f"exudyn GA {key}={value}", _EXUDYN_STEPS, QUICK_STEPS, {key: value}, variant=True)
             for key, value in _EXUDYN_VARIANTS),
           step_family("exudyn RK44 penalty", (1e-5, 2e-5, 2.5e-5, 3.125e-5, 4e-5), (2e-5,), {"solver": "RK44"},
                       implicit=False),
           mesh_family("exudyn GA mesh", ANCF_MESHES, ANCF_QUICK_MESHES)),
    reference_family="exudyn GA",
    display_name="Exudyn",
    timing=Timing(overhead=True, baseline=str(Path(__file__).with_name("baseline.py")),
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
                                          "rod_midpoint_deflection": Tolerance(relative=0.008)},
        # measured 1.8e-2 rad, 1.3 % and 1.6 % of the peaks: the paper's element converges at about first
        # order in the mesh on this very flexible beam (docs/accuracy.md)
        "flexible-pendulum": {"angle": Tolerance(absolute=3.5e-2), "tip_x": Tolerance(relative=0.026),
                              "tip_y": Tolerance(relative=0.031)},
        # measured 3.7 % and 5.4 % of the peaks at 16 elements: the paper's element does not converge to the
        # exact circle (Exudyn's is 1.0e-4 m from it, docs/accuracy.md)
        "roll-up": {"tip_x_displacement": Tolerance(relative=0.074), "tip_y_displacement": Tolerance(relative=0.11)}},
    line_style="-",
    continuum=True)

