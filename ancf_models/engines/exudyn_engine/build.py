"""Building a mechanism into an Exudyn ``MainSystem``.

Each beam node is a ``NodePoint2DSlope1`` and each element an
``ObjectANCFCable2D``; coincident nodes of two beams stay separate nodes joined
by two coordinate constraints (positions equal, slopes free).  Pins, clamps and
sliders are linear ``CoordinateConstraint``s (an ``ObjectConnectorCoordinate``
for an inclined guide), solved as Lagrange multipliers, or coordinate springs
under an explicit solver.  Moments are ``LoadTorqueVector``s and forces
``LoadForceVector``s whose time law runs in C++ as a symbolic user function;
gravity is ``LoadMassProportional``.  Only the nodes whose coordinates are asked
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
    NodePoint2DSlope1,
    NodePointGround,
    ObjectANCFCable2D,
    ObjectConnectorCartesianSpringDamper,
    ObjectConnectorCoordinate,
    ObjectConnectorCoordinateSpringDamper,
    ObjectGround,
    ObjectJointGeneric,
    SensorNode,
)

from ...model import laws
from ...model.mechanism import Clamp, Mechanism, Moment, Pin, PinToGround, PointForce, Slider, SpringDamper
from ...model.refs import NodeRef


@dataclass(eq=False)   # holds a MainSystem: compared by identity
class ExudynModel:
    """A mechanism built into Exudyn.

    ``mbs`` is the MainSystem (kept alive by ``container``); ``nodes`` maps each
    NodeRef to its Exudyn node index, ``elements`` each ``(beam name, element index)``
    to its ``ObjectANCFCable2D`` and ``joints`` each joint's index in
    ``mechanism.joints`` to the Exudyn objects that make it; ``sensors`` maps the
    reported NodeRefs to their sensor, ``velocity_sensors`` to their velocity sensor;
    ``timed_loads`` lists the ``(load index, mechanism load)`` pairs whose law is set
    per time segment; ``reference`` holds each sensed node's reference coordinates.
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


def build(mechanism: Mechanism, nodes=(), reduced_integration: int = 0, penalty=None,
          velocities: bool = False) -> ExudynModel:
    """Put ``mechanism`` into a new Exudyn ``MainSystem`` and assemble it.

    ``nodes``: NodeRefs to sense (absolute coordinates are reconstructed from
    the sensed displacements).  ``penalty``: None for joints as constraints,
    or a stiffness (N/m) for joints as coordinate springs (explicit solvers).
    ``velocities``: sense the velocities of ``nodes`` too.
    Returns the :class:`ExudynModel`.
    """
    container = exu.SystemContainer()
    mbs = container.AddSystem()
    node_index, element_index = {}, {}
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

    ground: list[int] = []  # the ground coordinate marker, made when first needed

    def ground_marker():
        if not ground:
            node = mbs.AddNode(NodePointGround(referenceCoordinates=[0.0, 0.0, 0.0]))
            ground.append(mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node, coordinate=0)))
        return ground[0]

    def coordinate(ref, c):
        return mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node_index[mechanism.node(ref)], coordinate=c))

    def fix(markers):  # markers[1] - markers[0] = 0: a constraint, or its penalty spring
        if penalty is None:
            return mbs.AddObject(CoordinateConstraint(markerNumbers=markers))
        return mbs.AddObject(ObjectConnectorCoordinateSpringDamper(markerNumbers=markers, stiffness=penalty))

    driven = []   # (object index, joint, reference slope angle) of the driven clamps
    sliding = []  # (object index, position law, factor) of the driven sliders' coordinate constraints
    def add_joint(joint):
        """Add ``joint``'s Exudyn objects."""
        if isinstance(joint, Clamp) and joint.driven:
            if penalty is not None:
                raise ValueError("a driven Clamp needs the generalized-alpha solver (no penalty form)")
            ref = mechanism.reference(joint.node)
            ground_body = mbs.AddObject(ObjectGround(referencePosition=[0.0, 0.0, 0.0]))
            frame = mbs.AddMarker(MarkerBodyRigid(bodyNumber=ground_body, localPosition=[ref[0], ref[1], 0.0]))
            node = mbs.AddMarker(MarkerNodeRigid(nodeNumber=node_index[mechanism.node(joint.node)]))
            driven.append((mbs.AddObject(ObjectJointGeneric(markerNumbers=[frame, node],
                                                            constrainedAxes=[1, 1, 0, 0, 0, 1])),
                           joint, math.atan2(ref[3], ref[2])))
        elif isinstance(joint, Slider) and joint.driven:
            if penalty is not None:
                raise ValueError("a driven Slider needs the generalized-alpha solver (no penalty form)")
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
                raise ValueError("an inclined Slider needs the generalized-alpha solver (no penalty form)")
            else:  # inclined guide: n_x u_x + n_y u_y = 0, i.e. u_x = (-n_y / n_x) u_y
                markers = [coordinate(joint.node, 0), coordinate(joint.node, 1)]
                mbs.AddObject(ObjectConnectorCoordinate(markerNumbers=markers, factor1=-normal[1] / normal[0]))
        else:
            raise ValueError(f"the Exudyn engine does not know the joint {joint!r}")

    joint_objects = {}   # joint index -> the Exudyn objects that make it
    for k, joint in enumerate(mechanism.joints):
        first = mbs.systemData.NumberOfObjects()
        add_joint(joint)
        joint_objects[k] = list(range(first, mbs.systemData.NumberOfObjects()))

    model = ExudynModel(container, mbs, node_index, {}, {}, driven_joints=driven, driven_coordinates=sliding,
                        elements=element_index, joints=joint_objects)
    for load in mechanism.loads:
        if isinstance(load, (Moment, PointForce)):
            beam_name, k, x = mechanism.element_point(load.node)
            marker_type, load_type = ((MarkerBodyRigid, LoadTorqueVector) if isinstance(load, Moment)
                                      else (MarkerBodyPosition, LoadForceVector))
            marker = mbs.AddMarker(marker_type(bodyNumber=element_index[(beam_name, k)], localPosition=[x, 0.0, 0.0]))
            model.timed_loads.append((mbs.AddLoad(load_type(markerNumber=marker, loadVector=[0.0, 0.0, 0.0])), load))
        elif isinstance(load, SpringDamper):
            ra, rb = mechanism.reference(load.node_a)[:2], mechanism.reference(load.node_b)[:2]
            ma = mbs.AddMarker(MarkerNodePosition(nodeNumber=node_index[mechanism.node(load.node_a)]))
            mb = mbs.AddMarker(MarkerNodePosition(nodeNumber=node_index[mechanism.node(load.node_b)]))
            mbs.AddObject(ObjectConnectorCartesianSpringDamper(
                markerNumbers=[ma, mb], stiffness=[load.stiffness] * 2 + [0.0],
                damping=[load.damping] * 2 + [0.0], offset=[*(rb - ra), 0.0]))
        else:
            raise ValueError(f"the Exudyn engine does not know the load {load!r}")

    if any(mechanism.gravity):
        for element in element_index.values():
            mbs.AddLoad(LoadMassProportional(markerNumber=mbs.AddMarker(MarkerBodyMass(bodyNumber=element)),
                                             loadVector=[*mechanism.gravity, 0.0]))

    for ref in nodes:
        ref = mechanism.node(ref)
        model.sensors[ref] = mbs.AddSensor(SensorNode(nodeNumber=node_index[ref], storeInternal=True,
                                                      outputVariableType=exu.OutputVariableType.Coordinates))
        model.reference[ref] = mechanism.reference(ref)
        if velocities:
            model.velocity_sensors[ref] = mbs.AddSensor(SensorNode(
                nodeNumber=node_index[ref], storeInternal=True,
                outputVariableType=exu.OutputVariableType.Coordinates_t))
    mbs.Assemble()
    return model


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


def _offset_function(piece, reference_angle: float):
    """A joint-offset user function turning the node's slope to ``reference_angle + piece(t)``, for
    symbolic conversion (the rigid-marker angle of a ``NodePoint2DSlope1`` is its slope's direction)."""
    def user_function(mbs, t, itemNumber, offsetUserFunctionParameters):
        return [0.0, 0.0, 0.0, 0.0, 0.0, reference_angle + piece.expression(t, exu.symbolic)]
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
    drives = [(index, _offset_function(laws.piece_at(joint.angle, t_mid), angle), "ObjectJointGeneric")
              for index, joint, angle in model.driven_joints]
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
            raise ValueError(f"a static solve needs Constant load laws, got {load.law!r}")
        model.mbs.SetLoadParameter(index, "loadVector", _load_vector(load, load.law.value))
