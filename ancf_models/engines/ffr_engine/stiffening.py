"""Geometric stiffening from every axial load: the axial shortening that bending causes.

A bent beam is shorter than its chord: to second order, the point at arc
length ``s`` moves towards the frame's origin (arc ``x0``) by

    d(s) = 1/2 q^T D(s) q,      D(s) = Phi^T (integral from x0 to s of v'^T v' dx) Phi

(signed: negative for ``s < x0``).  ``"geometric"`` keeps this shortening in the
body's kinematics, ``u(s) = u0(s) + S_l(s) q - d(s) e_x`` (Kane, Ryan & Banerjee
1987; Banerjee & Dickens 1990), and keeps, in the kinetic energy, the terms of
second order in ``q`` that it brings: the body's first moment
``w = S0 + S_bar q - 1/2 q^T D_w q`` with ``D_w = integral rho D(s) ds`` and its
inertia ``m_thetatheta = I00 + 2 I0f . q + q . q - q^T D_c q`` with
``D_c = integral rho (s - x0) D(s) ds``; at the points where joints and loads act,
positions ``r = R + A (rho0 + Phi_p q - d(s_p) e_x)`` (:mod:`.points`).  The
equations of motion are then Lagrange's for that kinetic energy: every axial load
stiffens the modes through them, as the geometric stiffness of Wallrapp and
Schwertassek for unit loads, with exactly their unit matrices,

    K_G = theta'^2 D_c + (g - a_R)_x D_w + sum over points f_x D(s_p),

the centrifugal force of the frame's rotation, gravity minus the frame origin's
acceleration along the frame's x axis, and the axial component of every force on
the body at a point (joint reactions, point forces, spring-dampers), with the
consistent terms in the frame's equations (so that the equations conserve energy,
and the reactions and accelerations of the index-3 solution do not feed a
stiffness that is not part of them).  Moments, a clamp's reaction moment and the
transverse components of forces carry no axial force in a straight beam.

``"none"`` keeps the linear kinematics: the paper's linear FFR.
"""
from __future__ import annotations

import numpy as np


class Stiffening:
    """The shortening of an :class:`~.system.FFRSystem`'s bodies.

    mode: ``"geometric"`` or ``"none"``.  Attributes: ``active``; ``units`` (2 nb, nf, nf):
    every body's ``D_c`` then every body's ``D_w`` (:class:`~.body.FlexibleBody`'s
    ``centrifugal`` and ``axial_load``), each in its body's block of the modes; ``flat``
    (2 nb + S, nf nf): those and minus every shortening point's ``K_s``
    (:class:`~.points.Points`), one row each, so that ``K_G`` of coefficients
    ``[omega_bar^2, -Re(a_loc), Re(f)]`` is one product.
    """

    def __init__(self, system, mode: str):
        self.active = mode == "geometric"
        nb, nf = system.nb, system.nf
        self.units = np.zeros((2 * nb, nf, nf))
        if self.active:
            for b, body in enumerate(system.bodies):
                block = slice(system.mode_offsets[b], system.mode_offsets[b] + body.modes)
                self.units[b, block, block] = body.centrifugal
                self.units[nb + b, block, block] = body.axial_load
        self.flat = np.concatenate([self.units.reshape(2 * nb, nf * nf),
                                    -system.points.short_units.reshape(-1, nf * nf)])
