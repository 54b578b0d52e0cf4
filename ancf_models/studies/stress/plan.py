"""What the stress studies vary: the ladders of :class:`Plan` and the fixed settings.

Plain data only.  The models are the named cases of
:mod:`ancf_models.problems.cases` (``case("pendulum").spec``, ...), varied
field by field where a study needs it (:func:`variant`).
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import field

from ...engines import engine_profile
from ...model.values import Value
from ...problems.cases import case


class Integrator(Value):
    """An engine with fixed settings (``simulate`` keywords) and the step ladder it is tried on:
    :attr:`Plan.explicit_steps` when ``explicit``, else :attr:`Plan.steps`."""

    engine: str
    label: str
    settings: dict = field(default_factory=dict)
    explicit: bool = False


def integrators(engines) -> tuple:
    """The integrators of the step study on ``engines`` (names), in that order: each engine's
    :attr:`~ancf_models.engines.profile.EngineProfile.stress` (ValueError for an engine without a profile)."""
    return tuple(Integrator(engine, i.label, dict(i.settings), i.explicit)
                 for engine in engines for i in engine_profile(engine).stress)


#: Largest error (in each model's primary output: rad, m) that counts as accurate in the step study.
STEP_TOLERANCES = {"pendulum": ("angle", 1e-3), "slider-crank-eq46": ("slider_x", 1e-4)}


class Plan(Value):
    """The sizes of every study (times and steps in s, moduli in N/m^2, moments in N m,
    angles in rad): :data:`FULL` for the command, :data:`QUICK` for tests."""

    steps: tuple                # implicit step ladder (s), finest first
    explicit_steps: tuple       # explicit step ladder (s), finest first
    step_sample: float          # sample interval of the step study (s); every step divides it
    pendulum_t_end: float
    crank_t_end: float          # > 0.7 s: the eq. 46 jump lies inside
    elements: tuple
    youngs_moduli: tuple
    stiffness_steps: tuple
    stiff_moduli: tuple         # Exudyn settings study
    energy_t_end: float
    long_t_end: float
    long_steps: tuple
    dead_centre_moments: tuple
    dead_start_t_end: float     # short enough for the response to stay linear in the moment
    initial_angles: tuple


FULL = Plan(steps=(1e-4, 2e-4, 5e-4, 1e-3, 2e-3, 5e-3, 1e-2, 2e-2, 5e-2, 1e-1),
            explicit_steps=(1e-5, 2e-5, 2.5e-5, 5e-5, 1e-4),
            step_sample=0.1, pendulum_t_end=1.0, crank_t_end=2.0,
            elements=(1, 2, 3, 5, 10, 20, 40, 80, 160),
            youngs_moduli=tuple(10.0**k for k in range(5, 14)), stiffness_steps=(1e-3, 2.5e-4),
            stiff_moduli=(1e12, 1e13, 1e14, 1e15),
            energy_t_end=20.0, long_t_end=4.0, long_steps=(1e-3, 5e-4),
            dead_centre_moments=(1e-6, 1e-4, 1e-2), dead_start_t_end=0.3,
            initial_angles=(-math.pi / 2, -math.pi / 3, -math.pi / 6, 0.0, math.pi / 6, math.pi / 3, math.pi / 2))

QUICK = Plan(steps=(2e-3, 5e-3, 1e-2, 5e-2), explicit_steps=(2.5e-5, 1e-4), step_sample=0.1,
             pendulum_t_end=0.1, crank_t_end=1.0, elements=(1, 4), youngs_moduli=(1e5, 1e13),
             stiffness_steps=(1e-3,), stiff_moduli=(1e13,), energy_t_end=0.2, long_t_end=0.2,
             long_steps=(2e-3, 1e-3), dead_centre_moments=(1e-4, 1e-2), dead_start_t_end=0.1,
             initial_angles=(-math.pi / 2, 0.5))

#: Sample interval (s) of the energy, long and dead-centre runs.
LONG_SAMPLE = 1e-2
#: Crank angle difference (rad) at which two runs of the slider-crank count as parted.
PARTED = 1e-2
#: Spectral radii rho_inf of the energy study.
ENERGY_RADII = (1.0, 0.9)


def element_options(engine: str, elements: int) -> dict:
    """Engine options of the elements study's pendulum with ``elements`` elements: the engine profile's
    :attr:`~ancf_models.engines.profile.EngineProfile.mesh_options` for that mesh (e.g. the FFR's modes,
    capped at what one or two elements have)."""
    return engine_profile(engine).mesh_options(variant("pendulum", elements=elements), elements)


def variant(name: str, **fields):
    """The specification of the named case ``name`` with ``fields`` changed (e.g. ``elements=4``)."""
    return dataclasses.replace(case(name).spec, **fields)


#: The step study's models: named case -> (specification, its end time (s) in a Plan).
STEP_MODELS = {"pendulum": (case("pendulum").spec, lambda plan: plan.pendulum_t_end),
               "slider-crank-eq46": (case("slider-crank-eq46").spec, lambda plan: plan.crank_t_end)}

#: Runs of the determinism check: named case -> (specification, simulate keywords).
DETERMINISM_RUNS = {"pendulum": (case("pendulum").spec, {"t_end": 0.2}),
                    "slider-crank-eq46": (case("slider-crank-eq46").spec, {"t_end": 1.0, "sample": 0.01})}

#: The model of the long runs and of the dead-centre starts: the slider-crank under eq. 45.
LONG_MODEL = "slider-crank-eq45"
