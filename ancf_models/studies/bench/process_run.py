"""One whole-process run of the benchmark: ``python -m ancf_models.studies.bench.process_run JOB OUT.csv``.

JOB is JSON ``{"benchmark": case name, "engine": name, "mesh": mesh factor, "kwargs": simulate keyword
arguments}`` (the mesh factor applied by the engine's profile,
:meth:`~ancf_models.engines.profile.EngineProfile.discretised`); the run's outputs are written to
OUT.csv.  :func:`~.measure.process_time` times it.
"""
from __future__ import annotations

import json
import sys

from ...api import simulate
from ...engines import engine_profile
from ...problems.cases import case

USAGE = "usage: python -m ancf_models.studies.bench.process_run JOB OUT.csv (see python -m ancf_models bench)"


def main(argv) -> int:
    """Run the job ``argv[0]`` in this process and write its CSV to ``argv[1]``; returns the exit status."""
    if len(argv) != 2:
        print(USAGE, file=sys.stderr)
        return 2
    job = json.loads(argv[0])
    model, kwargs = engine_profile(job["engine"]).discretised(case(job["benchmark"]).spec, job.get("mesh", 1),
                                                              job["kwargs"])
    result = simulate(model, job["engine"], **kwargs)
    result.write_csv(argv[1])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
