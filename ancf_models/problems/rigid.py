"""The rigid-body limit of a mechanism: every beam a rigid uniform bar, integrated
independently of the engines (the limit E -> infinity that a very stiff run must approach).

Each bar has the coordinates of its centre of mass and its angle, ``(x_c, y_c, theta)``,
mass ``rho a L`` and moment of inertia ``rho a L^3 / 12``.  The joints are the same as
the engines' (positions of nodes or points, slopes by the bar's direction); the equations
of motion with Lagrange multipliers are solved for the accelerations at each instant (index
1, with Baumgarte stabilisation of the position and velocity constraints) and integrated by
DOP853 at a tight tolerance.  The result holds the nodal coordinates ``[x, y, x', y']`` of
every node (the slope is the bar's unit direction), so that the outputs of
:mod:`ancf_models.model.outputs` evaluate on it as on any engine's run.

Loads: moments, dead point forces, spring-dampers between nodes and gravity; driven clamps
and sliders follow their laws.  Redundant joints (a rigid bar clamped twice) are solved in
the least-squares sense, which gives the unique accelerations of consistent constraints.
"""
from __future__ import annotations

import math

import numpy as np

from ..errors import BadInput
from ..model import laws
from ..model.mechanism import Clamp, Mechanism, Moment, Pin, PinToGround, PointForce, Slider, SpringDamper
from ..model.refs import BeamPoint, NodeRef

#: Baumgarte's stabilisation rate (1/s) of the position and velocity constraints.
BAUMGARTE_RATE = 20.0


class _Bars:
    """The bars of ``mechanism``: index, arc length of a place from the centre, mass matrix."""

    def __init__(self, mechanism: Mechanism):
        self.mechanism = mechanism
        self.index = {b.name: k for k, b in enumerate(mechanism.beams)}
        self.half = np.array([0.5 * b.beam.length for b in mechanism.beams])
        mass = np.array([b.beam.mass_per_length * b.beam.length for b in mechanism.beams])
        inertia = mass * np.array([b.beam.length for b in mechanism.beams]) ** 2 / 12.0
        self.mass = mass
        self.diagonal = np.column_stack([mass, mass, inertia]).ravel()

    def place(self, where) -> tuple:
        """``(bar index, arc length from the centre in m)`` of a NodeRef or BeamPoint."""
        beam = self.mechanism.beam(where.beam).beam
        if isinstance(where, BeamPoint):
            s = where.fraction * beam.length
        else:
            s = self.mechanism.node(where).index * beam.element_length
        k = self.index[where.beam]
        return k, s - self.half[k]

    def initial(self) -> tuple:
        """Coordinates and velocities of the bars at t = 0 (the reference configuration)."""
        q, v = [], []
        motion = self.mechanism.initial_motion
        for b, half in zip(self.mechanism.beams, self.half):
            c = np.array(b.start) + half * np.array([math.cos(b.angle), math.sin(b.angle)])
            q += [c[0], c[1], b.angle]
            if motion is None:
                v += [0.0, 0.0, 0.0]
            else:
                w = motion.angular_velocity
                v += [motion.velocity[0] - w * (c[1] - motion.center[1]),
                      motion.velocity[1] + w * (c[0] - motion.center[0]), w]
        return np.array(q), np.array(v)


def _point(q, v, k, s):
    """Position, velocity, Jacobian row block (2 x 3) and the velocity-product term of the point
    at arc length ``s`` from the centre of bar ``k``."""
    x, y, th = q[3 * k:3 * k + 3]
    w = v[3 * k + 2]
    t = np.array([math.cos(th), math.sin(th)])
    n = np.array([-t[1], t[0]])
    r = np.array([x, y]) + s * t
    jac = np.column_stack([np.eye(2), s * n])
    return r, jac @ v[3 * k:3 * k + 3], jac, -s * w * w * t


def _constraints(bars: _Bars, q, v, t):
    """Rows of the constraints at time ``t``: (residual C, its rate C', Jacobian C_q, gamma),
    where C_q q'' = gamma holds on the motion."""
    mech = bars.mechanism
    n = len(q)
    rows = []   # (residual, rate, jacobian row (n,), gamma)

    def add(value, rate, jac_cols, gamma):
        rows.append((value, rate, jac_cols, gamma))

    def point_rows(where, target, target_rate, target_acc, normal=None):
        k, s = bars.place(where)
        r, rv, jac, quad = _point(q, v, k, s)
        big = np.zeros((2, n))
        big[:, 3 * k:3 * k + 3] = jac
        directions = np.eye(2) if normal is None else normal[None, :]
        for d in directions:
            add(d @ (r - target), d @ (rv - target_rate), d @ big, d @ (target_acc - quad))

    for joint in mech.joints:
        if isinstance(joint, (PinToGround, Clamp)):
            ref = mech.reference(_node(joint.node))
            point_rows(joint.node, ref[:2], np.zeros(2), np.zeros(2))
            if isinstance(joint, Clamp):
                k, _ = bars.place(joint.node)
                base = math.atan2(ref[3], ref[2])
                angle = joint.angle
                drive = [float(laws.evaluate(angle, t, d)) for d in range(3)] if angle is not None else [0.0] * 3
                row = np.zeros(n)
                row[3 * k + 2] = 1.0
                add(_wrap(q[3 * k + 2] - base - drive[0]), v[3 * k + 2] - drive[1], row, drive[2])
        elif isinstance(joint, Slider):
            ref = mech.reference(_node(joint.node))
            if joint.position is not None:
                p = [float(laws.evaluate(joint.position, t, d)) for d in range(3)]
                point_rows(joint.node, ref[:2] + p[0] * joint.tangent, p[1] * joint.tangent, p[2] * joint.tangent)
            else:
                point_rows(joint.node, ref[:2], np.zeros(2), np.zeros(2), normal=joint.normal)
        elif isinstance(joint, Pin):
            ka, sa = bars.place(joint.node_a)
            kb, sb = bars.place(joint.node_b)
            ra, va, ja, qa = _point(q, v, ka, sa)
            rb, vb, jb, qb = _point(q, v, kb, sb)
            big = np.zeros((2, n))
            big[:, 3 * ka:3 * ka + 3] += ja
            big[:, 3 * kb:3 * kb + 3] -= jb
            for d in np.eye(2):
                add(d @ (ra - rb), d @ (va - vb), d @ big, d @ (qb - qa))
    if not rows:
        return np.zeros(0), np.zeros(0), np.zeros((0, n)), np.zeros(0)
    value, rate, jac, gamma = (np.array(col) for col in zip(*rows))
    return value, rate, jac, gamma


def _node(where) -> NodeRef:
    """``where``, a beam node (the limit has no rigid bodies: :func:`rigid_limit` refuses them)."""
    if not isinstance(where, NodeRef):
        raise BadInput(f"the rigid-body limit joins beam nodes only, got {where!r}")
    return where


def _wrap(angle: float) -> float:
    """``angle`` (rad) wrapped into [-pi, pi)."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def _forces(bars: _Bars, q, v, t) -> np.ndarray:
    """Generalized applied forces on the bar coordinates at time ``t``."""
    mech = bars.mechanism
    f = np.zeros(len(q))
    g = np.array(mech.gravity)
    for k, m in enumerate(bars.mass):
        f[3 * k:3 * k + 2] += m * g
    for load in mech.loads:
        if isinstance(load, Moment):
            k, _ = bars.place(load.node)
            f[3 * k + 2] += float(laws.evaluate(load.law, t))
        elif isinstance(load, PointForce):
            k, s = bars.place(load.node)
            _, _, jac, _ = _point(q, v, k, s)
            f[3 * k:3 * k + 3] += jac.T @ (float(laws.evaluate(load.law, t)) * np.array(load.vector))
        elif isinstance(load, SpringDamper):
            ka, sa = bars.place(load.node_a)
            kb, sb = bars.place(load.node_b)
            ra, va, ja, _ = _point(q, v, ka, sa)
            rb, vb, jb, _ = _point(q, v, kb, sb)
            d0 = mech.reference(load.node_a)[:2] - mech.reference(load.node_b)[:2]
            force_b = load.stiffness * (ra - rb - d0) + load.damping * (va - vb)
            f[3 * kb:3 * kb + 3] += jb.T @ force_b
            f[3 * ka:3 * ka + 3] -= ja.T @ force_b
    return f


def rigid_limit(mechanism: Mechanism, times, rtol: float = 1e-10) -> dict:
    """Nodal coordinates (NodeRef -> array (len(times), 4): ``[x, y, x', y']``) of every node
    of ``mechanism`` at ``times`` (s, increasing from 0) with every beam rigid.

    Integrated by DOP853 at relative tolerance ``rtol`` piece by piece between the load
    laws' jumps.  ValueError if the integration fails, or for a mechanism with rigid bodies or
    point masses (not taken yet).
    """
    from scipy.integrate import solve_ivp  # only here: importing scipy.integrate is slow

    if mechanism.bodies or mechanism.point_masses:
        raise BadInput("the rigid-body limit takes mechanisms of beams only, without rigid bodies or point masses")
    times = np.asarray(times, dtype=float)
    bars = _Bars(mechanism)
    q0, v0 = bars.initial()
    n = len(q0)
    alpha = BAUMGARTE_RATE

    def rhs(t, y):
        q, v = y[:n], y[n:]
        value, rate, jac, gamma = _constraints(bars, q, v, t)
        m = len(value)
        system = np.zeros((n + m, n + m))
        system[:n, :n] = np.diag(bars.diagonal)
        system[:n, n:] = jac.T
        system[n:, :n] = jac
        right = np.concatenate([_forces(bars, q, v, t), gamma - 2.0 * alpha * rate - alpha * alpha * value])
        solution = np.linalg.lstsq(system, right, rcond=None)[0]
        return np.concatenate([v, solution[:n]])

    y = np.concatenate([q0, v0])
    states: list = []
    for t0, t1 in laws.segments(0.0, float(times[-1]), mechanism.jump_times()):
        wanted = times[((times > t0) | ((times == t0) & (not states))) & (times <= t1)]
        grid = np.union1d(wanted, [t1])
        sol = solve_ivp(rhs, (t0, t1), y, method="DOP853", rtol=rtol, atol=rtol * 1e-2, t_eval=grid)
        if not sol.success:
            raise BadInput(f"the rigid-body limit failed at t = {sol.t[-1]:g}: {sol.message}")
        states.append(sol.y.T[np.isin(grid, wanted)])
        y = sol.y[:, -1]
    q = np.concatenate(states)[:, :n]
    out = {}
    for placed in mechanism.beams:
        k = bars.index[placed.name]
        th = q[:, 3 * k + 2]
        t = np.column_stack([np.cos(th), np.sin(th)])
        for i in range(placed.beam.elements + 1):
            s = i * placed.beam.element_length - bars.half[k]
            out[NodeRef(placed.name, i)] = np.column_stack([q[:, 3 * k:3 * k + 2] + s * t, t])
    return out


def rigid_outputs(mechanism: Mechanism, times) -> dict:
    """Output name -> values at ``times`` (s) of ``mechanism``'s outputs in the rigid-body limit."""
    q = rigid_limit(mechanism, times)
    return {o.name: o.evaluate(mechanism, q) for o in mechanism.outputs}
