"""Progress on the command line: one line on stderr, rewritten in place on a terminal.

:class:`StatusLine` shows what a sweeping command (``validate``, ``stress``,
``bench``) has finished: on a terminal one line that each new message replaces;
anywhere else (a pipe, a file, a CI log) each message on a line of its own, as a
record of the cases that ended.  :func:`ticking` shows how long a single run has
been going: on a terminal one line rewritten every :data:`TICK` s once it has run
:data:`AFTER` s, and nothing at all anywhere else.

Nothing here runs inside a solver: the ticking line is drawn by a thread of its
own that reads only the wall clock, so the engines' hot loops carry no callback.
A solver that holds the interpreter lock (Exudyn's ``SolveDynamic`` does) pauses
the line until it returns.
"""
from __future__ import annotations

import contextlib
import shutil
import sys
import threading
import time
from collections.abc import Iterator
from typing import TextIO

#: Seconds a run goes before its ticking line appears (shorter runs show nothing).
AFTER = 1.0
#: Seconds between two redraws of the ticking line.
TICK = 0.5
#: Erase from the cursor to the end of the line (ANSI).
_ERASE = "\x1b[K"


def on_terminal(stream: TextIO) -> bool:
    """Whether ``stream`` is a terminal (a pipe, a file or a closed stream is not)."""
    try:
        return stream.isatty()
    except (AttributeError, ValueError):
        return False


class StatusLine:
    """One line of status on ``stream`` (default: ``sys.stderr`` when shown).

    On a terminal :meth:`show` replaces the line (cut to the terminal's width) and
    :meth:`close` erases it; elsewhere :meth:`show` prints each message as a line and
    :meth:`close` does nothing.
    """

    def __init__(self, stream: TextIO | None = None):
        self.stream = stream if stream is not None else sys.stderr
        self.live = on_terminal(self.stream)
        self._shown = False
        self._lock = threading.Lock()

    def show(self, text: str) -> None:
        """Show ``text``: in place on a terminal, as a line of its own elsewhere."""
        with self._lock:
            if self.live:
                width = shutil.get_terminal_size((80, 24)).columns - 1
                self.stream.write("\r" + text[:width] + _ERASE)
                self._shown = True
            else:
                self.stream.write(text + "\n")
            self.stream.flush()

    def close(self) -> None:
        """Erase the line on a terminal, so that what is printed next starts on a clean line."""
        with self._lock:
            if self.live and self._shown:
                self.stream.write("\r" + _ERASE)
                self.stream.flush()
                self._shown = False


@contextlib.contextmanager
def sweep_lines(stream: TextIO | None = None) -> Iterator:
    """A progress callback ``progress(done, total, case)`` for a sweep, shown on a :class:`StatusLine` as
    ``[done/total] <case label> done (<s> s)``; the line is erased when the block ends."""
    line, start = StatusLine(stream), time.perf_counter()

    def report(done, total, case):
        line.show(f"[{done}/{total}] {case.label} done ({time.perf_counter() - start:.1f} s)")
    try:
        yield report
    finally:
        line.close()


def elapsed(seconds: float) -> str:
    """A wall time as ``7 s`` or ``2 min 05 s``."""
    if seconds < 60:
        return f"{seconds:.0f} s"
    minutes, rest = divmod(int(round(seconds)), 60)
    return f"{minutes} min {rest:02d} s"


@contextlib.contextmanager
def ticking(label: str, stream: TextIO | None = None, after: float = AFTER, every: float = TICK) -> Iterator[None]:
    """While the block runs, show ``label: <elapsed>`` on a terminal ``stream`` (default
    ``sys.stderr``), first after ``after`` s, then every ``every`` s; erase it when the
    block ends.  Nothing is written when ``stream`` is not a terminal."""
    line = StatusLine(stream)
    if not line.live:
        yield
        return
    done = threading.Event()
    start = time.perf_counter()

    def tick() -> None:
        if done.wait(after):
            return
        while True:
            line.show(f"{label}: {elapsed(time.perf_counter() - start)}")
            if done.wait(every):
                return

    thread = threading.Thread(target=tick, name="ancf-models progress", daemon=True)
    thread.start()
    try:
        yield
    finally:
        done.set()
        thread.join(timeout=every + 1.0)
        line.close()
