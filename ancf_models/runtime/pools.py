"""Local process pools for sweeps: workers that leave signals to their parent and die with it.

- A worker ignores SIGINT (Ctrl-C reaches the whole process group; the parent
  alone reports it and stops the pool).
- A worker dies with its parent, whatever ends the parent (SIGKILL included):
  on Linux the kernel sends it SIGKILL when its parent exits (``prctl``
  ``PR_SET_PDEATHSIG``); elsewhere a watchdog thread ends it once its parent is
  gone (within :data:`ORPHAN_POLL` s of the worker's next Python bytecode).
- Which items a broken pool was running is kept in a shared array of flags
  (:class:`Running`), so that nothing is written to the file system.
"""
from __future__ import annotations

import ctypes
import ctypes.util
import multiprocessing
import os
import signal
import sys
import threading
import time
from concurrent.futures import ProcessPoolExecutor

#: The cause of a case whose worker process died while running it.
WORKER_DIED = "the worker process running it died"
#: Seconds a terminated worker gets before it is killed.
STOP_GRACE = 0.5
#: Seconds the pool's manager thread gets to end once a stopped pool's workers are gone.
MANAGER_GRACE = 2.0
#: Seconds between two looks of a worker's watchdog at its parent (where ``prctl`` is not available).
ORPHAN_POLL = 0.5
_PR_SET_PDEATHSIG = 1

#: The running flags of the pool this worker belongs to (set by :func:`_worker_start`).
_FLAGS: list = [None]


def _die_with(parent: int) -> None:
    """Make this process end when process ``parent`` (its parent) does."""
    if sys.platform.startswith("linux"):
        try:
            libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6", use_errno=True)
            if libc.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0) == 0:
                if os.getppid() != parent:   # the parent died before prctl took effect
                    os._exit(1)
                return
        except (OSError, AttributeError):
            pass

    def watch():
        while os.getppid() == parent:
            time.sleep(ORPHAN_POLL)
        os._exit(1)

    threading.Thread(target=watch, name="orphan-watchdog", daemon=True).start()


def detach_worker(parent: int) -> None:
    """What every worker of a sweep does as it starts (a local pool's, and the local dask cluster's,
    :mod:`.cluster`): Ctrl-C, which reaches the whole process group, is its parent's to handle; and it
    dies with its parent, however that ends."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _die_with(parent)


def _worker_start(parent: int, flags) -> None:
    """Initializer of local workers: :func:`detach_worker`, and not the parent's SIGTERM handler."""
    signal.signal(signal.SIGTERM, signal.SIG_DFL)   # not the parent's handler, inherited by fork
    detach_worker(parent)
    _FLAGS[0] = flags


class Running:
    """One shared flag per item of a sweep: set while a local worker runs that item."""

    def __init__(self, count: int):
        self.flags = multiprocessing.RawArray(ctypes.c_byte, max(1, count))

    def items(self) -> set:
        """The items whose flag is set (those running, or running when their worker died)."""
        return {i for i, flag in enumerate(self.flags) if flag}

    def clear(self) -> None:
        """Clear every flag."""
        ctypes.memset(self.flags, 0, len(self.flags))


def tracked(function, item, index: int):
    """``function(item)`` in a local worker, with flag ``index`` set while it runs."""
    _FLAGS[0][index] = 1
    try:
        return function(item)
    finally:
        _FLAGS[0][index] = 0


def local_pool(tasks: int, running: Running, workers: int | None = None) -> ProcessPoolExecutor:
    """A process pool of ``workers`` processes (default one per core), at most one per task,
    whose workers leave interrupts to the parent, die with it and mark in ``running`` what they run."""
    workers = workers or os.cpu_count() or 1
    return ProcessPoolExecutor(max_workers=max(1, min(tasks, workers)), initializer=_worker_start,
                               initargs=(os.getpid(), running.flags))


def stop_pool(pool: ProcessPoolExecutor) -> None:
    """Stop ``pool`` now: cancel what has not started, terminate the workers (killed after
    :data:`STOP_GRACE` s) and do not wait for running tasks, nor, at exit, for a result a worker
    was sending when it ended; return once the pool's manager thread has ended (at most
    :data:`MANAGER_GRACE` s after the workers).  Call it from the main thread."""
    # ProcessPoolExecutor has no public way to reach its worker processes or its result queue,
    # and terminating them is the only way to stop a running task; these private attributes
    # (CPython's, unchanged since 3.8) are read with getattr and a default, so that a pool
    # without them (another implementation) is only shut down.
    processes = list((getattr(pool, "_processes", None) or {}).values())
    result_queue = getattr(pool, "_result_queue", None)   # shutdown() forgets it
    manager = getattr(pool, "_executor_manager_thread", None)   # and this
    pool.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        if process.is_alive():
            process.terminate()
    deadline = time.monotonic() + STOP_GRACE
    for process in processes:
        process.join(max(0.0, deadline - time.monotonic()))
        if process.is_alive():
            process.kill()
            process.join(1.0)
    # A worker ended while sending its result leaves a partial message in the result pipe; the
    # pool's manager thread would wait for the rest forever (and the interpreter for that thread
    # at exit).  With the workers gone, this process holds the pipe's last write end: closing it
    # turns the wait into an end of file, which the manager thread takes for a broken pool.
    if result_queue is not None:
        result_queue._writer.close()
    # The manager thread, seeing the workers gone, closes its wake-up pipe; at exit CPython (3.11)
    # writes to every such pipe without the lock that guards the close, so that an exit during
    # the close fails with "OSError: [Errno 9] Bad file descriptor" after the command's last line.
    # Once the thread has ended, its pipe is marked closed and the exit does not write to it.
    if manager is not None:
        manager.join(MANAGER_GRACE)


class WorkerDied(RuntimeError):
    """The worker process running a case died (:data:`WORKER_DIED`); ``cause`` says how."""

    def __init__(self, cause: str):
        self.cause = cause
        super().__init__(cause)


def exit_cause(exitcode) -> str:
    """:data:`WORKER_DIED` with how, from a worker's exit code (negative: the signal)."""
    if exitcode is not None and exitcode < 0:
        try:
            how = f"killed by {signal.Signals(-exitcode).name}"
        except ValueError:
            how = f"killed by signal {-exitcode}"
    else:
        how = f"exit status {exitcode}" if exitcode is not None else "exit status unknown"
    return f"{WORKER_DIED} ({how}: a crash, a kill or no memory left)"
