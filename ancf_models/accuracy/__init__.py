"""How far a run is from the beam's actual motion, and how to buy a given accuracy:

- :mod:`.metrics`: the one definition of each measure (largest difference, peak, observed order,
  Richardson estimate, fitted rate, parting time, energies);
- :mod:`.converged`: the shipped converged solutions with their error bars;
- :mod:`.estimate`: a run's errors against its converged solution, or estimated from the run
  repeated at half the step and on a finer discretisation;
- :mod:`.table`: the shipped work-precision table and the cheapest measured setting meeting a
  requested accuracy;
- :mod:`.adaptive`: the step and the discretisation refined until the estimate meets it.

:func:`ancf_models.simulate` resolves ``accuracy=`` and ``estimate_error=`` with these, above the
plain run (:mod:`ancf_models.engines.simulation`).
"""
from __future__ import annotations

import importlib

from ..runtime.moved_modules import warn_moved

#: Names of the former module ``ancf_models.accuracy``, now in :mod:`.table` (old name -> new name).
_TABLE_NAMES = {**{name: name for name in ("TABLE", "OUTPUT_NAMES", "PER_OUTPUT", "TABLE_COLUMNS", "TEXT_COLUMNS",
                                           "read_table", "table_row", "bounds", "choose", "table_case",
                                           "settings_for_accuracy")},
                "limits_of": "requested_bounds"}


def __getattr__(name: str):
    """The former module's names (``ancf_models.accuracy.read_table``, ...), from :mod:`.table`
    with a DeprecationWarning."""
    if name not in _TABLE_NAMES:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    warn_moved(f"{__name__}.{name}", f"{__name__}.table.{_TABLE_NAMES[name]}")
    return getattr(importlib.import_module(f"{__name__}.table"), _TABLE_NAMES[name])
