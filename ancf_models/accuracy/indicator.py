"""How far a run is off, indicated from the run itself at no extra run's cost: its time-step part.

Every dynamic run of :func:`ancf_models.simulate` carries it: as ``Result.errors`` where neither
an estimate nor a converged solution is there (:func:`indicated`), else beside them under
``errors["indicator"]`` (:func:`beside`), so that the record of every run holds it.

The step part: the package's fixed-step integrators (generalized-alpha, and the trapezoidal rule
it becomes at spectral radius 1) err in an output ``y`` by about ``h^3 |y'''| / 12`` per step of
``h`` s (a mode of angular frequency ``w`` loses ``(w h)^2 / 12`` rad of phase per radian it
turns).  Summed over the run's steps, with ``y'''`` read from the sampled output's third
differences (``D3 y = dt^3 y'''`` over the sample interval ``dt = k h``), the ``k`` steps of one
sample interval contribute ``|D3 y| / (12 k^2)``.  The indicator is the largest such sum up to any
sample (output units), capped at the output's range (largest minus smallest value: an error past
it means the motion is lost, and the cap says as much).  Windows of four samples that hold a jump
of a law (a restart; the kink there is the motion's, not the integrator's) or an uneven interval
(the last, shortened sample) are left out.

What it does not see: the mesh part (the discretisation's error, which only a refined run
measures) and an engine's model error (the FFR's linear modes); and modes the integrator damped
out or never resolved leave no third differences.  ``simulate(..., estimate_error=True)``
(:mod:`ancf_models.accuracy.estimate`) is the thorough estimate; docs/honesty.md compares the two
with the true errors.
"""
from __future__ import annotations

import numpy as np

from ..result import INDICATED

#: The trapezoidal rule's error per step in ``h^3 y'''`` (and generalized-alpha's, nearly).
STEP_CONSTANT = 1.0 / 12.0


def step_part(times, values, step: float, jump_times=()) -> float | None:
    """The indicated time-step error of one output (its units) sampled at ``times`` (s) by a
    run with steps of ``step`` s, the laws jumping at ``jump_times`` (s): see the module.  None
    where no window of four evenly spaced samples between jumps is there to indicate it."""
    t = np.asarray(times, dtype=float)
    y = np.asarray(values, dtype=float)
    if len(y) < 4 or not step > 0:
        return None
    spacing = np.diff(t)
    k = np.maximum(np.rint(spacing / step), 1.0)
    even = np.isclose(spacing[:-2], spacing[1:-1], rtol=1e-9) & np.isclose(spacing[1:-1], spacing[2:], rtol=1e-9)
    start, end = t[:-3], t[3:]
    inside = np.zeros(len(start), dtype=bool)
    for jump in jump_times:
        if t[0] < jump < t[-1]:
            inside |= (start + 1e-9 * step < jump) & (jump < end - 1e-9 * step)
    kept = even & ~inside
    if not kept.any():
        return None
    per_window = np.where(kept, np.abs(np.diff(y, 3)) * STEP_CONSTANT / k[1:-1] ** 2, 0.0)
    return float(min(per_window.sum(), y.max() - y.min()))


def _relative(error: float, values) -> float:
    """``error`` over the output's peak magnitude; 0 for an output that stays 0 (its range, and so
    the capped error, is 0 too)."""
    peak = float(np.abs(np.asarray(values, dtype=float)).max())
    return error / peak if peak else 0.0


def indicator_outputs(result, jump_times=()) -> dict:
    """Output name -> ``{"error", "relative", "step_part"}`` of ``result`` (a dynamic Result):
    the step part (output units) and its fraction of the output's peak magnitude (None, both,
    where :func:`step_part` has nothing to go by)."""
    out = {}
    for name, values in result.outputs.items():
        error = step_part(result.times, values, result.step, jump_times)
        relative = None if error is None else _relative(error, values)
        out[name] = {"error": error, "relative": relative, "step_part": error}
    return out


def indicated(result, jump_times=()) -> dict:
    """The errors of a run that has no other (``Result.errors``): the indicator of every output,
    ``"indicated": True`` and what it is (:data:`ancf_models.result.INDICATED`)."""
    return {"source": INDICATED, "indicated": True, "outputs": indicator_outputs(result, jump_times)}


def beside(errors: dict, result, jump_times=()) -> dict:
    """``errors`` (an estimate or a comparison with a converged solution) with the indicator of
    every output of ``result`` under ``"indicator"``, for the record."""
    return {**errors, "indicator": indicator_outputs(result, jump_times)}
