"""What each stress study runs: ``*_cases(plan, engines) -> [(meta, Case), ...]``.

``meta`` is a plain dict of what the case varies (engine, step, modulus, ...);
the summaries of :mod:`ancf_models.studies.stress.analyse` group the outcomes by it.  A case whose meta
has ``in_process`` runs in this process instead of the pool.
"""
from __future__ import annotations

from ...engines import engine_profile, get_engine
from ...model.specification import mechanism_of
from ...settings import DEFAULT_STEP
from ..sweeps import Case
from .plan import (
    DETERMINISM_RUNS,
    ENERGY_RADII,
    LONG_MODEL,
    LONG_SAMPLE,
    STEP_MODELS,
    Plan,
    element_options,
    integrators,
    variant,
)


def _case(study: str, spec, engine: str, label: str, **settings) -> Case:
    """A Case of ``spec`` on ``engine`` with ``simulate`` keywords ``settings``, labelled ``study: label``."""
    return Case(spec, engine, settings, label=f"{study}: {label}")


def _options(options: dict) -> dict:
    """``simulate`` keywords giving the engine ``options``: none when there are none (the defaults)."""
    return {"options": dict(options)} if options else {}


def step_cases(plan: Plan, engines) -> list:
    """Every step model on every integrator of ``engines``, over its step ladder."""
    items = []
    for model, (spec, t_end) in STEP_MODELS.items():
        for integ in integrators(engines):
            for h in (plan.explicit_steps if integ.explicit else plan.steps):
                meta = {"model": model, "integrator": integ.label, "step": h}
                items.append((meta, _case("step", spec, integ.engine, f"{model} {integ.label} h={h:g}",
                                          t_end=t_end(plan), step=h, sample=plan.step_sample,
                                          **integ.settings)))
    return items


def element_cases(plan: Plan, engines) -> list:
    """The pendulum with each of ``plan.elements`` elements at the default step, per engine, with the
    engine options of :func:`.plan.element_options` (the FFR's modes, capped on coarse meshes)."""
    return [({"engine": e, "elements": n, "options": element_options(e, n)},
             _case("elements", variant("pendulum", elements=n), e, f"{e} {n} elements", t_end=plan.pendulum_t_end,
                   sample=plan.step_sample, **_options(element_options(e, n))))
            for e in engines for n in plan.elements]


def stiffness_cases(plan: Plan, engines) -> list:
    """The pendulum with each Young's modulus (N/m^2) at each step (s), per engine."""
    return [({"engine": e, "step": h, "youngs_modulus": E},
             _case("stiffness", variant("pendulum", youngs_modulus=E), e, f"{e} E={E:g} h={h:g}",
                   t_end=plan.pendulum_t_end, step=h, sample=plan.step_sample))
            for e in engines for h in plan.stiffness_steps for E in plan.youngs_moduli]


def stiff_settings_cases(plan: Plan, engines) -> list:
    """The very stiff pendulums on each setting of the engines' profiles
    (:attr:`~ancf_models.engines.profile.EngineProfile.stiff_settings`; none where a profile has none)."""
    return [({"engine": e, "youngs_modulus": E, "settings": s.label, "elements": s.elements, "step": s.step,
              "newton_tolerance": s.newton_tolerance, "options": dict(s.options)},
             _case("stiff settings", variant("pendulum", youngs_modulus=E, elements=s.elements), e,
                   f"E={E:g} {s.label}", t_end=plan.pendulum_t_end, step=s.step, sample=plan.step_sample,
                   newton_tolerance=s.newton_tolerance, options=dict(s.options)))
            for e in engines for E in plan.stiff_moduli for s in engine_profile(e).stiff_settings]


def energy_cases(plan: Plan, engines) -> list:
    """The undamped pendulum with nodal velocities at each of :data:`ENERGY_RADII`, on those of
    ``engines`` that report velocities, each with the engine's ``conservative_options`` (the
    options under which its undamped equations conserve energy: the linear FFR, whose constant
    modal stiffness has an energy, unlike the FFR's default geometric stiffness)."""
    return [({"engine": e, "spectral_radius": rho, "options": dict(get_engine(e).conservative_options)},
             _case("energy", variant("pendulum"), e, f"{e} rho={rho:g} {plan.energy_t_end:g} s",
                   t_end=plan.energy_t_end, sample=LONG_SAMPLE, spectral_radius=rho, velocities=True,
                   **_options(get_engine(e).conservative_options)))
            for e in engines if get_engine(e).reports_velocities for rho in ENERGY_RADII]


def long_cases(plan: Plan, engines) -> list:
    """The slider-crank under eq. 45 for ``plan.long_t_end`` at each of ``plan.long_steps``, per engine."""
    return [({"engine": e, "step": h}, _case("long slider-crank", variant(LONG_MODEL), e, f"{e} eq45 h={h:g}",
                                             t_end=plan.long_t_end, step=h, sample=LONG_SAMPLE))
            for e in engines for h in plan.long_steps]


def dead_start_cases(plan: Plan, engines) -> list:
    """Starts from the initial dead centre under each moment amplitude (N m), per engine."""
    return [({"engine": e, "moment_amplitude": m},
             _case("dead centre", variant(LONG_MODEL, moment_amplitude=m), e, f"{e} M0={m:g}",
                   t_end=plan.dead_start_t_end, sample=LONG_SAMPLE))
            for e in engines for m in plan.dead_centre_moments]


def initial_angle_cases(plan: Plan, engines) -> list:
    """Pendulums released from rest at each of ``plan.initial_angles`` (rad), per engine."""
    return [({"engine": e, "initial_angle": a},
             _case("initial angle", variant("pendulum", initial_angle=a), e, f"{e} {a:+.4f} rad",
                   t_end=plan.pendulum_t_end, sample=plan.step_sample))
            for e in engines for a in plan.initial_angles]


def determinism_cases(plan: Plan, engines) -> list:
    """Each of :data:`DETERMINISM_RUNS` twice in the pool (copies 0, 1) and once in this process
    (copy ``"here"``), per engine."""
    return [({"engine": e, "model": name, "copy": k, "in_process": k == "here"},
             _case("determinism", spec, e, f"{e} {name} #{k}", **settings))
            for e in engines for name, (spec, settings) in DETERMINISM_RUNS.items() for k in (0, 1, "here")]


def cost(case: Case) -> float:
    """Steps times elements: a rough measure of a case's run time (a case without an end time of its
    own or its specification's counts as one second)."""
    t_end = case.settings.get("t_end", case.spec.default_t_end or 1.0)
    elements = sum(b.beam.elements for b in mechanism_of(case.spec).beams)
    return t_end / case.settings.get("step", DEFAULT_STEP) * elements
