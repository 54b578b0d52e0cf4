"""Options of the FFR engine (``RunSettings.options`` / ``StaticSettings.options``).

- ``modes``: elastic modes per beam, an integer for every beam or a dict
  ``{beam name: integer}``: the FFR's discretisation.  A beam the option does not
  name takes its default: for the paper's benchmark beams :data:`PAPER_MODES`
  (the pendulum's beam 10, the slider-crank's crank 3 and rod 5, the beam of the
  spin-up beam and of the hub-beam 10), for any other beam :data:`DEFAULT_MODES`
  (fewer if its mesh has fewer bending modes).  The deprecated ``Beam.modes``
  (and the specifications' ``modes`` fields), where set, come before those
  defaults (:func:`run_options`).
- ``stiffening``: ``"geometric"`` (default) adds the geometric stiffness of every
  axial load (inertia, gravity, point loads, springs, joint reactions) through
  the shortening of bending (:mod:`.stiffening`); ``"none"`` is the paper's
  linear FFR, the constant modal stiffness alone.
- ``max_newton_iterations`` (default 25).
"""
from __future__ import annotations

from collections.abc import Mapping

from ...model import checks
from ...model.specification import mechanism_of

#: The engine's name.
NAME = "ffr"
#: Elastic modes of a beam that neither the options nor :data:`PAPER_MODES` set.
DEFAULT_MODES = 8
#: The default modes of the paper's benchmark beams: specification kind -> {beam name: modes}
#: (section 6: the pendulum's 10, the crank's 3 and the rod's 5; 10 for Kane's beam), whatever
#: their other fields (a stiffer pendulum, a refined slider-crank keep them).
PAPER_MODES = {"pendulum": {"beam": 10}, "slider-crank": {"crank": 3, "rod": 5},
               "spin-up-beam": {"beam": 10}, "hub-beam": {"beam": 10}}
#: The small-deformation range of the linear modes: a run whose largest elastic rotation of a
#: cross-section in its body's frame exceeds this (rad) says so (``Result.info["small_deformation"]``).
SMALL_ROTATION = 0.1
#: Values of the ``stiffening`` option.
STIFFENING = ("geometric", "none")
_OPTIONS = {"modes": None, "stiffening": "geometric", "max_newton_iterations": 25}


def deprecated_modes(mechanism) -> dict:
    """beam name -> the deprecated ``Beam.modes`` of the beams of ``mechanism`` that set it: the one
    place that reads it."""
    return {p.name: p.beam.modes for p in mechanism.beams if p.beam.modes is not None}


def requested_modes(spec, options: Mapping) -> dict:
    """beam name -> the modes a run of the specification ``spec`` with the engine ``options`` asks
    for: the option's, else the beam's deprecated ``modes``, else :data:`PAPER_MODES`; beams with
    none left out (they take :data:`DEFAULT_MODES`)."""
    mechanism = mechanism_of(spec)
    given = options.get("modes")
    if isinstance(given, int):
        return {p.name: given for p in mechanism.beams}
    found = {**PAPER_MODES.get(spec.kind, {}), **deprecated_modes(mechanism),
             **(given if isinstance(given, dict) else {})}
    return {p.name: found[p.name] for p in mechanism.beams if found.get(p.name) is not None}


def run_options(spec, options: Mapping) -> dict:
    """The engine options of a run of ``spec``: ``options`` with ``modes`` a dict beam name -> modes,
    the beams it does not name given their defaults (the deprecated ``Beam.modes``, else
    :data:`PAPER_MODES`), unless ``options`` give one integer for every beam or a value that
    :func:`engine_options` refuses.  They are the settings the Result records, so that a run of its
    mechanism alone (an error estimate's) has the same modes."""
    given = options.get("modes")
    if not (given is None or isinstance(given, dict)):
        return dict(options)
    mechanism = mechanism_of(spec)
    defaults = {**PAPER_MODES.get(spec.kind, {}), **deprecated_modes(mechanism)}
    modes = {**{p.name: defaults[p.name] for p in mechanism.beams if p.name in defaults}, **(given or {})}
    return {**options, "modes": modes} if modes else dict(options)


def engine_options(options: dict, mechanism=None) -> dict:
    """The FFR options with defaults filled in; an unknown name or a bad value raises ValueError.

    With ``mechanism``, ``modes`` is resolved to a dict beam name -> requested modes
    (None where neither the options nor the deprecated ``Beam.modes`` set them).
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
        old = deprecated_modes(mechanism)
        merged["modes"] = {b.name: (modes if isinstance(modes, int) else (modes or {}).get(b.name))
                           or old.get(b.name) for b in mechanism.beams}
    return merged
