"""Child processes that a test waits on, every wait with a deadline: a child that hangs fails its
test instead of hanging the suite."""
from __future__ import annotations

import os
import queue
import signal
import subprocess
import sys
import threading
import time

import pytest


def _terminal_signals() -> None:
    """In the child before it starts: SIGINT and SIGTERM as a terminal's command gets them (not
    ignored, even where the suite was started with them ignored)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


class Child:
    """``python -m ancf_models ARGV...`` in its own process group, its stderr read line by line by
    a thread (so that no read blocks the test).  Use it as a context manager: leaving kills the
    group if anything of it still runs."""

    def __init__(self, *argv: str, cwd=None):
        self.proc = subprocess.Popen([sys.executable, "-m", "ancf_models", *argv], stderr=subprocess.PIPE,
                                     stdout=subprocess.DEVNULL, text=True, start_new_session=True, cwd=cwd,
                                     preexec_fn=_terminal_signals)
        self.lines: list[str] = []
        self._queue: queue.Queue = queue.Queue()
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self) -> None:
        for line in self.proc.stderr:
            self._queue.put(line)
        self._queue.put(None)

    def wait_for(self, prefix: str, timeout: float) -> str:
        """The first stderr line starting with ``prefix``; fails the test after ``timeout`` s or when
        stderr ends first."""
        deadline = time.monotonic() + timeout
        while True:
            try:
                line = self._queue.get(timeout=max(0.0, deadline - time.monotonic()))
            except queue.Empty:
                pytest.fail(f"no line {prefix!r} on stderr within {timeout} s; so far: {''.join(self.lines)[-2000:]!r}")
            if line is None:
                pytest.fail(f"stderr ended without a line {prefix!r} (exit status {self.proc.poll()}): "
                            f"{''.join(self.lines)[-2000:]!r}")
            self.lines.append(line)
            if line.startswith(prefix):
                return line

    def signal_group(self, signum: int) -> None:
        """Send ``signum`` to the whole process group (as a terminal sends Ctrl-C)."""
        os.killpg(self.proc.pid, signum)

    def finish(self, timeout: float) -> tuple[int, str]:
        """The exit status and the rest of stderr, once the child has exited and its stderr is
        closed; fails the test after ``timeout`` s."""
        deadline = time.monotonic() + timeout
        rest = []
        while True:
            try:
                line = self._queue.get(timeout=max(0.0, deadline - time.monotonic()))
            except queue.Empty:
                pytest.fail(f"the child did not end within {timeout} s (exit status {self.proc.poll()}); "
                            f"stderr after the signal: {''.join(rest)[-2000:]!r}")
            if line is None:
                break
            rest.append(line)
        try:
            status = self.proc.wait(timeout=max(0.1, deadline - time.monotonic()))
        except subprocess.TimeoutExpired:
            pytest.fail(f"the child closed stderr but did not exit within {timeout} s")
        return status, "".join(rest)

    def group_alive(self) -> bool:
        """Whether any process of the child's group still exists."""
        try:
            os.killpg(self.proc.pid, 0)
        except ProcessLookupError:
            return False
        return True

    def group_gone_within(self, timeout: float) -> bool:
        """Wait up to ``timeout`` s for every process of the group to end; whether they did."""
        deadline = time.monotonic() + timeout
        while self.group_alive():
            if time.monotonic() > deadline:
                return False
            time.sleep(0.02)
        return True

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        if self.group_alive():
            try:
                os.killpg(self.proc.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        try:
            self.proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            pass
        return False
