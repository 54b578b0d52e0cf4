"""Validation: every engine against the reference engine on the named cases, and every run
against the case's converged solution.

plan (:func:`plan`: the cases on the reference engine and on every other engine,
:func:`engines`, one step) -> measure (:func:`measure`: run them) -> analyse
(:func:`analyse`: one :class:`Row` per engine and output, the largest difference
from the reference engine against the tolerance in the engine's profile;
:func:`not_compared`: the outputs an engine's profile leaves out;
:func:`accuracy`: one :class:`Accuracy` per engine and output, the largest error
against the shipped converged solution, with its error bar).  The figures and
files are :mod:`ancf_models.reports.validation`.
"""
from __future__ import annotations

import numpy as np

from ..accuracy import converged, metrics
from ..engines import REFERENCE_ENGINE, available_engines, engine_name, engine_profile
from ..errors import BadInput
from ..model.values import Value
from ..problems.cases import CASES, VALIDATION_SAMPLE, VALIDATION_STEP, Outside, Tolerance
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
    def used(self) -> float:
        """max_difference / allowed: the part of the tolerance the difference takes (above 1: failed)."""
        if self.allowed:
            return self.max_difference / self.allowed
        return float("inf") if self.max_difference else 0.0

    @property
    def passed(self) -> bool:
        """Whether the difference is within the tolerance."""
        return self.max_difference <= self.allowed


class Accuracy(Value):
    """One output of one case on one engine against the case's converged solution
    (:mod:`ancf_models.accuracy.converged`): the largest error over time (output units), when (s), the
    converged peak, and the converged solution's largest error bar (output units)."""

    benchmark: str
    engine: str
    output: str
    unit: str
    error: float
    time: float
    peak: float
    bar: float

    @property
    def relative(self) -> float:
        """error / peak."""
        return self.error / self.peak if self.peak else float("inf")

    @property
    def resolved(self) -> bool:
        """Whether the error is larger than the converged solution's error bar (else the error
        is only known to be at most about the bar)."""
        return self.error > self.bar


def accuracy(runs) -> list:
    """:class:`Accuracy` of every run of ``runs`` (from :func:`measure`) whose case has a shipped
    converged solution, output by output."""
    shipped = converged.names()
    out = []
    for c, results in runs:
        if c.name not in shipped:
            continue
        solution = converged.load(c.name)
        for engine, result in results.items():
            for output, e in solution.error_of(result).items():
                out.append(Accuracy(c.name, engine, output, result.units[output], e["error"], e["time"], e["peak"],
                                    e["bar"]))
    return out


def tolerances(engine: str, case) -> dict:
    """``{output: Tolerance}`` of ``engine`` on the named ``case``, from the engine's profile (empty
    where the profile says the engine does not run the case, :class:`~ancf_models.problems.cases.Outside`);
    ValueError naming what is missing."""
    found = _declared(engine, case)
    return {} if isinstance(found, Outside) else found


def _declared(engine: str, case):
    """What ``engine``'s profile declares for the named ``case``: its tolerances, or an Outside."""
    table = engine_profile(engine).tolerances
    if case.name not in table:
        raise BadInput(f"engine {engine_name(engine)!r}: its profile has no validation tolerances for the case "
                         f"{case.name!r} "
                         f"(EngineProfile.tolerances has {', '.join(table) or 'none'})")
    return table[case.name]


def outside(engine: str, case) -> Outside | None:
    """Why ``engine`` does not run the named ``case`` (its profile's Outside), or None where it does."""
    found = _declared(engine, case) if engine != REFERENCE_ENGINE else None
    return found if isinstance(found, Outside) else None


def engines(names=None, cases=CASES) -> tuple:
    """The engines a validation runs: the reference engine, then the others of ``names`` (default:
    every registered engine that loads here), each of which must have tolerances (or an Outside) for
    every case of ``cases`` in its profile (ValueError otherwise)."""
    others = tuple(e for e in (available_engines() if names is None else names) if e != REFERENCE_ENGINE)
    for engine in others:
        for c in cases:
            _declared(engine, c)
    return (REFERENCE_ENGINE, *others)


def engines_for(case, names=None) -> tuple:
    """The engines of :func:`engines` that run the named ``case`` (not those whose profile says it is
    :class:`~ancf_models.problems.cases.Outside` them)."""
    return tuple(e for e in engines(names, (case,)) if outside(e, case) is None)


def plan(cases=CASES, step: float = VALIDATION_STEP, sample: float = VALIDATION_SAMPLE, names=None) -> list:
    """The runs: every case on each of its :func:`engines_for` (of ``names``), in that order, reporting
    every node (for the pictures of the motion); a case's own default step and sample interval replace
    ``step`` and ``sample`` (s); a static case solves its load path."""
    engines(names, cases)   # every profile declares every case, before anything runs
    return [Case(c.spec, engine, _settings(c, step, sample), static=c.static, label=f"{c.name} {engine}")
            for c in cases for engine in engines_for(c, names)]


def _settings(c, step: float, sample: float) -> dict:
    """The keyword arguments of a validation run of the named case ``c``: its load steps (static), or its
    validated span (:attr:`~ancf_models.problems.cases.NamedCase.validation_t_end`) at its own default
    step and sample interval, else ``step`` and ``sample`` (s); every node."""
    if c.static:
        return dict(load_steps=c.load_steps, all_nodes=True)
    return dict(t_end=c.validation_t_end, step=c.spec.default_step or step, sample=c.spec.default_sample or sample,
                all_nodes=True)


def measure(cases=CASES, step: float = VALIDATION_STEP, sample: float = VALIDATION_SAMPLE,
            executor=None, progress=None, journal=None, names=None) -> list:
    """Run every case on :func:`engines` (of ``names``); returns ``[(case, {engine: result}), ...]``
    (the reference engine first); ``journal``: see :func:`~ancf_models.studies.sweeps.sweep`."""
    ran = engines(names, cases)
    results = iter(run_cases(plan(cases, step, sample, ran), executor, progress, journal))
    return [(c, {engine: next(results) for engine in engines_for(c, ran)}) for c in cases]


def compare(name: str, a, b, tolerances: dict) -> list:
    """Rows comparing result ``a`` with the reference result ``b`` (same sample times) output
    by output; the peak is the largest magnitude of ``b``'s output."""
    if a.times.shape != b.times.shape or not np.allclose(a.times, b.times):
        raise BadInput("compare needs results on the same sample times")
    return [Row(name, a.engine, output, a.units[output], metrics.max_difference(a[output], b[output]),
                metrics.peak(b[output]), tolerance) for output, tolerance in tolerances.items()]


class Skipped(Value):
    """An output of a case that an engine reports but ``validate`` does not compare, and why."""

    benchmark: str
    engine: str
    output: str
    reason: str


def not_compared(runs, names=None) -> list:
    """A :class:`Skipped` for every output of ``runs`` (from :func:`measure`, of the engines ``names``)
    that an engine other than the reference engine reports but has no tolerance for in its profile, and
    one (output "every output") for every case an engine does not run, with its profile's reason."""
    skipped = [Skipped(c.name, engine, output, "no tolerance in the engine's profile")
               for c, results in runs for engine, result in results.items() if engine != REFERENCE_ENGINE
               for output in result.outputs if output not in tolerances(engine, c)]
    return skipped + [Skipped(c.name, engine, "every output", f"not run: {reason.reason}")
                      for c, _ in runs for engine in engines(names, (c,))
                      if (reason := outside(engine, c)) is not None]


def analyse(runs) -> list:
    """The rows of every case and engine of ``runs`` (from :func:`measure`), each against the tolerances
    of the engine's profile."""
    return [row for c, results in runs for engine in results if engine != REFERENCE_ENGINE
            for row in compare(c.name, results[engine], results[REFERENCE_ENGINE], tolerances(engine, c))]
