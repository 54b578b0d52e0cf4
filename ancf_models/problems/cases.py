"""The named cases: the paper's benchmarks with their end times, and how validation tolerances are given.

One registry, :data:`CASES`, read by ``validate``, ``bench``, ``stress``,
``simulate(accuracy=...)`` and the example scripts.
"""
from __future__ import annotations

from ..errors import BadInput
from ..model.specification import Specification
from ..model.values import Value
from .classic import FlexiblePendulum, RollUp
from .hub import HubBeam
from .kane import SpinUpBeam
from .paper import Pendulum, SliderCrank


class Tolerance(Value):
    """Largest allowed difference: ``absolute`` (output units), or ``relative``
    to the output's peak magnitude; the larger of the two when both are given."""

    absolute: float = 0.0
    relative: float = 0.0

    def allowed(self, peak: float) -> float:
        """The allowed difference for an output whose peak magnitude is ``peak``."""
        return max(self.absolute, self.relative * peak)

    def describe(self) -> str:
        """How the allowed difference is given: ``absolute`` (its value is :meth:`allowed`),
        ``2 % of peak``, or both (the larger applies)."""
        parts = (["absolute"] if self.absolute else []) + (
            [f"{100 * self.relative:g} % of peak"] if self.relative else [])
        return " or ".join(parts) or "exact"


class Outside(Value):
    """In an engine profile's tolerances: the engine does not run the case, for ``reason`` (e.g. the
    case lies outside its formulation's range); ``validate`` names it as not run."""

    reason: str


class NamedCase(Value):
    """A named case: ``spec`` (a :class:`~ancf_models.model.specification.Specification`) over
    0..``t_end`` (s), called ``name``; or, ``static``, its load path solved in ``load_steps``
    (``t_end`` None).

    ``benchmarked``: whether the work-precision benchmark (``bench``, and so
    ``simulate(accuracy=...)``) measures the case (never a static one); ``validate`` runs every
    case (each engine's tolerances are in its profile, :mod:`ancf_models.engines.profile`), over
    0..``validated_to`` (s) where that is set (a span shorter than ``t_end``), else over 0..``t_end``.
    """

    name: str
    spec: Specification
    t_end: float | None
    benchmarked: bool = True
    static: bool = False
    load_steps: int = 10
    validated_to: float | None = None

    def __post_init__(self):
        if self.static != (self.t_end is None) or (self.static and self.benchmarked):
            raise BadInput(f"case {self.name!r}: a static case has no t_end and no benchmark, a dynamic one a t_end")
        if self.validated_to is not None and (self.t_end is None or not 0.0 < self.validated_to < self.t_end):
            raise BadInput(f"case {self.name!r}: validated_to must lie in (0, t_end = {self.t_end}) s, "
                           f"got {self.validated_to!r}")

    @property
    def validation_t_end(self) -> float | None:
        """The end (s) of ``validate``'s runs of the case: ``validated_to``, else ``t_end`` (None: static)."""
        return self.t_end if self.validated_to is None else self.validated_to


#: The paper's benchmarks, over their models' default spans.  eq. 45 is validated (the engines
#: against each other at their default settings) over 0-1.2 s only: later the rod deforms strongly
#: and the two formulations part at the paper's mesh, by about 1 % of peak (docs/validation.md);
#: its converged solution and the benchmark cover 0-2 s.
CASES = (
    NamedCase("pendulum", Pendulum(), 1.0),
    NamedCase("slider-crank-eq46", SliderCrank(moment="eq46"), 2.0),
    NamedCase("slider-crank-eq45", SliderCrank(moment="eq45"), 2.0, validated_to=1.2),
    # Kane's spin-up beam (docs/spin-up.md) at its own default step
    NamedCase("spin-up-beam", SpinUpBeam(), 20.0, benchmarked=False),
    # with rigid parts (docs/rigid-bodies.md): the pendulum with a payload of half its beam's mass at
    # the tip, the free counterpart of the spin-up beam (a hub with inertia under a torque, at its own
    # default step), the slider-crank with a slider block of 50 g (the rod's 66 g, the crank's 33 g)
    NamedCase("pendulum-tip-mass", Pendulum(tip_mass=2.0), 1.0, benchmarked=False),
    NamedCase("hub-beam", HubBeam(), 8.0, benchmarked=False),
    NamedCase("slider-crank-eq45-slider-mass", SliderCrank(moment="eq45", slider_mass=0.05), 1.2, benchmarked=False),
    # a classic large-deformation benchmark (problems/classic.py): Berzeri & Shabana's very flexible pendulum
    NamedCase("flexible-pendulum", FlexiblePendulum(), 1.0, benchmarked=False),
    # and a static one: the cantilever rolled up into a circle by an end moment, exact
    NamedCase("roll-up", RollUp(), None, benchmarked=False, static=True),
)
#: Their names, in order.
CASE_NAMES = tuple(c.name for c in CASES)
#: The names of the cases the work-precision benchmark measures.
BENCHMARK_NAMES = tuple(c.name for c in CASES if c.benchmarked)

#: Step (s) and sample interval (s) of the validation runs (a case's specification may
#: set its own, ``default_step`` and ``default_sample``).
VALIDATION_STEP = 2.5e-4
VALIDATION_SAMPLE = 1e-3


def case(name: str) -> NamedCase:
    """The named case ``name``; ValueError naming the choices otherwise."""
    for c in CASES:
        if c.name == name:
            return c
    raise BadInput(f"case must be one of {', '.join(CASE_NAMES)}, got {name!r}")


def case_of(spec: Specification) -> NamedCase:
    """The named case whose specification has ``spec``'s name (its kind and, on the slider-crank, its
    moment law); ValueError otherwise."""
    for c in CASES:
        if spec.name == c.spec.name:
            return c
    raise BadInput(f"no named case is a {type(spec).__name__}; the cases are {', '.join(CASE_NAMES)}")
