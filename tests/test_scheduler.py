"""``--scheduler`` of the sweeping commands (``converge``, ``bench``, ``stress``, ``validate``): the cases
of a command on a dask cluster give what they give on the local pool; dask missing, an address that
cannot be used or reached, a scheduler without workers are one line and status 2, fast; a Ctrl-C
stops a command on a local cluster as on the pool, and its workers die with it."""
import contextlib
import io
import os
import re
import signal
import subprocess
import sys
import tempfile
import time

import pytest

from ancf_models.cli import main
from ancf_models.runtime import cluster
from children import Child

#: The cheapest sweep through a command (three static solves, under a second on the pool).
CONVERGE = ["converge", "cantilever-k1", "--quick", "--engine", "exudyn"]
#: Each sweeping command with its cheapest arguments, for what is refused before anything runs.
COMMANDS = {"converge": CONVERGE, "bench": ["bench", "--quick"], "stress": ["stress", "--quick"],
            "validate": ["validate"]}
#: Seconds a refusal may take (a connection attempt given a timeout of SHORT s included).
REFUSED_WITHIN = 5.0
SHORT = 0.2


def _table(out: str) -> list[str]:
    """The lines of ``converge``'s stdout but how long it took (in the table's first line, and the last
    line, which also names the folder)."""
    return [re.sub(r"; \d+ s\):$", "; (wall) s):", line) for line in out.splitlines()[:-1]]


def _printed(capsys) -> tuple[list[str], str]:
    """The table (:func:`_table`) on stdout, and stderr."""
    captured = capsys.readouterr()
    return _table(captured.out), captured.err


@pytest.fixture(scope="module")
def on_the_pool(tmp_path_factory):
    """What ``converge cantilever-k1 --quick`` prints without --scheduler (the local process pool)."""
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        assert main([*CONVERGE, "--out", str(tmp_path_factory.mktemp("pool"))]) == 0
    return _table(printed.getvalue())


@pytest.mark.slow   # a cluster of one worker per core (the everyday tier: a running scheduler's, below)
@pytest.mark.timeout(120)
def test_converge_on_a_local_cluster_prints_what_the_pool_prints(on_the_pool, tmp_path, monkeypatch, capsys):
    """``--scheduler local``: a cluster of one worker process per core, started and closed by the
    command; the same table as on the pool, the figure written, the journal gone, nothing left in the
    temporary folder (the workers' scratch space)."""
    pytest.importorskip("distributed")
    (tmp_path / "tmp").mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path / "tmp"))
    assert main([*CONVERGE, "--out", str(tmp_path / "out"), "--scheduler", "local"]) == 0
    table, err = _printed(capsys)
    assert table == on_the_pool
    assert f"--scheduler: the cases run on a local dask cluster of {os.cpu_count()} worker processes" in err
    assert os.listdir(tmp_path / "out") == ["cantilever-k1.png"]
    assert os.listdir(tmp_path / "tmp") == []


@pytest.mark.timeout(120)
def test_converge_on_a_running_scheduler_prints_what_the_pool_prints(on_the_pool, tmp_path, capsys):
    """``--scheduler ADDRESS`` of a running scheduler: the command connects, runs its cases on the
    cluster's workers and leaves the cluster running."""
    with _running_cluster(tmp_path / "scratch", n_workers=1) as running:
        assert main([*CONVERGE, "--out", str(tmp_path), "--scheduler", running.scheduler_address]) == 0
        assert running.status.name == "running"
    table, err = _printed(capsys)
    assert table == on_the_pool
    assert f"the dask scheduler at {running.scheduler_address} (1 worker)" in err


@contextlib.contextmanager
def _running_cluster(scratch, n_workers: int):
    """A running dask scheduler with ``n_workers`` worker threads in this process (cheap to start), on
    TCP, its files in the folder ``scratch``: what ``--scheduler ADDRESS`` connects to."""
    distributed = pytest.importorskip("distributed")
    import dask

    with dask.config.set({"temporary-directory": str(scratch)}), \
            distributed.LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=False, protocol="tcp",
                                     dashboard_address=None, scheduler_kwargs={"dashboard_address": ":0"}) as running:
        yield running


def _refused(argv, capsys, *words) -> str:
    """``argv`` exits with status 2 within REFUSED_WITHIN s, one line on stderr holding ``words``."""
    start = time.monotonic()
    assert main(argv) == 2
    took = time.monotonic() - start
    captured = capsys.readouterr()
    assert took < REFUSED_WITHIN, took
    assert captured.err.startswith("error: --scheduler") and captured.err.count("\n") == 1, captured.err
    for word in words:
        assert word in captured.err, captured.err
    return captured.err


@pytest.mark.timeout(60)
@pytest.mark.parametrize("command", COMMANDS)
def test_without_dask_each_command_says_how_to_install_it(command, tmp_path, monkeypatch, capsys):
    """dask not installed (its import fails): one line naming the extra, status 2, nothing run or written."""
    monkeypatch.setitem(sys.modules, "distributed", None)     # ``import distributed`` raises ImportError
    _refused([*COMMANDS[command], "--out", str(tmp_path / "out"), "--scheduler", "local"], capsys,
             "pip install 'ancf-models[dask]'")
    assert not (tmp_path / "out").exists()


@pytest.mark.timeout(60)
@pytest.mark.parametrize("address, words", [
    ("tcp://127.0.0.1:1", ("cannot reach a dask scheduler", "tcp://127.0.0.1:1", f"after {SHORT} s")),
    ("nonsense", ("cannot use 'nonsense' as a dask scheduler's address", "port")),
    ("", ("must be a dask scheduler's address", "'local'")),
], ids=["unreachable", "no port", "empty"])
def test_an_address_that_cannot_be_used_is_refused_fast(address, words, tmp_path, monkeypatch, capsys):
    """An address nothing answers at is refused once the connection timeout has passed, a malformed one
    at once: one line, status 2, no hang and no client left behind to wait at exit."""
    pytest.importorskip("distributed")
    monkeypatch.setattr(cluster, "CONNECT_TIMEOUT", SHORT)
    _refused([*CONVERGE, "--out", str(tmp_path), "--scheduler", address], capsys, *words)


@pytest.mark.timeout(60)
def test_a_scheduler_without_workers_is_refused_fast(tmp_path, monkeypatch, capsys):
    """A scheduler no worker joins within the timeout: refused, not waited on forever."""
    monkeypatch.setattr(cluster, "CONNECT_TIMEOUT", SHORT)
    with _running_cluster(tmp_path / "scratch", n_workers=0) as empty:
        _refused([*CONVERGE, "--out", str(tmp_path), "--scheduler", empty.scheduler_address], capsys,
                 "has no workers", f"within {SHORT:g} s")


@pytest.mark.slow   # a worker process of its own
@pytest.mark.timeout(60)
def test_workers_that_cannot_import_the_package_are_refused(tmp_path, monkeypatch, capsys):
    """A worker of another environment (here one whose ``ancf_models`` fails to import): refused before
    anything runs, naming what to install, not a traceback of the first case."""
    elsewhere = tmp_path / "elsewhere" / "ancf_models"
    elsewhere.mkdir(parents=True)
    (elsewhere / "__init__.py").write_text('raise ImportError("not this package")\n')
    with _running_cluster(tmp_path / "scratch", n_workers=0) as running:
        worker = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker", running.scheduler_address,
                                   "--nthreads", "1", "--no-dashboard"], stderr=subprocess.DEVNULL, cwd=tmp_path,
                                  env={**os.environ, "PYTHONPATH": str(elsewhere.parent)})
        try:
            _refused([*CONVERGE, "--out", str(tmp_path), "--scheduler", running.scheduler_address], capsys,
                     "1 of the 1 dask workers cannot run", "not this package", "install ancf-models there")
        finally:
            worker.terminate()
            worker.wait(timeout=30)


def test_bench_from_a_report_takes_no_scheduler(tmp_path, capsys):
    """``bench --from`` measures nothing: a scheduler given with it is refused, not started."""
    _refused(["bench", "--from", str(tmp_path / "bench.json"), "--scheduler", "local"], capsys, "--from")


@pytest.mark.parametrize("command", COMMANDS)
def test_each_command_offers_the_option(command, capsys):
    with pytest.raises(SystemExit):
        main([command, "-h"])
    assert "--scheduler ADDRESS" in capsys.readouterr().out


@pytest.mark.slow   # a child command on a cluster of its own (the everyday tier: Ctrl-C on the pool)
@pytest.mark.timeout(180)
@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGKILL], ids=["Ctrl-C", "SIGKILL"])
def test_a_command_on_a_local_cluster_stops_and_its_workers_with_it(child_tmp, signum):
    """``validate --scheduler local`` stopped once a case has ended: Ctrl-C to its process group (as a
    terminal sends it) prints "interrupted" and exits with 130, the workers without tracebacks and the
    journal kept; SIGKILL to the command alone: its workers end too.  Nothing is left in TMPDIR."""
    pytest.importorskip("distributed")
    with Child("validate", "--out", "v", "--scheduler", "local") as child:
        child.wait_for("[1/", timeout=120)
        if signum == signal.SIGINT:
            child.signal_group(signum)
        else:
            os.kill(child.proc.pid, signum)
        code, rest = child.finish(timeout=15)
        assert child.group_gone_within(10.0), "a process of the stopped command still runs"
    if signum == signal.SIGINT:
        # a worker cut off from the stopping scheduler may log that (dask's own log records, each a line
        # and its traceback's lines up to the next progress line), and nothing else
        lines, in_record = [], False
        for x in rest.splitlines(keepends=True):
            in_record = " - distributed." in x or (in_record and not x.startswith("[") and x != "interrupted\n")
            if not in_record:
                lines.append(x)
        assert code == 130 and lines[-1:] == ["interrupted\n"] and all(x.startswith("[") for x in lines[:-1]), \
            (code, rest)
        assert os.listdir("v") == ["journal.pickle"]
        assert os.listdir(child_tmp) == []
    else:
        assert code == -signal.SIGKILL


def test_dask_logs_are_silenced_only_while_an_interrupted_block_is_left():
    """On leaving by an interrupt dask's loggers say nothing (a cancelled gather's traceback once
    followed Ctrl-C's one line); their levels come back afterwards, and a normal exit changes none."""
    import logging

    from ancf_models.runtime import cluster

    logger = logging.getLogger("distributed.scheduler")
    logger.setLevel(logging.ERROR)
    silenced: dict = {}
    cluster._quiet_when_stopped(silenced, None, None, None)
    assert silenced == {} and logger.level == logging.ERROR
    cluster._quiet_when_stopped(silenced, KeyboardInterrupt, KeyboardInterrupt(), None)
    assert not logger.isEnabledFor(logging.CRITICAL) and silenced["distributed.scheduler"] == logging.ERROR
    cluster._restore_levels(silenced)
    assert logger.level == logging.ERROR
