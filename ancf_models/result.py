"""Results of a run: sample times, named outputs and run metadata, unchangeable once built."""
from __future__ import annotations

import dataclasses
import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .runtime.atomic import csv_text, json_text, write_texts
from .runtime.provenance import record, record_path

#: An error larger than this fraction of the output's peak is flagged in a run's summary.
FLAG_RELATIVE = 0.1
#: How to ask for an estimate, named where a run has none.
HOW_TO_ESTIMATE = "not estimated: simulate(..., estimate_error=True) or run --estimate-error"
#: What an accuracy indicated by the run itself (:mod:`ancf_models.accuracy.indicator`) states of itself.
INDICATED = ("indicated from the run itself: its time-step part (on the paper's element with the stretch its "
             "chord-frame strains leave, on the FFR with its shortening), no other mesh part")
#: How to ask for an estimate, named where a static solve (a load path) has none.
HOW_TO_ESTIMATE_STATIC = "not estimated: solve_static(..., estimate_error=True) or static --estimate-error"


def percent(relative: float) -> str:
    """A relative error (a fraction of the output's peak magnitude) as the package prints every one:
    ``0.013 %`` (two significant digits); ``relative`` is ``error / peak``."""
    if not math.isfinite(relative):
        return "n/a (peak 0)"
    return f"{100 * relative:.2g} %"


def of_peak(relative: float) -> str:
    """A relative error in running text: ``0.013 % of peak`` (:func:`percent` of the output's peak)."""
    return f"{percent(relative)} of peak"


def span_text(times, label: str = "time", unit: str = "s") -> str:
    """The span of ``times`` in ``unit`` (none for a load path) as a summary gives it.

    For example ``time 0 .. 1 s, 1001 samples``.
    """
    if not len(times):
        return "no samples"
    unit = f" {unit}" if unit else ""
    return f"{label} {times[0]:g} .. {times[-1]:g}{unit}, {len(times)} samples"


class ReadOnlyDict(dict):
    """A dict that cannot be changed after it is made (pickles and compares as a dict)."""

    def _refuse(self, *args, **kwargs):
        raise TypeError("a Result cannot be changed after it is built: make a new one (dataclasses.replace)")

    __setitem__ = __delitem__ = clear = pop = popitem = setdefault = update = __ior__ = _refuse

    def __reduce__(self):
        return type(self), (dict(self),)


def frozen(value: Any) -> Any:
    """``value`` made unchangeable: arrays as read-only views, dicts as :class:`ReadOnlyDict` (their
    values frozen too), lists and tuples as tuples of frozen values; anything else as it is."""
    if isinstance(value, np.ndarray):
        view = value.view()
        view.flags.writeable = False
        return view
    if isinstance(value, Mapping):
        return ReadOnlyDict({key: frozen(item) for key, item in value.items()})
    if isinstance(value, (list, tuple)):
        return tuple(frozen(item) for item in value)
    return value


@dataclass(frozen=True, eq=False, repr=False)   # holds arrays: compared by identity; a short repr
class Result:
    """Outputs of a dynamic run (``times`` in s) or a static solve (``times`` = load factors, or
    what ``time_label`` names).

    Complete when built and unchangeable afterwards: its arrays are read-only, its dicts refuse
    changes; :func:`dataclasses.replace` (or :meth:`with_run`) makes a new Result.

    - ``outputs``: output name -> NumPy array, one value per entry of ``times``
      (units as in :mod:`ancf_models.model.outputs`).
    - ``units``: output name -> unit string.
    - ``coordinates``: NodeRef -> absolute nodal coordinates ``[x, y, x', y']``, shape (n, 4).
    - ``velocities``: NodeRef -> ``[vx, vy, vx', vy']`` (m/s, 1/s), shape (n, 4), of every node when
      the run was asked for velocities (``simulate(..., velocities=True)``), else None.
    - ``engine``: engine name; ``step``: time step (s, None for static); ``steps``: steps
      taken; ``newton_iterations``: Newton iterations in total; ``solve_time``: wall
      time of the solver alone (s).
    - ``info``: engine-specific counters (and ``accuracy``, the
      setting :func:`~ancf_models.simulate` chose for ``accuracy=``).
    - ``run``: how it was made (``function``, ``engine``, ``specification``, ``settings``, set by
      :func:`~ancf_models.simulate` and :func:`~ancf_models.solve_static`), which
      :meth:`write_csv` records beside the CSV.
    - ``errors``: how far the outputs are from the beam's actual motion, against a converged
      solution or estimated (:mod:`ancf_models.accuracy.estimate`); where neither is there, a
      dynamic run's own indication of its time-step part, and of the mesh or model part its engine
      indicates (:mod:`ancf_models.accuracy.indicator`, ``errors["indicated"]``), which the others
      keep under ``errors["indicator"]``; None where nothing is known (a Result built by hand, a
      static solve without an estimate).
    - ``info["small_deformation"]``: from an engine of small deformation, how far the run went from
      its range (the FFR: largest elastic rotation, limit, ``within``); :meth:`summary` and the
      record say so.
    - ``info["shortening"]``: from the FFR, the shortening ``theta^2 L / 6`` (m) of its most
      rotated beam, when, and the shortest beam's length: the model part its indicator adds
      (:meth:`ancf_models.engines.ffr_engine.system.FFRSystem.shortening`).
    - ``info["chord_stretch"]``: from the reference engine, the stretch of the beams (m, largest
      total over the samples, when, and the shortest beam's length) that the paper's element's
      chord-frame strains leave (:mod:`ancf_models.engines.reference_engine.stretch`), the mesh part
      its indicator adds.
    """

    times: np.ndarray
    outputs: Mapping[str, np.ndarray]
    units: Mapping[str, str]
    coordinates: Mapping
    engine: str
    step: float | None
    steps: int
    newton_iterations: int
    solve_time: float
    time_label: str = "time"
    info: Mapping[str, Any] = field(default_factory=dict)
    run: Mapping[str, Any] = field(default_factory=dict)
    velocities: Mapping | None = None
    errors: Mapping[str, Any] | None = None

    def __post_init__(self):
        for f in dataclasses.fields(self):
            object.__setattr__(self, f.name, frozen(getattr(self, f.name)))

    def __setstate__(self, state: dict) -> None:
        """Unpickled as built: frozen again (arrays come back writable from a pickle)."""
        for name, value in state.items():
            object.__setattr__(self, name, frozen(value))

    def __getitem__(self, name: str) -> np.ndarray:
        return self.outputs[name]

    def __repr__(self) -> str:
        """One line: engine, span and samples, outputs with units, steps (``summary()`` has the values)."""
        span = span_text(self.times, self.time_label, "s" if self.step else "")
        outputs = ", ".join(f"{name} ({self.units.get(name, '?')})" for name in self.outputs)
        steps = f"{self.steps} steps" + (f" of {self.step:g} s" if self.step else "")
        return f"<Result {self.engine}: {span}; {outputs or 'no outputs'}; {steps}, solver {self.solve_time:.3g} s>"

    def with_run(self, **entries) -> Result:
        """A new Result whose ``run`` record also holds ``entries`` (e.g. ``command``)."""
        return dataclasses.replace(self, run={**self.run, **entries})

    def summary(self) -> str:
        """A few lines: run metadata, the span (s), each output's final, min and max value in its
        unit, then the accuracy (:func:`statement`: each error in the output's unit and as a
        percentage of the output's peak)."""
        head = (f"engine {self.engine}: {self.steps} steps"
                + (f" of {self.step:g} s" if self.step else "")
                + f", {self.newton_iterations} Newton iterations, solver {self.solve_time:.3f} s")
        lines = [head, span_text(self.times, self.time_label, "s" if self.step else "")]
        for name, values in self.outputs.items():
            lines.append(f"  {name:<26} final {values[-1]: .6e}  min {values.min(): .6e}  "
                         f"max {values.max(): .6e}  {self.units[name]}")
        if "accuracy" in self.info:
            lines.append(asked(self.info["accuracy"], self.units))
        small = self.info.get("small_deformation")
        if small:
            verdict = "within" if small["within"] else "OUTSIDE"
            lines.append(f"small deformation: {verdict} the range, largest elastic rotation "
                         f"{small['elastic_rotation']:.3g} rad (beam {small['beam']!r}, {self.time_label} "
                         f"{small['time']:g}), limit {small['limit']:g} rad")
        return "\n".join(lines + statement(self.errors, self.units, static=self.run.get("function") == "solve_static"))

    def write_csv(self, path) -> None:
        """Write a CSV (header ``time`` then the output names; one row per sample).

        Beside it, ``<path>.json`` records the run (:func:`ancf_models.runtime.provenance.record`:
        specification, settings, engine, versions, the errors, and the CSV's checksum, which
        :func:`~ancf_models.runtime.provenance.read_record` checks); the CSV itself holds only the
        table.  Both are written to temporary files in the same folder, then renamed
        (:func:`~ancf_models.runtime.atomic.write_texts`), so a failed write leaves both as
        they were.  ValueError if the folder is missing or read-only or ``path`` is a
        folder; OSError, naming the file, if writing fails.
        """
        names = list(self.outputs)
        table = np.column_stack([self.times] + [self.outputs[n] for n in names])
        text = csv_text([self.time_label] + names, table.tolist())
        run = {**self.run, "errors": self.errors}
        if "small_deformation" in self.info:
            run["small_deformation"] = self.info["small_deformation"]
        entry = record(run, os.path.basename(os.fspath(path)), text.encode("utf-8"))
        write_texts({path: text, record_path(path): json_text(entry)})


def asked(chosen: Mapping[str, Any], units: Mapping[str, str]) -> str:
    """The line saying how ``accuracy=`` chose a run's setting (``chosen``: the run's
    ``info["accuracy"]``): what was asked (a fraction of every output's peak, or each output's
    error in its unit), then the table's measured setting with its error bounds (against the
    converged solution, its bar included), or the estimates' setting, tries and cost."""
    requested, relative = chosen["requested"], chosen["relative"]

    def amount(name: str, value: float) -> str:
        return f"{value:.2g}{' ' + units[name] if units.get(name) else ''}"

    what = (f"{requested:g} of each output's peak" if relative else
            ", ".join(f"{name} {amount(name, limit)}" for name, limit in requested.items()))
    if chosen["method"] == "table":
        bounds = chosen["error_bounds"]
        within = (f"{max(bounds.values()):.2g} of peak" if relative else
                  ", ".join(f"{name} {amount(name, b)}" for name, b in bounds.items()))
        modes = f", {chosen['modes']} modes" if chosen["modes"] else ""
        return (f"accuracy asked: {what}; chosen from the table: {chosen['chosen']} on {chosen['elements']} "
                f"elements{modes} (measured within {within} of the converged solution, its bar included)")
    tries = len(chosen["tries"])
    return (f"accuracy asked: {what}; refined by estimates to a step of {chosen['step']:g} s on the mesh "
            f"x{chosen['mesh']} ({tries} tr{'y' if tries == 1 else 'ies'}, {chosen['cost']:.2f} s)")


def statement(errors, units: Mapping[str, str] | None = None, static: bool = False) -> list:
    """Lines stating ``errors`` (a Result's; None: not estimated) for a run's summary: each error in
    its output's unit (``units``: output name -> unit) and as :func:`of_peak`, with a flag on every
    output off by more than :data:`FLAG_RELATIVE` of its peak; ``static``: the errors of a static
    solve's load path (the way to an estimate named is then ``static --estimate-error``, and an
    estimate's step part is that of the load steps)."""
    units = units or {}
    if not errors:
        return [f"accuracy {HOW_TO_ESTIMATE_STATIC if static else HOW_TO_ESTIMATE}"]
    if errors.get("indicated"):
        return [f"accuracy {HOW_TO_ESTIMATE}"] + indication(errors["outputs"], units)
    stepped, step = ("load-step part", "load step") if static else ("time part", "step")
    lines = []
    if "converged" in errors:   # an estimate of a case with a converged solution: that first, the measure
        lines = statement(errors["converged"], units, static)
        errors = {k: v for k, v in errors.items() if k != "converged"}
    head = f"accuracy, against {errors['source']}" if "case" in errors else f"accuracy, {errors['source']}"
    cost = f", cost {errors['cost']:.2f} s" if "cost" in errors else ""
    lines.append(head + cost + (":" if errors["outputs"] else ""))
    for name, e in errors["outputs"].items():
        unit = f" {units[name]}" if units.get(name) else ""
        detail = (f"converged error bar {e['bar']:.1e}{unit}" if "bar" in e else
                  f"{stepped} {e['time_part']:.1e}{unit}, mesh part {e['mesh_part']:.1e}{unit}; orders "
                  f"{e['step_order']:.2g} in {step}, {e['mesh_order']:.2g} in mesh ({e['orders']})")
        flag = f"  OFF BY MORE THAN {100 * FLAG_RELATIVE:g} % OF PEAK" if e["relative"] > FLAG_RELATIVE else ""
        lines.append(f"  {name:<26} error {e['error']:.2e}{unit} ({of_peak(e['relative'])}; {detail}){flag}")
    if not errors["outputs"] and errors.get("indicator"):   # an estimate that could not be made
        lines += indication(errors["indicator"], units)
    return lines


def indication(indicated: Mapping[str, Any], units: Mapping[str, str]) -> list:
    """Lines stating an indicated accuracy (``indicated``: output name -> its indicator,
    :mod:`ancf_models.accuracy.indicator`: the time-step part, the paper's element's chord
    stretch and the FFR's shortening, from the run itself): what it is (:data:`INDICATED`), then
    each output's parts in its unit and their sum as :func:`of_peak`, flagged as an estimate is
    where it exceeds :data:`FLAG_RELATIVE` of the peak, and then a line saying that the other
    outputs, coupled to it, may be as far off, and what to refine."""
    lines = [f"{INDICATED}:"]
    flagged, stretched, shortened = False, False, False
    for name, e in indicated.items():
        if e["step_part"] is None:
            lines.append(f"  {name:<26} step part not indicated (fewer than four evenly spaced samples "
                         f"between jumps of the laws)")
            continue
        unit = f" {units[name]}" if units.get(name) else ""
        flag = e["relative"] > FLAG_RELATIVE
        flagged |= flag
        stretched |= flag and (e.get("mesh_part") or 0.0) > e["step_part"]
        shortened |= flag and (e.get("model_part") or 0.0) > e["step_part"]
        parts = "".join(f" + {label} {e[key]:.1e}{unit}" for key, label in (("mesh_part", "chord stretch"),
                                                                            ("model_part", "shortening"))
                        if e.get(key) is not None)
        lines.append(f"  {name:<26} step part {e['step_part']:.1e}{unit}{parts} ({of_peak(e['relative'])})"
                     + (f"  OFF BY MORE THAN {100 * FLAG_RELATIVE:g} % OF PEAK" if flag else ""))
    if flagged:
        remedy = ("on an ANCF engine (the FFR's shortening is the larger part)" if shortened else
                  "on more elements" if stretched else "with a smaller step")
        lines.append(f"  an output is off by more than {100 * FLAG_RELATIVE:g} % of its peak by what the run indicates "
                     f"of itself: the others move with it and may be as far off; run again {remedy}")
    return lines


@dataclass(frozen=True, eq=False, repr=False)   # holds arrays: compared by identity; a short repr
class Modes:
    """Natural modes of a mechanism linearised about its reference configuration or its static
    equilibrium (:func:`ancf_models.natural_frequencies`), unchangeable once built.

    - ``omega``: angular frequencies (rad/s), ascending, >= 0 (rigid modes at about 0);
      :attr:`hertz` the same in Hz.
    - ``kinds``: each mode's kind, ``"rigid"``, ``"bending"`` or ``"axial"``
      (:func:`ancf_models.model.modes.mode_kinds`).
    - ``shapes``: NodeRef (every node, its index counted from 0) -> the node's displacement
      ``[dx, dy, dx', dy']`` in each mode, shape (modes, 4); each mode scaled so that its largest nodal
      displacement (m) is 1, and signed so that the largest component of that displacement is positive
      (a mode's sign and size are arbitrary).
    - ``configuration``: NodeRef -> the absolute coordinates ``[x, y, x', y']`` linearised about.
    - ``engine``, ``about`` (``"reference"``, ``"static"`` or ``"spin"``), ``spin`` (rad/s,
      counter-clockwise, about the origin: the frame's rate for ``"spin"``, the frequencies and shapes
      then in the spinning frame; else 0), ``info`` (engine counters), ``run`` (how they were made,
      which :meth:`write_csv` records).
    """

    omega: np.ndarray
    kinds: tuple
    shapes: Mapping
    configuration: Mapping
    engine: str
    about: str
    spin: float = 0.0
    info: Mapping[str, Any] = field(default_factory=dict)
    run: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self):
        for f in dataclasses.fields(self):
            object.__setattr__(self, f.name, frozen(getattr(self, f.name)))

    @property
    def hertz(self) -> np.ndarray:
        """The natural frequencies (Hz), ``omega / (2 pi)``."""
        return self.omega / (2.0 * math.pi)

    def __repr__(self) -> str:
        span = f"{self.hertz[0]:.4g} .. {self.hertz[-1]:.4g} Hz" if len(self.omega) else "none"
        return f"<Modes {self.engine} about the {self.about} configuration: {len(self.omega)} modes, {span}>"

    def with_run(self, **entries) -> Modes:
        """New Modes whose ``run`` record also holds ``entries`` (e.g. ``command``)."""
        return dataclasses.replace(self, run={**self.run, **entries})

    def summary(self) -> str:
        """One line of what was linearised, then one per mode: its number, kind, frequency (Hz) and
        angular frequency (rad/s)."""
        about = {"static": "its static equilibrium",
                 "spin": f"its steady state spinning at {self.spin:g} rad/s about the origin (in the spinning "
                         f"frame)"}.get(self.about, "its reference configuration")
        lines = [f"engine {self.engine}: {len(self.omega)} natural modes, linearised about {about}",
                 f"  {'mode':>4}  {'kind':<8} {'frequency':>14} {'angular frequency':>20}"]
        lines += [f"  {k + 1:>4}  {kind:<8} {hz:>11.6g} Hz {w:>14.6g} rad/s"
                  for k, (kind, hz, w) in enumerate(zip(self.kinds, self.hertz, self.omega))]
        return "\n".join(lines)

    def write_csv(self, path) -> None:
        """Write a CSV, one row per mode: ``mode``, ``kind``, ``frequency_hz``, ``angular_frequency``
        (rad/s), then the mode shape, the displacement of every node (``<beam>[<index>].dx``, ``.dy``
        in m, ``.dslope_x``, ``.dslope_y``); beside it ``<path>.json`` records how the modes were made
        (as :meth:`Result.write_csv`, written together, atomically)."""
        names = ("dx", "dy", "dslope_x", "dslope_y")
        header = ["mode", "kind", "frequency_hz", "angular_frequency"] + [
            f"{ref.beam}[{ref.index}].{name}" for ref in self.shapes for name in names]
        rows = [[k + 1, kind, hz, w] + [float(v) for ref in self.shapes for v in self.shapes[ref][k]]
                for k, (kind, hz, w) in enumerate(zip(self.kinds, self.hertz, self.omega))]
        text = csv_text(header, rows)
        entry = record({**self.run, "about": self.about}, os.path.basename(os.fspath(path)), text.encode("utf-8"))
        write_texts({path: text, record_path(path): json_text(entry)})
