"""Hand the package's pendulum to Exudyn, add a point mass at its tip, solve it in Exudyn.

    python examples/exudyn_handoff.py [TIP_MASS_RATIO]

``to_exudyn`` returns the ``MainSystem`` with the maps into it (beam node ->
Exudyn node, joint -> objects, output -> sensors).  Here an Exudyn
``MassPoint2D`` (TIP_MASS_RATIO times the beam's mass, default 1) is pinned to
the tip node, gravity acts on it, Exudyn's own solver runs, and the package's
outputs are read back from the sensors.  A stiff beam (E = 1e12) makes the
result comparable with the rigid pendulum carrying a tip mass, which the
script prints.
"""
import sys

import numpy as np
from exudyn.itemInterface import LoadForceVector, MarkerNodePosition, MassPoint2D, NodePoint2D, ObjectJointRevolute2D

from ancf_models import NodeRef, Pendulum
from ancf_models.engines.exudyn_engine import to_exudyn
from ancf_models.problems.exact import rigid_pendulum_angle


def tip_mass_pendulum(ratio: float = 1.0, t_end: float = 0.5, step: float = 5e-4):
    """``(times, outputs)`` of the stiff pendulum with a tip mass, solved by Exudyn."""
    spec = Pendulum(youngs_modulus=1e12)
    handoff = to_exudyn(spec)
    mbs = handoff.mbs
    mass = ratio * spec.beam.mass_per_length * spec.length
    tip = handoff.nodes[NodeRef("beam", spec.elements)]
    point = mbs.AddNode(NodePoint2D(referenceCoordinates=[spec.length, 0.0]))
    mbs.AddObject(MassPoint2D(mass=mass, nodeNumber=point))
    tip_marker, point_marker = (mbs.AddMarker(MarkerNodePosition(nodeNumber=n)) for n in (tip, point))
    mbs.AddObject(ObjectJointRevolute2D(markerNumbers=[tip_marker, point_marker]))
    mbs.AddLoad(LoadForceVector(markerNumber=point_marker, loadVector=[0.0, -mass * spec.gravity, 0.0]))
    mbs.Assemble()
    # Exudyn's own solver with the engine's settings (its absolute Newton tolerance is scaled to
    # the stiff beam's round-off: Exudyn's default stalls at E = 1e12)
    mbs.SolveDynamic(handoff.simulation_settings(t_end, step, sample=1e-3))
    return handoff.outputs()


def main(ratio="1.0"):
    ratio = float(ratio)
    times, outputs = tip_mass_pendulum(ratio)
    rigid = rigid_pendulum_angle(times, Pendulum().length, tip_mass_ratio=ratio)
    plain = rigid_pendulum_angle(times, Pendulum().length)
    print(f"tip mass {ratio:g} x the beam's: angle at {times[-1]:g} s {outputs['angle'][-1]:.5f} rad; rigid "
          f"pendulum with that tip mass {rigid[-1]:.5f} rad, without it {plain[-1]:.5f} rad; largest difference "
          f"from the rigid one {np.abs(outputs['angle'] - rigid).max():.2e} rad")


if __name__ == "__main__":
    main(*sys.argv[1:])
