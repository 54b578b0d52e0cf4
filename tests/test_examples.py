"""The example scripts run as a new user runs them and write what they promise."""
import pathlib
import subprocess
import sys

import pytest

EXAMPLES = pathlib.Path(__file__).resolve().parent.parent / "examples"


@pytest.mark.parametrize("script, figures, extra", [
    pytest.param("paper_figures.py", {"fig4_pendulum_angle.png", "fig5_pendulum_tip_deflection.png", "fig7_slider_eq45.png",
                          "fig8_slider_eq46.png", "fig9_rod_midpoint_eq45.png", "fig10_rod_midpoint_eq46.png",
                          "slider_crank_eq45_configurations_reference.png",
                          "slider_crank_eq45_configurations_ffr.png"}, ["1e-3"], marks=pytest.mark.slow),
    pytest.param("convergence_studies.py", {"pendulum_mesh.png", "rod_mesh.png", "cantilever_mesh.png",
                                            "eq45_parting.png"}, [], marks=pytest.mark.slow),
    # a coarser step than its default
    pytest.param("ffr_studies.py", {"ffr_modes.png", "ffr_eq45_parting.png"}, ["1e-3"], marks=pytest.mark.slow),
    pytest.param("spin_up_beam.py", {"spin_up_tip_deflection.png", "spin_up_linear_ffr.png", "spin_up_axial.png",
                                     "spin_up_shapes.png"}, ["5"], marks=pytest.mark.slow),
])
def test_example_writes_its_figures(tmp_path, script, figures, extra):
    proc = subprocess.run([sys.executable, str(EXAMPLES / script), str(tmp_path), *extra], capture_output=True,
                          text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    written = {p.name for p in tmp_path.iterdir()}
    assert written == figures
    assert all((tmp_path / name).stat().st_size > 10_000 for name in figures)
