"""The README's Python examples run as written (the cluster example needs a dask scheduler)."""
import pathlib
import re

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
