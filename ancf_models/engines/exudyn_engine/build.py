"""Building a mechanism into an Exudyn ``MainSystem``.

Each beam node is a ``NodePoint2DSlope1`` and each element an
``ObjectANCFCable2D``; coincident nodes of two beams stay separate nodes joined
by two coordinate constraints (positions equal, slopes free).  Pins, clamps and
sliders are linear ``CoordinateConstraint``s (an ``ObjectConnectorCoordinate``
for an inclined guide), solved as Lagrange multipliers, or coordinate springs
under an explicit solver.  A rigid body is Exudyn's planar ``ObjectRigidBody2D`` on a
``NodeRigidBody2D`` (centre of mass and angle); its joints are Exudyn's joints on markers
at its points (``ObjectJointRevolute2D`` for pins, ``ObjectJointGeneric`` for clamps,
sliders and driven bodies), kept as Lagrange multipliers.  A point mass is a
``MassPoint2D`` on the beam node, or, inside an element, an ``ObjectGenericODE2`` adding
its mass matrix ``m S^T S`` (eq. 2) to the element's two nodes.  Moments are
``LoadTorqueVector``s and forces ``LoadForceVector``s whose time law runs in C++ as a
symbolic user function; gravity is ``LoadMassProportional`` (a ``forceVector`` for a
point mass inside an element).  Only the nodes and bodies whose coordinates are asked
for get a sensor, stored in memory; no graphics, no solution file.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import exudyn as exu
import numpy as np
from exudyn.advancedUtilities import CreateSymbolicUserFunction
from exudyn.itemInterface import (
    CoordinateConstraint,
    LoadForceVector,
    LoadMassProportional,
    LoadTorqueVector,
    MarkerBodyMass,
    MarkerBodyPosition,
    MarkerBodyRigid,
    MarkerNodeCoordinate,
    MarkerNodePosition,
    MarkerNodeRigid,
    MassPoint2D,
    NodePoint2DSlope1,
    NodePointGround,
    NodeRigidBody2D,
    ObjectANCFCable2D,
    ObjectConnectorCartesianSpringDamper,
    ObjectConnectorCoordinate,
    ObjectConnectorCoordinateSpringDamper,
    ObjectGenericODE2,
    ObjectGround,
    ObjectJointGeneric,
    ObjectJointRevolute2D,
    ObjectRigidBody2D,
    SensorNode,
)

from ...errors import BadInput
from ...model import laws
from ...model.bodies import angular_rate
from ...model.kinematics import hermite
from ...model.mechanism import (
    Clamp,
    ClampToBody,
    Mechanism,
    Moment,
    Pin,
    PinToGround,
    PointForce,
    Slider,
    SpringDamper,
)
from ...model.refs import BeamPoint, BodyPoint, BodyRef, NodeRef


@dataclass(eq=False)   # holds a MainSystem: compared by identity
class ExudynModel:
    """A mechanism built into Exudyn.

    ``mbs`` is the MainSystem (kept alive by ``container``); ``nodes`` maps each
    NodeRef to its Exudyn node index, ``elements`` each ``(beam name, element index)``
    to its ``ObjectANCFCable2D``, ``bodies`` each rigid body's name to its
    ``(NodeRigidBody2D, ObjectRigidBody2D)`` numbers and ``joints`` each joint's index in
    ``mechanism.joints`` to the Exudyn objects that make it; ``sensors`` maps the
    reported NodeRefs and BodyRefs to their sensor, ``velocity_sensors`` to their velocity
    sensor; ``timed_loads`` lists the ``(load index, mechanism load)`` pairs whose law is set
    per time segment, ``driven_joints`` the ``(object, law, offset slot, base)`` of the
    joints whose offset follows a law; ``reference`` holds each sensed node's reference
    coordinates (a body's ``[x, y, angle]``).
    """

    container: Any
    mbs: Any
    nodes: dict
    sensors: dict
    reference: dict
    timed_loads: list = field(default_factory=list)
    user_functions: list = field(default_factory=list)
    driven_joints: list = field(default_factory=list)
    driven_coordinates: list = field(default_factory=list)
    velocity_sensors: dict = field(default_factory=dict)
    elements: dict = field(default_factory=dict)
    joints: dict = field(default_factory=dict)
    bodies: dict = field(default_factory=dict)

    def absolute(self, ref, data: np.ndarray) -> np.ndarray:
        """Absolute coordinates of ``ref`` per sample from its sensor rows ``[t, displacements...]``:
        a node's ``[x, y, x', y']``, a body's frame ``[x, y, cos, sin]``."""
        state = data[:, 1:] + self.reference[ref]
        if isinstance(ref, BodyRef):
            return np.column_stack([state[:, :2], np.cos(state[:, 2]), np.sin(state[:, 2])])
        return state[:, :4]

    def rates(self, ref, coordinates: np.ndarray, data: np.ndarray) -> np.ndarray:
        """Velocities of ``ref`` per sample from its velocity sensor rows: a node's
        ``[vx, vy, vx', vy']``, the rate ``[vx, vy, -w sin, w cos]`` of a body's frame
        ``coordinates`` (from :meth:`absolute`)."""
        if isinstance(ref, BodyRef):
            w = data[:, 3]
            return np.column_stack([data[:, 1:3], -w * coordinates[:, 3], w * coordinates[:, 2]])
        return data[:, 1:5]


def build(mechanism: Mechanism, nodes=(), reduced_integration: int = 0, penalty=None,
          velocities: bool = False) -> ExudynModel:
    """Put ``mechanism`` into a new Exudyn ``MainSystem`` and assemble it.

    ``nodes``: NodeRefs and BodyRefs to sense (absolute coordinates are reconstructed from
    the sensed displacements).  ``penalty``: None for joints as constraints,
    or a stiffness (N/m) for joints as coordinate springs (explicit solvers; not for the
    joints of rigid bodies, which need the generalized-alpha solver).
    ``velocities``: sense the velocities of ``nodes`` too.
    Returns the :class:`ExudynModel`.
    """
    container = exu.SystemContainer()
    mbs = container.AddSystem()
    node_index, element_index, body_index = {}, {}, {}
    initial = mechanism.initial_velocities()
    for placed in mechanism.beams:
        beam = placed.beam
        for i, ref in enumerate(placed.reference_nodes()):
            node = NodeRef(placed.name, i)
            node_index[node] = mbs.AddNode(NodePoint2DSlope1(referenceCoordinates=list(ref),
                                                             initialVelocities=list(initial[node])))
        for k in range(beam.elements):
            element_index[(placed.name, k)] = mbs.AddObject(ObjectANCFCable2D(
                nodeNumbers=[node_index[NodeRef(placed.name, k)], node_index[NodeRef(placed.name, k + 1)]],
                length=beam.element_length, massPerLength=beam.mass_per_length,
                axialStiffness=beam.axial_stiffness, bendingStiffness=beam.bending_stiffness,
                axialDamping=beam.stiffness_damping * beam.axial_stiffness,
                bendingDamping=beam.stiffness_damping * beam.bending_stiffness,
                useReducedOrderIntegration=reduced_integration))
    for body in mechanism.bodies:
        frame, rate = body.frame(), initial[BodyRef(body.name)]
        node = mbs.AddNode(NodeRigidBody2D(referenceCoordinates=[*body.position, body.angle],
                                           initialVelocities=[*rate[:2], float(angular_rate(frame, rate))]))
        body_index[body.name] = (node, mbs.AddObject(ObjectRigidBody2D(mass=body.mass, inertia=body.inertia,
                                                                       nodeNumber=node)))
    masses = [_add_point_mass(mbs, mechanism, m, node_index, element_index) for m in mechanism.point_masses]

    ground: list[int] = []  # the ground coordinate marker, made when first needed
    ground_body: list[int] = []

    def ground_marker():
        if not ground:
            node = mbs.AddNode(NodePointGround(referenceCoordinates=[0.0, 0.0, 0.0]))
            ground.append(mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node, coordinate=0)))
        return ground[0]

    def ground_frame(where, turn: float = 0.0):
        """A rigid marker fixed in space at the reference position of ``where``, turned by ``turn`` (rad)."""
        if not ground_body:
            ground_body.append(mbs.AddObject(ObjectGround(referencePosition=[0.0, 0.0, 0.0])))
        x, y = mechanism.position(where)
        return mbs.AddMarker(MarkerBodyRigid(bodyNumber=ground_body[0],
                                             localHT=_frame(turn, [x, y, 0.0])))

    def coordinate(ref, c):
        node = body_index[ref.body][0] if isinstance(ref, BodyPoint) else node_index[mechanism.node(ref)]
        return mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node, coordinate=c))

    def position_marker(where):
        if isinstance(where, BodyPoint):
            return mbs.AddMarker(MarkerBodyPosition(bodyNumber=body_index[where.body][1],
                                                    localPosition=[*where.local, 0.0]))
        return mbs.AddMarker(MarkerNodePosition(nodeNumber=node_index[mechanism.node(where)]))

    def rigid_marker(where, turn: float = 0.0):
        if isinstance(where, BodyPoint):
            return mbs.AddMarker(MarkerBodyRigid(bodyNumber=body_index[where.body][1],
                                                 localHT=_frame(turn, [*where.local, 0.0])))
        return mbs.AddMarker(MarkerNodeRigid(nodeNumber=node_index[mechanism.node(where)]))

    def fix(markers):  # markers[1] - markers[0] = 0: a constraint, or its penalty spring
        if penalty is None:
            return mbs.AddObject(CoordinateConstraint(markerNumbers=markers))
        return mbs.AddObject(ObjectConnectorCoordinateSpringDamper(markerNumbers=markers, stiffness=penalty))

    driven = []   # (object index, law, offset slot, base) of the joints whose offset follows a law
    sliding = []  # (object index, position law, factor) of the driven sliders' coordinate constraints

    def generic(markers, axes, law=None, slot=5, base=0.0):
        index = mbs.AddObject(ObjectJointGeneric(markerNumbers=markers, constrainedAxes=axes))
        if law is not None:
            driven.append((index, law, slot, base))

    def add_body_joint(joint):
        """Add the Exudyn joint of ``joint`` on a rigid body's point (Lagrange multipliers only)."""
        if penalty is not None:
            raise BadInput(f"a {type(joint).__name__} on a rigid body needs the generalized-alpha solver "
                             f"(no penalty form)")
        if isinstance(joint, ClampToBody):
            slope = mechanism.reference(joint.node)
            turn = math.atan2(slope[3], slope[2]) - mechanism.body(joint.point.body).angle
            generic([rigid_marker(joint.point, turn), rigid_marker(joint.node)], [1, 1, 0, 0, 0, 1])
        elif isinstance(joint, Pin):
            mbs.AddObject(ObjectJointRevolute2D(markerNumbers=[position_marker(joint.node_a),
                                                               position_marker(joint.node_b)]))
        elif isinstance(joint, PinToGround):
            frame = ground_frame(joint.node)
            mbs.AddObject(ObjectJointRevolute2D(markerNumbers=[frame, position_marker(joint.node)]))
        elif isinstance(joint, Clamp):
            generic([ground_frame(joint.node), rigid_marker(joint.node)], [1, 1, 0, 0, 0, 1], joint.angle,
                    base=mechanism.body(joint.node.body).angle)
        elif isinstance(joint, Slider):   # along the guide (x of the turned frame) free or driven, across fixed
            generic([ground_frame(joint.node, joint.direction), rigid_marker(joint.node)],
                    [int(joint.driven), 1, 0, 0, 0, 0], joint.position, slot=0)

    def add_joint(joint):
        """Add ``joint``'s Exudyn objects."""
        if isinstance(joint, ClampToBody) or any(isinstance(p, BodyPoint) for p in _joined(joint)):
            add_body_joint(joint)
        elif isinstance(joint, Clamp) and joint.driven:
            if penalty is not None:
                raise BadInput("a driven Clamp needs the generalized-alpha solver (no penalty form)")
            ref = mechanism.reference(joint.node)
            generic([ground_frame(joint.node), rigid_marker(joint.node)], [1, 1, 0, 0, 0, 1], joint.angle,
                    base=math.atan2(ref[3], ref[2]))
        elif isinstance(joint, Slider) and joint.driven:
            if penalty is not None:
                raise BadInput("a driven Slider needs the generalized-alpha solver (no penalty form)")
            for c in range(2):   # both coordinates prescribed: displacement = tangent * position(t)
                index = mbs.AddObject(CoordinateConstraint(markerNumbers=[ground_marker(), coordinate(joint.node, c)]))
                sliding.append((index, joint.position, float(joint.tangent[c])))
        elif isinstance(joint, (PinToGround, Clamp)):
            for c in range(2 if isinstance(joint, PinToGround) else 4):
                fix([ground_marker(), coordinate(joint.node, c)])
        elif isinstance(joint, Pin):
            for c in range(2):
                fix([coordinate(joint.node_b, c), coordinate(joint.node_a, c)])
        elif isinstance(joint, Slider):
            normal = joint.normal
            axis = np.flatnonzero(np.abs(normal) > 1e-15)
            if len(axis) == 1:
                fix([ground_marker(), coordinate(joint.node, int(axis[0]))])
            elif penalty is not None:
                raise BadInput("an inclined Slider needs the generalized-alpha solver (no penalty form)")
            else:  # inclined guide: n_x u_x + n_y u_y = 0, i.e. u_x = (-n_y / n_x) u_y
                markers = [coordinate(joint.node, 0), coordinate(joint.node, 1)]
                mbs.AddObject(ObjectConnectorCoordinate(markerNumbers=markers, factor1=-normal[1] / normal[0]))
        else:
            raise BadInput(f"the Exudyn engine does not know the joint {joint!r}")

    joint_objects = {}   # joint index -> the Exudyn objects that make it
    for k, joint in enumerate(mechanism.joints):
        first = mbs.systemData.NumberOfObjects()
        add_joint(joint)
        joint_objects[k] = list(range(first, mbs.systemData.NumberOfObjects()))

    model = ExudynModel(container, mbs, node_index, {}, {}, driven_joints=driven, driven_coordinates=sliding,
                        elements=element_index, joints=joint_objects, bodies=body_index)
    for load in mechanism.loads:
        if isinstance(load, (Moment, PointForce)):
            marker_type, load_type = ((MarkerBodyRigid, LoadTorqueVector) if isinstance(load, Moment)
                                      else (MarkerBodyPosition, LoadForceVector))
            if isinstance(load.node, BodyPoint):
                body, local = body_index[load.node.body][1], [*load.node.local, 0.0]
            else:
                beam_name, k, x = mechanism.element_point(load.node)
                body, local = element_index[(beam_name, k)], [x, 0.0, 0.0]
            marker = mbs.AddMarker(marker_type(bodyNumber=body, localPosition=local))
            model.timed_loads.append((mbs.AddLoad(load_type(markerNumber=marker, loadVector=[0.0, 0.0, 0.0])), load))
        elif isinstance(load, SpringDamper):
            ra, rb = mechanism.reference(load.node_a)[:2], mechanism.reference(load.node_b)[:2]
            ma = mbs.AddMarker(MarkerNodePosition(nodeNumber=node_index[mechanism.node(load.node_a)]))
            mb = mbs.AddMarker(MarkerNodePosition(nodeNumber=node_index[mechanism.node(load.node_b)]))
            mbs.AddObject(ObjectConnectorCartesianSpringDamper(
                markerNumbers=[ma, mb], stiffness=[load.stiffness] * 2 + [0.0],
                damping=[load.damping] * 2 + [0.0], offset=[*(rb - ra), 0.0]))
        else:
            raise BadInput(f"the Exudyn engine does not know the load {load!r}")

    if any(mechanism.gravity):
        weighed = list(element_index.values()) + [obj for _, obj in body_index.values()] + [m for m in masses
                                                                                              if m is not None]
        for item in weighed:
            mbs.AddLoad(LoadMassProportional(markerNumber=mbs.AddMarker(MarkerBodyMass(bodyNumber=item)),
                                             loadVector=[*mechanism.gravity, 0.0]))

    for ref in nodes:
        if isinstance(ref, BodyRef):
            sensed, model.reference[ref] = body_index[ref.body][0], np.array([*mechanism.body(ref.body).position,
                                                                               mechanism.body(ref.body).angle])
        else:
            ref = mechanism.node(ref)
            sensed, model.reference[ref] = node_index[ref], mechanism.reference(ref)
        model.sensors[ref] = mbs.AddSensor(SensorNode(nodeNumber=sensed, storeInternal=True,
                                                      outputVariableType=exu.OutputVariableType.Coordinates))
        if velocities:
            model.velocity_sensors[ref] = mbs.AddSensor(SensorNode(
                nodeNumber=sensed, storeInternal=True, outputVariableType=exu.OutputVariableType.Coordinates_t))
    mbs.Assemble()
    return model


def _joined(joint) -> tuple:
    """The places ``joint`` joins."""
    return (joint.node_a, joint.node_b) if isinstance(joint, Pin) else (joint.node,)


def _frame(angle: float, position: list):
    """Exudyn's homogeneous transformation turning by ``angle`` (rad) about z and moving to ``position`` (m)."""
    c, s = math.cos(angle), math.sin(angle)
    rotation = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
    return exu.HT(rotation=rotation, translation=position)   # type: ignore[call-arg]  # (the stub lacks them)


def _add_point_mass(mbs, mechanism: Mechanism, mass, node_index: dict, element_index: dict):
    """Add a point mass: a ``MassPoint2D`` on its node (returned, for gravity), or inside an element an
    ``ObjectGenericODE2`` with the mass matrix ``m S^T S`` and its weight ``m S^T g`` on the element's
    nodes (None returned)."""
    where = mass.where
    if isinstance(where, BeamPoint):
        start, end, xi, length = mechanism.element_of(where)
        if xi in (0.0, 1.0):
            where = start if xi == 0.0 else end
        else:
            h1, h2, h3, h4 = hermite(xi)
            shape = np.kron([h1, length * h2, h3, length * h4], np.eye(2))     # (2, 8): r = S e
            matrix = exu.MatrixContainer()
            matrix.SetWithDenseMatrix(mass.mass * shape.T @ shape, useDenseMatrix=False)
            mbs.AddObject(ObjectGenericODE2(nodeNumbers=[node_index[start], node_index[end]], massMatrix=matrix,
                                            forceVector=list(mass.mass * shape.T @ np.asarray(mechanism.gravity))))
            return None
    return mbs.AddObject(MassPoint2D(mass=mass.mass, nodeNumber=node_index[mechanism.node(where)]))


def _load_vector(load, value):
    """Exudyn 3-vector of ``load`` with its law's value ``value``."""
    if isinstance(load, Moment):
        return [0.0, 0.0, value]
    return [load.vector[0] * value, load.vector[1] * value, 0.0]


def _user_function(load, piece):
    """A load-vector user function of ``load`` following the smooth ``piece``, for symbolic conversion."""
    def user_function(mbs, t, loadVector):
        return _load_vector(load, piece.expression(t, exu.symbolic))
    return user_function


def _offset_function(piece, slot: int, base: float):
    """A generic joint's offset user function, ``base + piece(t)`` in its ``slot`` (5: the angle, turning
    a node's slope or a body to ``base + piece(t)``, the rigid-marker angle of a ``NodePoint2DSlope1``
    being its slope's direction; 0: the displacement along a guide), for symbolic conversion."""
    def user_function(mbs, t, itemNumber, offsetUserFunctionParameters):
        offset = [0.0] * 6
        offset[slot] = base + piece.expression(t, exu.symbolic)
        return offset
    return user_function


def _coordinate_offset(piece, factor: float):
    """A coordinate-constraint offset user function ``factor * piece(t)`` (a driven slider's
    displacement along one axis), for symbolic conversion."""
    def user_function(mbs, t, itemNumber, lOffset):
        return factor * piece.expression(t, exu.symbolic)
    return user_function


def set_piece(model: ExudynModel, t_mid: float) -> None:
    """Give each timed load and driven joint the law piece that holds around ``t_mid`` (s), as C++
    symbolic code."""
    model.user_functions.clear()
    for index, load in model.timed_loads:
        function = CreateSymbolicUserFunction(model.mbs, _user_function(load, laws.piece_at(load.law, t_mid)),
                                              "loadVectorUserFunction", index)
        model.mbs.SetLoadParameter(index, "loadVectorUserFunction", function)
        model.user_functions.append(function)
    drives = [(index, _offset_function(laws.piece_at(law, t_mid), slot, base), "ObjectJointGeneric")
              for index, law, slot, base in model.driven_joints]
    drives += [(index, _coordinate_offset(laws.piece_at(law, t_mid), factor), "ObjectConnectorCoordinate")
               for index, law, factor in model.driven_coordinates]
    for index, offset, item_type in drives:
        function = CreateSymbolicUserFunction(model.mbs, offset, "offsetUserFunction", itemTypeName=item_type)
        model.mbs.SetObjectParameter(index, "offsetUserFunction", function)
        model.user_functions.append(function)


def set_constant_loads(model: ExudynModel) -> None:
    """Give each load its constant law's value (static solve: Exudyn scales it by the load factor)."""
    for index, load in model.timed_loads:
        if not isinstance(load.law, laws.Constant):
            raise BadInput(f"a static solve needs Constant load laws, got {load.law!r}")
        model.mbs.SetLoadParameter(index, "loadVector", _load_vector(load, load.law.value))
