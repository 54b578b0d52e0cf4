"""Progress on the command line: one line rewritten in place on a terminal, nothing (a single run) or a line
per finished case (a sweep) anywhere else."""
import io
import time

from ancf_models.runtime import progress


class Terminal(io.StringIO):
    """A stream that says it is a terminal."""

    def isatty(self):
        return True


def test_status_line_rewrites_in_place_on_a_terminal_and_erases_itself():
    stream = Terminal()
    line = progress.StatusLine(stream)
    line.show("[1/3] pendulum exudyn done (0.4 s)")
    line.show("[2/3] pendulum ffr done (1.1 s)")
    line.close()
    text = stream.getvalue()
    assert "\n" not in text and text.count("\r") == 3 and text.endswith("\r\x1b[K")
    assert text.index("[1/3]") < text.index("[2/3]")


def test_status_line_prints_a_line_per_message_elsewhere():
    stream = io.StringIO()
    line = progress.StatusLine(stream)
    line.show("[1/2] a done")
    line.show("[2/2] b done")
    line.close()
    assert stream.getvalue() == "[1/2] a done\n[2/2] b done\n"


def test_ticking_shows_the_elapsed_time_on_a_terminal_only():
    stream, pipe = Terminal(), io.StringIO()
    with progress.ticking("running pendulum on exudyn", stream, after=0.05, every=0.05):
        time.sleep(0.3)
    with progress.ticking("running pendulum on exudyn", pipe, after=0.0, every=0.05):
        time.sleep(0.1)
    assert "running pendulum on exudyn: 0 s" in stream.getvalue() and stream.getvalue().endswith("\r\x1b[K")
    assert pipe.getvalue() == ""


def test_a_short_run_shows_nothing():
    stream = Terminal()
    with progress.ticking("running", stream, after=5.0):
        pass
    assert stream.getvalue() == ""


def test_elapsed_times_read_as_seconds_then_minutes():
    assert progress.elapsed(7.4) == "7 s" and progress.elapsed(125.2) == "2 min 05 s"
