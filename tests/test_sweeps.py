"""Sweeps survive faults: a worker that dies costs only its own case; an interrupted sweep
keeps what it finished and a resumed one repeats none of it; the same on a dask cluster."""
import argparse
import dataclasses
import os
import pickle
import signal
import time

import pytest

from ancf_models import Beam, Constant, NodeRef, Pendulum, PointForce, Specification
from ancf_models.errors import SimulationError
from ancf_models.runtime.interrupts import Interrupted
from ancf_models.studies.sweeps import POLL, WORKER_DIED, Case, Journal, run_case, run_cases, run_tolerant, sweep
from conftest import clamped_beam
from messages import assert_names, names, raises


class Killer(Specification):
    """A specification whose run kills the worker process running it (as a crash inside Exudyn would)."""

    default_t_end = 0.01

    def mechanism(self):
        """Kill this process."""
        os.kill(os.getpid(), signal.SIGKILL)


class Logged(Specification):
    """A small pendulum that records each run of it as a file ``<tag>-...`` in the folder ``log``."""

    tag: str
    log: str

    default_t_end = 0.02

    def mechanism(self):
        """The pendulum's mechanism, after recording the run."""
        with open(os.path.join(self.log, f"{self.tag}-{os.getpid()}-{time.monotonic_ns()}"), "w"):
            pass
        return Pendulum(elements=2).mechanism()


def _cases(n: int, killer_at: int | None = None) -> list:
    """``n`` small pendulum cases (labels p0, p1, ...), with a :class:`Killer` at ``killer_at``."""
    cases = [Case(Pendulum(elements=2 + i % 2), settings={"t_end": 0.02}, label=f"p{i}") for i in range(n)]
    if killer_at is not None:
        cases.insert(killer_at, Case(Killer(), label="killer"))
    return cases


def test_a_dying_worker_costs_only_its_case():
    """The killed worker's case is failed with the cause; every other case finishes."""
    outcomes = run_tolerant(_cases(5, killer_at=2))
    assert [o.ok for o in outcomes] == [True, True, False, True, True, True]
    assert WORKER_DIED in outcomes[2].cause and "SIGKILL" in outcomes[2].cause and outcomes[2].time == 0.0
    assert all(len(o.result.times) == 21 for o in outcomes if o.ok)


def test_a_failed_simulation_in_a_worker_reaches_the_caller_as_itself():
    """A SimulationError raised in a worker pickles with its fields: run_cases raises it, naming the
    case's own failure, and the pool is not broken (no case is reported as a dead worker)."""
    beam = Beam(length=0.1, area=1e-6, second_moment_of_area=1e-14, density=1000.0, youngs_modulus=1e9, elements=2)
    overflowing = clamped_beam(beam, [PointForce(NodeRef("beam", -1), (1e308, 0.0), Constant(10.0))])
    failing = Case(overflowing, settings={"t_end": 0.01, "step": 1e-3}, label="failing")
    pairs = sweep(run_case, [failing, *_cases(2)])
    assert type(pairs[0][1]) is SimulationError
    assert_names(pairs[0][1], pairs[0][1].engine, pairs[0][1].time)
    assert all(error is None for _, error in pairs[1:])
    error = SimulationError("exudyn", 0.5, "SolverError: x")
    again = pickle.loads(pickle.dumps(error))
    assert (again.engine, again.time, again.cause, str(again)) == ("exudyn", 0.5, "SolverError: x", str(error))


def test_run_cases_reports_the_dead_worker_as_its_case_failing():
    """run_cases raises a SimulationError naming the case whose worker died."""
    with raises(SimulationError, "killer") as info:            # the case whose worker died
        run_cases(_cases(2, killer_at=1))
    assert WORKER_DIED in info.value.cause


@pytest.mark.parametrize("signum", [signal.SIGINT, pytest.param(signal.SIGTERM, marks=pytest.mark.slow)],
                         ids=["SIGINT", "SIGTERM"])      # the same path for either signal (SIGTERM: the full tier)
def test_a_stop_signal_is_recorded_not_raised_inside_the_sweep(signum):
    """A stop signal while the main thread runs code of its own during a sweep (here the progress
    callback) raises nothing there: it is recorded, and the sweep stops as soon as that code returns
    (an exception raised from the handler could land inside concurrent.futures while it holds locks)."""
    ended, raised_in_callback = [], []

    def callback(done, total, item):
        ended.append(done)
        if done == 1:
            try:
                os.kill(os.getpid(), signum)
                time.sleep(0.5)
            except BaseException as error:   # noqa: BLE001 - what the handler must not do
                raised_in_callback.append(error)

    start = time.monotonic()
    with pytest.raises(Interrupted) as info:
        sweep(time.sleep, [0.5] * 12, progress=callback, workers=2)
    assert info.value.signum == signum and info.value.exit_status == 128 + signum
    assert raised_in_callback == [] and ended[0] == 1 and len(ended) < 4
    assert time.monotonic() - start < 0.5 + 0.5 + 2 * POLL + 1.5
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler   # restored after the sweep
    assert signal.getsignal(signal.SIGTERM) is signal.SIG_DFL


def _runs(folder, after=()) -> set:
    """The names of the cases :class:`Logged` recorded as run in ``folder``, except the files ``after``."""
    return {name.split("-")[0] for name in os.listdir(folder) if name not in after}


def _resume_repeats_nothing(tmp_path, executor=None, settle=None):
    """Interrupt a sweep of five logged cases once two have ended, then resume it: the resumed
    sweep runs exactly the cases the journal does not hold (``settle()`` is called between the two)."""
    log = tmp_path / "log"
    log.mkdir()
    cases = [Case(Logged(f"c{i}", str(log)), label=f"c{i}") for i in range(5)]
    path, ended = tmp_path / "journal.pickle", []

    def interrupt(done, total, case):
        """Record the case that ended; interrupt once two have."""
        ended.append(case.label)
        if done >= 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_tolerant(cases, executor, interrupt, Journal(path))
    assert len(Journal(path, resume=True).done) == len(ended) == 2
    if settle is not None:
        settle()
    before = set(os.listdir(log))
    outcomes = run_tolerant(cases, executor, None, Journal(path, resume=True))
    assert all(o.ok for o in outcomes) and len(Journal(path, resume=True).done) == 5
    assert _runs(log, before) & set(ended) == set()          # nothing finished ran again
    assert _runs(log, before) >= {c.label for c in cases} - set(ended)
    assert len(Journal(path).done) == 0 and not path.exists()   # without resume: a fresh start


def test_a_resumed_sweep_repeats_nothing_it_finished(tmp_path):
    """The journal keeps the cases an interrupted sweep finished; resuming runs only the others."""
    _resume_repeats_nothing(tmp_path)


def _double(x):
    """Twice ``x`` (a picklable sweep function)."""
    return 2 * x


def test_a_resumed_sweep_finds_its_items_in_another_order(tmp_path):
    """The journal names an item by what it is, not by its place: a sweep resumed with its items
    reordered (e.g. by a changed estimate of their cost) repeats none it finished, and equal items
    stay apart (each its own entry)."""
    path, calls = tmp_path / "journal.pickle", []
    journal = Journal(path)
    first = sweep(_double, [1, 2, 2, 3], executor=_Inline(calls), journal=journal)
    assert [v for v, _ in first] == [2, 4, 4, 6] and len(Journal(path, resume=True).done) == 4
    calls.clear()
    again = sweep(_double, [3, 2, 1, 2, 5], executor=_Inline(calls), journal=Journal(path, resume=True))
    assert [v for v, _ in again] == [6, 4, 2, 4, 10] and calls == [5]     # only the new item ran


class _Inline:
    """An executor running each submitted call at once in this process, recording its argument."""

    def __init__(self, calls):
        self.calls = calls

    def submit(self, function, item):
        from concurrent.futures import Future

        self.calls.append(item)
        future: Future = Future()
        future.set_result(function(item))
        return future


def test_the_command_line_resumes_a_sweep(tmp_path, capsys, monkeypatch):
    """``--resume`` continues from the journal in the --out folder (a torn one too, saying so), which
    is gone once the command completes; with no journal there it says that it runs every case.  The
    sweep is ``stress --quick`` on a smaller plan (every study, shorter ladders; the quick plan itself:
    tests/test_stress_command.py, full tier), its figures not drawn (tests/test_figures.py draws them)."""
    from ancf_models.cli import main
    from ancf_models.cli.arguments import JOURNAL, journal_of
    from ancf_models.reports import stress as stress_report
    from ancf_models.runtime.journal import MAGIC
    from ancf_models.studies import stress

    monkeypatch.setattr(stress_report, "FIGURES", {})

    monkeypatch.setattr(stress, "QUICK", dataclasses.replace(
        stress.QUICK, steps=(1e-2, 5e-2), explicit_steps=(1e-4,), elements=(1, 2), youngs_moduli=(1e13,),
        energy_t_end=0.1, long_t_end=0.1, long_steps=(2e-3,), dead_centre_moments=(1e-2,), dead_start_t_end=0.05,
        initial_angles=(0.5,)))

    out = tmp_path / "stress"
    out.mkdir()
    (out / JOURNAL).write_bytes(MAGIC + b"\0\0\0\x09torn")
    assert main(["stress", "--quick", "--engine", "reference", "--out", str(out), "--resume"]) == 0
    assert_names(capsys.readouterr().err, "--resume", 0, out / JOURNAL)       # none finished, in that journal
    assert not (out / JOURNAL).exists()
    journal_of(argparse.Namespace(out=str(out), resume=True))
    err = capsys.readouterr().err
    assert_names(err, "--resume", out, JOURNAL)                # no journal in that folder
    assert not names(err, out / JOURNAL), err                   # which is not there


@pytest.fixture(scope="module")
def dask_client():
    """A local dask cluster of two worker processes (the "dask" extra, installed by .ci/run)."""
    distributed = pytest.importorskip("distributed")
    import dask

    # a task fails at the second worker it kills (one sent to a worker as it died is retried); a
    # worker holds only the task it runs (with more tasks than twice the threads: they are queued)
    with dask.config.set({"distributed.scheduler.allowed-failures": 1, "distributed.scheduler.worker-saturation": 1.0}), \
            distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) \
            as cluster, distributed.Client(cluster) as client:
        yield client


@pytest.mark.slow   # a worker killed and replaced (the everyday tier: a dask sweep interrupted and resumed)
def test_dask_cluster_survives_a_dying_worker(dask_client):
    """On a dask cluster of processes too, a killed worker costs only its case."""
    outcomes = run_tolerant(_cases(6, killer_at=1), executor=dask_client.get_executor())
    assert [o.ok for o in outcomes] == [True, False] + [True] * 5
    assert WORKER_DIED in outcomes[1].cause and "KilledWorker" in outcomes[1].cause
    results = run_cases(_cases(5), executor=dask_client.get_executor())
    assert [len(r.times) for r in results] == [21] * 5


def test_dask_sweep_interrupted_and_resumed(dask_client, tmp_path):
    """An interrupted sweep on the cluster keeps what it finished; resumed, it repeats none of it."""
    # pure=False: fresh task keys for the resumed sweep, as a new process would have (the client
    # would otherwise still hold the interrupted sweep's cancelled tasks under the same keys)
    _resume_repeats_nothing(tmp_path, dask_client.get_executor(pure=False))
