"""Stress tests: where each engine stops working.

``python -m ancf_models stress [--out DIR] [--quick] [--engine NAME ...]``
runs the studies below on every engine that loads in one sweep through a
process pool (:func:`ancf_models.studies.sweeps.run_tolerant`) and writes
``stress.json`` (every number) and one figure per study into DIR
(:mod:`ancf_models.reports.stress`).  Here a failed run is data, not an
error: each case records whether it ran to the end and, if not, the time
reached and the cause of its :class:`~ancf_models.errors.SimulationError`.

plan (:mod:`.plan`: the ladders of :data:`FULL` and :data:`QUICK`, the
integrators and settings) -> cases (:mod:`.cases`: what each study runs) ->
measure (:func:`measure`) -> analyse (:mod:`.analyse`: plain data per study).
The models are the named cases of :mod:`ancf_models.problems.cases`.

Studies (``--quick`` runs the same code on tiny ladders):

- ``step``: for each engine and integrator (:func:`integrators`: those of each
  engine's profile, the FFR's with its default options and the paper's linear
  FFR among them), a ladder of
  steps on the pendulum and the slider-crank under eq. 46; the error of each
  step is its largest difference from the finest step of the same
  integrator; reported: the largest step that runs, its error, and the
  largest step whose error is within :data:`STEP_TOLERANCES`.
- ``jump``: the eq. 46 runs of ``step`` split at the jump t_c: errors before
  and after it and their observed orders.
- ``elements``: the pendulum with few to many elements at the default step
  (the FFR with the pendulum's modes, capped at what one or two elements have:
  :func:`.plan.element_options`).
- ``stiffness``: the pendulum from a very soft (large deformation) to a nearly
  rigid beam against the rigid pendulum; ``stiff_settings``: Exudyn's
  settings on very stiff beams (the profile's ``stiff_settings``: absolute tolerance,
  Newton residual or increment criterion, full Newton, coarse or fine mesh).
- ``energy``: the undamped pendulum at two spectral radii: kinetic + strain +
  gravity energy against time (:func:`ancf_models.accuracy.metrics.energies`: the
  strain energy of each engine's own element), on the engines that report
  nodal velocities, each with its ``conservative_options`` (the FFR: the
  linear FFR, since its default geometric stiffness has no energy).
- ``long_slider_crank``: eq. 45 through several revolutions at two steps;
  ``dead_centres``: the dead-centre passages of that run;
  ``dead_centre_starts``: starts from the initial dead centre under small
  to moderate moments.
- ``initial_angle``: pendulums released from rest at angles from -pi/2 to
  pi/2 against the rigid pendulum.
- ``determinism``: the same run twice in the pool and once in this process,
  compared bit for bit.
"""
from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from typing import Any

from ...engines import engine_profile, engine_status, get_engine
from ...errors import BadInput
from ...model.values import Value
from ..sweeps import run_tolerant
from .analyse import (
    dead_centres_summary,
    dead_start_summary,
    determinism_summary,
    element_summary,
    energy_summary,
    initial_angle_summary,
    jump_summary,
    long_summary,
    step_summary,
    stiff_settings_summary,
    stiffness_summary,
)
from .cases import (
    cost,
    dead_start_cases,
    determinism_cases,
    element_cases,
    energy_cases,
    initial_angle_cases,
    long_cases,
    step_cases,
    stiff_settings_cases,
    stiffness_cases,
)
from .plan import ENERGY_RADII, FULL, LONG_SAMPLE, PARTED, QUICK, STEP_TOLERANCES, Integrator, Plan, integrators

__all__ = ["Study", "STUDIES", "measure", "run_studies", "Plan", "FULL", "QUICK", "Integrator", "integrators",
           "STEP_TOLERANCES", "ENERGY_RADII", "LONG_SAMPLE", "PARTED"]


class Study(Value):
    """A study: its cases ``cases(plan, engines) -> [(meta, Case)]``, its ``summary(plan,
    [(meta, Outcome)]) -> dict``, and ``derived`` further report entries ``(name,
    f(plan, [(meta, Outcome)], summary) -> dict)`` of the same outcomes."""

    name: str
    cases: Callable[..., list]
    summary: Callable[..., dict]
    derived: tuple = ()


STUDIES = (
    Study("energy", energy_cases, energy_summary),
    Study("step", step_cases, step_summary, derived=(("jump", jump_summary),)),
    Study("elements", element_cases, element_summary),
    Study("stiffness", stiffness_cases, stiffness_summary),
    Study("stiff_settings", stiff_settings_cases, stiff_settings_summary),
    Study("long_slider_crank", long_cases, long_summary, derived=(("dead_centres", dead_centres_summary),)),
    Study("dead_centre_starts", dead_start_cases, dead_start_summary),
    Study("initial_angle", initial_angle_cases, initial_angle_summary),
    Study("determinism", determinism_cases, determinism_summary),
)


def _counted(progress, offset: int, total: int):
    """``progress`` with each call's count moved on by ``offset`` and its total set to ``total``."""
    def counted(done, _, case):
        """Report case ``done`` of a part as case ``offset + done`` of ``total``."""
        if progress is not None:
            progress(offset + done, total, case)
    return counted


def measure(items, executor=None, progress=None, journal=None) -> list:
    """The :class:`~ancf_models.studies.sweeps.Outcome` of each ``(meta, Case)`` of ``items``, in order.

    The cases run on ``executor`` (None: a local process pool), longest first
    (:func:`.cases.cost`) so that the pool ends together; those whose meta has
    ``in_process`` run afterwards in this process.  ``progress(done, total, case)``
    is called as each case ends; ``journal``: see :func:`~ancf_models.studies.sweeps.sweep` (the
    cases in this process are always run: they check that a pool gives the same results).
    """
    pooled = sorted((i for i, (meta, _) in enumerate(items) if not meta.get("in_process")),
                    key=lambda i: -cost(items[i][1]))
    here = [i for i, (meta, _) in enumerate(items) if meta.get("in_process")]
    done = dict(zip(pooled, run_tolerant([items[i][1] for i in pooled], executor,
                                         _counted(progress, 0, len(items)), journal)))
    if here:
        with ThreadPoolExecutor(max_workers=1) as this_process:
            done.update(zip(here, run_tolerant([items[i][1] for i in here], this_process,
                                               _counted(progress, len(pooled), len(items)))))
    return [done[i] for i in range(len(items))]


def run_studies(plan: Plan = FULL, engines=None, executor=None, progress=None, journal=None) -> dict:
    """Run every study of :data:`STUDIES` on ``engines`` (default: every registered one that loads)
    in one sweep; returns the JSON-ready report: the plan, the engines run and skipped (with why),
    those without nodal velocities, each study's summary, and the wall time (s)."""
    status = engine_status(engines)
    loaded = tuple(name for name, why in status.items() if why is None)
    skipped = {name: why for name, why in status.items() if why is not None}
    if not loaded:
        raise BadInput(f"no engine to test: {skipped}")
    for name in loaded:
        engine_profile(name)
    planned = [(study, study.cases(plan, loaded)) for study in STUDIES]
    start = time.perf_counter()
    outcomes = iter(measure([item for _, items in planned for item in items], executor, progress, journal))
    report: dict[str, Any] = {"plan": dataclasses.asdict(plan), "engines": list(loaded), "skipped_engines": skipped,
              "engines_without_velocities": [e for e in loaded if not get_engine(e).reports_velocities],
              "studies": {}}
    for study, items in planned:
        paired = [(meta, next(outcomes)) for meta, _ in items]
        summary = report["studies"][study.name] = study.summary(plan, paired)
        for name, derive in study.derived:
            report["studies"][name] = derive(plan, paired, summary)
    report["wall_s"] = round(time.perf_counter() - start, 1)
    return report
