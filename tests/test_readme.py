"""The README's Python examples run as written (the cluster example needs a dask scheduler), and its quick
start's test command works in a new shell."""
import pathlib
import re
import shutil
import subprocess
import sys

import pytest

README = (pathlib.Path(__file__).resolve().parent.parent / "README.md").read_text()
BLOCKS = [b for b in re.findall(r"```python\n(.*?)```", README, re.S) if "dask" not in b]


@pytest.mark.parametrize("index", range(len(BLOCKS)))
def test_readme_example_runs(index, in_tmp):
    namespace = {}
    exec(compile(BLOCKS[index], f"README block {index}", "exec"), namespace)
    assert "result" in namespace


def test_readme_has_examples():
    assert len(BLOCKS) >= 3


def _quick_start() -> list:
    """The command lines of the README's quick start (its first ``sh`` block)."""
    section = README.split("## Quick start", 1)[1]
    block = re.search(r"```sh\n(.*?)```", section, re.S).group(1)
    return [line.strip() for line in block.splitlines() if line.strip()]


def test_the_second_quick_start_line_names_the_virtual_environment():
    """The test command works in a new shell: it runs the venv's Python or activates the venv in the
    same line, never a bare ``python -m pytest`` (another Python, without pytest-xdist)."""
    first, second = _quick_start()
    assert ".venv" in first and "pytest" in second
    assert (second.startswith(".venv/bin/python -m pytest")
            or re.match(r"^(\.|source) \.venv/bin/activate && python -m pytest", second)), second


def test_the_second_quick_start_line_runs_in_a_new_shell(tmp_path):
    """The line itself, run by ``sh`` with a bare environment (``env -i PATH=/usr/bin:/bin``), in a folder
    whose ``.venv`` is this test's virtual environment and whose pyproject.toml is the package's (its
    ``addopts`` need pytest-xdist): pytest starts and passes one trivial test."""
    if sys.prefix == sys.base_prefix:
        pytest.skip("not run from a virtual environment")
    root = pathlib.Path(__file__).resolve().parent.parent
    (tmp_path / ".venv").symlink_to(sys.prefix, target_is_directory=True)
    shutil.copy(root / "pyproject.toml", tmp_path / "pyproject.toml")
    (tmp_path / "tests").mkdir()
    (tmp_path / "tests" / "test_one.py").write_text("def test_one():\n    assert True\n")
    line = _quick_start()[1]
    proc = subprocess.run(["env", "-i", "PATH=/usr/bin:/bin", "sh", "-c", f"{line} -n 0 -q -p no:cacheprovider"],
                          cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0 and "1 passed" in proc.stdout, proc.stdout + proc.stderr
