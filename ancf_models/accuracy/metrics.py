"""Metrics of results, one definition each, used by every study and by the tests.

Differences and peaks of outputs, observed orders of convergence, the
Richardson estimate, fitted rates, the time at which two runs part, the
frequency of an oscillation, and the energies of a run (kinetic and gravity here, strain from the engine's own
element) and its angular momentum, of the beams, rigid bodies and point masses alike.
"""
from __future__ import annotations

import math

import numpy as np

from ..engines import get_engine
from ..errors import BadInput
from ..model.kinematics import along, element_histories, integrate_beams, quadrature
from ..model.outputs import point_history
from ..model.refs import BodyPoint, BodyRef


# ---------------------------------------------------------------- differences
def max_difference(a, b) -> float:
    """Largest absolute difference of two equally sampled histories."""
    return float(np.abs(np.asarray(a, dtype=float) - np.asarray(b, dtype=float)).max())


def peak(values) -> float:
    """Largest magnitude of a history."""
    return float(np.abs(np.asarray(values, dtype=float)).max())


def max_errors(outputs: dict, reference) -> dict:
    """:func:`max_difference` of each output of ``outputs`` (name -> history) from ``reference`` (a Result)."""
    return {name: max_difference(values, reference[name]) for name, values in outputs.items()}


def peaks(reference) -> dict:
    """:func:`peak` of each output of ``reference`` (a Result)."""
    return {name: peak(values) for name, values in reference.outputs.items()}


def same_run(a, b) -> bool:
    """Whether two Results have bit-identical times, outputs and nodal coordinates."""
    return (np.array_equal(a.times, b.times) and a.outputs.keys() == b.outputs.keys()
            and all(np.array_equal(a[n], b[n]) for n in a.outputs)
            and all(np.array_equal(a.coordinates[k], b.coordinates[k]) for k in a.coordinates))


# ---------------------------------------------------------------- convergence
def observed_order(h1: float, e1, h2: float, e2):
    """Observed order of convergence between errors ``e1`` at step ``h1`` and ``e2`` at
    ``h2``: ``log(e2 / e1) / log(h2 / h1)``; None unless both errors are > 0."""
    if not (e1 and e2) or e1 <= 0 or e2 <= 0:
        return None
    return math.log(e2 / e1) / math.log(h2 / h1)


def successive_orders(results, name: str, ratio: float = 2.0) -> np.ndarray:
    """Observed orders of output ``name`` from runs at steps that shrink by ``ratio``:
    from the differences of neighbouring runs, ``log_ratio(d_k / d_k+1)``."""
    differences = np.array([max_difference(a[name], b[name]) for a, b in zip(results, results[1:])])
    return np.log(differences[:-1] / differences[1:]) / math.log(ratio)


#: The smallest observed order a Richardson estimate uses: below it a run is outside its asymptotic
#: range (its differences do not shrink as a convergent run's do), and the estimate takes this order.
ORDER_FLOOR = 0.5


def richardson(fine, middle, coarse) -> dict:
    """Richardson check of a run ``fine`` (step h) against the same run at 2h and 4h.

    Per output: ``difference_2h = max|fine - middle|``, ``difference_4h =
    max|middle - coarse|``, ``observed_order p = log2(d4h / d2h)`` and
    ``estimated_error = d2h / (2^p - 1)`` of ``fine``, with ``p`` taken as at least
    :data:`ORDER_FLOOR` so that a run outside its asymptotic range is not declared exact.
    """
    out = {}
    for name in fine.outputs:
        d1 = max_difference(fine[name], middle[name])
        d2 = max_difference(middle[name], coarse[name])
        order = math.log2(d2 / d1) if d1 > 0 and d2 > 0 else float("nan")
        used = max(order, ORDER_FLOOR) if math.isfinite(order) else ORDER_FLOOR
        out[name] = {"difference_2h": d1, "difference_4h": d2, "observed_order": order,
                     "estimated_error": d1 / (2.0 ** used - 1.0)}
    return out


def fitted_rate(counts, errors) -> float:
    """Convergence rate: minus the least-squares slope of log(error) against log(count)."""
    return float(-np.polyfit(np.log(counts), np.log(errors), 1)[0])


def fitted_exponent(counts, values) -> float:
    """Least-squares slope of log(value) against log(count) (e.g. run time against mesh size)."""
    return -fitted_rate(counts, values)


def parting_time(times, a, b, threshold: float, scale=None, after: float = -math.inf):
    """First time (s) after ``after`` at which ``|a - b|`` exceeds ``threshold``, or None.

    With ``scale`` (a history, e.g. the reference's output) the threshold is
    relative to its running peak magnitude.
    """
    times = np.asarray(times, dtype=float)
    difference = np.abs(np.asarray(a, dtype=float) - np.asarray(b, dtype=float))
    limit = threshold if scale is None else threshold * np.maximum(
        np.maximum.accumulate(np.abs(np.asarray(scale, dtype=float))), 1e-12)
    above = np.flatnonzero((difference > limit) & (times > after))
    return float(times[above[0]]) if len(above) else None


def dominant_frequency(times, values, padding: int = 64) -> float:
    """Angular frequency (rad/s) of the strongest oscillation of a uniformly sampled history:
    the peak of its Hann-windowed spectrum (zero-padded ``padding`` times), refined by a
    parabola through the peak and its neighbours; its mean is removed first."""
    times = np.asarray(times, dtype=float)
    centred = np.asarray(values, dtype=float) - np.mean(values)
    dt = (times[-1] - times[0]) / (len(times) - 1)
    size = padding * len(centred)
    spectrum = np.abs(np.fft.rfft(centred * np.hanning(len(centred)), size))
    k = int(np.argmax(spectrum[1:-1])) + 1
    a, b, c = np.log(spectrum[k - 1:k + 2])
    shift = 0.5 * (a - c) / (a - 2.0 * b + c)
    return float(2.0 * math.pi * (k + shift) / (size * dt))


# ---------------------------------------------------------------- energies
def _rigid_parts(mechanism) -> list:
    """``(mass (kg), inertia (kg m^2), place)`` of every rigid body (at its centre of mass) and point mass."""
    return ([(b.mass, b.inertia, BodyPoint(b.name)) for b in mechanism.bodies]
            + [(m.mass, 0.0, m.where) for m in mechanism.point_masses])


def kinetic_energy(mechanism, velocities: dict) -> np.ndarray:
    """Kinetic energy (J) per sample: 1/2 integral of ``rho a |r_dot|^2`` over the beams (exact: 4 Gauss
    points), plus ``1/2 m |v|^2 (+ 1/2 J w^2)`` of every point mass (rigid body).

    ``velocities``: NodeRef -> ``[vx, vy, vx', vy']`` per sample, every node, and BodyRef -> the rate
    of its frame, every body."""
    total = integrate_beams(mechanism, velocities, lambda b, v, x, l: 0.5 * b.mass_per_length
                            * np.sum(along(v, x, l) ** 2, axis=-1))
    for mass, inertia, place in _rigid_parts(mechanism):
        v = point_history(mechanism, place, velocities)
        total = total + 0.5 * mass * np.sum(v * v, axis=-1)
        if inertia:   # |frame rate[2:]| = |w|
            total = total + 0.5 * inertia * np.sum(velocities[BodyRef(place.body)][:, 2:] ** 2, axis=-1)
    return total


def gravity_energy(mechanism, coordinates: dict) -> np.ndarray:
    """Potential energy (J) of gravity per sample: -integral of rho a g . r over the beams, minus
    ``m g . r`` of every rigid body's centre of mass and point mass (zero at y = 0 for g along -y)."""
    g = np.asarray(mechanism.gravity)
    total = integrate_beams(mechanism, coordinates, lambda b, e, x, l: -b.mass_per_length * (along(e, x, l) @ g))
    for mass, _, place in _rigid_parts(mechanism):
        total = total - mass * (point_history(mechanism, place, coordinates) @ g)
    return total


def angular_momentum(mechanism, result, about=(0.0, 0.0)) -> np.ndarray:
    """Angular momentum (kg m^2/s, counter-clockwise positive) per sample about the point ``about`` (m)
    of a ``velocities=True`` result: integral of rho a (r - about) x r_dot over the beams (exact: 4
    Gauss points), plus ``m (r - about) x v (+ J w)`` of every point mass (rigid body)."""
    if result.velocities is None:
        raise BadInput("angular_momentum needs a result of simulate(..., velocities=True)")
    q, v, centre = result.coordinates, result.velocities, np.asarray(about, dtype=float)

    def moment(r, rate):
        return (r[..., 0] - centre[0]) * rate[..., 1] - (r[..., 1] - centre[1]) * rate[..., 0]

    xs, ws = quadrature("gauss", 4)
    total: np.ndarray | float = 0.0
    for placed in mechanism.beams:
        e, e_dot, l = element_histories(q, placed), element_histories(v, placed), placed.beam.element_length
        total = total + l * placed.beam.mass_per_length * sum(
            w * moment(along(e, x, l), along(e_dot, x, l)) for x, w in zip(xs, ws)).sum(axis=1)
    for mass, inertia, place in _rigid_parts(mechanism):
        total = total + mass * moment(point_history(mechanism, place, q), point_history(mechanism, place, v))
        if inertia:
            frame, rate = q[BodyRef(place.body)], v[BodyRef(place.body)]
            total = total + inertia * (frame[:, 2] * rate[:, 3] - frame[:, 3] * rate[:, 2])
    return np.asarray(total)


def energies(mechanism, result, options=None) -> dict:
    """Kinetic, strain, gravity and total energy (J) per sample of a ``velocities=True`` result;
    the strain energy is that of the element of the engine that ran it."""
    if result.velocities is None:
        raise BadInput("energies need a result of simulate(..., velocities=True)")
    parts = {"kinetic": kinetic_energy(mechanism, result.velocities),
             "strain": get_engine(result.engine).strain_energy(mechanism, result.coordinates, options),
             "gravity": gravity_energy(mechanism, result.coordinates)}
    parts["total"] = parts["kinetic"] + parts["strain"] + parts["gravity"]
    return parts


def energy_drift(parts: dict) -> float:
    """Largest ``|E(t) - E(0)|`` relative to the largest kinetic energy of the run."""
    return float(np.abs(parts["total"] - parts["total"][0]).max() / parts["kinetic"].max())
