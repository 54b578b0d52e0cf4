"""Hand a mechanism to Exudyn: the built ``MainSystem`` and the maps into it.

:func:`to_exudyn` builds a mechanism (or a model specification) into a new
Exudyn ``MainSystem`` exactly as the Exudyn engine does, and returns it with
the maps a user needs to go on in Exudyn: beam node -> Exudyn node number,
element -> ``ObjectANCFCable2D`` object number, joint -> the Exudyn objects
that make it, output -> the sensors it reads.  The user may add Exudyn items
(then call ``mbs.Assemble()`` again), use Exudyn's solvers or renderer, and
still read the package's outputs from the sensors with :meth:`ExudynHandoff.outputs`.

Load and drive laws run as symbolic user functions, as in the engine; a law
that jumps (eq. 46) holds the piece of its first segment until
:meth:`ExudynHandoff.set_segment` gives it another: the engine restarts at each
jump, a hand-made solve has to do the same.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ...model.mechanism import Mechanism
from ...model.outputs import evaluate_outputs, rate_outputs, required_nodes
from ...model.specification import mechanism_of
from ...settings import RunSettings
from .build import ExudynModel, build, set_piece
from .options import engine_options

if TYPE_CHECKING:
    import exudyn as exu
from .run import dynamic_settings


@dataclass(eq=False)   # holds a MainSystem: compared by identity
class ExudynHandoff:
    """A mechanism in Exudyn, for further use.

    mbs: the ``MainSystem`` (``container`` keeps it alive); mechanism: the description
    it was built from; model: the engine's :class:`~.build.ExudynModel`; nodes:
    NodeRef -> Exudyn node number; elements: ``(beam name, element index)`` -> object
    number; bodies: rigid body name -> ``(NodeRigidBody2D, ObjectRigidBody2D)`` numbers;
    joints: index in ``mechanism.joints`` -> object numbers; sensors: output
    name -> {NodeRef or BodyRef: sensor number} (coordinates, stored in memory; an output that
    reads rates has velocity sensors too, ``model.velocity_sensors``).
    """

    container: Any
    mbs: Any
    mechanism: Mechanism
    model: ExudynModel
    nodes: dict
    elements: dict
    joints: dict
    sensors: dict
    bodies: dict

    def simulation_settings(self, t_end: float, step: float, sample: float | None = None,
                            **settings) -> "exu.SimulationSettings":
        """Exudyn simulation settings as the engine would use them for a run of 0..``t_end``
        (s) at ``step`` (s), sensors written every ``sample`` (s, default: every step);
        ``settings``: further :class:`~ancf_models.settings.RunSettings` fields (spectral
        radius, Newton tolerance)."""
        run = RunSettings(t_end=t_end, step=step, sample=sample or step, **settings)
        ss = dynamic_settings(self.mechanism, run, engine_options({}))
        ss.timeIntegration.endTime, ss.timeIntegration.numberOfSteps = t_end, run.steps
        ss.solution.sensors.writePeriod = run.sample
        return ss

    def set_segment(self, t: float) -> None:
        """Give every load and drive law the smooth piece that holds at time ``t`` (s)."""
        set_piece(self.model, t)

    def outputs(self) -> tuple:
        """``(times, {output name: values})`` from the sensors' stored data after a solve
        (units as in :mod:`ancf_models.model.outputs`), times in s."""
        model = self.model
        stored = {ref: np.array(self.mbs.GetSensorStoredData(sensor)) for ref, sensor in model.sensors.items()}
        times = next(iter(stored.values()))[:, 0]
        coordinates = {ref: model.absolute(ref, data) for ref, data in stored.items()}
        rates = {ref: model.rates(ref, coordinates[ref], np.array(self.mbs.GetSensorStoredData(sensor)))
                 for ref, sensor in model.velocity_sensors.items()} or None
        return times, evaluate_outputs(self.mechanism, self.mechanism.outputs, coordinates, rates)


def to_exudyn(spec, reduced_integration: int = 0) -> ExudynHandoff:
    """Build ``spec`` (a :class:`~ancf_models.model.mechanism.Mechanism` or a model
    specification with ``mechanism()``) into a new Exudyn ``MainSystem``, assembled, with
    sensors on the nodes its outputs read and its laws set for the first segment;
    ``reduced_integration`` as the engine option.  See the module documentation."""
    mechanism = mechanism_of(spec)
    nodes = required_nodes(mechanism, mechanism.outputs)
    model = build(mechanism, nodes, reduced_integration, velocities=bool(rate_outputs(mechanism.outputs)))
    jumps = mechanism.jump_times()
    set_piece(model, 0.5 * jumps[0] if jumps else 1.0)
    sensors = {o.name: {ref: model.sensors[ref] for ref in o.nodes(mechanism)} for o in mechanism.outputs}
    return ExudynHandoff(model.container, model.mbs, mechanism, model, dict(model.nodes), dict(model.elements),
                         dict(model.joints), sensors, dict(model.bodies))
