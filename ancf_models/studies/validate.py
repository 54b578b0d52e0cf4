"""Validation: every engine against the reference engine on the named cases.

plan (:func:`plan`: the cases on every engine that a case has tolerances for
and on the reference engine, one step) -> measure (:func:`measure`: run them)
-> analyse (:func:`analyse`: one :class:`Row` per engine and output, the
largest difference from the reference engine against its tolerance).  The
figures and files are :mod:`ancf_models.reports.validation`.
"""
from __future__ import annotations


import numpy as np

from .. import metrics
from ..model.values import Value
from ..problems.cases import CASES, REFERENCE_ENGINE, VALIDATION_SAMPLE, VALIDATION_STEP, Tolerance
from .sweeps import Case, run_cases


class Row(Value):
    """One output of one case: largest difference over time, peak, ratio, tolerance."""

    benchmark: str
    engine: str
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


def engines(case) -> tuple:
    """The engines ``case`` is run on: the reference engine, then those it has tolerances for."""
    return (REFERENCE_ENGINE,) + tuple(case.tolerances)


def plan(cases=CASES, step: float = VALIDATION_STEP, sample: float = VALIDATION_SAMPLE) -> list:
    """The runs: every case on each of its :func:`engines`, in that order, reporting every node
    (for the pictures of the motion)."""
    return [Case(c.spec, engine, dict(t_end=c.t_end, step=getattr(c.spec, "default_step", step),
                                      sample=getattr(c.spec, "default_sample", sample), all_nodes=True),
                 label=f"{c.name} {engine}")
            for c in cases for engine in engines(c)]


def measure(cases=CASES, step: float = VALIDATION_STEP, sample: float = VALIDATION_SAMPLE,
            executor=None, progress=None, journal=None) -> list:
    """Run every case on its engines; returns ``[(case, {engine: result}), ...]`` (the
    reference engine first); ``journal``: see :func:`~ancf_models.studies.sweeps.sweep`."""
    results = iter(run_cases(plan(cases, step, sample), executor, progress, journal))
    return [(c, {engine: next(results) for engine in engines(c)}) for c in cases]


def compare(name: str, a, b, tolerances: dict) -> list:
    """Rows comparing result ``a`` with the reference result ``b`` (same sample times) output
    by output; the peak is the largest magnitude of ``b``'s output."""
    if a.times.shape != b.times.shape or not np.allclose(a.times, b.times):
        raise ValueError("compare needs results on the same sample times")
    return [Row(name, a.engine, output, a.units[output], metrics.max_difference(a[output], b[output]),
                metrics.peak(b[output]), tolerance) for output, tolerance in tolerances.items()]


def analyse(runs) -> list:
    """The rows of every case and engine of ``runs`` (from :func:`measure`)."""
    return [row for c, results in runs for engine, tolerances in c.tolerances.items()
            for row in compare(c.name, results[engine], results[REFERENCE_ENGINE], tolerances)]
