"""Cross-validation of the Exudyn engine against the reference engine.

The benchmarks, the time spans and the tolerances live here once; the
``validate`` command and the test suite both use them.
"""
from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np

from .result import write_table
from .scenarios import Pendulum, SliderCrank
from .sweeps import Case, run_cases


@dataclass(frozen=True)
class Tolerance:
    """Largest allowed difference: ``absolute`` (output units), or ``relative``
    to the output's peak magnitude; the larger of the two when both are given."""

    absolute: float = 0.0
    relative: float = 0.0

    def allowed(self, peak: float) -> float:
        """The allowed difference for an output whose peak magnitude is ``peak``."""
        return max(self.absolute, self.relative * peak)

    def describe(self) -> str:
        """``1e-04`` or ``2% of peak``."""
        parts = ([f"{self.absolute:.0e}"] if self.absolute else []) + (
            [f"{100 * self.relative:g}% of peak"] if self.relative else [])
        return " or ".join(parts)


@dataclass(frozen=True)
class Benchmark:
    """A validation case: ``spec`` over 0..``t_end`` (s) with a tolerance per output."""

    name: str
    spec: object
    t_end: float
    tolerances: dict


# Tolerances: the issue asked for crank 1e-3 rad, slider 1e-4 m, mid-point 5 %
# of peak, pendulum angle 1e-4 rad, tip 2 % of peak; tightened to about twice
# the measured differences at VALIDATION_STEP (eq. 46 / eq. 45: crank 2.5e-5 /
# 3.5e-5 rad, slider 3.1e-6 / 4.6e-6 m, mid-point 0.15 % / 0.19 %; pendulum
# angle 2.5e-5 rad, tip 0.95 %).  The differences come from the mesh (they
# shrink at rate 2.1-2.4 with the element count), not from the step.
SLIDER_CRANK_TOLERANCES = {"crank_angle": Tolerance(absolute=1e-4), "slider_x": Tolerance(absolute=1e-5),
                           "rod_midpoint_deflection": Tolerance(relative=0.005)}

#: The cross-validation benchmarks.  eq. 45 stops at 1.2 s: after about 1.3 s
#: the rod deforms strongly and the two formulations part (see the README).
BENCHMARKS = (
    Benchmark("pendulum", Pendulum(), 1.0,
              {"angle": Tolerance(absolute=5e-5), "tip_deflection": Tolerance(relative=0.015)}),
    Benchmark("slider-crank-eq46", SliderCrank(moment="eq46"), 2.0, SLIDER_CRANK_TOLERANCES),
    Benchmark("slider-crank-eq45", SliderCrank(moment="eq45"), 1.2, SLIDER_CRANK_TOLERANCES),
)

#: Step (s) and sample interval (s) of the validation runs.
VALIDATION_STEP = 2.5e-4
VALIDATION_SAMPLE = 1e-3


@dataclass(frozen=True)
class Row:
    """One output of one benchmark: largest difference over time, peak, ratio, tolerance."""

    benchmark: str
    output: str
    unit: str
    max_difference: float
    peak: float
    tolerance: Tolerance

    @property
    def ratio(self) -> float:
        """max_difference / peak."""
        return self.max_difference / self.peak if self.peak else float("inf")

    @property
    def allowed(self) -> float:
        return self.tolerance.allowed(self.peak)

    @property
    def passed(self) -> bool:
        return self.max_difference <= self.allowed


def compare(name: str, a, b, tolerances: dict) -> list:
    """Rows comparing results ``a`` and ``b`` (same sample times) output by output.

    The peak is the largest magnitude of ``b``'s output (the reference engine
    when ``b`` is the reference).
    """
    if a.times.shape != b.times.shape or not np.allclose(a.times, b.times):
        raise ValueError("compare needs results on the same sample times")
    rows = []
    for output, tolerance in tolerances.items():
        diff = np.abs(a[output] - b[output]).max()
        rows.append(Row(name, output, a.units[output], float(diff), float(np.abs(b[output]).max()), tolerance))
    return rows


def run_benchmarks(benchmarks=BENCHMARKS, step: float = VALIDATION_STEP, sample: float = VALIDATION_SAMPLE,
                   executor=None, progress=None) -> list:
    """Run every benchmark on both engines; returns ``[(benchmark, exudyn, reference), ...]``."""
    cases = [Case(b.spec, engine, dict(t_end=b.t_end, step=step, sample=sample), label=f"{b.name} {engine}")
             for b in benchmarks for engine in ("exudyn", "reference")]
    results = run_cases(cases, executor, progress)
    return [(b, results[2 * i], results[2 * i + 1]) for i, b in enumerate(benchmarks)]


def format_table(rows) -> str:
    """The comparison as a fixed-width text table."""
    head = f"{'benchmark':<19} {'output':<24} {'max |diff|':>11} {'peak':>10} {'ratio':>9}  {'tolerance':<16} result"
    lines = [head, "-" * len(head)]
    for r in rows:
        lines.append(f"{r.benchmark:<19} {r.output:<24} {r.max_difference:11.3e} {r.peak:10.3e} "
                     f"{r.ratio:9.2e}  {r.tolerance.describe():<16} {'pass' if r.passed else 'FAIL'}")
    return "\n".join(lines)


def write_outputs(out_dir: str, runs, rows) -> list:
    """Write per-benchmark CSV data and PNG figures and a summary CSV to ``out_dir``; returns the paths."""
    from .plotting import plot_comparison

    os.makedirs(out_dir, exist_ok=True)
    paths = []
    for bench, exu_result, ref_result in runs:
        names = list(bench.tolerances)
        header = ["time"] + [f"{n}_exudyn" for n in names] + [f"{n}_reference" for n in names]
        table = np.column_stack([exu_result.times] + [exu_result[n] for n in names] + [ref_result[n] for n in names])
        path = os.path.join(out_dir, f"{bench.name}.csv")
        write_table(path, header, table)
        figure = os.path.join(out_dir, f"{bench.name}.png")
        plot_comparison(exu_result, ref_result, figure, title=bench.name)
        paths += [path, figure]
    summary = os.path.join(out_dir, "summary.csv")
    write_table(summary, ["benchmark", "output", "max_difference", "peak", "ratio", "allowed", "passed"],
                np.array([[r.benchmark, r.output, r.max_difference, r.peak, r.ratio, r.allowed, int(r.passed)]
                          for r in rows], dtype=object), fmt="%s")
    return paths + [summary]


def validate(out_dir: str = "validation", executor=None, progress=None) -> tuple:
    """Run, compare and write everything; returns ``(rows, all_passed)``."""
    runs = run_benchmarks(executor=executor, progress=progress)
    rows = [row for bench, a, b in runs for row in compare(bench.name, a, b, bench.tolerances)]
    write_outputs(out_dir, runs, rows)
    return rows, all(r.passed for r in rows)
