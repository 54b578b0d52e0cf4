"""The named cases: the paper's benchmarks with their end times and validation tolerances.

One registry, :data:`CASES`, read by ``validate``, ``bench``, ``stress``,
``simulate(accuracy=...)`` and the example scripts.
"""
from __future__ import annotations

from dataclasses import dataclass

from .paper import Pendulum, SliderCrank


@dataclass(frozen=True)
class Tolerance:
    """Largest allowed difference: ``absolute`` (output units), or ``relative``
    to the output's peak magnitude; the larger of the two when both are given."""

    absolute: float = 0.0
    relative: float = 0.0

    def allowed(self, peak: float) -> float:
        """The allowed difference for an output whose peak magnitude is ``peak``."""
        return max(self.absolute, self.relative * peak)

    def describe(self) -> str:
        """``1e-04`` or ``2% of peak``."""
        parts = ([f"{self.absolute:.0e}"] if self.absolute else []) + (
            [f"{100 * self.relative:g}% of peak"] if self.relative else [])
        return " or ".join(parts)


@dataclass(frozen=True)
class NamedCase:
    """A named case: ``spec`` over 0..``t_end`` (s); ``tolerances`` (output -> Tolerance)
    bound the difference between the Exudyn and the reference engine (docs/validation.md)."""

    name: str
    spec: object
    t_end: float
    tolerances: dict


# Tolerances: about twice the differences measured at VALIDATION_STEP (docs/validation.md).
SLIDER_CRANK_TOLERANCES = {"crank_angle": Tolerance(absolute=1e-4), "slider_x": Tolerance(absolute=1e-5),
                           "rod_midpoint_deflection": Tolerance(relative=0.005)}

#: The paper's benchmarks.  eq. 45 stops at 1.2 s: later the rod deforms strongly
#: and the two ANCF formulations part (docs/validation.md).
CASES = (
    NamedCase("pendulum", Pendulum(), 1.0,
              {"angle": Tolerance(absolute=5e-5), "tip_deflection": Tolerance(relative=0.015)}),
    NamedCase("slider-crank-eq46", SliderCrank(moment="eq46"), 2.0, SLIDER_CRANK_TOLERANCES),
    NamedCase("slider-crank-eq45", SliderCrank(moment="eq45"), 1.2, SLIDER_CRANK_TOLERANCES),
)
#: Their names, in order.
CASE_NAMES = tuple(c.name for c in CASES)

#: Step (s) and sample interval (s) of the validation runs.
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
