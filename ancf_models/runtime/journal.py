"""The journal of a sweep: its finished items, on disk as they end, for ``--resume``.

The file is a header (:data:`MAGIC`) followed by one frame per finished item:
the payload's length (4 bytes, big-endian), its SHA-256 digest (32 bytes), and
the payload, a pickle of ``(key, value)``.  Each frame is written with one
``write`` and made durable (``fsync``) before the sweep goes on.  A frame torn
by a kill or a full disk fails its length or digest check: reading stops there,
and a resumed journal cuts the file back to its last whole frame, so that what
is appended next is readable again.  Nothing a torn or foreign file holds can
make the reader fail or allocate more than the file's size.
"""
from __future__ import annotations

import hashlib
import os
import pickle
import struct

#: The first bytes of a journal file (format version 1).
MAGIC = b"ANCF-JOURNAL-1\n"
_HEAD = struct.Struct(">I32s")


def _frames(data: bytes):
    """``(end, payload)`` for each whole, verified frame of ``data`` (after the header), in order;
    stops at the first torn or corrupt one."""
    at = len(MAGIC)
    while at + _HEAD.size <= len(data):
        length, digest = _HEAD.unpack_from(data, at)
        start, end = at + _HEAD.size, at + _HEAD.size + length
        if end > len(data) or hashlib.sha256(data[start:end]).digest() != digest:
            return
        yield end, data[start:end]
        at = end


class Journal:
    """The finished items of sweeps, one verified frame each appended to ``path`` as they end.

    ``resume``: read the items a previous, interrupted sweep finished (a torn tail
    is cut off, :attr:`dropped` counts its bytes; a file that is not a journal is
    started afresh); else start afresh (the file is removed).  ``done`` maps each
    item's key (:meth:`key`) to its value; :attr:`found` says whether there was a
    journal to resume.
    """

    def __init__(self, path, resume: bool = False):
        self.path = os.fspath(path)
        self.done: dict = {}
        self.found = False
        self.dropped = 0
        if not resume:
            self.remove()
            return
        try:
            with open(self.path, "rb") as fh:
                data = fh.read()
        except FileNotFoundError:
            return
        self.found = True
        if not data.startswith(MAGIC):
            self.dropped = len(data)
            self.remove()
            return
        good = len(MAGIC)
        for good, payload in _frames(data):
            try:
                key, value = pickle.loads(payload)
            except Exception:   # noqa: BLE001 - a verified frame of a class gone since: run it again
                continue
            self.done[key] = value
        if good < len(data):
            self.dropped = len(data) - good
            with open(self.path, "r+b") as fh:
                fh.truncate(good)
                os.fsync(fh.fileno())

    @staticmethod
    def key(function, item, occurrence: int = 0) -> str:
        """The digest naming ``function(item)`` in the journal, the ``occurrence``-th of equal items of
        its sweep (0 for the first): not the item's place in the sweep, so that a sweep whose items
        come in another order (e.g. ordered by an estimate of their cost that has changed) still
        finds the ones it finished."""
        return hashlib.sha256(repr((function.__module__, function.__qualname__, item, occurrence)).encode()
                              ).hexdigest()

    def add(self, key: str, value) -> None:
        """Append the finished item ``key`` with its ``value``, on disk before returning (the
        journal's folder is made if missing)."""
        payload = pickle.dumps((key, value), protocol=pickle.HIGHEST_PROTOCOL)
        frame = _HEAD.pack(len(payload), hashlib.sha256(payload).digest()) + payload
        try:
            os.makedirs(os.path.dirname(os.path.abspath(self.path)), exist_ok=True)
            with open(self.path, "ab") as fh:
                if fh.tell() == 0:
                    frame = MAGIC + frame
                fh.write(frame)
                fh.flush()
                os.fsync(fh.fileno())
        except OSError as error:   # e.g. a full disk: the error names the journal
            error.filename = error.filename or self.path
            raise
        self.done[key] = value

    def remove(self) -> None:
        """Delete the journal's file (the sweep it served is complete)."""
        try:
            os.unlink(self.path)
        except FileNotFoundError:
            pass
