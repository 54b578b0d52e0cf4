"""The reference solver's plain description (:mod:`reference_solver.description`) of a
:class:`~ancf_models.model.mechanism.Mechanism` and of the run settings, and the solver's states read
back as the package reports them: the one place that knows both the package's model and the solver.

Nodes are numbered beam after beam, elements too, rigid bodies in the mechanism's order; places on
beams become global nodes or element points, the laws plain callables of time (evaluated with
:mod:`math` for a float time and with NumPy for an array of times), the initial motion each node's
velocities and each body's ``(vx, vy, omega)``.
"""
from __future__ import annotations

import math

import numpy as np

from reference_solver import description as d
from reference_solver.assembly import System

from ...model.bodies import angular_rate
from ...model.laws import Constant, Piecewise, SpinUp, breakpoints
from ...model.mechanism import Clamp, ClampToBody, Mechanism, Moment, Pin, PinToGround, PointForce, Slider, SpringDamper
from ...model.refs import BeamPoint, BodyPoint, BodyRef, NodeRef
from ...settings import RunSettings, StaticSettings


def time_law(law) -> d.TimeLaw:
    """The solver's :class:`~reference_solver.description.TimeLaw` of a law of :mod:`ancf_models.model.laws`."""
    expanded = law.as_piecewise() if isinstance(law, SpinUp) else law
    smooth = expanded.pieces if isinstance(expanded, Piecewise) else (expanded,)
    return d.TimeLaw(tuple(_piece(p) for p in smooth), breakpoints(law), isinstance(law, Constant), repr(law))


def _drive(law) -> d.TimeLaw | None:
    """The time law of a driven joint's ``law``, None for a joint that is not driven."""
    return None if law is None else time_law(law)


def _piece(smooth):
    """A smooth law as ``piece(t, derivative=0)``: with :mod:`math` for a float ``t`` (s), NumPy for an array."""
    def piece(t, derivative: int = 0):
        return smooth.expression(t, np if isinstance(t, np.ndarray) else math, derivative)
    return piece


class Numbering:
    """Where the parts of ``mechanism`` are in its description: ``first_nodes`` and ``first_elements``
    (beam name -> global number of its first node, element) and ``body_numbers`` (body name -> number);
    and the solver's states read back by NodeRef and BodyRef."""

    def __init__(self, mechanism: Mechanism):
        self.mechanism = mechanism
        self.first_nodes, self.first_elements, nodes, elements = {}, {}, 0, 0
        for placed in mechanism.beams:
            self.first_nodes[placed.name], self.first_elements[placed.name] = nodes, elements
            nodes, elements = nodes + placed.beam.elements + 1, elements + placed.beam.elements
        self.body_numbers = {b.name: k for k, b in enumerate(mechanism.bodies)}

    def node(self, ref: NodeRef) -> int:
        """The global number of node ``ref`` (negative indices count from the beam's end)."""
        ref = self.mechanism.node(ref)
        return self.first_nodes[ref.beam] + ref.index

    def place(self, where):
        """The solver's place of a NodeRef, BeamPoint or BodyPoint."""
        if isinstance(where, BodyPoint):
            return d.BodyPoint(self.body_numbers[where.body], tuple(where.local))
        if isinstance(where, BeamPoint):
            start, _, xi, _ = self.mechanism.element_of(where)
            return d.ElementPoint(self.first_elements[where.beam] + start.index, xi)
        return d.Node(self.node(where))

    def coordinates(self, system: System, z, refs) -> dict:
        """Absolute ``[x, y, x', y']`` of each NodeRef of ``refs`` for solver states ``z`` (samples, n),
        the frame ``[x, y, cos, sin]`` of each BodyRef."""
        return {ref: system.bodies.frame(self.body_numbers[ref.body], z) if isinstance(ref, BodyRef)
                else system.node_coordinates(z, self.node(ref)) for ref in refs}

    def beam_nodes(self, system: System, z) -> dict:
        """Beam name -> absolute ``[x, y, x', y']`` of its nodes for solver states ``z`` (samples, n),
        shape (samples, nodes, 4)."""
        every = system.coordinates(np.asarray(z))
        return {placed.name: every[:, self.first_nodes[placed.name]:self.first_nodes[placed.name]
                                   + placed.beam.elements + 1] for placed in self.mechanism.beams}

    def velocities(self, system: System, z, v, refs) -> dict:
        """``[vx, vy, vx', vy']`` (m/s, 1/s) of each NodeRef of ``refs`` for solver states ``z`` and
        velocities ``v`` (samples, n), the rate ``[vx, vy, -w sin, w cos]`` of each BodyRef's frame."""
        return {ref: system.bodies.frame(self.body_numbers[ref.body], z, v) if isinstance(ref, BodyRef)
                else system.node_velocities(v, self.node(ref)) for ref in refs}


def describe(mechanism: Mechanism) -> tuple[d.Problem, Numbering]:
    """The solver's description of ``mechanism`` and its :class:`Numbering`; ValueError if it is not a
    Mechanism or holds a load or joint the solver does not know."""
    if not isinstance(mechanism, Mechanism):
        raise ValueError(f"mechanism must be a Mechanism, got {type(mechanism).__name__}")
    numbers = Numbering(mechanism)
    loads = tuple(_load(numbers, ld) for ld in mechanism.loads)
    joints = tuple(_joint(numbers, j) for j in mechanism.joints)
    table = mechanism.initial_velocities()
    moving = mechanism.initial_motion is not None
    beams = tuple(d.Beam(placed.reference_nodes(), placed.beam.length, placed.beam.axial_stiffness,
                         placed.beam.bending_stiffness, placed.beam.mass_per_length, placed.beam.stiffness_damping,
                         np.array([table[NodeRef(placed.name, i)] for i in range(placed.beam.elements + 1)])
                         if moving else None)
                  for placed in mechanism.beams)
    bodies = []
    for body in mechanism.bodies:
        rate = table[BodyRef(body.name)]
        bodies.append(d.RigidBody(body.mass, body.inertia, tuple(body.position), body.angle,
                                  (float(rate[0]), float(rate[1]), float(angular_rate(body.frame(), rate)))))
    point_masses = tuple(d.PointMass(numbers.place(p.where), p.mass) for p in mechanism.point_masses)
    return d.Problem(beams, joints, loads, mechanism.gravity, tuple(bodies), point_masses), numbers


def _joint(numbers: Numbering, joint):
    place = numbers.place
    if isinstance(joint, PinToGround):
        return d.PinToGround(place(joint.node))
    if isinstance(joint, Clamp):
        return d.Clamp(place(joint.node), _drive(joint.angle))
    if isinstance(joint, Pin):
        return d.Pin(place(joint.node_a), place(joint.node_b))
    if isinstance(joint, Slider):
        return d.Slider(place(joint.node), joint.direction, _drive(joint.position))
    if isinstance(joint, ClampToBody):
        return d.ClampToBody(place(joint.node), place(joint.point))
    raise ValueError(f"joints: unsupported joint {joint!r}")


def _load(numbers: Numbering, load):
    if isinstance(load, SpringDamper):
        return d.SpringDamper(d.Node(numbers.node(load.node_a)), d.Node(numbers.node(load.node_b)),
                              load.stiffness, load.damping)
    if isinstance(load, Moment):
        return d.Moment(numbers.place(load.node), time_law(load.law))
    if isinstance(load, PointForce):
        return d.PointForce(numbers.place(load.node), tuple(load.vector), time_law(load.law))
    raise ValueError(f"loads: unsupported load {load!r}")


def integration(settings: RunSettings, mechanism: Mechanism) -> d.Integration:
    """The solver's :class:`~reference_solver.description.Integration` of ``settings``; ValueError unless
    the step divides every jump of the mechanism's laws inside the run."""
    settings.check_jumps(mechanism.jump_times())
    return d.Integration(settings.t_end, settings.step, settings.steps, settings.sample_times(),
                         settings.spectral_radius, settings.newton_tolerance, dict(settings.options))


def load_stepping(settings: StaticSettings) -> d.LoadStepping:
    """The solver's :class:`~reference_solver.description.LoadStepping` of ``settings``."""
    return d.LoadStepping(settings.load_factors(), settings.newton_tolerance, dict(settings.options))
