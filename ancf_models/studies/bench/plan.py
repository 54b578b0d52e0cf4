"""What the work-precision benchmark measures: the :class:`Plan`, its solver
configurations (:class:`Config`) and the constants the measurements and the
analysis share."""
from __future__ import annotations

from ...engines import engine_profile
from ...engines.profile import BenchFamily
from ...errors import BadInput
from ...model.values import Value

#: A run longer than this (s) is timed once instead of ``repeats`` times (and gets no
#: whole-process run, which would only add the start-up time to it) ...
LONG_RUN = 5.0
#: ... and one longer than this (s) at most three times.
SHORT_RUN = 0.5
#: The hand-written Exudyn script (:mod:`ancf_models.engines.exudyn_engine.baseline`, run by its path).
BASELINE_FAMILY = "hand-written baseline"
#: The Newton tolerance the hand-written baseline runs with (Exudyn's own default).
BASELINE_NEWTON_TOLERANCE = 1e-8


class Plan(Value):
    """What a benchmark run measures (the engines' families and step ladders are in their
    profiles, :attr:`~ancf_models.engines.profile.EngineProfile.bench`).

    quick: run the families' quick ladders instead of their full ones; its runs are also too
    short for the targets' ratios, which it reports without a verdict; families: the names of
    the families to measure (None: every family of the engines run); reference_divisor:
    reference step = smallest step of the engine's reference family / divisor; repeats: timed
    runs per configuration; sample: sample interval (s) on which errors are measured (that of the
    converged solutions and of a run's default); t_end:
    ``(case name, end time in s)`` pairs replacing the cases' own end times (quick mode);
    baseline_steps: steps (s) of the hand-written baseline; scaling_elements, scaling_t_end:
    element counts and end time (s) of the scaling study; process_runs: "all" configurations
    get a whole-process run, or only "default" (the default engine's default run; any other
    value: none).
    """

    reference_divisor: int = 16
    repeats: int = 5
    sample: float = 1e-3
    t_end: tuple = ()
    baseline_steps: tuple = (2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4)
    scaling_elements: tuple = (5, 10, 20, 40, 80, 160)
    scaling_t_end: float = 0.5
    process_runs: str = "all"
    quick: bool = False
    families: tuple | None = None

    def end_time(self, bench) -> float:
        """End time (s) of the named case ``bench`` (a :class:`~ancf_models.problems.cases.NamedCase`)."""
        return dict(self.t_end).get(bench.name, bench.t_end)

    def points(self, family: BenchFamily) -> tuple:
        """The :class:`~ancf_models.engines.profile.BenchPoint` s of ``family`` this plan measures."""
        return family.quick if self.quick else family.full


#: The full benchmark.
FULL = Plan()
#: Seconds, not minutes: short spans, the families' quick ladders (two steps of each engine's
#: default family), references at 1/4 of the step (their 4x on the 2 ms grid).
QUICK = Plan(reference_divisor=4, repeats=2, sample=2e-3,
             t_end=(("pendulum", 0.1), ("slider-crank-eq45", 0.1), ("slider-crank-eq46", 0.75)),
             baseline_steps=(2e-3, 1e-3), scaling_elements=(5, 10, 20), scaling_t_end=0.05,
             process_runs="default", quick=True)


class Config(Value):
    """One solver configuration: ``engine`` with a fixed ``step`` (s; None: the step is
    the sample interval, for ``solve_ivp`` whose own steps are adaptive), a Newton
    tolerance (None: the default), engine ``options`` as sorted pairs and the ``mesh`` factor
    (:meth:`~ancf_models.engines.profile.EngineProfile.discretised`); ``point`` names it within its
    ``family``; ``implicit``: whether it solves with Newton.  A step longer than the sample
    interval is sampled on a coarser grid (:meth:`run_sample`)."""

    family: str
    engine: str
    step: float | None = None
    newton_tolerance: float | None = None
    options: tuple = ()
    point: str = ""
    implicit: bool = True
    mesh: int = 1

    @property
    def label(self) -> str:
        """``<family> <point>``: ``<family> h=<step>``, or ``<family> rtol=<rtol>`` for a ``solve_ivp`` run."""
        return f"{self.family} {self.point or f'h={self.step:g}'}"

    def run_sample(self, sample: float) -> float:
        """The sample interval (s) of this configuration's runs on the grid of ``sample`` (s): ``sample``
        itself, or for a step longer than it the smallest multiple of ``sample`` that is a whole
        number of steps (the run's samples are then a subset of the grid)."""
        if self.step is None or self.step <= sample:
            return sample
        for k in range(1, 1001):
            steps = k * sample / self.step
            if abs(steps - round(steps)) <= 1e-9 * steps:
                return round(steps) * self.step
        raise BadInput(f"step {self.step:g} s has no common multiple with the sample interval {sample:g} s")

    def kwargs(self, t_end: float, sample: float) -> dict:
        """Keyword arguments of :func:`ancf_models.simulate` for a run to ``t_end`` (s) sampled every
        ``sample`` (s), or every :meth:`run_sample` for a step longer than that."""
        step = self.step if self.step is not None else sample
        out: dict[str, object] = {"t_end": t_end, "sample": self.run_sample(sample), "step": step}
        if self.newton_tolerance is not None:
            out["newton_tolerance"] = self.newton_tolerance
        if self.options:
            out["options"] = dict(self.options)
        return out

    def setup(self, spec, t_end: float, sample: float) -> tuple:
        """``(model, simulate keyword arguments)`` of this configuration's run of ``spec``: :meth:`kwargs`
        on the engine's discretisation of its mesh factor
        (:meth:`~ancf_models.engines.profile.EngineProfile.discretised`)."""
        return engine_profile(self.engine).discretised(spec, self.mesh, self.kwargs(t_end, sample))


def configurations(plan: Plan, engines) -> list:
    """Every configuration of ``plan`` on ``engines``, grouped by family: each engine's bench families
    (:attr:`~ancf_models.engines.profile.EngineProfile.bench`) in the order of its profile, each over
    its full or quick ladder (:meth:`Plan.points`), only those named in ``plan.families`` if given.
    ValueError for an engine without a profile, or for a family name no engine has."""
    out = []
    known = set()
    for engine in engines:
        for family in engine_profile(engine).bench:
            known.add(family.name)
            if plan.families is not None and family.name not in plan.families:
                continue
            out += [Config(family.name, engine, point.step, family.newton_tolerance,
                           tuple(sorted(family.options + point.options)), point.label, family.implicit, point.mesh)
                    for point in plan.points(family)]
    unknown = sorted(set(plan.families or ()) - known)
    if unknown:
        raise BadInput(f"Plan.families: no engine run has the families {unknown}; they have {sorted(known)}")
    return out


def reference_step(plan: Plan, engine: str) -> float:
    """The step (s) of ``engine``'s converged reference: the smallest step of its reference family
    (:attr:`~ancf_models.engines.profile.EngineProfile.reference_family`) over ``plan.reference_divisor``."""
    profile = engine_profile(engine)
    return min(p.step for p in plan.points(profile.family(profile.reference_family))) / plan.reference_divisor
