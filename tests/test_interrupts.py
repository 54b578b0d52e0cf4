"""Stop signals during a sweep: Ctrl-C and SIGTERM stop the command at once with one line and their
own exit status; the workers die with their parent however it ends; nothing is left behind; and the
signal never deadlocks the process (it is recorded, not raised inside ``concurrent.futures``)."""
import os
import random
import signal
import subprocess
import sys

import pytest

from children import Child

#: Seconds a stopped command and all its workers get to be gone.
GONE_WITHIN = 2.0


def _stopped(signum: int, line: str, status: int, child_tmp) -> None:
    """``validate`` in a child, ``signum`` to its group once a case has ended: ``line`` as the last
    output after it (after at most the progress of cases that ended meanwhile), exit ``status``,
    every process gone within GONE_WITHIN s, the journal kept and no temporary file or folder left."""
    with Child("validate", "--out", "s") as child:
        child.wait_for("[1/", timeout=120)
        child.signal_group(signum)
        code, rest = child.finish(timeout=10)
        assert child.group_gone_within(GONE_WITHIN), "a process of the stopped command still runs"
    # a case that ends before the signal is noticed (within the sweep's POLL) is still reported
    lines = rest.splitlines(keepends=True)
    assert code == status and lines[-1:] == [line] and all(x.startswith("[") for x in lines[:-1]), \
        (code, rest, "".join(child.lines)[-2000:])
    assert os.listdir("s") == ["journal.pickle"]   # what it finished, for --resume
    assert os.listdir(child_tmp) == []


def test_ctrl_c_stops_a_sweep_at_once(child_tmp):
    """Ctrl-C (SIGINT to the whole process group, as a terminal sends it): "interrupted", status 130."""
    _stopped(signal.SIGINT, "interrupted\n", 130, child_tmp)


@pytest.mark.slow      # as Ctrl-C (above) but for the signal and status; SIGTERM recorded: tests/test_sweeps.py
def test_sigterm_stops_a_sweep_like_ctrl_c(child_tmp):
    """SIGTERM to the group (a batch scheduler, ``timeout``): "terminated", status 143."""
    _stopped(signal.SIGTERM, "terminated\n", 143, child_tmp)


# SIGKILL: the parent cannot clean up, its workers must notice alone; SIGTERM (full tier): it stops
# as from a stop to its group (above), its workers with it
@pytest.mark.parametrize("signum", [signal.SIGKILL, pytest.param(signal.SIGTERM, marks=pytest.mark.slow)],
                         ids=["SIGKILL", "SIGTERM"])
def test_workers_die_with_their_parent(child_tmp, signum):
    """A signal to the parent alone (a scheduler killing the job's main process): its workers end too."""
    with Child("validate", "--out", "v") as child:
        child.wait_for("[1/", timeout=120)
        os.kill(child.proc.pid, signum)
        child.finish(timeout=10)
        assert child.group_gone_within(GONE_WITHIN), "a worker outlived its parent"
    assert os.listdir(child_tmp) == []


def _busy():
    """A process that keeps one core busy."""
    return subprocess.Popen([sys.executable, "-c", "while True: pass"])


@pytest.mark.slow
def test_ctrl_c_at_random_instants_beside_a_busy_process(child_tmp):
    """50 Ctrl-Cs at random instants of ``validate`` (planning, pool start, running, between cases),
    with a busy process beside it: each stops the command within the deadline, with status 130."""
    rng = random.Random(20261217)
    busy = _busy()
    try:
        for attempt in range(50):
            with Child("validate", "--out", f"v{attempt}") as child:
                child.wait_for("running", timeout=60)
                try:
                    child.proc.wait(timeout=rng.uniform(0.0, 2.5))
                except subprocess.TimeoutExpired:
                    pass
                child.signal_group(signal.SIGINT)
                code, rest = child.finish(timeout=10)
                assert child.group_gone_within(GONE_WITHIN), f"attempt {attempt}: a process still runs"
            assert code == 130 and rest.splitlines()[-1:] == ["interrupted"], (attempt, code, rest[-2000:])
    finally:
        busy.kill()
        busy.wait(timeout=5)
    assert os.listdir(child_tmp) == []


#: A pool whose worker dies in the middle of sending its result: it writes a message's length and
#: part of the message to the pool's result pipe, then waits to be stopped.
_HALF_SENT = r'''
import struct, sys, time
from concurrent.futures.process import BrokenProcessPool
from ancf_models.runtime.pools import Running, local_pool, stop_pool, tracked

def half_sent(_):
    frame = sys._getframe()
    while "result_queue" not in frame.f_locals:   # up to concurrent.futures' worker loop
        frame = frame.f_back
    writer = frame.f_locals["result_queue"]._writer
    writer._send(struct.pack("!i", 1 << 20) + b"part of a result")
    time.sleep(60)

running = Running(1)
pool = local_pool(1, running, 1)
future = pool.submit(tracked, half_sent, None, 0)
while not running.items():
    time.sleep(0.01)
time.sleep(0.5)   # the pool's manager thread now waits for the rest of the message
stop_pool(pool)
print(type(future.exception(timeout=10)).__name__)
'''


def test_a_pool_stopped_while_a_worker_sends_its_result_ends():
    """A worker stopped halfway through sending its result (a Ctrl-C at that instant; the cause of
    a hang of the random Ctrl-C test): the interpreter still exits, the task ends as a broken pool."""
    proc = subprocess.run([sys.executable, "-c", _HALF_SENT], capture_output=True, text=True, timeout=30)
    assert proc.returncode == 0 and proc.stdout.split() == ["BrokenProcessPool"], (proc.returncode, proc.stderr)


def test_an_ignored_sigint_stays_ignored():
    """A command started with SIGINT ignored (nohup, a background job of a script) is not made
    interruptible by a sweep: the package replaces only default handlers."""
    from ancf_models.runtime import interrupts

    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        with interrupts.recorded():
            assert signal.getsignal(signal.SIGINT) is signal.SIG_IGN
            assert signal.getsignal(signal.SIGTERM) is not signal.SIG_DFL   # SIGTERM is recorded
        assert signal.getsignal(signal.SIGINT) is signal.SIG_IGN
    finally:
        signal.signal(signal.SIGINT, previous)


#: A pool stopped while its worker runs a long task; then whether its manager thread still runs.
_STOPPED_MANAGER = r'''
import time
from ancf_models.runtime.pools import Running, local_pool, stop_pool, tracked

running = Running(1)
pool = local_pool(1, running, 1)
future = pool.submit(tracked, time.sleep, 60, 0)
manager = pool._executor_manager_thread   # started by the first submit
while not running.items():
    time.sleep(0.01)
stop_pool(pool)
print(manager.is_alive())
'''


def test_a_stopped_pool_leaves_no_manager_thread_to_race_the_exit():
    """``stop_pool`` returns once the pool's manager thread has ended: at exit CPython writes to
    that thread's wake-up pipe without the lock of its close, and an exit during the close printed
    "OSError: [Errno 9] Bad file descriptor" after "interrupted" (one Ctrl-C in 50 of the random test)."""
    proc = subprocess.run([sys.executable, "-c", _STOPPED_MANAGER], capture_output=True, text=True, timeout=30)
    assert proc.returncode == 0 and proc.stdout.split() == ["False"] and proc.stderr == "", \
        (proc.returncode, proc.stdout, proc.stderr)   # without the join: "True", 3 runs of 3
