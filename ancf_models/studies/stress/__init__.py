"""Stress tests: where each engine stops working, measured and drawn.

``python -m ancf_models stress [--out DIR] [--quick] [--engine NAME ...]``
runs the studies below on every engine that loads, through
:func:`ancf_models.sweeps.run_cases` (a process pool), and writes
``stress.json`` (every number) and one PNG per study into DIR (default
``stress/``).  Here a failed run is data, not an error: each case records
whether it ran to the end and, if not, the time reached and the cause of its
:class:`~ancf_models.errors.SimulationError`.

Studies (:data:`FULL`; ``--quick`` runs the same code on tiny ladders):

- ``step``: for each engine and integrator (:data:`INTEGRATORS`), a ladder of
  steps on the pendulum (1 s) and the slider-crank with eq. 46 (2 s); the
  error of each step is its largest difference from the finest step of the
  same integrator; reported: the largest step that runs, its error, and the
  largest step whose error is within :data:`STEP_TOLERANCES`.
- ``jump``: the eq. 46 runs of ``step`` split at t_c: errors before and after
  the jump and their observed orders.
- ``elements``: the pendulum with 1 to 160 elements at the default step.
- ``stiffness``: the pendulum with E = 1e5 (very soft, large deformation) to
  1e13 N/m^2 (nearly rigid) against the rigid pendulum; ``stiff_settings``:
  Exudyn settings at E = 1e12 to 1e15 (absolute tolerance, Newton residual
  or increment criterion, full Newton, 10 or 160 elements).
- ``energy``: the undamped pendulum for 20 s with rho_inf = 1 and 0.9:
  kinetic + strain + gravity energy against time (:func:`energies`), on
  the engines that report nodal velocities.
- ``long_slider_crank``: eq. 45 through several revolutions at two steps.
- ``dead_centres``: the dead-centre passages of that run;
  ``dead_centre_starts``: starts from the initial dead centre under moments
  from 1e-6 to 1e-2 N m.
- ``initial_angle``: pendulums released at -pi/2 .. pi/2 against the rigid
  pendulum.
- ``determinism``: the same run twice in the pool and once here, compared
  bit for bit.

Energy needs nodal velocities: engines report them when ``simulate(...,
velocities=True)`` asks (``result.info["velocities"]``).  The strain energy
is each engine's own: an engine may offer ``strain_energy(mechanism,
coordinates, options)``; otherwise :data:`STRAIN_ENERGY` holds it by engine
name (Exudyn's cable: :func:`cable_strain_energy`; the paper's eq. 12:
:func:`paper_strain_energy`).
"""
from __future__ import annotations

import dataclasses
import json
import math
import os
import sys
import time
from dataclasses import dataclass, field

import numpy as np

from ...model import checks
from ...reports.files import atomic_path
from ...engines import ENGINES, get_engine
from ...errors import SimulationError
from ...model.mechanism import Mechanism
from ...model.refs import NodeRef
from ...problems.exact import rigid_pendulum_angle
from ...problems.paper import Pendulum, SliderCrank
from ...settings import DEFAULT_STEP
from ..sweeps import Case, local_pool, run_case, run_cases


# ================================================================ energy
def _rule(name: str, points: int) -> tuple:
    """Quadrature on [0, 1]: abscissae and weights summing to 1 ("gauss" or "lobatto" with 3 points)."""
    if name == "lobatto":
        return np.array([0.0, 0.5, 1.0]), np.array([1.0, 4.0, 1.0]) / 6.0
    x, w = np.polynomial.legendre.leggauss(points)
    return 0.5 * (x + 1.0), 0.5 * w


def _shape(xi: float, derivative: int) -> tuple:
    """The Hermite functions of eq. 2 at ``xi``, or their first or second derivative in ``xi``."""
    return {0: (1 - 3 * xi**2 + 2 * xi**3, xi - 2 * xi**2 + xi**3, 3 * xi**2 - 2 * xi**3, xi**3 - xi**2),
            1: (6 * xi**2 - 6 * xi, 1 - 4 * xi + 3 * xi**2, 6 * xi - 6 * xi**2, 3 * xi**2 - 2 * xi),
            2: (12 * xi - 6, 6 * xi - 4, 6 - 12 * xi, 6 * xi - 2)}[derivative]


def _along(e: np.ndarray, xi: float, length: float, derivative: int = 0) -> np.ndarray:
    """r, r' or r'' (``derivative`` 0, 1, 2 in the arc length) at ``xi`` of elements ``e``.

    ``e``: element coordinates ``[r_O, r_O', r_A, r_A']``, shape (..., 8); the
    result has shape (..., 2).  Applied to velocities it gives velocities.
    """
    h1, h2, h3, h4 = _shape(xi, derivative)
    r = h1 * e[..., 0:2] + length * h2 * e[..., 2:4] + h3 * e[..., 4:6] + length * h4 * e[..., 6:8]
    return r / length**derivative


def _elements(mech: Mechanism, table: dict, beam) -> np.ndarray:
    """Element coordinates (samples, elements, 8) of ``beam`` from per-node rows in ``table``."""
    nodes = np.stack([table[NodeRef(beam.name, i)] for i in range(beam.beam.elements + 1)], axis=1)
    return np.concatenate([nodes[:, :-1], nodes[:, 1:]], axis=2)


def _integrate(mech: Mechanism, table: dict, density, rule=("gauss", 4)) -> np.ndarray:
    """Sum over beams and elements of ``l * sum_ip w_ip * density(beam, e, xi, l)`` per sample."""
    xs, ws = _rule(*rule)
    total = 0.0
    for placed in mech.beams:
        e, l = _elements(mech, table, placed), placed.beam.element_length
        total = total + l * sum(w * density(placed.beam, e, x, l) for x, w in zip(xs, ws)).sum(axis=1)
    return total


def kinetic_energy(mech: Mechanism, velocities: dict) -> np.ndarray:
    """Kinetic energy (J) per sample: 1/2 integral of rho a |r_dot|^2 (exact: 4 Gauss points)."""
    return _integrate(mech, velocities, lambda b, v, x, l: 0.5 * b.mass_per_length
                      * np.sum(_along(v, x, l) ** 2, axis=-1))


def gravity_energy(mech: Mechanism, coordinates: dict) -> np.ndarray:
    """Potential energy (J) of gravity per sample: -integral of rho a g . r (zero at y = 0 for g along -y)."""
    g = np.asarray(mech.gravity)
    return _integrate(mech, coordinates, lambda b, e, x, l: -b.mass_per_length * (_along(e, x, l) @ g))


#: Exudyn's ObjectANCFCable2D quadrature by ``useReducedOrderIntegration``:
#: (axial rule, bending rule), from its documentation.
CABLE_RULES = {0: (("gauss", 5), ("gauss", 3)), 1: (("gauss", 4), ("gauss", 2)), 2: (("lobatto", 3), ("gauss", 2))}


def cable_strain_energy(mech: Mechanism, coordinates: dict, options=None) -> np.ndarray:
    """Strain energy (J) per sample of Exudyn's ``ObjectANCFCable2D`` (Gerstmayr & Irschik 2008).

    ``1/2 integral E a eps^2 + E I K^2`` with ``eps = |r'| - 1`` and
    ``K = e3 . (r' x r'') / |r'|^2``, on the element's own quadrature
    (:data:`CABLE_RULES`, by the engine option ``reduced_integration``), so
    that its gradient is the element's elastic force.
    """
    axial_rule, bending_rule = CABLE_RULES[(options or {}).get("reduced_integration", 0)]

    def axial(beam, e, x, l):
        return 0.5 * beam.axial_stiffness * (np.linalg.norm(_along(e, x, l, 1), axis=-1) - 1.0) ** 2

    def bending(beam, e, x, l):
        d1, d2 = _along(e, x, l, 1), _along(e, x, l, 2)
        curvature = (d1[..., 0] * d2[..., 1] - d1[..., 1] * d2[..., 0]) / np.sum(d1**2, axis=-1)
        return 0.5 * beam.bending_stiffness * curvature**2

    return _integrate(mech, coordinates, axial, axial_rule) + _integrate(mech, coordinates, bending, bending_rule)


def paper_strain_energy(mech: Mechanism, coordinates: dict, options=None) -> np.ndarray:
    """Strain energy (J) per sample of the paper's element, eq. 12 (linear strains in the chord frame),
    from the reference solver's own :class:`reference_solver.element.ElasticElements`."""
    from reference_solver.element import ElasticElements

    total = 0.0
    for placed in mech.beams:
        beam = placed.beam
        elastic = ElasticElements(axial_stiffness=beam.axial_stiffness, bending_stiffness=beam.bending_stiffness,
                                  length=beam.element_length, count=beam.elements)
        e = _elements(mech, coordinates, placed)
        total = total + np.array([elastic.energy(np.ascontiguousarray(sample)).sum() for sample in e])
    return total


#: Strain energy of each engine's element, for engines without a ``strain_energy`` method.
STRAIN_ENERGY = {"exudyn": cable_strain_energy, "reference": paper_strain_energy}


def strain_energy_of(engine: str):
    """The strain-energy function ``f(mechanism, coordinates, options)`` of ``engine``."""
    method = getattr(get_engine(engine), "strain_energy", None)
    if method is not None:
        return method
    if engine not in STRAIN_ENERGY:
        raise ValueError(f"no strain energy known for engine {engine!r}")
    return STRAIN_ENERGY[engine]


def energies(mech: Mechanism, result, options=None) -> dict:
    """Kinetic, strain, gravity and total energy (J) per sample of a ``velocities=True`` result."""
    if "velocities" not in result.info:
        raise ValueError("energies need a result of simulate(..., velocities=True)")
    parts = {"kinetic": kinetic_energy(mech, result.info["velocities"]),
             "strain": strain_energy_of(result.engine)(mech, result.coordinates, options),
             "gravity": gravity_energy(mech, result.coordinates)}
    parts["total"] = parts["kinetic"] + parts["strain"] + parts["gravity"]
    return parts


def energy_drift(parts: dict) -> float:
    """Largest |E(t) - E(0)| relative to the largest kinetic energy of the run."""
    return float(np.abs(parts["total"] - parts["total"][0]).max() / parts["kinetic"].max())


# ================================================================ running cases that may fail
@dataclass
class Outcome:
    """What became of one case: its ``result``, or the SimulationError's ``time`` and ``cause``."""

    result: object = None
    time: float | None = None
    cause: str | None = None
    wall: float = 0.0

    @property
    def ok(self) -> bool:
        return self.result is not None

    def record(self, measure=None, **fields) -> dict:
        """A JSON record: ``fields``, ran or failed (when, why), effort, and, when it ran,
        ``measure(result)`` (a dict of metrics)."""
        r = self.result
        row = {**fields, "ok": self.ok, "time_reached": self.time, "cause": self.cause, "wall_s": round(self.wall, 3)}
        if r is not None:
            row.update(steps=r.steps, newton_iterations=r.newton_iterations, solve_s=round(r.solve_time, 3))
            if measure is not None:
                row.update(measure(r))
        return row


def _attempt(function, case) -> Outcome:
    """Run ``function(case)``; a SimulationError becomes a failed Outcome (picklable)."""
    start = time.perf_counter()
    try:
        result = function(case)
    except SimulationError as error:
        return Outcome(None, error.time, error.cause, time.perf_counter() - start)
    return Outcome(result, None, None, time.perf_counter() - start)


class _Tolerant:
    """An Executor adapter whose futures hold an :class:`Outcome` instead of raising SimulationError."""

    def __init__(self, executor):
        self.executor = executor

    def submit(self, function, *args):
        return self.executor.submit(_attempt, function, *args)


def run_tolerant(cases, executor=None, progress=None) -> list:
    """:func:`~ancf_models.sweeps.run_cases` where a failed simulation is an Outcome, not an exception.

    ``executor``: None for a local process pool; ValueError still propagates.
    """
    cases = list(cases)
    if executor is None:
        with local_pool(len(cases)) as pool:
            return run_cases(cases, _Tolerant(pool), progress)
    return run_cases(cases, _Tolerant(executor), progress)


def available_engines(names=None) -> tuple:
    """``(engines that load, {engine: why not})`` among ``names`` (default: every registered engine)."""
    ok, skipped = [], {}
    for name in names or ENGINES:
        try:
            get_engine(name)
        except ImportError as error:
            skipped[name] = f"{type(error).__name__}: {error}"
        else:
            ok.append(name)
    return tuple(ok), skipped


# ================================================================ what the studies run
@dataclass(frozen=True)
class Integrator:
    """An engine with fixed settings (``simulate`` keywords) and the step ladder it is tried on."""

    engine: str
    label: str
    settings: dict = field(default_factory=dict)
    explicit: bool = False


#: Every engine's integrators for the step study.
INTEGRATORS = (
    Integrator("exudyn", "exudyn generalized-alpha rho 0.9"),
    Integrator("exudyn", "exudyn generalized-alpha rho 1", {"spectral_radius": 1.0}),
    Integrator("exudyn", "exudyn RK44 (penalty joints)", {"options": {"solver": "RK44"}}, explicit=True),
    Integrator("reference", "reference generalized-alpha rho 0.9"),
    Integrator("reference", "reference generalized-alpha rho 1", {"spectral_radius": 1.0}),
)

#: Largest error (in each model's primary output) that counts as accurate in the step study.
STEP_TOLERANCES = {"pendulum": ("angle", 1e-3), "slider-crank-eq46": ("slider_x", 1e-4)}


@dataclass(frozen=True)
class Plan:
    """The sizes of every study: :data:`FULL` for the command, :data:`QUICK` for tests."""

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
             long_steps=(2e-3, 1e-3), dead_centre_moments=(1e-4, 1e-2), dead_start_t_end=0.1, initial_angles=(-math.pi / 2, 0.5))

#: Sample interval (s) of the long runs.
LONG_SAMPLE = 1e-2
#: Crank angle difference (rad) at which two runs of the slider-crank count as parted.
PARTED = 1e-2


# ================================================================ helpers of the studies
def _rigid_error(spec: Pendulum, result) -> float:
    """Largest |angle - rigid pendulum angle| (rad) of a pendulum result."""
    rigid = rigid_pendulum_angle(result.times, spec.length, spec.gravity, spec.initial_angle)
    return float(np.abs(result["angle"] - rigid).max())


def _max_diff(a, b) -> float:
    return float(np.abs(np.asarray(a) - np.asarray(b)).max())


def _same(a, b) -> bool:
    """Bit-identical times, outputs and nodal coordinates."""
    return (np.array_equal(a.times, b.times) and a.outputs.keys() == b.outputs.keys()
            and all(np.array_equal(a[n], b[n]) for n in a.outputs)
            and all(np.array_equal(a.coordinates[k], b.coordinates[k]) for k in a.coordinates))


def _order(h1, e1, h2, e2):
    """Observed order of convergence between (h1, e1) and (h2, e2), None unless both errors are > 0."""
    if not (e1 and e2) or e1 <= 0 or e2 <= 0:
        return None
    return math.log(e2 / e1) / math.log(h2 / h1)


def _by(items, *keys) -> dict:
    """Group ``(meta, outcome)`` items by the values of ``keys`` in their meta (insertion order)."""
    groups = {}
    for meta, outcome in items:
        groups.setdefault(tuple(meta[k] for k in keys), []).append((meta, outcome))
    return groups


def _subsample(times, values, most: int = 401) -> dict:
    every = max(1, int(math.ceil(len(times) / most)))
    return {"time": [float(t) for t in times[::every]], "value": [float(v) for v in values[::every]]}


def _case(study: str, spec, engine: str, label: str, **settings):
    return Case(spec, engine, settings, label=f"{study}: {label}")


def _integrators(engines) -> tuple:
    return tuple(i for i in INTEGRATORS if i.engine in engines)


#: The step study's models: name -> (specification, end-time field of the Plan).
STEP_MODELS = {"pendulum": (Pendulum(), "pendulum_t_end"), "slider-crank-eq46": (SliderCrank(moment="eq46"), "crank_t_end")}


# ================================================================ the studies
def step_cases(plan: Plan, engines) -> list:
    items = []
    for model, (spec, t_end_field) in STEP_MODELS.items():
        for integ in _integrators(engines):
            for h in (plan.explicit_steps if integ.explicit else plan.steps):
                meta = {"model": model, "integrator": integ.label, "step": h}
                items.append((meta, _case("step", spec, integ.engine, f"{model} {integ.label} h={h:g}",
                                          t_end=getattr(plan, t_end_field), step=h, sample=plan.step_sample,
                                          **integ.settings)))
    return items


def step_summary(plan: Plan, items) -> dict:
    """Per model and integrator: each step's record and error, the largest step that runs, and so on."""
    out = {}
    for (model, label), runs in _by(items, "model", "integrator").items():
        runs = sorted(runs, key=lambda item: item[0]["step"])
        primary, tolerance = STEP_TOLERANCES[model]
        reference = runs[0][1].result
        rows = []
        for meta, o in runs:
            errors = None
            if o.ok and reference is not None and o.result is not reference:
                errors = {n: _max_diff(o.result[n], reference[n]) for n in reference.outputs}
            rows.append(o.record(step=meta["step"], errors=errors, reference=o.result is reference))
        ran = [r for r in rows if r["ok"]]
        accurate = [r for r in ran if r["reference"] or (r["errors"] and r["errors"][primary] <= tolerance)]
        largest = max(ran, key=lambda r: r["step"]) if ran else None
        out.setdefault(model, {})[label] = {
            "primary_output": primary, "tolerance": tolerance, "reference_step": runs[0][0]["step"],
            "largest_step_that_runs": largest and largest["step"],
            "error_there": largest and largest["errors"] and largest["errors"][primary],
            "largest_accurate_step": max((r["step"] for r in accurate), default=None),
            "failing_steps": [{"step": r["step"], "time_reached": r["time_reached"], "cause": r["cause"]}
                              for r in rows if not r["ok"]],
            "runs": rows}
    return out


def jump_summary(plan: Plan, items) -> dict:
    """The eq. 46 runs of the step study, split at t_c: errors before and after the jump, orders."""
    out = {}
    t_c = STEP_MODELS["slider-crank-eq46"][0].moment_cutoff
    for (model, label), runs in _by(items, "model", "integrator").items():
        if model != "slider-crank-eq46":
            continue
        runs = sorted(runs, key=lambda item: item[0]["step"])
        reference = runs[0][1].result
        rows = []
        for meta, o in runs[1:]:
            row = {"step": meta["step"], "ok": o.ok}
            if o.ok and reference is not None:
                before = reference.times <= t_c + 1e-9
                for name in ("slider_x", "rod_midpoint_deflection"):
                    diff = np.abs(o.result[name] - reference[name])
                    row[f"{name}_before"] = float(diff[before].max())
                    row[f"{name}_after"] = float(diff[~before].max())
            rows.append(row)
        for a, b in zip(rows, rows[1:]):
            for key in ("slider_x_before", "slider_x_after"):
                b[f"order_{key}"] = _order(a["step"], a.get(key), b["step"], b.get(key))
        out[label] = {"moment_cutoff": t_c, "reference_step": runs[0][0]["step"], "runs": rows}
    return out


def element_cases(plan: Plan, engines) -> list:
    return [({"engine": e, "elements": n}, _case("elements", Pendulum(elements=n), e, f"{e} {n} elements",
                                                  t_end=plan.pendulum_t_end, sample=plan.step_sample))
            for e in engines for n in plan.elements]


def element_summary(plan: Plan, items) -> dict:
    out = {}
    for (engine,), runs in _by(items, "engine").items():
        ran = [(m, o) for m, o in runs if o.ok]
        finest = max(ran, key=lambda item: item[0]["elements"])[1].result if ran else None
        rows = [o.record(lambda r: {"final_angle": float(r["angle"][-1]),
                                    "max_tip_deflection": float(np.abs(r["tip_deflection"]).max()),
                                    "angle_difference_to_finest": _max_diff(r["angle"], finest["angle"])},
                         elements=m["elements"]) for m, o in runs]
        out[engine] = {"step": DEFAULT_STEP, "most_elements_that_run": max((r["elements"] for r in rows if r["ok"]),
                                                                         default=None), "runs": rows}
    return out


def stiffness_cases(plan: Plan, engines) -> list:
    return [({"engine": e, "step": h, "youngs_modulus": E},
             _case("stiffness", Pendulum(youngs_modulus=E), e, f"{e} E={E:g} h={h:g}",
                   t_end=plan.pendulum_t_end, step=h, sample=plan.step_sample))
            for e in engines for h in plan.stiffness_steps for E in plan.youngs_moduli]


def _pendulum_row(meta, o, **fields) -> dict:
    """A pendulum's record with its largest difference from the rigid pendulum and its largest tip deflection."""
    spec = Pendulum(youngs_modulus=meta.get("youngs_modulus", 1e9), initial_angle=meta.get("initial_angle", 0.0),
                    elements=meta.get("elements", 10))
    return o.record(lambda r: {"rigid_error": _rigid_error(spec, r),
                               "max_tip_deflection": float(np.abs(r["tip_deflection"]).max())}, **fields)


def stiffness_summary(plan: Plan, items) -> dict:
    out = {}
    for (engine, h), runs in _by(items, "engine", "step").items():
        rows = [_pendulum_row(m, o, youngs_modulus=m["youngs_modulus"]) for m, o in runs]
        ran = [r["youngs_modulus"] for r in rows if r["ok"]]
        out.setdefault(engine, {})[f"{h:g}"] = {"step": h, "softest_that_runs": min(ran, default=None),
                                                "stiffest_that_runs": max(ran, default=None), "runs": rows}
    return out


_EXUDYN_OWN = {"newton_absolute_tolerance": 1e-10}
_INCREMENT = {"newton_residual": "increment"}
#: Exudyn settings tried on very stiff pendulums: (label, elements, step, Newton tolerance, engine options).
STIFF_SETTINGS = (
    ("absolute tolerance 1e-10 (Exudyn's own)", 10, 2.5e-4, 1e-6, _EXUDYN_OWN),
    ("absolute tolerance 1e-10, Newton tolerance 1e-8", 10, 2.5e-4, 1e-8, _EXUDYN_OWN),
    ("absolute tolerance 1e-10, full Newton", 10, 2.5e-4, 1e-6, {**_EXUDYN_OWN, "modified_newton": False}),
    ("scaled absolute tolerance (default)", 10, 2.5e-4, 1e-6, {}),
    ("scaled, full Newton", 10, 2.5e-4, 1e-6, {"modified_newton": False}),
    ("scaled, Newton tolerance 1e-8, h 1e-4", 10, 1e-4, 1e-8, {}),
    ("scaled, 160 elements", 160, 2.5e-4, 1e-6, {}),
    ("increment criterion", 10, 2.5e-4, 1e-6, _INCREMENT),
    ("increment criterion, h 1e-4", 10, 1e-4, 1e-6, _INCREMENT),
    ("increment criterion, 160 elements", 160, 2.5e-4, 1e-6, _INCREMENT),
)


def stiff_settings_cases(plan: Plan, engines) -> list:
    if "exudyn" not in engines:
        return []
    return [({"youngs_modulus": E, "settings": label, "elements": n, "step": h, "newton_tolerance": tol,
              "options": options},
             _case("stiff settings", Pendulum(youngs_modulus=E, elements=n), "exudyn", f"E={E:g} {label}",
                   t_end=plan.pendulum_t_end, step=h, sample=plan.step_sample, newton_tolerance=tol, options=options))
            for E in plan.stiff_moduli for label, n, h, tol, options in STIFF_SETTINGS]


def stiff_settings_summary(plan: Plan, items) -> dict:
    return {f"{E:g}": [_pendulum_row(m, o, **{k: m[k] for k in ("settings", "elements", "step", "newton_tolerance",
                                                                 "options", "youngs_modulus")}) for m, o in runs]
            for (E,), runs in _by(items, "youngs_modulus").items()}


#: Spectral radii of the energy study.
ENERGY_RADII = (1.0, 0.9)


def reports_velocities(engine: str) -> bool:
    """Whether ``engine`` reports nodal velocities (``simulate(..., velocities=True)``)."""
    return bool(getattr(get_engine(engine), "reports_velocities", False))


def energy_cases(plan: Plan, engines) -> list:
    return [({"engine": e, "spectral_radius": rho},
             _case("energy", Pendulum(), e, f"{e} rho={rho:g} {plan.energy_t_end:g} s", t_end=plan.energy_t_end,
                   sample=LONG_SAMPLE, spectral_radius=rho, velocities=True))
            for e in engines if reports_velocities(e) for rho in ENERGY_RADII]


def energy_summary(plan: Plan, items) -> dict:
    mech = Pendulum().mechanism()
    out = {}
    for meta, o in items:
        def measure(r):
            parts = energies(mech, r)
            error = (parts["total"] - parts["total"][0]) / parts["kinetic"].max()
            return {"drift": energy_drift(parts), "final_error": float(error[-1]),
                    "kinetic_max": float(parts["kinetic"].max()), "strain_max": float(parts["strain"].max()),
                    "relative_energy_error": _subsample(r.times, error)}

        row = o.record(measure, spectral_radius=meta["spectral_radius"], step=DEFAULT_STEP, t_end=plan.energy_t_end)
        out.setdefault(meta["engine"], {})[f"{meta['spectral_radius']:g}"] = row
    return out


def long_cases(plan: Plan, engines) -> list:
    return [({"engine": e, "step": h}, _case("long slider-crank", SliderCrank(moment="eq45"), e, f"{e} eq45 h={h:g}",
                                             t_end=plan.long_t_end, step=h, sample=LONG_SAMPLE))
            for e in engines for h in plan.long_steps]


def _parted(a, b) -> float | None:
    """First time (s) at which the crank angles of results ``a`` and ``b`` differ by more than PARTED."""
    apart = np.abs(a["crank_angle"] - b["crank_angle"]) > PARTED
    return float(a.times[np.argmax(apart)]) if apart.any() else None


def _dead_centres(result, crank: float, rod: float, until, compared: bool) -> list:
    """Passages of the crank through k pi (k >= 1): time, slider x against the rigid value, rod deflection,
    and whether the run is still step-converged there (None unless ``compared`` with a second step)."""
    angle = np.abs(result["crank_angle"])
    rows = []
    for k in range(1, int(angle.max() / math.pi) + 1):
        i = int(np.argmax(angle >= k * math.pi))
        rigid = rod + crank if k % 2 == 0 else rod - crank
        rows.append({"k": k, "time": float(result.times[i]), "slider_x": float(result["slider_x"][i]),
                     "rigid_slider_x": rigid, "deviation": float(result["slider_x"][i] - rigid),
                     "rod_midpoint_deflection": float(result["rod_midpoint_deflection"][i]),
                     "step_converged": (until is None or result.times[i] < until) if compared else None})
    return rows


def long_summary(plan: Plan, items) -> dict:
    spec = SliderCrank()
    out = {"t_end": plan.long_t_end, "parted_threshold_rad": PARTED, "engines": {}}
    finest = {}
    for (engine,), runs in _by(items, "engine").items():
        runs = sorted(runs, key=lambda item: item[0]["step"])
        rows = [o.record(lambda r: {"revolutions": float(r["crank_angle"][-1] / (2 * math.pi)),
                                    "min_slider_x": float(r["slider_x"].min()),
                                    "max_rod_deflection": float(np.abs(r["rod_midpoint_deflection"]).max()),
                                    "series": {n: _subsample(r.times, r[n]) for n in r.outputs}},
                         step=m["step"]) for m, o in runs]
        results = [o.result for _, o in runs]
        compared = len(results) > 1 and all(results[:2])
        until = _parted(results[0], results[1]) if compared else None
        entry = {"runs": rows, "steps_part_at": until, "steps_compared": compared}
        if results[0] is not None:
            finest[engine] = results[0]
            entry["dead_centres"] = _dead_centres(results[0], spec.crank.length, spec.rod.length, until, compared)
        out["engines"][engine] = entry
    if len(finest) > 1:
        a, b = list(finest.values())[:2]
        out["engines_part_at"] = _parted(a, b)
    return out


def dead_start_cases(plan: Plan, engines) -> list:
    return [({"engine": e, "moment_amplitude": m}, _case("dead centre", SliderCrank(moment_amplitude=m), e,
                                                          f"{e} M0={m:g}", t_end=plan.dead_start_t_end,
                                                          sample=LONG_SAMPLE))
            for e in engines for m in plan.dead_centre_moments]


def dead_start_summary(plan: Plan, items) -> dict:
    """Starts from the initial dead centre: crank angle at the end per unit moment (rigid: independent of M0)."""
    return {engine: [o.record(lambda r, m=m: {"final_crank_angle": float(r["crank_angle"][-1]),
                                              "angle_per_moment": float(r["crank_angle"][-1] / m["moment_amplitude"])},
                              moment_amplitude=m["moment_amplitude"])
                     for m, o in runs] for (engine,), runs in _by(items, "engine").items()}


def initial_angle_cases(plan: Plan, engines) -> list:
    return [({"engine": e, "initial_angle": a}, _case("initial angle", Pendulum(initial_angle=a), e, f"{e} {a:+.4f} rad",
                                                       t_end=plan.pendulum_t_end, sample=plan.step_sample))
            for e in engines for a in plan.initial_angles]


def initial_angle_summary(plan: Plan, items) -> dict:
    out = {engine: [_pendulum_row(m, o, initial_angle=m["initial_angle"]) for m, o in runs]
           for (engine,), runs in _by(items, "engine").items()}
    engines = list(out)
    if len(engines) > 1:
        pairs = _by(items, "initial_angle")
        out["engine_difference"] = [{"initial_angle": a, "max_angle_difference": _max_diff(runs[0][1].result["angle"],
                                                                                           runs[1][1].result["angle"])}
                                    for (a,), runs in pairs.items() if all(o.ok for _, o in runs[:2])]
    return out


#: Runs of the determinism check: name -> (specification, simulate keywords).
DETERMINISM_RUNS = {"pendulum": (Pendulum(), {"t_end": 0.2}),
                    "slider-crank-eq46": (SliderCrank(moment="eq46"), {"t_end": 1.0, "sample": 0.01})}


def determinism_cases(plan: Plan, engines) -> list:
    return [({"engine": e, "model": name, "copy": k}, _case("determinism", spec, e, f"{e} {name} #{k}", **settings))
            for e in engines for name, (spec, settings) in DETERMINISM_RUNS.items() for k in (0, 1)]


def determinism_summary(plan: Plan, items) -> dict:
    """Both pool runs and one run in this process: bit-identical?"""
    out = {}
    for (engine, model), runs in _by(items, "engine", "model").items():
        results = [o.result for _, o in runs]
        if not all(results):
            out.setdefault(engine, {})[model] = {"ok": False, "cause": next(o.cause for _, o in runs if not o.ok)}
            continue
        spec, settings = DETERMINISM_RUNS[model]
        here = run_case(Case(spec, engine, settings))
        out.setdefault(engine, {})[model] = {"ok": True, "pool_runs_identical": _same(results[0], results[1]),
                                             "identical_to_this_process": _same(results[0], here)}
    return out


def _cost(case: Case) -> float:
    """Steps times elements: a rough measure of a case's run time."""
    t_end = case.settings.get("t_end", getattr(case.spec, "default_t_end", 1.0))
    elements = sum(b.beam.elements for b in case.spec.mechanism().beams)
    return t_end / case.settings.get("step", DEFAULT_STEP) * elements


@dataclass(frozen=True)
class Study:
    """A study: its cases ``cases(plan, engines) -> [(meta, Case)]`` and ``summary(plan, [(meta, Outcome)])``."""

    name: str
    cases: object
    summary: object


STUDIES = (
    Study("energy", energy_cases, energy_summary),
    Study("step", step_cases, step_summary),
    Study("elements", element_cases, element_summary),
    Study("stiffness", stiffness_cases, stiffness_summary),
    Study("stiff_settings", stiff_settings_cases, stiff_settings_summary),
    Study("long_slider_crank", long_cases, long_summary),
    Study("dead_centre_starts", dead_start_cases, dead_start_summary),
    Study("initial_angle", initial_angle_cases, initial_angle_summary),
    Study("determinism", determinism_cases, determinism_summary),
)


def run_studies(plan: Plan = FULL, engines=None, executor=None, progress=None) -> dict:
    """Run every study on ``engines`` (default: all that load) in one sweep; returns the JSON-ready report."""
    loaded, skipped = available_engines(engines)
    if not loaded:
        raise ValueError(f"no engine to test: {skipped}")
    planned = [(study, study.cases(plan, loaded)) for study in STUDIES]
    cases = [case for _, items in planned for _, case in items]
    start = time.perf_counter()
    order = sorted(range(len(cases)), key=lambda i: -_cost(cases[i]))  # longest first: the pool ends together
    done = run_tolerant([cases[i] for i in order], executor, progress)
    by_index = dict(zip(order, done))
    outcomes = iter(by_index[i] for i in range(len(cases)))
    report = {"plan": dataclasses.asdict(plan), "engines": list(loaded), "skipped_engines": skipped,
              "engines_without_velocities": [e for e in loaded if not reports_velocities(e)], "studies": {}}
    for study, items in planned:
        paired = [(meta, next(outcomes)) for meta, _ in items]
        report["studies"][study.name] = study.summary(plan, paired)
        if study.name == "step":
            report["studies"]["jump"] = jump_summary(plan, paired)
        if study.name == "long_slider_crank":
            report["studies"]["dead_centres"] = {e: v.get("dead_centres") for e, v in
                                                 report["studies"][study.name]["engines"].items()}
    report["wall_s"] = round(time.perf_counter() - start, 1)
    return report


# ================================================================ report: JSON, figures, text
def _jsonable(value):
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(f"not JSON serialisable: {type(value).__name__}")


def write_json(path: str, data) -> None:
    """Write ``data`` as JSON to ``path`` through a temporary file and a rename (nothing half-written)."""
    with atomic_path(path) as tmp, open(tmp, "w") as fh:
        json.dump(data, fh, indent=1, default=_jsonable, allow_nan=False)


def _axes(ncols: int, title: str, width: float = 5.2):
    from ...reports.figures import plt

    fig, axes = plt.subplots(1, ncols, figsize=(width * ncols + 0.8, 4.2), squeeze=False)
    fig.suptitle(title)
    for ax in axes[0]:
        ax.grid(True, which="both", alpha=0.3)
    return fig, axes[0]


def _failures(ax, xs, color) -> None:
    """Mark failed runs at ``xs`` with crosses along the top of ``ax``."""
    if xs:
        ax.plot(xs, [0.96] * len(xs), "x", color=color, ms=8, mew=2, transform=ax.get_xaxis_transform(), clip_on=False)


def _curve(ax, rows, x, y, label, style="o-"):
    """Plot ``y`` against ``x`` of the rows that ran (and have a positive value); cross the failed ones."""
    good = [r for r in rows if r["ok"] and r.get(y)]
    line, = ax.plot([r[x] for r in good], [r[y] for r in good], style, label=label)
    _failures(ax, [r[x] for r in rows if not r["ok"]], line.get_color())


def _finish(fig, axes, path) -> None:
    from ...reports.figures import save_figure

    for ax in axes:
        if ax.lines:
            ax.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, path)


def draw_step(report, path):
    study = report["studies"]["step"]
    fig, axes = _axes(len(study), "Error against the finest step of the same integrator (x: the run failed)")
    for ax, (model, integrators) in zip(axes, study.items()):
        for label, entry in integrators.items():
            rows = [dict(r, error=r["errors"] and r["errors"][entry["primary_output"]]) for r in entry["runs"]
                    if not r["reference"]]
            _curve(ax, rows, "step", "error", label)
            ax.axhline(entry["tolerance"], color="k", lw=0.6, ls=":")
        ax.set(xscale="log", yscale="log", xlabel="step (s)", title=model,
               ylabel=f"max |{entry['primary_output']} error|")
    _finish(fig, axes, path)


def draw_jump(report, path):
    fig, axes = _axes(1, "Slider-crank eq. 46: slider x error before and after the jump at t_c")
    for label, entry in report["studies"]["jump"].items():
        for side, style in (("before", "o-"), ("after", "s--")):
            _curve(axes[0], entry["runs"], "step", f"slider_x_{side}", f"{label}, {side}", style)
    axes[0].set(xscale="log", yscale="log", xlabel="step (s)", ylabel="max |slider x error| (m)")
    _finish(fig, axes, path)


def draw_elements(report, path):
    fig, axes = _axes(2, "Pendulum with 1 to 160 elements at the default step")
    for engine, entry in report["studies"]["elements"].items():
        _curve(axes[0], entry["runs"], "elements", "angle_difference_to_finest", engine)
        _curve(axes[1], entry["runs"], "elements", "solve_s", engine)
    axes[0].set(xscale="log", yscale="log", xlabel="elements", ylabel="max |angle - finest mesh| (rad)")
    axes[1].set(xscale="log", yscale="log", xlabel="elements", ylabel="solver time (s)")
    _finish(fig, axes, path)


def draw_stiffness(report, path):
    fig, axes = _axes(2, "Pendulum against the rigid pendulum: Young's modulus (left), Exudyn settings (right)")
    for engine, steps in report["studies"]["stiffness"].items():
        for h, entry in steps.items():
            _curve(axes[0], entry["runs"], "youngs_modulus", "rigid_error", f"{engine}, h = {h} s")
    axes[0].set(xscale="log", yscale="log", xlabel="E (N/m²)", ylabel="max |angle - rigid| (rad)")
    settings = report["studies"]["stiff_settings"]
    for k, label in enumerate(s[0] for s in STIFF_SETTINGS):
        rows = [r for runs in settings.values() for r in runs if r["settings"] == label]
        _curve(axes[1], rows, "youngs_modulus", "rigid_error", label, ["o-", "s-", "^-", "v--", "D--", "<--", ">--",
                                                                        "p:", "h:", "*:"][k % 10])
    axes[1].set(xscale="log", yscale="log", xlabel="E (N/m²)", ylabel="max |angle - rigid| (rad)")
    _finish(fig, axes, path)


def draw_energy(report, path):
    fig, axes = _axes(1, "Undamped pendulum: energy error (kinetic + strain + gravity) / max kinetic energy", 8.0)
    for engine, radii in report["studies"]["energy"].items():
        for rho, row in radii.items():
            if row["ok"]:
                series = row["relative_energy_error"]
                axes[0].plot(series["time"], series["value"], label=f"{engine}, rho_inf = {rho}")
    axes[0].set(xlabel="time (s)", ylabel="(E(t) - E(0)) / max T")
    _finish(fig, axes, path)


def draw_long(report, path):
    study = report["studies"]["long_slider_crank"]
    fig, axes = _axes(2, "Slider-crank, eq. 45: several revolutions (dots: dead centres)")
    for engine, entry in study["engines"].items():
        for row in entry["runs"]:
            if row["ok"]:
                angle, deflection = row["series"]["crank_angle"], row["series"]["rod_midpoint_deflection"]
                axes[0].plot(angle["time"], np.array(angle["value"]) / (2 * math.pi), label=f"{engine}, h = {row['step']:g}")
                axes[1].plot(deflection["time"], deflection["value"], lw=0.8, label=f"{engine}, h = {row['step']:g}")
        dead = entry.get("dead_centres") or []
        axes[0].plot([d["time"] for d in dead], [d["k"] / 2 for d in dead], "k.", ms=4)
    axes[0].set(xlabel="time (s)", ylabel="crank revolutions")
    axes[1].set(xlabel="time (s)", ylabel="rod mid-point deflection (m)")
    _finish(fig, axes, path)


def draw_initial_angle(report, path):
    fig, axes = _axes(1, "Pendulum released at an angle: difference from the rigid pendulum")
    for engine, rows in report["studies"]["initial_angle"].items():
        if engine != "engine_difference":
            _curve(axes[0], rows, "initial_angle", "rigid_error", engine)
    axes[0].set(yscale="log", xlabel="initial angle (rad)", ylabel="max |angle - rigid| (rad)")
    _finish(fig, axes, path)


#: Figure file name -> drawing function.
FIGURES = {"step.png": draw_step, "jump.png": draw_jump, "elements.png": draw_elements,
           "stiffness.png": draw_stiffness, "energy.png": draw_energy, "slider_crank_long.png": draw_long,
           "initial_angle.png": draw_initial_angle}


def write_report(report: dict, out_dir: str) -> list:
    """Write ``stress.json`` and the figures into ``out_dir`` (made if missing); returns the paths."""
    folder = checks.output_folder("--out", out_dir)
    os.makedirs(folder, exist_ok=True)
    paths = []
    for name, draw in FIGURES.items():
        paths.append(os.path.join(folder, name))
        draw(report, paths[-1])
    paths.append(os.path.join(folder, "stress.json"))
    write_json(paths[-1], report)
    return paths


def _g(value, unit: str = "") -> str:
    return "-" if value is None else f"{value:.3g}{unit}"


def format_envelope(report: dict) -> str:
    """The measured stability envelope as text: one line per finding."""
    st = report["studies"]
    lines = ["largest step that runs (error there) / largest step within tolerance:"]
    for model, integrators in st["step"].items():
        for label, e in integrators.items():
            lines.append(f"  {model:<18} {label:<36} {_g(e['largest_step_that_runs'], ' s'):>8} "
                         f"({e['primary_output']} {_g(e['error_there'])}) / {_g(e['largest_accurate_step'], ' s')}")
    for engine, e in st["elements"].items():
        failed = [r["elements"] for r in e["runs"] if not r["ok"]]
        lines.append(f"elements, {engine}: up to {e['most_elements_that_run']} run"
                     + (f"; failed: {failed}" if failed else ""))
    for engine, steps in st["stiffness"].items():
        for h, e in steps.items():
            failed = [f"{r['youngs_modulus']:g} (t = {r['time_reached']:.3g} s)" for r in e["runs"] if not r["ok"]]
            stiffest = [r for r in e["runs"] if r["ok"] and r["youngs_modulus"] == e["stiffest_that_runs"]]
            lines.append(f"stiffness, {engine}, h = {h} s: E = {_g(e['softest_that_runs'])} .. "
                         f"{_g(e['stiffest_that_runs'])} run" + (f", rigid error at the stiffest "
                         f"{_g(stiffest[0]['rigid_error'])} rad" if stiffest else "")
                         + (f"; failed: {', '.join(failed)}" if failed else ""))
    for engine, radii in st["energy"].items():
        for rho, row in radii.items():
            lines.append(f"energy, {engine}, rho_inf {rho}, {row['t_end']:g} s: "
                         + (f"drift {_g(row['drift'])} of max kinetic energy" if row["ok"]
                            else f"FAILED at t = {row['time_reached']:.3g} s: {row['cause']}"))
    for engine in report["engines_without_velocities"]:
        lines.append(f"energy, {engine}: not measured (the engine reports no nodal velocities)")
    for engine, e in st["long_slider_crank"]["engines"].items():
        revs = ", ".join(f"h = {r['step']:g}: " + (f"{r['revolutions']:.3g} rev" if r["ok"] else
                                                       f"failed at t = {r['time_reached']:.3g} s") for r in e["runs"])
        parted = (f"steps part (> {PARTED:g} rad) at t = {_g(e['steps_part_at'], ' s')}" if e["steps_compared"]
                  else "steps not compared (a run failed)")
        lines.append(f"slider-crank eq. 45, {engine}: {revs}; {parted}")
    for engine, rows in st["dead_centre_starts"].items():
        lines.append(f"start at the dead centre, {engine}: crank angle / M0 = "
                     + ", ".join(f"{_g(r.get('angle_per_moment'))} (M0 {r['moment_amplitude']:g})" for r in rows))
    for engine, rows in st["initial_angle"].items():
        if engine != "engine_difference":
            worst = max((r for r in rows if r["ok"]), key=lambda r: r["rigid_error"], default=None)
            lines.append(f"initial angle, {engine}: {sum(r['ok'] for r in rows)}/{len(rows)} run, largest rigid "
                         f"difference {_g(worst and worst['rigid_error'])} rad")
    for engine, models in st["determinism"].items():
        same = all(m.get("pool_runs_identical") and m.get("identical_to_this_process") for m in models.values())
        lines.append(f"determinism, {engine}: {'bit-identical' if same else 'DIFFERENT'} over {', '.join(models)}")
    if report["skipped_engines"]:
        lines.append(f"skipped engines: {report['skipped_engines']}")
    return "\n".join(lines)


# ================================================================ command line
def register(commands) -> None:
    """Add the ``stress`` sub-command to ``commands`` (see :mod:`ancf_models.cli`)."""
    sub = commands.add_parser("stress", help="stability envelope of every engine: steps, meshes, stiffness, "
                                             "long runs, energy; JSON and figures")
    sub.add_argument("--out", default="stress", help="folder for stress.json and the figures (default stress/)")
    sub.add_argument("--quick", action="store_true", help="tiny ladders (seconds): checks the machinery only")
    sub.add_argument("--engine", action="append", help="only this engine (repeatable; default: every one that loads)")
    sub.set_defaults(handler=_command)


def _command(args) -> int:
    checks.output_folder("--out", args.out)
    for name in args.engine or ():
        checks.one_of("--engine", name, tuple(ENGINES))
    start = time.perf_counter()

    def progress(done, total, case):
        print(f"[{done}/{total}] {case.label} ({time.perf_counter() - start:.0f} s)", file=sys.stderr)

    report = run_studies(QUICK if args.quick else FULL, args.engine, progress=progress)
    write_report(report, args.out)
    print(format_envelope(report))
    print(f"data and figures in {args.out}/ ({report['wall_s']:g} s)")
    return 0
