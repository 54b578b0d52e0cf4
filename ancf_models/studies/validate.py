"""Validation: the Exudyn engine against the reference engine on the named cases.

plan (:func:`plan`: the cases, both engines, one step) -> measure
(:func:`measure`: run them) -> analyse (:func:`analyse`: one :class:`Row` per
output, the largest difference against its tolerance).  The figures and files
are :mod:`ancf_models.reports.validation`.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import metrics
from ..problems.cases import CASES, VALIDATION_SAMPLE, VALIDATION_STEP, Tolerance
from .sweeps import Case, run_cases

#: The engines compared, the first against the second (the reference).
ENGINES = ("exudyn", "reference")


@dataclass(frozen=True)
class Row:
    """One output of one case: largest difference over time, peak, ratio, tolerance."""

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
        """The largest difference the tolerance allows at this peak."""
        return self.tolerance.allowed(self.peak)

    @property
    def passed(self) -> bool:
        """Whether the difference is within the tolerance."""
        return self.max_difference <= self.allowed


def plan(cases=CASES, step: float = VALIDATION_STEP, sample: float = VALIDATION_SAMPLE) -> list:
    """The runs: every case on each of :data:`ENGINES`, in that order."""
    return [Case(c.spec, engine, dict(t_end=c.t_end, step=step, sample=sample), label=f"{c.name} {engine}")
            for c in cases for engine in ENGINES]


def measure(cases=CASES, step: float = VALIDATION_STEP, sample: float = VALIDATION_SAMPLE,
            executor=None, progress=None) -> list:
    """Run every case on both engines; returns ``[(case, exudyn result, reference result), ...]``."""
    results = run_cases(plan(cases, step, sample), executor, progress)
    return [(c, results[2 * i], results[2 * i + 1]) for i, c in enumerate(cases)]


def compare(name: str, a, b, tolerances: dict) -> list:
    """Rows comparing results ``a`` and ``b`` (same sample times) output by output;
    the peak is the largest magnitude of ``b``'s output."""
    if a.times.shape != b.times.shape or not np.allclose(a.times, b.times):
        raise ValueError("compare needs results on the same sample times")
    return [Row(name, output, a.units[output], metrics.max_difference(a[output], b[output]),
                metrics.peak(b[output]), tolerance) for output, tolerance in tolerances.items()]


def analyse(runs) -> list:
    """The rows of every case of ``runs`` (from :func:`measure`)."""
    return [row for c, a, b in runs for row in compare(c.name, a, b, c.tolerances)]
