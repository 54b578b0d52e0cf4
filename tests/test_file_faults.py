"""Faults of the file system: each is one line naming the path, exit status 2 when found
before the simulation (the output a folder, its folder missing or read-only), 1 when found
while writing (a full disk); a CSV and its record are a pair that a reader never takes
mismatched.

A real full disk and a read-only folder are made in a private mount namespace
(``unshare -Urm``: a user namespace, no privileges needed where the kernel allows them),
as a tmpfs of a few KiB; the same faults are also simulated in this process.
"""
import errno
import os
import shutil
import subprocess
import sys
import threading

import numpy as np
import pytest

import ancf_models.runtime.atomic as atomic
from ancf_models import Pendulum
from ancf_models.cli import main
from ancf_models.cli import run as cli_run
from ancf_models.errors import BadInput
from ancf_models.result import Result
from ancf_models.runtime.provenance import read_record
from conftest import failing_writes
from messages import assert_names, raises

RUN = ["run", "pendulum", "--t-end", "0.01"]


NO_SPACE, DENIED = os.strerror(errno.ENOSPC), os.strerror(errno.EACCES)     # the system's reasons, as it states them


def _one_line(err: str, *facts) -> None:
    """``err`` is one line, an error naming each of ``facts`` (tests/messages.py)."""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    assert_names(lines[0], *facts)


@pytest.fixture
def no_simulation(monkeypatch):
    """Fail the test if the command gets as far as simulating."""
    def simulate(*args, **kwargs):
        raise AssertionError("the simulation ran although the output could not be written")
    monkeypatch.setattr(cli_run, "simulate", simulate)
    monkeypatch.setattr(cli_run, "solve_static", simulate)


@pytest.mark.parametrize("output, words", [         # the path at fault
    ("folder", ["folder"]),
    ("folder/", ["folder/"]),
    ("missing/x.csv", ["missing"]),                     # its folder does not exist
    ("plain/x.csv", ["plain"]),                         # its folder is a file
    ("pair.csv", ["pair.csv.json"]),                    # the record's place is taken by a folder
])
@pytest.mark.parametrize("command", [RUN, ["static", "cantilever"]])
def test_output_that_cannot_be_written_is_bad_input_before_the_simulation(in_tmp, capsys, no_simulation,
                                                                          output, words, command):
    (in_tmp / "folder").mkdir()
    (in_tmp / "plain").write_text("")
    (in_tmp / "pair.csv.json").mkdir()
    assert main([*command, "--output", output]) == 2
    _one_line(capsys.readouterr().err, "--output", *words)


@pytest.mark.parametrize("flag", ["--plot", "--shapes", "--animate"])
def test_picture_that_cannot_be_written_is_bad_input(in_tmp, capsys, no_simulation, flag):
    (in_tmp / "folder").mkdir()
    assert main([*RUN, flag, "folder"]) == 2
    _one_line(capsys.readouterr().err, flag, "folder")


def test_sweep_out_that_is_a_file_is_bad_input(in_tmp, capsys):
    (in_tmp / "taken").write_text("")
    assert main(["validate", "--out", "taken"]) == 2
    _one_line(capsys.readouterr().err, "--out", "taken")


def test_full_disk_while_writing_is_one_line_naming_the_file(in_tmp, capsys, monkeypatch):
    failing_writes(monkeypatch)
    assert main([*RUN, "--output", "p.csv"]) == 1
    _one_line(capsys.readouterr().err, "p.csv", NO_SPACE)
    assert os.listdir(in_tmp) == []                   # no temporary file left behind


def test_full_disk_on_the_record_leaves_the_old_pair_as_it_was(in_tmp, capsys, monkeypatch):
    assert main([*RUN, "--output", "p.csv"]) == 0
    before = {name: (in_tmp / name).read_bytes() for name in ("p.csv", "p.csv.json")}
    failing_writes(monkeypatch, after=1)      # the CSV is written, its record is not
    assert main(["run", "pendulum", "--t-end", "0.02", "--output", "p.csv"]) == 1
    _one_line(capsys.readouterr().err, "p.csv.json", NO_SPACE)
    assert {name: (in_tmp / name).read_bytes() for name in before} == before
    assert read_record(in_tmp / "p.csv")["settings"]["fields"]["t_end"] == 0.01


def test_folder_made_read_only_while_running_is_one_line(in_tmp, capsys, monkeypatch):
    def refused(folder, suffix):
        raise PermissionError(errno.EACCES, os.strerror(errno.EACCES), os.path.join(folder, ".tmp-x" + suffix))
    monkeypatch.setattr(atomic, "_new_file", refused)
    assert main([*RUN, "--output", "p.csv"]) == 1
    _one_line(capsys.readouterr().err, "p.csv", DENIED)


def test_a_model_file_that_cannot_be_read_is_bad_input(in_tmp, capsys, monkeypatch, no_simulation):
    import ancf_models.model.mechanism_files as model_files

    (in_tmp / "m.toml").write_text(model_files.model_text(Pendulum()))

    def refused(path, *args, **kwargs):
        raise PermissionError(errno.EACCES, os.strerror(errno.EACCES), path)
    monkeypatch.setattr(model_files, "open", refused, raising=False)
    assert main(["run", "m.toml"]) == 2
    _one_line(capsys.readouterr().err, "model", "m.toml", DENIED)


def _result(k: float) -> Result:
    t = np.linspace(0.0, 1.0, 50)
    return Result(times=t, outputs={"x": k * t}, units={"x": "m"}, coordinates={}, engine="e", step=0.02,
                  steps=50, newton_iterations=50, solve_time=0.0, run={"run": k})


def test_record_names_the_csv_checksum_and_a_mismatch_is_refused(in_tmp):
    _result(1.0).write_csv("a.csv")
    _result(2.0).write_csv("b.csv")
    assert read_record("a.csv")["run"] == 1.0
    shutil.copy("b.csv", "a.csv")                      # a CSV beside another run's record
    with raises(BadInput, "a.csv"):
        read_record("a.csv")


def test_two_writers_of_one_output_leave_a_matching_pair(in_tmp):
    # Without the folder lock, 54 of 200 rounds ended with one writer's CSV beside the other's record.
    mismatched = 0
    for _ in range(100):
        barrier = threading.Barrier(2)

        def write(k):
            barrier.wait()
            _result(k).write_csv("race.csv")

        threads = [threading.Thread(target=write, args=(k,)) for k in (1.0, 2.0)]
        for thread in threads:
            thread.start()
        for thread in threads:
            thread.join(timeout=30)
        try:
            read_record("race.csv")
        except ValueError:
            mismatched += 1
    assert mismatched == 0
    assert sorted(os.listdir(in_tmp)) == ["race.csv", "race.csv.json"]


# ---------------------------------------------------------------- a real full disk, a real read-only folder
def _namespaces_work() -> bool:
    if not shutil.which("unshare"):
        return False
    try:
        return subprocess.run(["unshare", "-Urm", "true"], capture_output=True, timeout=30).returncode == 0
    except (OSError, subprocess.TimeoutExpired):
        return False


needs_namespaces = pytest.mark.skipif(not _namespaces_work(), reason="no user and mount namespaces (unshare -Urm)")


def _in_tmpfs(folder, argv, size="16k", read_only=False, timeout=120):
    """``python -m ancf_models ARGV`` with a fresh tmpfs of ``size`` mounted on ``folder`` (read-only
    with ``read_only``), in a private mount namespace; returns the finished process."""
    options = f"size={size}" + (",ro" if read_only else "")
    script = f'mount -t tmpfs -o {options} tmpfs "$1" && shift && exec "$@"'
    return subprocess.run(["unshare", "-Urm", "sh", "-c", script, "sh", str(folder), sys.executable, "-m",
                           "ancf_models", *argv], capture_output=True, text=True, timeout=timeout)


@needs_namespaces
def test_real_full_disk_in_run(tmp_path):
    disk = tmp_path / "disk"
    disk.mkdir()
    proc = _in_tmpfs(disk, ["run", "pendulum", "--output", f"{disk}/p.csv"])
    assert proc.returncode == 1
    _one_line(proc.stderr, f"{disk}/p.csv", NO_SPACE)


@needs_namespaces
def test_real_read_only_folder_is_bad_input_before_the_simulation(tmp_path):
    disk = tmp_path / "disk"
    disk.mkdir()
    proc = _in_tmpfs(disk, [*RUN, "--output", f"{disk}/p.csv"], read_only=True)
    assert proc.returncode == 2
    _one_line(proc.stderr, "--output", str(disk))


@needs_namespaces
@pytest.mark.slow
@pytest.mark.parametrize("command", [["stress", "--quick", "--engine", "reference"], ["validate"]])
def test_real_full_disk_in_a_sweep(tmp_path, command):
    disk = tmp_path / "disk"
    disk.mkdir()
    proc = _in_tmpfs(disk, [*command, "--out", f"{disk}/out"], timeout=600)
    assert proc.returncode == 1, proc.stderr[-2000:]
    errors = [line for line in proc.stderr.splitlines() if not line.startswith("[")]   # progress lines
    _one_line("\n".join(line for line in errors if not line.startswith(("running ", "bench"))),
              f"{disk}/out/", NO_SPACE)


def test_a_new_output_folder_beside_a_folder_named_x_is_fine(tmp_path):
    """The check of a folder to be made looks at its parent only (it once probed a file ``x`` there,
    and a folder ``x`` beside the new one made it fail)."""
    from ancf_models.runtime import path_checks as folders

    (tmp_path / "x").mkdir()
    assert folders.output_folder("--out", tmp_path / "new") == str(tmp_path / "new")
    assert not (tmp_path / "new").exists()   # nothing is created
    with raises(BadInput, "--out", tmp_path / "missing"):
        folders.output_folder("--out", tmp_path / "missing" / "new")
