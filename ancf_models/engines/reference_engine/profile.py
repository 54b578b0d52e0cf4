"""The reference engine's profile (:class:`~ancf_models.engines.profile.EngineProfile`): what a study
or a report needs of it (docs/performance.md, docs/limits.md).  It is what the other engines are
validated against, so it has no tolerances of its own.
"""
from __future__ import annotations

from ..profile import (
    ANCF_MESHES,
    ANCF_QUICK_MESHES,
    QUICK_STEPS,
    BenchFamily,
    BenchPoint,
    EngineProfile,
    StressIntegrator,
    Target,
    Timing,
    mesh_family,
    step_family,
)

#: ``solve_ivp`` methods and relative tolerances (full, quick); not BDF, which the engine refuses.
_IVP = (("Radau", (1e-3, 1e-4), (1e-3,)), ("LSODA", (1e-3,), ()))


#: The converged solutions' adaptive integrator (docs/accuracy.md): explicit, eighth order, error-controlled.
ADAPTIVE_METHOD = "DOP853"
#: Its absolute tolerance per unit of its relative one (coordinates in m and 1, velocities in m/s and 1/s).
ADAPTIVE_ATOL = 1e-3


def adaptive_options(rtol: float) -> dict:
    """The engine options of a run integrated by :data:`ADAPTIVE_METHOD` to the relative tolerance ``rtol``
    (absolute: :data:`ADAPTIVE_ATOL` times it)."""
    return {"method": ADAPTIVE_METHOD, "rtol": rtol, "atol": rtol * ADAPTIVE_ATOL}


def _ivp_points(rtols) -> tuple:
    """The points of a ``solve_ivp`` family at the relative tolerances ``rtols`` (absolute: 1e-3 of them)."""
    return tuple(BenchPoint(f"rtol={rtol:.0e}", None, (("atol", rtol * 1e-3), ("rtol", rtol))) for rtol in rtols)


PROFILE = EngineProfile(
    bench=(step_family("reference GA", (2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4), QUICK_STEPS),
           *(BenchFamily(f"reference {method}", _ivp_points(full), _ivp_points(quick), (("method", method),),
                         implicit=False) for method, full, quick in _IVP),
           mesh_family("reference GA mesh", ANCF_MESHES, ANCF_QUICK_MESHES)),
    reference_family="reference GA",
    timing=Timing(same_step_as="exudyn",
                  targets=(Target("same_step", "reference GA / Exudyn GA at the same step", 1.2),
                           Target("scaling", "scaling exponent, reference", 1.0))),
    stress=(StressIntegrator("reference generalized-alpha rho 0.9"),
            StressIntegrator("reference generalized-alpha rho 1", {"spectral_radius": 1.0})),
    line_style="--",
    continuum=True,
    adaptive=adaptive_options)

