"""The sweep journal survives any tear: a reader that never crashes, keeps every whole frame before
the tear and lets the frames appended after it be read again (so a resume repeats nothing)."""
import os

import numpy as np
import pytest

from ancf_models.runtime.journal import MAGIC, Journal

VALUES = [("a", 1.5), ("b", np.arange(7.0)), ("c", {"nested": [1, 2, 3]}), ("d", None), ("e", "x" * 300)]


def _written(path) -> list:
    """A journal of VALUES at ``path``; the file's size after each frame."""
    journal, ends = Journal(path), []
    for key, value in VALUES:
        journal.add(key, value)
        ends.append(os.path.getsize(path))
    return ends


def _same(done: dict, count: int) -> bool:
    """Whether ``done`` holds exactly the first ``count`` of VALUES."""
    if list(done) != [key for key, _ in VALUES[:count]]:
        return False
    return all(np.array_equal(done[key], value) if isinstance(value, np.ndarray) else done[key] == value
               for key, value in VALUES[:count])


def test_a_journal_reads_back_what_was_added(tmp_path):
    path = tmp_path / "j"
    _written(path)
    journal = Journal(path, resume=True)
    assert journal.found and journal.dropped == 0 and _same(journal.done, len(VALUES))
    assert not Journal(path).done and not path.exists()   # without resume: a fresh start


def test_a_tear_at_any_byte_keeps_what_came_before_and_what_comes_after(tmp_path, request):
    """Cut the file at every byte (the everyday tier: every byte of the first frame, a byte either side
    of every frame's end and every 7th byte): resume keeps the whole frames before the cut, never fails,
    and a frame added after the resume is read by the next one (the torn tail was cut off)."""
    whole = tmp_path / "whole"
    ends = _written(whole)
    data = whole.read_bytes()
    path = tmp_path / "j"
    cuts = range(len(data)) if request.config.getoption("--full") else sorted(
        {*range(ends[0] + 1), *(e + d for e in ends for d in (-1, 0, 1)), *range(0, len(data), 7)} & {*range(len(data))})
    for cut in cuts:
        path.write_bytes(data[:cut])
        journal = Journal(path, resume=True)
        kept = sum(end <= cut for end in ends)
        assert _same(journal.done, kept), cut
        journal.add("later", cut)
        again = Journal(path, resume=True).done
        assert again.pop("later") == cut and _same(again, kept), cut


@pytest.mark.parametrize("where", ["length", "digest", "payload"])
def test_corrupt_frames_stop_the_reader_without_failing(tmp_path, where):
    """A flipped byte in a frame's length, digest or payload ends the readable journal there."""
    path = tmp_path / "j"
    ends = _written(path)
    data = bytearray(path.read_bytes())
    offset = {"length": 0, "digest": 4, "payload": 40}[where]
    data[ends[1] + offset] ^= 0xFF   # inside the third frame
    path.write_bytes(bytes(data))
    journal = Journal(path, resume=True)
    assert _same(journal.done, 2) and journal.dropped == len(data) - ends[1]


def test_a_huge_length_allocates_nothing(tmp_path):
    """A length field of 4 GiB in a short file is a tear, not a MemoryError."""
    path = tmp_path / "j"
    path.write_bytes(MAGIC + b"\xff\xff\xff\xff" + b"\0" * 32 + b"short")
    assert Journal(path, resume=True).done == {}


def test_a_file_that_is_not_a_journal_is_started_afresh(tmp_path):
    path = tmp_path / "j"
    path.write_bytes(b"\x80\x04not a journal at all")
    journal = Journal(path, resume=True)
    assert journal.found and journal.done == {} and journal.dropped > 0 and not path.exists()
    journal.add("k", 1)
    assert Journal(path, resume=True).done == {"k": 1}
