"""Solver settings shared by every engine, validated when made."""
from __future__ import annotations

from dataclasses import field
from typing import TYPE_CHECKING

import numpy as np

from .errors import BadInput
from .model import checks
from .model.input_limits import MAX_LOAD_STEPS, MAX_SAMPLES, MAX_STEPS
from .model.values import Value

if TYPE_CHECKING:
    from .model.specification import Specification

#: Default time step (s) and sample interval (s) of dynamic runs: chosen from the
#: work-precision measurements (docs/performance.md).
DEFAULT_STEP = 1e-3
DEFAULT_SAMPLE = 1e-3
#: Default spectral radius at infinity of generalized-alpha (1: no numerical damping).
DEFAULT_SPECTRAL_RADIUS = 0.9
#: Default relative Newton tolerance (docs/performance.md).
DEFAULT_NEWTON_TOLERANCE = 1e-6


def _multiple(value: float, unit: float) -> int | None:
    """``value / unit`` if it is an integer to 1e-9 relative, else None."""
    ratio = value / unit
    n = round(ratio)
    return n if n >= 1 and abs(ratio - n) <= 1e-9 * max(1.0, ratio) else None


def _too_many(span: float, interval: float, most: int) -> bool:
    """Whether ``span / interval`` exceeds ``most`` by more than round-off (1e-9 relative): an interval
    of ``span / most`` itself, however the division rounds, is allowed."""
    return span / interval > most * (1.0 + 1e-9)


def _apart(bound: float, got: float) -> tuple:
    """``bound`` and ``got`` written with the fewest significant digits (6 at least) that tell them apart."""
    for digits in range(6, 18):
        a, b = f"{bound:.{digits}g}", f"{got:.{digits}g}"
        if a != b or bound == got:
            return a, b
    return repr(bound), repr(got)


def _options(options) -> dict:
    """A copy of the engine ``options`` if they are a dict with string keys, else ValueError."""
    if not isinstance(options, dict) or not all(isinstance(key, str) for key in options):
        raise BadInput(f"options must be a dict of option names to values, got {checks.shown(options)}")
    return dict(options)


class RunSettings(Value):
    """Settings of a dynamic run.

    - ``t_end``: end time (s), the run starts at 0 from rest.
    - ``step``: fixed time step (s); t_end, the sample interval and every load jump
      inside the run must be multiples of it.
    - ``sample``: interval (s) of the reported samples; t = 0 and t_end are included.
    - ``spectral_radius``: generalized-alpha spectral radius at infinity, in [0, 1].
    - ``newton_tolerance``: relative Newton tolerance, > 0.
    - ``options``: engine-specific options (a dict, see each engine's documentation).

    At most :data:`~ancf_models.model.input_limits.MAX_STEPS` steps and
    :data:`~ancf_models.model.input_limits.MAX_SAMPLES` samples.
    """

    t_end: float
    step: float = DEFAULT_STEP
    sample: float = DEFAULT_SAMPLE
    spectral_radius: float = DEFAULT_SPECTRAL_RADIUS
    newton_tolerance: float = DEFAULT_NEWTON_TOLERANCE
    options: dict = field(default_factory=dict)

    def __post_init__(self):
        t_end = checks.positive("t_end", self.t_end)
        step = checks.positive("step", self.step)
        sample = checks.positive("sample", self.sample)
        if step > t_end:
            raise BadInput(f"step must be <= t_end = {t_end:g} s, got {step:g}")
        if sample > t_end:
            raise BadInput(f"sample must be <= t_end = {t_end:g} s, got {sample:g}")
        if _too_many(t_end, step, MAX_STEPS):
            bound, got = _apart(t_end / MAX_STEPS, step)
            raise BadInput(f"step must be >= t_end / {MAX_STEPS:.0e} = {bound} s (a run takes at most "
                           f"{MAX_STEPS:.0e} steps), got {got}")
        if _too_many(t_end, sample, MAX_SAMPLES):
            bound, got = _apart(t_end / MAX_SAMPLES, sample)
            raise BadInput(f"sample must be >= t_end / {MAX_SAMPLES:.0e} = {bound} s (a run reports at most "
                           f"{MAX_SAMPLES:.0e} samples after t = 0), got {got}")
        if _multiple(t_end, step) is None:
            raise BadInput(f"step must divide t_end = {t_end:g} s into whole steps, got {step:g}")
        if _multiple(sample, step) is None:
            raise BadInput(f"sample must be a whole multiple of step = {step:g} s, got {sample:g}")
        rho = checks.real("spectral_radius", self.spectral_radius)
        if not 0.0 <= rho <= 1.0:
            raise BadInput(f"spectral_radius must lie in [0, 1], got {self.spectral_radius!r}")
        object.__setattr__(self, "t_end", t_end)
        object.__setattr__(self, "step", step)
        object.__setattr__(self, "sample", sample)
        object.__setattr__(self, "spectral_radius", rho)
        object.__setattr__(self, "newton_tolerance",
                           checks.positive("newton_tolerance", self.newton_tolerance))
        object.__setattr__(self, "options", _options(self.options))

    @property
    def steps(self) -> int:
        """Number of time steps, t_end / step (a whole number, checked when made)."""
        steps = _multiple(self.t_end, self.step)
        assert steps is not None
        return steps

    def sample_times(self) -> np.ndarray:
        """Sample times (s): 0, sample, 2 sample, ..., with t_end included."""
        every = _multiple(self.sample, self.step)
        indices = np.arange(0, self.steps + 1, every)
        if indices[-1] != self.steps:
            indices = np.append(indices, self.steps)
        return indices * self.step

    def check_jumps(self, jump_times) -> None:
        """Raise unless every jump time inside (0, t_end) is a multiple of step."""
        for t in jump_times:
            if 0.0 < t < self.t_end and _multiple(t, self.step) is None:
                raise BadInput(f"step must divide the load jump at t = {t:g} s into whole steps, "
                                 f"got {self.step:g}")


class StaticSettings(Value):
    """Settings of a static equilibrium solve with load stepping.

    - ``load_steps``: number of equal load increments (1 to
      :data:`~ancf_models.model.input_limits.MAX_LOAD_STEPS`); loads and gravity are
      scaled by k / load_steps at step k.
    - ``newton_tolerance``: relative Newton tolerance of each load step, > 0 (tight by
      default: looser ones leave the intermediate load steps off equilibrium,
      docs/limits.md); engines add an absolute tolerance scaled to the axial
      stiffness so that small loads do not stall at round-off.
    - ``options``: engine-specific options.
    """

    load_steps: int = 10
    newton_tolerance: float = 1e-9
    options: dict = field(default_factory=dict)

    def __post_init__(self):
        load_steps = checks.integer_at_least("load_steps", self.load_steps, 1)
        if load_steps > MAX_LOAD_STEPS:
            raise BadInput(f"load_steps must be at most {MAX_LOAD_STEPS}, got {load_steps}")
        object.__setattr__(self, "load_steps", load_steps)
        object.__setattr__(self, "newton_tolerance",
                           checks.positive("newton_tolerance", self.newton_tolerance))
        object.__setattr__(self, "options", _options(self.options))

    def load_factors(self) -> np.ndarray:
        """Load factors 1/N, 2/N, ..., 1."""
        return np.arange(1, self.load_steps + 1) / self.load_steps


def run_settings(spec: Specification, t_end: float | None = None, **settings) -> RunSettings:
    """RunSettings for ``spec``; ``t_end`` defaults to the model's ``default_t_end``, and the
    step and sample interval to its ``default_step`` and ``default_sample`` where it has them
    (else the package's defaults)."""
    if t_end is None:
        t_end = spec.default_t_end
        if t_end is None:
            raise BadInput("t_end must be given for a mechanism without a default_t_end")
    defaults = {"step": spec.default_step, "sample": spec.default_sample}
    for name, default in defaults.items():
        if settings.get(name) is None and default is not None:
            settings[name] = default
    return RunSettings(t_end=t_end, **{k: v for k, v in settings.items() if v is not None})
