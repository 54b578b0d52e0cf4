"""Start-up of whole processes, as ratios measured in one run, interleaved (docs/performance.md).

    python benchmarks/startup.py [ROUNDS]

Times, ROUNDS times in turn (default 15): a bare Exudyn script of the pendulum
(10 cables, 1 ms steps to 1 s, the tip's coordinates written as CSV), then
``ancf-models run pendulum --output x.csv`` on the Exudyn engine and on the
reference engine.  Prints the medians (s) and the ratios package / bare and
reference / Exudyn.  Bytecode is cached (in a temporary folder), as an
installed package has it, after one warm-up round.
"""
import os
import statistics
import subprocess
import sys
import tempfile
import time

BARE = '''
import sys
import exudyn as exu
from exudyn.itemInterface import ObjectANCFCable2D, SensorNode
from exudyn.beams import GenerateBeamElementsAlongLine
import numpy as np
SC = exu.SystemContainer()
mbs = SC.AddSystem()
beam = GenerateBeamElementsAlongLine(mbs, [0, 0, 0], [0.4, 0, 0], 10, ObjectANCFCable2D(
    massPerLength=5540 * 0.0018, axialStiffness=1e9 * 0.0018, bendingStiffness=1e9 * 1.215e-8),
    gravity=[0, -9.81, 0], groundConstraintsStart=[1, 1, 0, 0])
sensor = mbs.AddSensor(SensorNode(nodeNumber=beam["nodes"][-1], storeInternal=True, writeToFile=False,
                                  outputVariableType=exu.OutputVariableType.Coordinates))
mbs.Assemble()
ss = exu.SimulationSettings()
ss.timeIntegration.numberOfSteps = 1000
ss.timeIntegration.endTime = 1.0
ss.timeIntegration.verboseMode = 0
ss.solution.file.write = False
mbs.SolveDynamic(ss)
np.savetxt(sys.argv[1], mbs.GetSensorStoredData(sensor), delimiter=",")
'''


def main(rounds: int) -> None:
    """Time the three processes ``rounds`` times, interleaved; print medians and ratios."""
    with tempfile.TemporaryDirectory() as folder:
        env = dict(os.environ, PYTHONPYCACHEPREFIX=os.path.join(folder, "pyc"))
        env.pop("PYTHONDONTWRITEBYTECODE", None)
        bare = os.path.join(folder, "bare.py")
        with open(bare, "w") as fh:
            fh.write(BARE)
        run = [sys.executable, "-m", "ancf_models", "run", "pendulum", "--output"]
        commands = {"bare Exudyn": [sys.executable, bare, "b.csv"], "package, exudyn": run + ["e.csv"],
                    "package, reference": run + ["r.csv", "--engine", "reference"]}
        times = {name: [] for name in commands}
        for i in range(rounds + 1):
            for name, command in commands.items():
                start = time.perf_counter()
                subprocess.run(command, cwd=folder, env=env, check=True, capture_output=True)
                if i:   # round 0 fills the bytecode cache
                    times[name].append(time.perf_counter() - start)
    median = {name: statistics.median(values) for name, values in times.items()}
    for name, value in median.items():
        print(f"{name:<20} {value:.3f} s")
    print(f"package / bare Exudyn script: {median['package, exudyn'] / median['bare Exudyn']:.3f}")
    print(f"reference / exudyn engine:    {median['package, reference'] / median['package, exudyn']:.3f}")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 15)
