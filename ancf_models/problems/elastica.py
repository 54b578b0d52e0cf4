"""The exact large-deflection solution of a clamped cantilever under a dead tip force.

With reference arc length s/L in [0, 1], tangent angle theta (rad) and the load
parameter k = P L^2 / (E I), the (inextensible) elastica is ``theta'' = k
cos(theta)``, ``theta(0) = 0`` (clamp) and ``theta'(1) = 0`` (no moment at the
free end).  The extensible elastica (Reissner's shear-rigid beam: axial force
``N = E a eps``, bending moment ``M = E I dtheta/ds``) of slenderness ``lambda
= L sqrt(a / I)`` stretches the centre line by ``1 + eps`` with ``eps = -(k /
lambda^2) sin(theta)`` (the tangential component of the tip force over E a):
``theta'' = k (1 + eps) cos(theta)``, ``x' = (1 + eps) cos(theta)``, ``y' = (1 +
eps) sin(theta)``.  It is the continuum that both ANCF elements discretise.
:func:`tip_displacement` solves either by shooting, independently of any beam
element; :data:`MATTIASSON` holds the published (inextensible) values it is
checked against.
"""
from __future__ import annotations

import numpy as np

from ..model import checks

#: Mattiasson (1981), Int. J. Numer. Meth. Eng. 17, 145-153, table of the
#: cantilever under a dead tip force: load parameter P L^2/EI -> (horizontal,
#: vertical) tip displacement over length, both positive (towards the clamp,
#: and in the direction of the load).
MATTIASSON = {
    1.0: (0.05643, 0.30172),
    2.0: (0.16064, 0.49346),
    3.0: (0.25442, 0.60325),
    4.0: (0.32894, 0.66996),
    5.0: (0.38763, 0.71379),
    10.0: (0.55500, 0.81061),
}


def _shoot(k: float, curvature0: float, stretch: float = 0.0, dense: bool = False):
    """Integrate from the clamp with theta'(0) = ``curvature0``; ``stretch`` = k / lambda^2."""
    from scipy.integrate import solve_ivp  # only here: importing scipy.integrate is slow

    def rhs(s, y):
        theta, dtheta, _, _ = y
        scale = 1.0 - stretch * np.sin(theta)
        return [dtheta, k * scale * np.cos(theta), scale * np.cos(theta), scale * np.sin(theta)]
    return solve_ivp(rhs, (0.0, 1.0), [0.0, curvature0, 0.0, 0.0], method="DOP853",
                     rtol=1e-12, atol=1e-14, dense_output=dense)


def tip_displacement(load_parameter: float, slenderness: float | None = None) -> tuple:
    """Tip displacement over length ``(horizontal, vertical)`` for P L^2/EI = ``load_parameter``,
    of the inextensible elastica, or of the extensible one of ``slenderness`` L sqrt(a / I).

    Both are positive: horizontal towards the clamp, vertical along the load
    (the horizontal one is negative if the stretch outweighs the shortening).
    A force along -y on a beam along +x thus moves the tip by
    ``(-horizontal L, -vertical L)``.
    """
    from scipy.optimize import brentq  # only here: importing scipy.optimize is slow

    k = checks.non_negative("load_parameter", load_parameter)
    stretch = 0.0 if slenderness is None else k / checks.positive("slenderness", slenderness) ** 2
    if k == 0.0:
        return 0.0, 0.0
    # the clamp curvature theta'(0) lies in (-k (1 + k / lambda^2), 0): |theta'(0)| = k * x_tip
    bound = k * (1.0 + stretch)
    curvature0 = brentq(lambda c: _shoot(k, c, stretch).y[1, -1], -bound, 0.0, xtol=1e-15, rtol=1e-14)
    end = _shoot(k, curvature0, stretch).y[:, -1]
    return 1.0 - end[2], -end[3]
