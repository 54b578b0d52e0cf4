"""Options of the FFR engine (``RunSettings.options`` / ``StaticSettings.options``).

- ``modes``: elastic modes per beam, an integer for every beam or a dict
  ``{beam name: integer}``; a beam not named keeps its ``Beam.modes`` (the
  paper's specifications set 10 for the pendulum, 3 for the crank, 5 for the
  rod), else :data:`DEFAULT_MODES` (fewer if the mesh has fewer bending modes).
- ``stiffening``: ``"geometric"`` (default) adds the geometric stiffness of every
  axial load (inertia, gravity, point loads, springs, joint reactions) through
  the shortening of bending (:mod:`.stiffening`); ``"none"`` is the paper's
  linear FFR, the constant modal stiffness alone.
- ``max_newton_iterations`` (default 25).
"""
from __future__ import annotations

from ...model import checks

#: The engine's name.
NAME = "ffr"
#: Elastic modes of a beam that neither the options nor its ``Beam.modes`` set.
DEFAULT_MODES = 8
#: The small-deformation range of the linear modes: a run whose largest elastic rotation of a
#: cross-section in its body's frame exceeds this (rad) says so (``Result.info["small_deformation"]``).
SMALL_ROTATION = 0.1
#: Values of the ``stiffening`` option.
STIFFENING = ("geometric", "none")
_OPTIONS = {"modes": None, "stiffening": "geometric", "max_newton_iterations": 25}


def engine_options(options: dict, mechanism=None) -> dict:
    """The FFR options with defaults filled in; an unknown name or a bad value raises ValueError.

    With ``mechanism``, ``modes`` is resolved to a dict beam name -> requested modes
    (None where neither the options nor ``Beam.modes`` set them).
    """
    for key in options:
        checks.one_of("FFR engine option", key, tuple(_OPTIONS))
    merged = {**_OPTIONS, **options}
    checks.one_of("stiffening", merged["stiffening"], STIFFENING)
    merged["max_newton_iterations"] = checks.integer_at_least("max_newton_iterations",
                                                              merged["max_newton_iterations"], 1)
    modes = merged["modes"]
    if modes is not None and not isinstance(modes, dict):
        modes = checks.integer_at_least("modes", modes, 1)
    elif isinstance(modes, dict):
        modes = {name: checks.integer_at_least(f"modes[{name!r}]", n, 1) for name, n in modes.items()}
    merged["modes"] = modes
    if mechanism is not None:
        names = [b.name for b in mechanism.beams]
        if isinstance(modes, dict):
            for name in modes:
                checks.one_of("modes: beam", name, tuple(names))
        merged["modes"] = {b.name: (modes if isinstance(modes, int) else (modes or {}).get(b.name))
                           or b.beam.modes for b in mechanism.beams}
    return merged
