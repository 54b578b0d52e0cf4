"""What the studies need to know of an engine: its :class:`EngineProfile`.

An engine (:class:`~ancf_models.engines.base.Engine`) declares its profile as its
``profile`` attribute; every study and report reads it through
:func:`ancf_models.engines.engine_profile`, which refuses an engine without one
(ValueError naming what is missing): there is no fallback to another engine's
settings.  Each engine of this package keeps its profile in its own package
(``<name>_engine/profile.py``); an engine from outside the package (entry-point
group ``ancf_models.engines``) declares its own the same way (docs/architecture.md).

Plain values only: nothing here imports a solver, a study or a report.
"""
from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import field
from typing import Any

from ..errors import BadInput
from ..model.specification import mechanism_of
from ..model.values import Value

#: The kinds of :class:`Target`: what the benchmark measures for each (docs/performance.md, "Targets").
TARGET_KINDS = ("overhead", "baseline", "same_step", "scaling")


class BenchPoint(Value):
    """One run of a benchmark family: a fixed ``step`` (s; None: the step is the sample interval,
    for a ``solve_ivp`` run whose own steps are adaptive), further engine ``options`` (sorted
    pairs), the ``mesh`` factor (1: the case's own discretisation; m: the engine's profile's
    :attr:`~EngineProfile.refine` by m, e.g. every beam's elements, or a modal engine's modes,
    times m) and the ``label`` that names it within its family (``h=0.001``, ``x2 h=0.001``,
    ``rtol=1e-03``)."""

    label: str
    step: float | None = None
    options: tuple = ()
    mesh: int = 1


class BenchFamily(Value):
    """A family of the work-precision benchmark (``bench``): one solver setting over a ladder.

    name: the family's name in reports (unique over every engine); options: engine options of
    every run (sorted pairs); newton_tolerance: None for the default; full, quick: the
    :class:`BenchPoint` ladders of the full benchmark and of ``--quick`` (empty: not run there);
    implicit: whether its runs solve with Newton (False for explicit and ``solve_ivp`` runs,
    which then report no Newton tolerance); variant: a variant of the engine's default
    settings, which the defaults' rule compares with them
    (:func:`ancf_models.studies.bench.recommend_defaults`).
    """

    name: str
    full: tuple
    quick: tuple
    options: tuple = ()
    newton_tolerance: float | None = None
    implicit: bool = True
    variant: bool = False


def step_family(name: str, full, quick, options: Mapping | None = None, newton_tolerance: float | None = None,
                implicit: bool = True, variant: bool = False) -> BenchFamily:
    """A :class:`BenchFamily` over the fixed steps (s) ``full`` and ``quick``, with engine ``options``."""
    return BenchFamily(name, tuple(BenchPoint(f"h={h:g}", h) for h in full),
                       tuple(BenchPoint(f"h={h:g}", h) for h in quick),
                       tuple(sorted((options or {}).items())), newton_tolerance, implicit, variant)


def mesh_family(name: str, full: Mapping, quick: Mapping, options: Mapping | None = None) -> BenchFamily:
    """A :class:`BenchFamily` over refined discretisations: ``full`` and ``quick`` map each mesh factor
    (an integer above 1, :attr:`BenchPoint.mesh`) to its fixed steps (s); points labelled ``x<m> h=<step>``."""
    def points(grid: Mapping) -> tuple:
        for m in grid:
            if not isinstance(m, int) or isinstance(m, bool) or m < 2:
                raise BadInput(f"mesh_family {name!r}: mesh factors must be integers of at least 2, got {m!r}")
        return tuple(BenchPoint(f"x{m} h={h:g}", h, mesh=m) for m, steps in grid.items() for h in steps)

    return BenchFamily(name, points(full), points(quick), tuple(sorted((options or {}).items())))


class Target(Value):
    """A performance target of the benchmark on one engine (docs/performance.md, "Targets").

    kind: one of :data:`TARGET_KINDS`: ``overhead`` (the whole ``simulate`` call over the bare
    solve of the same run without outputs, at most ``limit``), ``baseline`` (the hand-written
    baseline's solve time over the engine's at equal error, at least ``limit``), ``same_step``
    (its solve time over that of the engine it is timed against at the same step, or of the engine
    ``against`` timed beside it, at most ``limit``), ``scaling`` (the fitted exponent of time per
    simulated second against the element count, at most ``limit``); name: how reports name it.
    """

    kind: str
    name: str
    limit: float
    against: str | None = None

    def __post_init__(self):
        if self.kind not in TARGET_KINDS:
            raise BadInput(f"Target.kind must be one of {', '.join(TARGET_KINDS)}, got {self.kind!r}")
        if self.against is not None and self.kind != "same_step":
            raise BadInput(f"Target.against names the engine of a same_step target, not of a {self.kind!r} one")

    @property
    def at_least(self) -> bool:
        """True when the measured value must be at least the limit (the baseline's speed-up)."""
        return self.kind == "baseline"

    def passes(self, value: float) -> bool:
        """Whether ``value`` meets the target."""
        return value >= self.limit if self.at_least else value <= self.limit


class Timing(Value):
    """What the benchmark times an engine against.

    overhead: its whole ``simulate`` call against the bare solve of the same run with no
    outputs, interleaved; baseline: the path of a hand-written script of the engine's own library
    that its default run is timed against, interleaved (run by its path, as a new user would run
    it; the Exudyn engine's is :mod:`ancf_models.engines.exudyn_engine.baseline`), or None;
    same_step_as: the engine it is
    timed against at the package's default step, interleaved (None: none); targets: its
    :class:`Target` s.
    """

    overhead: bool = False
    baseline: str | None = None
    same_step_as: str | None = None
    targets: tuple = ()


class StressIntegrator(Value):
    """An integrator of the stress step study: ``label`` in reports, fixed ``simulate`` keywords
    ``settings``, and whether it is ``explicit`` (then tried on the explicit step ladder)."""

    label: str
    settings: dict = field(default_factory=dict)
    explicit: bool = False


class StressSetting(Value):
    """A solver setting tried on very stiff beams by the stress study (``stiff_settings``):
    ``label``, the mesh (``elements``), ``step`` (s), ``newton_tolerance`` and engine ``options``."""

    label: str
    elements: int
    step: float
    newton_tolerance: float
    options: dict = field(default_factory=dict)


def no_mesh_options(spec: Any, elements: int) -> dict:
    """The engine options of a run of ``spec`` meshed with ``elements`` elements: none."""
    return {}


def more_elements(spec: Any, options: Mapping, factor: int = 2) -> tuple:
    """The default :attr:`EngineProfile.refine`, an ANCF engine's: ``(mechanism, options)`` of the
    specification ``spec`` (a Mechanism is one) with every beam's elements times ``factor``
    (:func:`~ancf_models.model.refine.refined`), options unchanged."""
    from ..model.refine import refined  # deferred: only an estimate or a benchmark refines (import ancf_models)

    return refined(mechanism_of(spec), factor), dict(options)


class EngineProfile(Value):
    """Everything the studies and reports need to know of one engine.

    bench: its :class:`BenchFamily` s, in the order they are measured (at least one);
    reference_family: the name of the family with its default settings, whose finest step (over
    the plan's divisor) is its converged reference in the benchmark and whose run at the
    default step is its default run; timing: what it is timed against (:class:`Timing`);
    stress: its integrators of the stress step study (:class:`StressIntegrator`, at least one);
    stiff_settings: its settings tried on very stiff beams (:class:`StressSetting`, may be
    empty); tolerances: named case -> {output -> :class:`~ancf_models.problems.cases.Tolerance`}
    (or :class:`~ancf_models.problems.cases.Outside`: the engine does not run the case, and why),
    how far ``validate`` lets its outputs lie from the reference engine's (every named case,
    except on the reference engine itself; an output it reports without a tolerance is listed
    beside the validation table as not compared); line_style: its matplotlib line style in
    figures; notes: what its benchmark numbers are measured against, added to the report's notes;
    display_name: how reports name it in prose ("Exudyn solver settings"; empty: its registered name);
    continuum: whether its limit in step and mesh is the continuum's (the extensible
    Euler-Bernoulli beam), so that ``converge`` extrapolates it (False for a modal engine);
    model_check: for an engine whose formulation approximates the continuum (not only discretises it),
    the registered engine of the nonlinear formulation it approximates: an error estimate runs the same
    mechanism there at the same step and counts the difference as the engine's model error, which no
    refinement of its own shows (the FFR's: the reference engine); empty: none.

    Its discretisation, which is the engine's business (the mechanism says only how many
    elements each beam has; an engine may discretise further by its own options, e.g. the FFR's
    ``modes``, with its own defaults, :meth:`~ancf_models.engines.base.Engine.run_options`), is
    declared by two hooks, the only way a study changes it:

    - refine: ``f(spec, options, factor=2) -> (model, options)``, a run of the specification
      ``spec`` with the engine ``options`` on a discretisation ``factor`` times finer: what an
      error estimate repeats a run on (at 2), a benchmark point of mesh factor m runs on
      (:meth:`discretised`, :func:`mesh_family`) and ``accuracy=`` refines; default
      :func:`more_elements` (every beam's elements times ``factor``), the FFR's its modes times
      ``factor`` (on as many times the elements), an engine with a refinement option of its own
      that option times ``factor`` (``tests/plugin/ancf_refined_engine.py``).
    - mesh_options: ``f(spec, elements) -> engine options`` for a run of ``spec`` whose beams
      the stress study meshes with ``elements`` elements (default none; the FFR: the modes such a
      mesh has).

    adaptive: for an engine with an error-controlled time integrator of high order,
    ``f(rtol) -> engine options`` of a run integrated to the relative tolerance ``rtol``: the
    ``converge`` study's time ladder on it is then in tolerances, not steps
    (:class:`~ancf_models.problems.ladders.Ladder`, docs/accuracy.md); None: it has none.
    """

    bench: tuple
    reference_family: str
    stress: tuple
    line_style: str
    tolerances: dict = field(default_factory=dict)
    timing: Timing = field(default_factory=Timing)
    stiff_settings: tuple = ()
    mesh_options: Callable[[Any, int], dict] = no_mesh_options
    notes: tuple = ()
    display_name: str = ""
    continuum: bool = False
    model_check: str = ""
    refine: Callable[..., tuple] = more_elements
    adaptive: Callable[[float], dict] | None = None

    def __post_init__(self):
        if not self.bench or not all(isinstance(f, BenchFamily) for f in self.bench):
            raise BadInput("EngineProfile.bench must hold at least one BenchFamily")
        names = [f.name for f in self.bench]
        if self.reference_family not in names:
            raise BadInput(f"EngineProfile.reference_family must be one of its bench families "
                             f"({', '.join(names)}), got {self.reference_family!r}")
        reference = self.family(self.reference_family)
        if not (reference.full and reference.quick and all(p.step for p in reference.full + reference.quick)):
            raise BadInput(f"EngineProfile.reference_family {self.reference_family!r} must have fixed steps "
                             f"in both its ladders, full and quick")
        if not self.stress or not all(isinstance(i, StressIntegrator) for i in self.stress):
            raise BadInput("EngineProfile.stress must hold at least one StressIntegrator")

    def discretised(self, spec: Any, mesh: int, kwargs: Mapping) -> tuple:
        """``(model, simulate keyword arguments)`` of a run of the specification ``spec`` at the mesh
        factor ``mesh`` with the keyword arguments ``kwargs``: ``spec`` itself at 1, else :attr:`refine`
        by ``mesh`` of ``spec`` and of the options in ``kwargs``."""
        if mesh == 1:
            return spec, dict(kwargs)
        rest = dict(kwargs)
        model, options = self.refine(spec, rest.pop("options", {}), mesh)
        return model, {**rest, **({"options": options} if options else {})}

    def shown_name(self, engine: str) -> str:
        """How reports name the engine registered as ``engine`` in prose: :attr:`display_name`, else ``engine``."""
        return self.display_name or engine

    def family(self, name: str) -> BenchFamily:
        """The bench family called ``name``."""
        for family in self.bench:
            if family.name == name:
                return family
        raise BadInput(f"no bench family {name!r}; the families are {', '.join(f.name for f in self.bench)}")


# ---------------------------------------------------------------- ladders the ANCF engines share
#: The refined meshes of the ANCF engines' benchmark (every beam's elements times 2 and 4) and their
#: steps (s), down to those the pendulum's tip deflection needs for 0.1 % of its peak on 40 elements
#: (it converges at first order in the step: docs/performance.md).
ANCF_MESHES = {2: (1e-3, 2.5e-4, 6.25e-5, 3.125e-5, 1.5625e-5),
               4: (1e-3, 2.5e-4, 6.25e-5, 1.5625e-5, 7.8125e-6, 3.90625e-6)}
ANCF_QUICK_MESHES = {2: (1e-3,)}
#: The steps (s) of a quick benchmark's step families.
QUICK_STEPS = (2e-3, 1e-3)
