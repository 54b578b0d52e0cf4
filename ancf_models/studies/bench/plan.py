"""What the work-precision benchmark measures: the :class:`Plan`, its solver
configurations (:class:`Config`) and the constants the measurements and the
analysis share."""
from __future__ import annotations

from ...model.values import Value


#: A run longer than this (s) is timed once instead of ``repeats`` times (and gets no
#: whole-process run, which would only add the start-up time to it) ...
LONG_RUN = 5.0
#: ... and one longer than this (s) at most three times.
SHORT_RUN = 0.5
#: The package's default configuration family (Exudyn, generalized-alpha, default settings).
DEFAULT_FAMILY = "exudyn GA"
#: The reference engine's generalized-alpha with the package's defaults.
REFERENCE_FAMILY = "reference GA"
#: The FFR engine's generalized-alpha with its default options (geometric stiffening, the paper's modes).
FFR_FAMILY = "ffr GA"
#: The paper's linear FFR (``stiffening="none"``), measured against the FFR reference of the default options.
FFR_LINEAR_FAMILY = "ffr GA stiffening=none"
#: Each engine's generalized-alpha family with its default options (that of its converged reference).
ENGINE_FAMILIES = {"exudyn": DEFAULT_FAMILY, "reference": REFERENCE_FAMILY, "ffr": FFR_FAMILY}
#: The hand-written Exudyn script (:mod:`ancf_models.studies.bench.baseline`, run by its path).
BASELINE_FAMILY = "hand-written baseline"
#: The Newton tolerance the hand-written baseline runs with (Exudyn's own default).
BASELINE_NEWTON_TOLERANCE = 1e-8
#: The engines :func:`configurations` has configurations for (the default engines of a run).
CONFIGURED_ENGINES = ("exudyn", "reference", "ffr")
#: The engines the issue's targets are set on; the FFR's ratios and scaling are reported without a target.
TARGET_ENGINES = ("exudyn", "reference")
#: The engines timed against Exudyn at the same step, interleaved (``engines_same_step``).
SAME_STEP_ENGINES = ("reference", "ffr")
#: Exudyn options varied one at a time from the engine's defaults (each other value is a family).
EXUDYN_VARIANTS = (("modified_newton", (True, False)), ("linear_solver", ("sparse", "dense")),
                   ("reduced_integration", (0, 1, 2)))


class Plan(Value):
    """What a benchmark run measures.

    steps: generalized-alpha steps (s) of the Exudyn families; reference_steps:
    those of the reference engine (s); ffr_steps: those of the FFR engine with its
    default options (s; it lacks the ANCF mesh's high axial and bending
    frequencies, so its ladder reaches larger steps), ffr_linear_steps: those
    of the linear FFR (s); explicit_steps: RK44 steps (s);
    tolerances: Newton tolerances measured besides the default; ivp:
    ``(method, rtol)`` of the ``solve_ivp`` runs; reference_divisor: reference
    step = smallest step / divisor; repeats: timed runs per configuration;
    sample: sample interval (s) on which errors are measured; t_end:
    ``(case name, end time in s)`` pairs replacing the cases' own end times
    (quick mode); baseline_steps: steps (s) of the hand-written baseline;
    scaling_elements, scaling_t_end: element counts and end time (s) of the
    scaling study; process_runs: "all" configurations get a whole-process run,
    or only "default" (any other value: none); quick: its runs are too short for
    the targets' ratios, which it reports without a verdict.
    """

    steps: tuple = (2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4, 6.25e-5)
    reference_steps: tuple = (2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4)
    ffr_steps: tuple = (1e-2, 5e-3, 2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4)
    ffr_linear_steps: tuple = (1e-2, 1e-3, 2.5e-4)
    explicit_steps: tuple = (1e-5, 2e-5, 2.5e-5, 3.125e-5, 4e-5)
    tolerances: tuple = (1e-4, 1e-5, 1e-8)
    ivp: tuple = (("Radau", 1e-3), ("Radau", 1e-4), ("LSODA", 1e-3))   # not BDF: refused, a wrong answer
    reference_divisor: int = 16
    repeats: int = 5
    sample: float = 2e-3
    t_end: tuple = ()
    baseline_steps: tuple = (2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4)
    scaling_elements: tuple = (5, 10, 20, 40, 80, 160)
    scaling_t_end: float = 0.5
    process_runs: str = "all"
    quick: bool = False

    def end_time(self, bench) -> float:
        """End time (s) of the named case ``bench`` (a :class:`~ancf_models.problems.cases.NamedCase`)."""
        return dict(self.t_end).get(bench.name, bench.t_end)


#: The full benchmark.
FULL = Plan()
#: Seconds, not minutes: short spans, two steps per family (one of the linear FFR, and the FFR's
#: larger one above the sample interval), references at 1/4 of the step.
QUICK = Plan(steps=(2e-3, 1e-3), reference_steps=(2e-3, 1e-3), ffr_steps=(1e-2, 2e-3), ffr_linear_steps=(2e-3,),
             explicit_steps=(2e-5,), tolerances=(1e-4,),
             ivp=(("Radau", 1e-3),), reference_divisor=4, repeats=2,
             t_end=(("pendulum", 0.1), ("slider-crank-eq45", 0.1), ("slider-crank-eq46", 0.75)),
             baseline_steps=(2e-3, 1e-3), scaling_elements=(5, 10, 20), scaling_t_end=0.05,
             process_runs="default", quick=True)


class Config(Value):
    """One solver configuration: ``engine`` with a fixed ``step`` (s; None: the step is
    the sample interval, for ``solve_ivp`` whose own steps are adaptive), a Newton
    tolerance (None: the default) and engine ``options`` as sorted pairs.  A step
    longer than the sample interval is sampled on a coarser grid (:meth:`run_sample`)."""

    family: str
    engine: str
    step: float | None = None
    newton_tolerance: float | None = None
    options: tuple = ()

    @property
    def label(self) -> str:
        """``<family> h=<step>``, or ``<family> rtol=<rtol>`` for a ``solve_ivp`` run."""
        opts = dict(self.options)
        if "rtol" in opts:
            return f"{self.family} rtol={opts['rtol']:.0e}"
        return f"{self.family} h={self.step:g}"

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
        raise ValueError(f"step {self.step:g} s has no common multiple with the sample interval {sample:g} s")

    def kwargs(self, t_end: float, sample: float) -> dict:
        """Keyword arguments of :func:`ancf_models.simulate` for a run to ``t_end`` (s) sampled every
        ``sample`` (s), or every :meth:`run_sample` for a step longer than that."""
        step = self.step if self.step is not None else sample
        out = {"t_end": t_end, "sample": self.run_sample(sample), "step": step}
        if self.newton_tolerance is not None:
            out["newton_tolerance"] = self.newton_tolerance
        if self.options:
            out["options"] = dict(self.options)
        return out


def _opts(**options) -> tuple:
    """Engine options as the sorted pairs of :attr:`Config.options`."""
    return tuple(sorted(options.items()))


def configurations(plan: Plan, engines) -> list:
    """Every configuration of ``plan`` on ``engines``, grouped by family.

    Exudyn: the package's defaults (family :data:`DEFAULT_FAMILY`), other Newton
    tolerances, each :data:`EXUDYN_VARIANTS` value other than the engine's
    default, each over ``plan.steps``; RK44 with penalty joints over
    ``plan.explicit_steps``.  Reference: generalized-alpha over
    ``plan.reference_steps``; ``solve_ivp`` at ``plan.ivp``.  FFR: generalized-alpha
    with the engine's default options (family :data:`FFR_FAMILY`) over
    ``plan.ffr_steps``, the linear FFR (:data:`FFR_LINEAR_FAMILY`) over
    ``plan.ffr_linear_steps``.
    """
    out = []
    if "exudyn" in engines:
        from ...engines.exudyn_engine.options import engine_options

        defaults = engine_options({})
        families = [(DEFAULT_FAMILY, None, ())]
        families += [(f"exudyn GA tol {tol:.0e}", tol, ()) for tol in plan.tolerances]
        families += [(f"exudyn GA {key}={value}", None, _opts(**{key: value}))
                     for key, values in EXUDYN_VARIANTS for value in values if value != defaults[key]]
        out += [Config(name, "exudyn", h, tol, options) for name, tol, options in families for h in plan.steps]
        out += [Config("exudyn RK44 penalty", "exudyn", h, None, _opts(solver="RK44")) for h in plan.explicit_steps]
    if "reference" in engines:
        out += [Config(REFERENCE_FAMILY, "reference", h) for h in plan.reference_steps]
        out += [Config(f"reference {method}", "reference", None, None,
                       _opts(method=method, rtol=rtol, atol=rtol * 1e-3)) for method, rtol in plan.ivp]
    if "ffr" in engines:
        out += [Config(FFR_FAMILY, "ffr", h) for h in plan.ffr_steps]
        out += [Config(FFR_LINEAR_FAMILY, "ffr", h, None, _opts(stiffening="none")) for h in plan.ffr_linear_steps]
    return out


def reference_step(plan: Plan, engine: str) -> float:
    """The step (s) of ``engine``'s converged reference: its smallest measured step over ``plan.reference_divisor``."""
    steps = getattr(plan, _ENGINE_STEPS.get(engine, "reference_steps"))
    return min(steps) / plan.reference_divisor


#: The Plan field of each engine's generalized-alpha steps with its default options.
_ENGINE_STEPS = {"exudyn": "steps", "reference": "reference_steps", "ffr": "ffr_steps"}
