"""The data the package ships, in one place (files, not code):

- ``work_precision.csv``: the work-precision table that ``simulate(accuracy=...)`` chooses from
  (:mod:`ancf_models.accuracy.table`; ``ancf-models bench --write-table`` remakes it);
- ``converged/<case>.csv`` and ``.json``: the converged solutions with their error bars and
  provenance (:mod:`ancf_models.accuracy.converged`; ``ancf-models converge --write`` remakes them).
"""
from __future__ import annotations

from pathlib import Path

#: The folder of the shipped data.
FOLDER = Path(__file__).resolve().parent
#: The shipped work-precision table.
WORK_PRECISION_TABLE = FOLDER / "work_precision.csv"
#: The folder of the shipped converged solutions.
CONVERGED_SOLUTIONS = FOLDER / "converged"
