"""The Exudyn engine: a mechanism as ``ObjectANCFCable2D`` elements in a ``MainSystem``.

- :mod:`.options`: the engine options and their checks;
- :mod:`.build`: the mechanism put into Exudyn (nodes, cables, joints, loads, sensors);
- :mod:`.run`: solving it and reporting nodal coordinates (:class:`ExudynEngine`);
- :mod:`.energy`: the cable element's strain energy;
- :mod:`.handoff`: :func:`to_exudyn`, a mechanism handed to Exudyn with the maps into it.
"""
from .run import ExudynEngine

__all__ = ["ExudynEngine", "ExudynHandoff", "to_exudyn"]


def __getattr__(name):
    """:mod:`.handoff`'s names, imported when first used (a run does not need them)."""
    if name in ("ExudynHandoff", "to_exudyn"):
        from . import handoff  # deferred: a run does not need the handoff (tests/test_cli.py)

        return getattr(handoff, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
