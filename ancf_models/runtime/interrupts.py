"""Stopping on a signal: SIGINT (Ctrl-C) and SIGTERM (a batch scheduler, ``timeout``, ``kill``).

Outside a sweep, both raise :class:`Interrupted` in the main thread, as Python
does for SIGINT (:func:`raise_on_terminate` installs that for SIGTERM; the
command line does it).  During a sweep (:func:`recorded`), the handlers only
record the signal: an exception raised from a signal handler lands wherever
the main thread happens to be, and inside ``concurrent.futures.wait``, which
holds the lock of every pending future, it leaves those locks held, so that
shutting the pool down deadlocks at exit.  The sweep's wait loop calls
:func:`check` between waits instead and stops the pool from the main thread.
"""
from __future__ import annotations

import contextlib
import signal
import threading

#: The signals that stop a command: Ctrl-C and a polite kill.
STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)


class Interrupted(KeyboardInterrupt):
    """A stop asked for by signal ``signum`` (SIGINT or SIGTERM); ``exit_status`` is 128 + signum."""

    def __init__(self, signum: int = signal.SIGINT):
        self.signum = int(signum)
        super().__init__(signal.Signals(self.signum).name)

    @property
    def exit_status(self) -> int:
        """The shell's convention for a command stopped by this signal: 130 for SIGINT, 143 for SIGTERM."""
        return 128 + self.signum


def _raise(signum, frame):
    """Handler outside sweeps: raise :class:`Interrupted` at once, as Python does for SIGINT."""
    raise Interrupted(signum)


@contextlib.contextmanager
def raise_on_terminate():
    """Within: SIGTERM raises :class:`Interrupted` in the main thread (if it has its default
    action), so that a terminated command cleans up and says so like an interrupted one; the
    previous action is restored on leaving."""
    if (threading.current_thread() is not threading.main_thread()
            or signal.getsignal(signal.SIGTERM) is not signal.SIG_DFL):
        yield
        return
    signal.signal(signal.SIGTERM, _raise)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, signal.SIG_DFL)


#: The signal received while recording (None: none yet).
_received: list = [None]


def _record(signum, frame):
    """Handler during a sweep: only note the signal (the first one is kept)."""
    if _received[0] is None:
        _received[0] = signum


def check() -> None:
    """Raise :class:`Interrupted` if a stop signal was recorded (call it from the main thread,
    where it holds no lock)."""
    if _received[0] is not None:
        raise Interrupted(_received[0])


def _ours(handler) -> bool:
    """Whether ``handler`` may be replaced while recording: Python's default SIGINT handler,
    the default action, or :func:`_raise`."""
    return handler in (signal.default_int_handler, signal.SIG_DFL, _raise)


@contextlib.contextmanager
def recorded():
    """Within: SIGINT and SIGTERM are recorded, never raised from their handler; :func:`check`
    raises them.  On leaving normally, a recorded signal is raised.  Only in the main thread, and
    only over default handlers (a handler someone else installed is left alone); nested uses
    share the outer one.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    if any(signal.getsignal(s) is _record for s in STOP_SIGNALS):
        yield
        return
    _received[0] = None
    previous = {s: signal.getsignal(s) for s in STOP_SIGNALS}
    for s, handler in previous.items():
        if _ours(handler):
            signal.signal(s, _record)
    try:
        yield
    except KeyboardInterrupt:
        raise
    except BaseException:
        check()   # a stop asked for while something else failed is not lost
        raise
    else:
        check()
    finally:
        for s, handler in previous.items():
            if signal.getsignal(s) is _record:
                signal.signal(s, handler)
