"""Converged solutions shipped with the package: each named case's outputs converged in the
step and the mesh, with an error bar for every sample.

The files are ``ancf_models/data/converged/<case>.csv`` (columns ``time``, or the load path's
label of a static case, then per output ``<output>`` and ``bar:<output>``, in the output's
unit) and ``<case>.json`` (how the solution
was made: the ladders, observed orders, both engines' limits and their agreement, the
versions); ``python -m ancf_models converge CASE --write`` makes them
(:mod:`ancf_models.studies.converge`).  This module only reads them and compares runs with
them; it imports no study.
"""
from __future__ import annotations

import csv
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..data import CONVERGED_SOLUTIONS
from ..errors import BadInput, nearest, shown
from ..problems.ladders import CONVERGE_NAMES

#: Where the converged solutions are shipped.
DATA = CONVERGED_SOLUTIONS
#: The column prefix of an output's error bar.
BAR = "bar:"


def names(folder=None) -> tuple:
    """The cases with a converged solution in ``folder`` (default: the shipped ones, :data:`DATA`)."""
    return tuple(sorted(p.stem for p in Path(DATA if folder is None else folder).glob("*.csv")))


class Error(dict):
    """One output's error against a converged solution: ``error`` (largest absolute
    difference over time, output units), ``time`` (s, where it is largest), ``relative``
    (error over the converged output's peak), ``bar`` (the converged solution's largest error
    bar there, output units, interpolation included) and ``peak``."""


@dataclass(eq=False)   # holds arrays: compared by identity
class Converged:
    """A converged solution: ``times`` (s, or the load path of a static case, labelled
    ``time_label``), per output its ``values`` and error ``bars`` (>= 0, output units),
    ``units``, and its ``record`` (how it was made)."""

    name: str
    times: np.ndarray
    values: dict
    bars: dict
    units: dict
    record: dict
    time_label: str = "time"

    def covers(self, result) -> bool:
        """Whether ``result`` (a Result) lies on this solution's span, in its time label, and asks
        only for outputs it holds."""
        span = 1e-9 * max(1.0, abs(self.times[-1]))
        return (result.time_label == self.time_label and set(result.outputs) <= set(self.values)
                and result.times[0] >= self.times[0] - span and result.times[-1] <= self.times[-1] + span)

    def peak(self, output: str) -> float:
        """The largest magnitude of ``output``."""
        return float(np.abs(self.values[output]).max())

    def at(self, output: str, times) -> tuple:
        """``output`` and its error bar at ``times`` (inside the solution's span): linear
        interpolation between samples, whose own error (bounded by half the largest second
        difference of the neighbouring samples) is added to the bar."""
        times = np.asarray(times, dtype=float)
        t0, t1 = self.times[0], self.times[-1]
        span = 1e-9 * max(1.0, abs(t1))
        if times.size and (times.min() < t0 - span or times.max() > t1 + span):
            raise BadInput(f"times must lie within the converged solution's span [{t0:g}, {t1:g}] "
                             f"of {self.name}, got [{times.min():g}, {times.max():g}]")
        u, bar = self.values[output], self.bars[output]
        values = np.interp(times, self.times, u)
        second = np.abs(np.diff(u, 2)) if len(u) > 2 else np.zeros(0)
        curvature = np.zeros(len(u))
        if second.size:
            curvature[1:-1] = second
            curvature[0], curvature[-1] = second[0], second[-1]
        index = np.clip(np.searchsorted(self.times, times), 1, len(u) - 1)
        on_sample = np.isclose(times, self.times[index]) | np.isclose(times, self.times[index - 1])
        interpolation = np.where(on_sample, 0.0, 0.5 * np.maximum(curvature[index], curvature[index - 1]))
        return values, np.interp(times, self.times, bar) + interpolation

    def errors(self, times, outputs: dict) -> dict:
        """The :class:`Error` of each of ``outputs`` (name -> history at ``times``) that the
        solution holds; names it lacks raise BadInput."""
        unknown = sorted(set(outputs) - set(self.values))
        if unknown:
            raise BadInput(f"the converged solution of {self.name} has no output {', '.join(unknown)}; "
                             f"it has {', '.join(self.values)}")
        out = {}
        for name, history in outputs.items():
            exact, bar = self.at(name, times)
            gap = np.abs(np.asarray(history, dtype=float) - exact)
            i = int(np.argmax(gap))
            peak = self.peak(name)
            out[name] = Error(error=float(gap[i]), time=float(np.asarray(times)[i]),
                              relative=float(gap[i] / peak) if peak else float("inf"),
                              bar=float(bar.max()), peak=peak)
        return out

    def error_of(self, result) -> dict:
        """:meth:`errors` of the outputs of ``result`` (a Result) that the solution holds."""
        return self.errors(result.times, {n: result[n] for n in result.outputs if n in self.values})


def load(name: str, folder=None) -> Converged:
    """The converged solution of case ``name`` in ``folder`` (default: the shipped one,
    :data:`DATA`); ValueError naming those there are."""
    path = Path(DATA if folder is None else folder) / f"{name}.csv"
    if not path.is_file():
        have = ", ".join(names(folder)) or "none"
        if name in CONVERGE_NAMES:
            raise BadInput(f"no converged solution of {shown(name)} is shipped (there are: {have}); "
                           f"python -m ancf_models converge {name} --write makes one")
        raise BadInput(f"no converged solution of {shown(name)} is shipped{nearest(name, names(folder))}; "
                       f"there are: {have}")
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    header, table = rows[0], np.array(rows[1:], dtype=float)
    columns = {h: table[:, i] for i, h in enumerate(header)}
    outputs = [h for h in header[1:] if not h.startswith(BAR)]
    record = json.loads(path.with_suffix(".json").read_text())
    return Converged(name, columns[header[0]], {o: columns[o] for o in outputs},
                     {o: columns[BAR + o] for o in outputs}, dict(record.get("units", {})), record, header[0])
