"""How far a run is off, indicated from the run itself at no extra run's cost: its time-step part,
the paper's element's mesh part and the FFR's model part.

Every dynamic run of :func:`ancf_models.simulate` carries it: as ``Result.errors`` where neither
an estimate nor a converged solution is there (:func:`indicated`), else beside them under
``errors["indicator"]`` (:func:`beside`), so that the record of every run holds it.

The step part: the package's fixed-step integrators (generalized-alpha, and the trapezoidal rule
it becomes at spectral radius 1) err in an output ``y`` by about ``h^3 |y'''| / 12`` per step of
``h`` s (a mode of angular frequency ``w`` loses ``(w h)^2 / 12`` rad of phase per radian it
turns).  Summed over the run's steps, with ``y'''`` read from the sampled output's third
differences (``D3 y = dt^3 y'''`` over the sample interval ``dt = k h``), the ``k`` steps of one
sample interval contribute ``|D3 y| / (12 k^2)``.  Windows of four samples that hold a jump of a
law (a restart; the kink there is the motion's, not the integrator's) or an uneven interval (the
last, shortened sample) are left out.

A phase error saturates: a mode that loses more than a radian of phase over the run's span ``T``
(angular frequency above ``w_c = (12 / (h^2 T))^(1/3)``, where ``(w h)^2 w T / 12 = 1``) is off by
at most twice its amplitude (two sinusoids of one amplitude differ by at most twice it), however
large its sum grows.  So the output is split at ``w_c`` (between jumps, piece by piece: the line
through a piece's ends kept whole, the rest's sine series cut at ``w_c``), and the step part is
the smaller of the whole sum and the sum of the band below ``w_c`` plus twice the largest value
of the band above; capped at the output's range (largest minus smallest value: an error past it
means the motion is lost, and the cap says as much).

The mesh part, where the engine indicates one: the paper's element (the reference engine) leaves
out a part of its arc's axial strain, and the stretch that leaves in its beams
(:mod:`ancf_models.engines.reference_engine.stretch`) is added, in a position whole and in an
angle over the shortest beam's length (:func:`mesh_part`).

The model part, where the engine indicates one: the FFR's linear modes represent the kinematics of
second order in the elastic rotation only as far as their geometric stiffening goes, and the
shortening of its most rotated beam, ``theta^2 L / 6`` (a slope growing linearly to the largest
elastic rotation ``theta`` along its length ``L``), is added the same way (:func:`model_part`).

What it does not see: the mesh part of the other engines (the discretisation's error of Exudyn's
cable and of the FFR's modes, which only a refined run measures); and modes the integrator damped
out or never resolved leave no third differences.  ``simulate(..., estimate_error=True)``
(:mod:`ancf_models.accuracy.estimate`) is the thorough estimate; docs/honesty.md compares the two
with the true errors.
"""
from __future__ import annotations

import numpy as np

from ..result import INDICATED

#: The trapezoidal rule's error per step in ``h^3 y'''`` (and generalized-alpha's, nearly).
STEP_CONSTANT = 1.0 / 12.0
#: Phase (rad) a mode loses over the run past which its error grows no more with the sum ...
SATURATION_PHASE = 1.0
#: ... but stays within this many times the mode's amplitude.
SATURATED_ERROR = 2.0


def saturation_frequency(step: float, span: float) -> float:
    """The angular frequency (rad/s) of the mode that loses SATURATION_PHASE rad of phase over
    ``span`` s at steps of ``step`` s (``(w h)^2 w span / 12``); the modes above it have saturated."""
    return (SATURATION_PHASE / (STEP_CONSTANT * step ** 2 * span)) ** (1.0 / 3.0)


def _pieces(t: np.ndarray, step: float, jump_times) -> list:
    """``(first, last)`` sample indices (inclusive) of the runs of evenly spaced samples between the
    jumps of a law: a jump on a sample ends one piece there and starts the next; a jump between two
    samples parts them; a change of spacing (the last, shortened sample) starts a new piece."""
    cuts = set()
    for jump in jump_times:
        if t[0] < jump < t[-1]:
            i = int(np.searchsorted(t, jump))   # t[i - 1] < jump <= t[i]
            cuts.add((i, i) if abs(t[i] - jump) <= 1e-9 * step else (i - 1, i))
    spacing = np.diff(t)
    for change in np.nonzero(~np.isclose(spacing[1:], spacing[:-1], rtol=1e-9))[0]:
        cuts.add((int(change) + 1, int(change) + 1))
    pieces, first = [], 0
    for last, following in sorted(cuts):
        pieces.append((first, last))
        first = following
    pieces.append((first, len(t) - 1))
    return pieces


def _low_band(t: np.ndarray, y: np.ndarray, step: float, jump_times, omega: float) -> np.ndarray:
    """``y`` with its content above ``omega`` (rad/s) removed, piece by piece (:func:`_pieces`): the
    line through a piece's ends kept, the rest's sine series (zero at both ends) cut at ``omega``."""
    low = y.copy()
    for first, last in _pieces(t, step, jump_times):
        n = last - first
        if n < 3:
            continue
        line = np.linspace(y[first], y[last], n + 1)
        rest = y[first:last + 1] - line
        scale = float(np.abs(rest).max())   # the transform of the scaled rest: no overflow near the largest doubles
        if not scale:
            continue
        spectrum = np.fft.rfft(np.concatenate([rest, -rest[-2:0:-1]]) / scale)   # odd about both ends: a sine series
        spectrum[np.pi * np.arange(n + 1) / (t[last] - t[first]) > omega] = 0.0   # sin(j pi (t - t_first) / span)
        low[first:last + 1] = line + scale * np.fft.irfft(spectrum, 2 * n)[:n + 1]
    return low


def summed(t: np.ndarray, y: np.ndarray, step: float, jump_times=()) -> float | None:
    """The step part of ``y`` (units of ``y``) sampled at ``t`` (s) before it saturates: the sum of
    ``|D3 y| / (12 k^2)`` over the windows kept (see the module); None where none is kept."""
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
    return float(np.where(kept, np.abs(np.diff(y, 3)) * STEP_CONSTANT / k[1:-1] ** 2, 0.0).sum())


def step_part(times, values, step: float, jump_times=()) -> float | None:
    """The indicated time-step error of one output (its units) sampled at ``times`` (s) by a
    run with steps of ``step`` s, the laws jumping at ``jump_times`` (s): see the module.  None
    where no window of four evenly spaced samples between jumps is there to indicate it."""
    t = np.asarray(times, dtype=float)
    y = np.asarray(values, dtype=float)
    if len(y) < 4 or not step > 0:
        return None
    with np.errstate(over="ignore", invalid="ignore"):   # values near the doubles' largest: inf, capped
        whole = summed(t, y, step, jump_times)
        spread = float(y.max() - y.min())
    if whole is None or not np.isfinite(spread):   # (no band split there: it would overflow)
        return None if whole is None else float(min(whole, spread))
    low = _low_band(t, y, step, jump_times, saturation_frequency(step, float(t[-1] - t[0])))
    saturated = (summed(t, low, step, jump_times) or 0.0) + SATURATED_ERROR * float(np.abs(y - low).max())
    return float(min(whole, saturated, spread))


def _relative(error: float, values) -> float:
    """``error`` over the output's peak magnitude; 0 for an output that stays 0 (its range, and so
    the capped error, is 0 too)."""
    peak = float(np.abs(np.asarray(values, dtype=float)).max())
    return error / peak if peak else 0.0


def _in_unit(result, name: str, key: str, field: str) -> float | None:
    """The displacement ``result.info[key][field]`` (m) that an engine reports of its run, in the output
    ``name``'s unit: whole in a position (m), over ``result.info[key]["lever"]`` (the shortest beam's
    length) in an angle (rad); None where the engine reports none and for another unit (a rate)."""
    found = result.info.get(key)
    unit = result.units.get(name)
    if not found or unit not in ("m", "rad"):
        return None
    return found[field] if unit == "m" else found[field] / found["lever"]


def mesh_part(result, name: str) -> float | None:
    """The mesh part the run's engine indicates of itself in the output ``name`` (its unit): the
    stretch the paper's element's chord-frame strains leave (the reference engine,
    ``info["chord_stretch"]``: :mod:`ancf_models.engines.reference_engine.stretch`); see
    :func:`_in_unit`."""
    return _in_unit(result, name, "chord_stretch", "stretch")


def model_part(result, name: str) -> float | None:
    """The model part the run's engine indicates of itself in the output ``name`` (its unit): the
    FFR's shortening, ``theta^2 L / 6`` of its beam of largest elastic rotation ``theta``, the
    second-order kinematics its linear modes represent only as far as their geometric stiffening
    goes (``info["shortening"]``: :meth:`ancf_models.engines.ffr_engine.system.FFRSystem.shortening`);
    see :func:`_in_unit`."""
    return _in_unit(result, name, "shortening", "shortening")


def indicator_outputs(result, jump_times=()) -> dict:
    """Output name -> ``{"error", "relative", "step_part", "mesh_part", "model_part"}`` of
    ``result`` (a dynamic Result): the step, mesh and model parts (output units; the latter two None
    where the engine indicates none, :func:`mesh_part`, :func:`model_part`), their sum capped at the
    output's range (``error``) and its fraction of the output's peak magnitude (``error`` and
    ``relative`` None where :func:`step_part` has nothing to go by)."""
    out = {}
    for name, values in result.outputs.items():
        step = step_part(result.times, values, result.step, jump_times)
        mesh, model = mesh_part(result, name), model_part(result, name)
        error = None if step is None else float(min(step + (mesh or 0.0) + (model or 0.0),
                                                    np.ptp(np.asarray(values, dtype=float))))
        relative = None if error is None else _relative(error, values)
        out[name] = {"error": error, "relative": relative, "step_part": step, "mesh_part": mesh, "model_part": model}
    return out


def indicated(result, jump_times=()) -> dict:
    """The errors of a run that has no other (``Result.errors``): the indicator of every output,
    ``"indicated": True`` and what it is (:data:`ancf_models.result.INDICATED`)."""
    return {"source": INDICATED, "indicated": True, "outputs": indicator_outputs(result, jump_times)}


def beside(errors: dict, result, jump_times=()) -> dict:
    """``errors`` (an estimate or a comparison with a converged solution) with the indicator of
    every output of ``result`` under ``"indicator"``, for the record."""
    return {**errors, "indicator": indicator_outputs(result, jump_times)}
