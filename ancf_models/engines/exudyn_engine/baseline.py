"""The hand-written baseline: the paper's benchmarks as a new Exudyn user writes them.

This is what one writes from the Exudyn examples (``ANCF_cantilever_test.py``,
``ANCFslidingAndALE.py``, the beam tutorials) without this package:
``GenerateBeamElementsAlongLine`` for the mesh, ``ObjectJointRevolute2D`` for
the crank-rod pin, a Python user function for the driving moment (eq. 46
integrated straight through its jump), ``exu.SimulationSettings()`` as it
comes (Newton tolerance 1e-8, dense linear solver, adaptive step, solution
file written every 0.01 s, default visualization settings), the usual
``verboseMode = 1``, and sensors on the nodes the plots need, written to
files every step.

It ships inside the package (``ancf_models/engines/exudyn_engine/baseline.py``) so that
``bench`` finds it wherever the package is installed.  Run it as a script, by
its path (from an empty folder: it writes ``solution/``)::

    python .../ancf_models/engines/exudyn_engine/baseline.py pendulum|slider-crank-eq45|slider-crank-eq46 T_END STEP

The last line printed is ``BASELINE {json}``: the time spent building and in
``SolveDynamic`` (s), the steps taken and the sensor files (one per sensed node,
rows ``t, ux, uy, ux', uy'``; the node is named ``beam:index`` as in
``ancf_models.model.refs.NodeRef``).  ``python -m ancf_models bench`` runs it
and compares it with the package.  It deliberately does not import
``ancf_models`` (nor is it imported by it): the model is written out by hand
with the paper's values.
"""
import json
import math
import sys
import time

start_of_script = time.perf_counter()

import exudyn as exu  # noqa: E402
from exudyn.beams import GenerateBeamElementsAlongLine  # noqa: E402
from exudyn.itemInterface import *  # noqa: E402,F401,F403 - as in the examples
from exudyn.utilities import *  # noqa: E402,F401,F403 - as in the examples


def cable(area, second_moment, density, youngs_modulus):
    """An ``ObjectANCFCable2D`` template (the mesh generator fills in length and nodes)."""
    return ObjectANCFCable2D(massPerLength=density * area, axialStiffness=youngs_modulus * area,
                             bendingStiffness=youngs_modulus * second_moment)


def pendulum(mbs):
    """Section 6.1: pinned at x = 0, released horizontally under gravity."""
    beam = GenerateBeamElementsAlongLine(mbs, [0, 0, 0], [0.4, 0, 0], 10,
                                         cable(0.0018, 1.215e-8, 5540.0, 1.0e9),
                                         gravity=[0, -9.81, 0], groundConstraintsStart=[1, 1, 0, 0])
    nodes = beam["nodes"]
    return {"beam:0": nodes[0], "beam:10": nodes[-1]}


def slider_crank(mbs, cutoff):
    """Section 6.2: crank pinned at the origin, rod pinned to its tip, rod end on the x axis."""
    crank = GenerateBeamElementsAlongLine(mbs, [0, 0, 0], [0.152, 0, 0], 3,
                                          cable(7.854e-5, 4.909e-10, 2770.0, 1.0e9),
                                          groundConstraintsStart=[1, 1, 0, 0])
    rod = GenerateBeamElementsAlongLine(mbs, [0.152, 0, 0], [0.456, 0, 0], 8,
                                        cable(7.854e-5, 4.909e-10, 2770.0, 0.5e8),
                                        groundConstraintsEnd=[0, 1, 0, 0])
    tip = mbs.AddMarker(MarkerNodePosition(nodeNumber=crank["nodes"][-1]))
    start = mbs.AddMarker(MarkerNodePosition(nodeNumber=rod["nodes"][0]))
    mbs.AddObject(ObjectJointRevolute2D(markerNumbers=[tip, start]))

    def moment(mbs, t, load):
        m = 0.01 * (1.0 - math.exp(-t / 0.167))
        if cutoff is not None and t > cutoff:
            m = 0.0
        return [0.0, 0.0, m]

    marker = mbs.AddMarker(MarkerBodyRigid(bodyNumber=crank["elements"][0], localPosition=[0, 0, 0]))
    mbs.AddLoad(LoadTorqueVector(markerNumber=marker, loadVector=[0, 0, 0], loadVectorUserFunction=moment))
    c, r = crank["nodes"], rod["nodes"]
    return {"crank:0": c[0], "crank:3": c[-1], "rod:0": r[0], "rod:4": r[4], "rod:8": r[-1]}


MODELS = {"pendulum": lambda mbs: pendulum(mbs),
          "slider-crank-eq45": lambda mbs: slider_crank(mbs, None),
          "slider-crank-eq46": lambda mbs: slider_crank(mbs, 0.7)}


def main(argv):
    """Build and solve the model ``argv[0]`` to ``argv[1]`` s with step ``argv[2]`` s; print the BASELINE line."""
    model, t_end, step = argv[0], float(argv[1]), float(argv[2])
    t0 = time.perf_counter()
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    sensed = MODELS[model](mbs)
    files = {}
    for name, node in sensed.items():
        files[name] = f"solution/sensor_{name.replace(':', '_')}.txt"
        mbs.AddSensor(SensorNode(nodeNumber=node, fileName=files[name],
                                 outputVariableType=exu.OutputVariableType.Coordinates))
    mbs.Assemble()

    simulationSettings = exu.SimulationSettings()
    simulationSettings.timeIntegration.numberOfSteps = round(t_end / step)
    simulationSettings.timeIntegration.endTime = t_end
    simulationSettings.timeIntegration.verboseMode = 1
    simulationSettings.solutionSettings.sensorsWritePeriod = step
    t1 = time.perf_counter()
    mbs.SolveDynamic(simulationSettings)
    t2 = time.perf_counter()
    it = mbs.sys["dynamicSolver"].it
    print("BASELINE " + json.dumps({"build_time": t1 - t0, "solve_time": t2 - t1,
                                    "script_time": t2 - start_of_script,
                                    "steps": it.currentStepIndex - 1, "newton_iterations": it.newtonStepsCount,
                                    "end_time": it.currentTime, "sensor_files": files}))


if __name__ == "__main__":
    main(sys.argv[1:])
