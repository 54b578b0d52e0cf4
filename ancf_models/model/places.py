"""Where a mechanism's places are, checked against its lengths, not its coordinates: two places
are one place when nearer than :data:`~.input_limits.ONE_PLACE` of its longest beam (or than the
rounding of doubles where they are); a mechanism so far from the origin that doubles cannot resolve
its deformation (:data:`~.input_limits.POSITION_RESOLUTION`) is refused, naming the beam's ``start``
or the body's ``position`` (docs/limits.md, "Input limits")."""
from __future__ import annotations

import numpy as np

from ..errors import BadInput
from . import checks
from .input_limits import ONE_PLACE, POSITION_RESOLUTION
from .joints import Pin
from .refs import BodyPoint, NodeRef


def one_place(mechanism, a, b) -> bool:
    """Whether the positions ``a`` and ``b`` (m) of ``mechanism`` are one place: nearer than
    :data:`ONE_PLACE` of its :attr:`~.mechanism.Mechanism.length_scale`, or than the rounding of doubles
    where they are (8 of their spacings)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    far = max(float(np.abs(a).max()), float(np.abs(b).max()))
    return float(np.hypot(*(b - a))) <= ONE_PLACE * mechanism.length_scale + 8 * float(np.spacing(far))


def check_resolution(mechanism) -> None:
    """BadInput naming the first beam's ``start`` (body's ``position``) of ``mechanism`` so far from
    the origin that doubles there are farther apart than :data:`POSITION_RESOLUTION` of the shortest
    element's length (m): every engine would lose the beams' deformation to round-off."""
    shortest = min(p.beam.element_length for p in mechanism.beams)
    limit = POSITION_RESOLUTION * shortest
    bound = limit / float(np.finfo(float).eps)     # |x| up to about here: spacing <= limit
    places = [(f"beams.{p.name}.start", p.start, p.reference_nodes()[[0, -1], :2]) for p in mechanism.beams]
    places += [(f"bodies.{b.name}.position", b.position, np.asarray([b.position])) for b in mechanism.bodies]
    for name, given, points in places:
        with np.errstate(over="ignore"):   # at the largest doubles the spacing is inf: far too far
            spacing = float(np.spacing(np.abs(points).max()))
        if spacing > limit:
            raise BadInput(f"{name}: {checks.shown(tuple(given))} m lies so far from the origin that doubles "
                           f"there are {spacing:.2g} m apart, more than {POSITION_RESOLUTION:g} of the shortest "
                           f"element's length {shortest:.3g} m: the deformation cannot be resolved; place the "
                           f"mechanism within about {bound:.2g} m of the origin")


def check_coincide(mechanism, k: int, joint, a, b) -> None:
    """BadInput naming ``joints[k]`` unless its places ``a`` and ``b`` are :func:`one_place` in the
    reference configuration and lie on different parts."""
    if isinstance(a, BodyPoint) and isinstance(b, BodyPoint) and a.body == b.body:
        raise BadInput(f"joints[{k}] ({type(joint).__name__}) joins two points of the same body {a.body!r}")
    pa, pb = mechanism.position(a), mechanism.position(b)
    if not one_place(mechanism, pa, pb):
        what = "pinned" if isinstance(joint, Pin) else "clamped"
        noun = "nodes" if isinstance(a, NodeRef) and isinstance(b, NodeRef) else "places"
        raise BadInput(f"joints[{k}] ({type(joint).__name__}): {what} {noun} {a} and {b} must coincide, "
                       f"they are at {tuple(map(float, pa))} and {tuple(map(float, pb))}")
