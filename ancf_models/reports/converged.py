"""The numbers of a converged solution as a table: each output's peak and when it occurs, and
its values at fixed instants, each with its error bar (the ``converged`` command, docs/accuracy.md)."""
from __future__ import annotations

import numpy as np

#: The instants of the table, as fractions of the solution's span.
FRACTIONS = (0.25, 0.5, 0.75, 1.0)


def _with_bar(value: float, bar: float) -> str:
    """``value ± bar`` with the digits the bar leaves meaningful (at least 3 significant)."""
    digits = 3 if bar <= 0 or value == 0 else max(3, int(np.floor(np.log10(abs(value)))) -
                                                  int(np.floor(np.log10(bar))) + 2)
    return f"{value:.{min(digits, 12)}g} ± {bar:.1g}"


def instants(solution) -> np.ndarray:
    """The instants (s, or load values) of the table: :data:`FRACTIONS` of the solution's span,
    each moved to the nearest sample."""
    t = solution.times
    wanted = t[0] + np.asarray(FRACTIONS) * (t[-1] - t[0])
    return t[np.abs(t[:, None] - wanted[None, :]).argmin(axis=0)]


def values_table(solution) -> str:
    """A Markdown table of ``solution`` (a :class:`~ancf_models.accuracy.converged.Converged`): per output
    its unit, its peak (the signed value of largest magnitude) with the instant it occurs, and its
    values at :func:`instants`, each ``value ± error bar``."""
    at = instants(solution)
    label = "t" if solution.time_label == "time" else solution.time_label
    head = ["output", "unit", "peak", f"at {label}", *(f"{label} = {x:g}" for x in at)]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for name, values in solution.values.items():
        bars = solution.bars[name]
        i = int(np.argmax(np.abs(values)))
        k = np.searchsorted(solution.times, at)
        cells = [name, solution.units.get(name, ""), _with_bar(float(values[i]), float(bars[i])),
                 f"{solution.times[i]:g}", *(_with_bar(float(values[j]), float(bars[j])) for j in k)]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


#: The accuracies a converged solution is asked to serve (fractions of the output's peak).  It serves one
#: where its error bar is at most :data:`SERVING_SHARE` of it: a code's error at that accuracy is then
#: measured to about a tenth, enough to say whether the code meets it.
SERVED = (1e-2, 1e-3)
#: The largest share of a served accuracy that the error bar may take.
SERVING_SHARE = 0.1


def bars_table(solutions) -> str:
    """A Markdown table of the ``solutions`` (:class:`~ancf_models.accuracy.converged.Converged` s), one row
    per output: its unit, peak magnitude, largest error bar (output units) and that bar over the peak,
    and for each of :data:`SERVED` whether the bar is at most :data:`SERVING_SHARE` of it (the solution can
    then score a code to that accuracy: ``yes``; else ``no``)."""
    head = ["case", "output", "unit", "peak", "largest bar", "bar / peak",
            *(f"serves {100 * x:g} %" for x in SERVED)]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for solution in solutions:
        for name in solution.values:
            peak, bar = solution.peak(name), float(np.max(solution.bars[name]))
            cells = [solution.name, name, solution.units.get(name, ""), f"{peak:.4g}", f"{bar:.2g}",
                     f"{bar / peak:.2g}", *("yes" if bar <= SERVING_SHARE * x * peak else "no" for x in SERVED)]
            lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)
