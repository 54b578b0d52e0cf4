"""Work-precision benchmark: run time against error for every engine and setting.

``ancf-models bench [--model NAME ...] [--engine NAME ...] [--quick] [--out DIR] [--write-table]
[--from BENCH.JSON]``; a plan -> measure -> analyse pipeline returning plain data:

- :mod:`.plan`: what is measured (:class:`Plan`, :data:`FULL`, :data:`QUICK`) and
  the solver configurations (:func:`configurations`);
- :mod:`.measure`: the references and the timed runs;
- :mod:`ancf_models.studies.bench.analyse`: the report from the measurements (:func:`analyse`,
  :func:`reanalyse` of a saved report);
- :mod:`.process_run`: one run in a fresh process, for the whole-process times;
- :mod:`.floor`: the arithmetic one step needs by each engine's formulation, set
  beside the measured time per step (the engines at the same step).

Its report (tables, figures, text) is :mod:`ancf_models.reports.bench`.

For each named case of :data:`ancf_models.problems.cases.CASES` (end times
shortened in the quick plan):

- A converged reference per engine: the engine's generalized-alpha at a step
  ``Plan.reference_divisor`` times smaller than the smallest step measured,
  checked by Richardson extrapolation from the same run at 2x and 4x that
  step (:func:`ancf_models.accuracy.metrics.richardson`): with ``d1 = max|ref(h) - ref(2h)|``,
  ``d2 = max|ref(2h) - ref(4h)|``, the observed order is ``p = log2(d2 / d1)``
  and the reference's own error is estimated as ``d1 / (2^p - 1)`` (``p``
  taken as at least 0.5, so that a reference outside its asymptotic range is
  not declared exact).  Errors of a configuration are measured against its
  own engine's reference (the engines differ in their strain measure, so
  their difference is a model difference, not a discretization error).
- Per configuration: the median solve time (the engine's ``solve_time``,
  the solver alone) and the median wall time of the whole ``simulate`` call
  over ``Plan.repeats`` runs (one run only when a run takes longer than
  :data:`~.plan.LONG_RUN` s, at most three when longer than
  :data:`~.plan.SHORT_RUN` s), the whole-process time of one run (not of runs
  longer than LONG_RUN) in a fresh Python (:mod:`.process_run`: start-up, imports,
  build, solve, CSV written), steps, Newton iterations and, for each output,
  the largest error over time on the sample grid.
- The hand-written baseline (:mod:`.baseline`, shipped in the package) over a
  range of steps, run as a script in a fresh process each time, interleaved
  with the package's default at the same step.
- What each engine's profile times it against
  (:class:`~ancf_models.engines.profile.Timing`): the package's overhead, the
  whole ``simulate`` call against the bare ``SolveDynamic`` calls of the same
  run with no outputs (no sensors), interleaved; the reference engine and the
  FFR engine against Exudyn at the default step (``engines_same_step``).
- Scaling: time per simulated second against the pendulum's element count
  (the FFR with the pendulum's 10 modes at every count).
- The defaults' rule (:func:`recommend_defaults`) and the targets of the
  engines' profiles (:func:`targets`, docs/performance.md), each a ratio from
  this run; the FFR's ratios are reported without one.

Configurations (:func:`configurations`): the bench families of each engine's
profile (:attr:`~ancf_models.engines.profile.EngineProfile.bench`, the
package's own in :mod:`ancf_models.engines.profiles`), each over its full or
quick ladder: Exudyn generalized-alpha over a range of steps at the default
Newton tolerance and at others, and with each other value of its options
(full Newton, dense solver, reduced integration); Exudyn RK44 with penalty
joints over steps around its stability limit; the reference engine's
generalized-alpha over the same steps; ``solve_ivp`` (Radau, LSODA; not BDF,
which the engine refuses) on the reference system at a few tolerances; the FFR
engine's generalized-alpha with its default options (geometric stiffening, the
paper's modes) over a ladder reaching larger steps, since the modal model lacks
the ANCF mesh's high frequencies (steps above the sample interval are sampled
on a coarser common grid, :meth:`Config.run_sample`), and the paper's linear
FFR (``stiffening="none"``) on a few steps, measured against the FFR reference
of the default options.

Timing on a small machine: the reference runs (long and untimed) go through
``executor`` in parallel (a local process pool by default, or any
``concurrent.futures.Executor``, e.g. a ``dask.distributed`` client's
``get_executor()``).  Every timed run goes afterwards, alone, through
``timing_executor`` (default: a local pool of ONE worker process), so no
two timings ever share the machine, and the timed worker warms each engine
up once before its first timing.

The shipped table ``ancf_models/data/work_precision.csv``, which
``simulate(spec, accuracy=...)`` chooses from
(:func:`ancf_models.accuracy.table.settings_for_accuracy`), is the ``runs`` of a
full benchmark of every case, engine by engine (``bench --write-table`` replaces
the rows of the engines it ran); measured times and errors are in docs/, not here.
"""
from __future__ import annotations

import time
from concurrent.futures import Executor

from ...engines import available_engines, engine_profile
from ...errors import BadInput
from ...problems.cases import BENCHMARK_NAMES, CASES
from .analyse import (
    DEFAULT_ERROR_SLACK,
    DEFAULT_TIME_MARGIN,
    analyse,
    baseline_comparison,
    default_run,
    families_same_step,
    reanalyse,
    recommend_defaults,
    run_row,
    same_step_row,
    scaling_fit,
    targets,
    time_at_error,
)
from .measure import (
    Task,
    baseline_script,
    cli_time,
    measure_references,
    process_time,
    run_task,
    run_timed,
    timing_tasks,
)
from .physical import EVERY_ENGINE, EVERY_OUTPUT, THRESHOLDS, cheapest, defaults_worth, front, fronts
from .plan import BASELINE_FAMILY, FULL, LONG_RUN, QUICK, SHORT_RUN, Config, Plan, configurations, reference_step


def run_bench(plan: Plan = FULL, models=BENCHMARK_NAMES, engines=None, executor: Executor | None = None,
              timing_executor: Executor | None = None, progress=None, journal=None) -> dict:
    """Run the benchmark; returns the report (plain data, see :func:`analyse`; ``elapsed`` in s).

    models: names of the named cases; engines: engine names (default: every
    registered engine that loads here; each must have a profile, ValueError
    otherwise, :func:`~ancf_models.engines.engine_profile`); executor: for the
    untimed reference runs (default: a local process pool); timing_executor:
    for the timed runs, which should run one at a time (default: a local pool
    of one worker process); progress: called with one line of text as work ends;
    journal: a :class:`~ancf_models.studies.sweeps.Journal` of finished runs (resume).
    """
    start = time.perf_counter()
    engines = tuple(engines) if engines is not None else available_engines()
    for engine in engines:
        engine_profile(engine)
    benches = [c for c in CASES if c.benchmarked and c.name in models]
    if not benches or len(benches) != len(set(models)):
        raise BadInput(f"models must be among {BENCHMARK_NAMES}, got {list(models)}")
    references = measure_references(plan, benches, engines, executor, progress, start, journal)
    tasks = timing_tasks(plan, benches, engines)
    timed = run_timed(tasks, timing_executor, progress, start, journal)
    report = analyse(plan, benches, engines, references, tasks, timed)
    report["elapsed"] = time.perf_counter() - start
    return report


__all__ = ["BASELINE_FAMILY", "DEFAULT_ERROR_SLACK", "DEFAULT_TIME_MARGIN", "EVERY_ENGINE", "EVERY_OUTPUT", "FULL",
           "LONG_RUN", "QUICK", "SHORT_RUN", "THRESHOLDS", "Config", "Plan", "Task", "analyse", "baseline_comparison",
           "baseline_script", "cheapest", "cli_time", "configurations", "default_run", "defaults_worth",
           "families_same_step", "front", "fronts", "measure_references", "process_time", "reanalyse",
           "recommend_defaults", "reference_step", "run_bench", "run_row", "run_task", "run_timed", "same_step_row",
           "scaling_fit", "targets", "time_at_error", "timing_tasks"]
