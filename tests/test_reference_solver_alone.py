"""reference_solver stands alone: its own tests (tests/reference_solver) pass in a Python where
``import ancf_models`` fails."""
import os
import pathlib
import re
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
#: Makes ``import ancf_models`` fail, checks that it does, then runs tests/reference_solver (without the
#: suite's conftest.py above it, which imports ancf_models).
ALONE = """
import sys
sys.modules["ancf_models"] = None
try:
    import ancf_models
except ImportError:
    pass
else:
    raise SystemExit("ancf_models could be imported")
import pytest
raise SystemExit(pytest.main(["-p", "no:cacheprovider", "-n", "0", "--confcutdir", "tests/reference_solver",
                              "tests/reference_solver"]))
"""


def test_reference_solver_tests_pass_without_ancf_models():
    path = os.environ.get("PYTHONPATH")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT)] + ([path] if path else []))}
    proc = subprocess.run([sys.executable, "-c", ALONE], cwd=ROOT, env=env, capture_output=True, text=True,
                          timeout=240)
    assert proc.returncode == 0, proc.stdout + proc.stderr       # 5 would be: no test collected
    assert re.search(r"\b[1-9][0-9]* passed", proc.stdout), proc.stdout
    assert "error" not in proc.stdout.splitlines()[-1], proc.stdout
