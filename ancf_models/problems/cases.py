"""The named cases: the paper's benchmarks with their end times and validation tolerances.

One registry, :data:`CASES`, read by ``validate``, ``bench``, ``stress``,
``simulate(accuracy=...)`` and the example scripts.
"""
from __future__ import annotations


from ..model.values import Value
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
        """``0.0001`` or ``2% of peak``."""
        parts = ([f"{self.absolute:.2g}"] if self.absolute else []) + (
            [f"{100 * self.relative:g}% of peak"] if self.relative else [])
        return " or ".join(parts)


class NamedCase(Value):
    """A named case: ``spec`` over 0..``t_end`` (s).

    ``tolerances``: engine name -> {output -> Tolerance}: how far each engine's
    outputs may lie from those of :data:`REFERENCE_ENGINE` (docs/validation.md).
    ``benchmarked``: whether the work-precision benchmark (``bench``, and so
    ``simulate(accuracy=...)``) measures the case; ``validate`` runs every case.
    """

    name: str
    spec: object
    t_end: float
    tolerances: dict
    benchmarked: bool = True


#: The engine every other is validated against: the paper's own element (eq. 14).
REFERENCE_ENGINE = "reference"


def _slider_crank(ffr_crank: float, ffr_slider: float, ffr_midpoint: float) -> dict:
    return {"exudyn": {"crank_angle": Tolerance(absolute=1e-4), "slider_x": Tolerance(absolute=1e-5),
                       "rod_midpoint_deflection": Tolerance(relative=0.005)},
            "ffr": {"crank_angle": Tolerance(absolute=ffr_crank), "slider_x": Tolerance(absolute=ffr_slider),
                    "rod_midpoint_deflection": Tolerance(relative=ffr_midpoint)}}


# Tolerances: about twice the differences measured at VALIDATION_STEP (docs/validation.md);
# the FFR engine with its default options (the paper's modes, geometric stiffening).
#: The paper's benchmarks.  eq. 45 stops at 1.2 s: later the rod deforms strongly
#: and the formulations part (docs/validation.md).
CASES = (
    NamedCase("pendulum", Pendulum(), 1.0,
              {"exudyn": {"angle": Tolerance(absolute=5e-5), "tip_deflection": Tolerance(relative=0.015)},
               "ffr": {"angle": Tolerance(absolute=2e-4), "tip_deflection": Tolerance(relative=0.04)}}),
    NamedCase("slider-crank-eq46", SliderCrank(moment="eq46"), 2.0, _slider_crank(1.5e-3, 3e-4, 0.07)),
    NamedCase("slider-crank-eq45", SliderCrank(moment="eq45"), 1.2, _slider_crank(1.5e-3, 1.2e-4, 0.08)),
    # Kane's spin-up beam (docs/spin-up.md) at its own default step; the FFR's linear kinematics
    # lack the foreshortening of the tip's axial displacement, so only its deflection is bounded.
    NamedCase("spin-up-beam", SpinUpBeam(), 20.0,
              {"exudyn": {"hub_angle": Tolerance(absolute=1e-8), "tip_deflection": Tolerance(relative=0.008),
                          "tip_axial_displacement": Tolerance(relative=0.009)},
               "ffr": {"hub_angle": Tolerance(absolute=1e-8), "tip_deflection": Tolerance(relative=0.035)}},
              benchmarked=False),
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
    raise ValueError(f"case must be one of {', '.join(CASE_NAMES)}, got {name!r}")


def case_of(spec) -> NamedCase:
    """The named case whose specification is of ``spec``'s kind (and moment law); ValueError otherwise."""
    for c in CASES:
        if type(spec) is type(c.spec) and getattr(spec, "moment", None) == getattr(c.spec, "moment", None):
            return c
    raise ValueError(f"no named case is a {type(spec).__name__}; the cases are {', '.join(CASE_NAMES)}")
