"""A sweep's executor on a dask.distributed cluster: the ``--scheduler`` of ``validate``, ``stress``,
``bench`` and ``converge``.

:func:`executor` yields ``None`` without an address (the sweep then uses the package's own local
process pool, :mod:`.pools`), else the ``concurrent.futures.Executor`` of a dask client of the
scheduler at that address, or of a cluster of worker processes on this machine (:data:`LOCAL`)
started for the block; on leaving the block, however it is left (an error, Ctrl-C), the client
is closed, and the local cluster too.  dask is optional (the ``dask`` extra): it is imported only
here, only when a scheduler is asked for.  Whatever keeps the cluster from being used (dask not
installed, an address it cannot parse or reach, a scheduler without workers, workers that cannot
import this package) is a :class:`~ancf_models.errors.BadInput` of one line, raised within
:data:`CONNECT_TIMEOUT` s and before anything runs.
"""
from __future__ import annotations

import asyncio
import contextlib
import functools
import logging
import os
import sys
import tempfile
from collections.abc import Iterator
from concurrent.futures import Executor

from ..errors import BadInput, shown
from . import pools

#: The address that asks for a cluster on this machine, started for the command and closed at its end:
#: one worker process of one thread per core (as the local pool), no dashboard.
LOCAL = "local"
#: Seconds to reach a scheduler and to find a worker on it before giving up.
CONNECT_TIMEOUT = 10.0
#: Seconds a worker of the local cluster gets to stop when the block is left by an error or an interrupt
#: (then its process is killed); dask's own close would wait 4 s for a running case.
STOP_GRACE = 0.5
#: How to install the optional dask.distributed.
INSTALL = "pip install 'ancf-models[dask]'"


def dask_setup(worker) -> None:
    """Run by each worker process of the local cluster as it starts (dask's preload hook): as the local
    pool's workers (:func:`.pools.detach_worker`; dask's own watch of the parent waits for the case
    running to let it in)."""
    pools.detach_worker(os.getppid())


def worker_ready() -> int:
    """Run on every worker before the sweep: its being unpickled there shows that the worker imports
    this package; returns the worker's process id."""
    return os.getpid()


@contextlib.contextmanager
def executor(name: str, address: str | None, timeout: float | None = None) -> Iterator[Executor | None]:
    """Within: the executor of the dask scheduler at ``address`` (e.g. ``tcp://10.0.0.5:8786``; or
    :data:`LOCAL`), None when ``address`` is None.  ``name``: the option or parameter that gave it,
    for the messages; ``timeout``: seconds to connect (default :data:`CONNECT_TIMEOUT`).

    Its futures are impure (``pure=False``): a case given twice runs twice, as on the local pool.
    One line on stderr says where the sweep runs."""
    if address is None:
        yield None
        return
    if not isinstance(address, str) or not address.strip():
        raise BadInput(f"{name} must be a dask scheduler's address (e.g. tcp://10.0.0.5:8786) or {LOCAL!r}, "
                       f"got {shown(address)}")
    distributed = _distributed(name)
    timeout = CONNECT_TIMEOUT if timeout is None else timeout
    with contextlib.ExitStack() as stack:
        silenced: dict = {}
        stack.callback(_restore_levels, silenced)    # the last to run on leaving
        if address == LOCAL:
            # the workers' scratch space (dask's own, in the temporary folder, would outlive the command)
            scratch = stack.enter_context(tempfile.TemporaryDirectory(prefix="ancf-models-dask-",
                                                                      ignore_cleanup_errors=True))
            stack.enter_context(_configured({"temporary-directory": scratch}))
            cluster = _local_cluster(distributed, name)
            stack.callback(cluster.close)
            stack.push(lambda kind, error, trace: _stop_workers(cluster) if kind is not None else None)
            client = distributed.Client(cluster, timeout=timeout, set_as_default=False)
        else:
            client = _client(distributed, name, address, timeout)
        stack.callback(client.close)
        stack.push(functools.partial(_quiet_when_stopped, silenced))   # the first to run: before the client closes
        workers = _check_workers(client, name, address, timeout)
        where = f"a local dask cluster of {workers} worker processes" if address == LOCAL else \
            f"the dask scheduler at {address} ({workers} worker{'s' if workers > 1 else ''})"
        print(f"{name}: the cases run on {where}", file=sys.stderr)
        yield client.get_executor(pure=False)


def _quiet_when_stopped(silenced: dict, kind, error, trace) -> None:
    """On leaving the block by an error or an interrupt: dask's own log records of what that cuts off
    (a gather of a cancelled case, its traceback) are not the user's news, the command's one line is;
    every ``distributed`` logger is silenced until the block is left, its former level kept in
    ``silenced`` (:func:`_restore_levels`)."""
    if kind is not None:
        for name in [n for n in logging.root.manager.loggerDict if n == "distributed" or n.startswith("distributed.")]:
            logger = logging.getLogger(name)
            silenced.setdefault(name, logger.level)
            logger.setLevel(logging.CRITICAL + 1)


def _restore_levels(silenced: dict) -> None:
    """The levels of the loggers :func:`_quiet_when_stopped` silenced, as they were."""
    for name, level in silenced.items():
        logging.getLogger(name).setLevel(level)


def _distributed(name: str):
    """The module ``distributed``, or BadInput saying how to install it."""
    try:
        # deferred: dask is an optional extra, imported only when a scheduler is asked for
        import distributed
    except ImportError as error:
        raise BadInput(f"{name} needs dask.distributed, which cannot be imported here ({error}): "
                       f"{INSTALL}") from None
    return distributed


def _configured(settings: dict):
    """A context within which dask's configuration has ``settings``."""
    # deferred: dask is an optional extra (it comes with distributed), imported only for a scheduler
    import dask.config

    return dask.config.set(settings)


def _local_cluster(distributed, name: str):
    """A cluster on this machine: one worker process of one thread per core, no dashboard, its
    workers ignoring Ctrl-C (:func:`dask_setup`); dask's warnings silenced (an interrupted case's)."""
    try:
        return distributed.LocalCluster(n_workers=os.cpu_count() or 1, threads_per_worker=1, processes=True,
                                        dashboard_address=None, preload=[__name__], silence_logs=logging.ERROR,
                                        # its plain HTTP server (health, metrics), which runs without a dashboard
                                        # too, on a free port: dask's 8787 may be taken (a warning)
                                        scheduler_kwargs={"dashboard_address": ":0"})
    except Exception as error:   # noqa: BLE001 - any failure to start is reported as one line
        raise BadInput(f"{name} {LOCAL}: the local dask cluster did not start ({type(error).__name__}: "
                       f"{error})") from None


def _client(distributed, name: str, address: str, timeout: float):
    """A client of the scheduler at ``address``, or BadInput within ``timeout`` s.  The address is
    first tried with a bare connection (:func:`_reach`): a client that fails to start leaves an object
    behind whose finalizer waits twice the timeout, and warns, before the command can end."""
    security = distributed.Security()   # as a client's own default: TLS and the like from dask's configuration
    try:
        asyncio.run(_reach(distributed, address, timeout, security))
        return distributed.Client(address, timeout=timeout, set_as_default=False, security=security)
    except OSError as error:
        raise BadInput(f"{name}: cannot reach a dask scheduler: {error}") from None
    except Exception as error:   # noqa: BLE001 - a bad address, or something else answering there
        raise BadInput(f"{name}: cannot use {shown(address)} as a dask scheduler's address "
                       f"({type(error).__name__}: {shown(str(error))})") from None


async def _reach(distributed, address: str, timeout: float, security) -> None:
    """Connect to ``address`` (retrying until ``timeout`` s), shake hands, and close."""
    comm = await distributed.comm.connect(address, timeout=timeout, **security.get_connection_args("client"))
    await comm.close()


def _check_workers(client, name: str, address: str, timeout: float) -> int:
    """The number of workers, once at least one is there and every one imports this package;
    BadInput where none joins within ``timeout`` s or one cannot import the package."""
    try:
        client.wait_for_workers(1, timeout=timeout)
    except TimeoutError:
        raise BadInput(f"{name}: the dask scheduler at {shown(address)} has no workers (none joined within "
                       f"{timeout:g} s)") from None
    found = client.run(worker_ready, on_error="return")
    failed = {worker: error for worker, error in found.items() if isinstance(error, BaseException)}
    if failed:
        worker, error = next(iter(failed.items()))
        raise BadInput(f"{name}: {len(failed)} of the {len(found)} dask workers cannot run this package's "
                       f"cases (e.g. {worker}: {type(error).__name__}: {shown(str(error))}); install "
                       f"ancf-models there, the same version as here")
    return len(found)


def _stop_workers(cluster) -> None:
    """Stop the worker processes of the local ``cluster`` within about :data:`STOP_GRACE` s (a running
    case is not waited for); its close then has nothing left to wait for."""
    nannies = list(cluster.workers.values())

    async def close_all():
        await asyncio.gather(*(nanny.close(timeout=STOP_GRACE) for nanny in nannies), return_exceptions=True)

    with contextlib.suppress(Exception):
        cluster.sync(close_all)
