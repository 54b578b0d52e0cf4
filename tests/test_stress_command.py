"""The stress command: ``stress --quick`` writes a complete report; a failing case is a record."""
import json

import pytest

from ancf_models.cli import main
from ancf_models.engines import get_engine
from ancf_models.reports import stress as stress_report
from ancf_models.studies import stress


@pytest.mark.slow
def test_stress_command_quick(in_tmp, capsys):
    """``stress --quick``: every study on every engine, the FFR among them, written and well formed."""
    assert main(["stress", "--quick", "--out", "out"]) == 0
    out = capsys.readouterr().out
    assert "largest step that runs" in out and "determinism" in out
    names = sorted(p.name for p in (in_tmp / "out").iterdir())
    assert names == sorted(["stress.json", *stress_report.FIGURES])  # nothing else, no temporary file
    report = json.loads((in_tmp / "out" / "stress.json").read_text(),
                        parse_constant=lambda c: pytest.fail(f"{c} in the JSON"))
    studies = report["studies"]
    assert set(studies) == {s.name for s in stress.STUDIES} | {"jump", "dead_centres"}
    for engine in report["engines"]:
        assert all(m["pool_runs_identical"] and m["identical_to_this_process"]
                   for m in studies["determinism"][engine].values())
    # the FFR: both of its integrators on the step ladder, energy under its conservative options,
    # every mesh (its modes capped on one element), and every other study
    assert "ffr" in report["engines"] and "ffr linear rho 0.9" in out
    for model in studies["step"].values():
        for label in ("ffr generalized-alpha rho 0.9", "ffr linear rho 0.9"):
            assert model[label]["largest_step_that_runs"] in stress.QUICK.steps
    energy = studies["energy"]["ffr"]
    assert all(r["ok"] and r["options"] == get_engine("ffr").conservative_options for r in energy.values())
    elements = studies["elements"]["ffr"]["runs"]
    assert all(r["ok"] for r in elements)
    modes = {r["elements"]: r["options"]["modes"] for r in elements}
    assert modes == {n: min(10, 2 * n) for n in stress.QUICK.elements}   # 2 n bending modes on n elements
    for name in ("stiffness", "dead_centre_starts", "initial_angle", "dead_centres"):
        assert "ffr" in studies[name]
    assert all(r["ok"] for r in studies["long_slider_crank"]["engines"]["ffr"]["runs"])
    # Exudyn's own absolute tolerance with Newton tolerance 1e-8 fails at once on E = 1e13: a record, not a crash.
    rows = {r["settings"]: r for r in studies["stiff_settings"]["1e+13"]}
    failed = rows["absolute tolerance 1e-10, Newton tolerance 1e-8"]
    assert not failed["ok"] and failed["time_reached"] < 0.01 and "SolverError" in failed["cause"]
    default, = (row for name, row in rows.items() if name.endswith("(default)"))
    assert "rigid_error" not in failed and default["ok"]
