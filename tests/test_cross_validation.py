"""Exudyn against the reference engine, and both against textbook limits."""
import numpy as np
import pytest

from ancf_models import Pendulum
from ancf_models.studies import cantilever_study, fitted_rate, pendulum_mesh_study
from ancf_models.validation import BENCHMARKS, compare, run_benchmarks

from conftest import euler_bernoulli_pinned_free



@pytest.fixture(scope="module")
def benchmark_runs():
    return run_benchmarks()


@pytest.mark.parametrize("index", range(len(BENCHMARKS)), ids=[b.name for b in BENCHMARKS])
def test_engines_agree_on_the_papers_benchmarks(benchmark_runs, index):
    bench, exudyn_result, reference_result = benchmark_runs[index]
    rows = compare(bench.name, exudyn_result, reference_result, bench.tolerances)
    failed = [(r.output, r.max_difference, r.allowed) for r in rows if not r.passed]
    assert not failed, failed


def test_difference_shrinks_with_the_pendulum_mesh():
    data = pendulum_mesh_study(counts=(5, 10, 20))
    for name in ("angle", "tip_deflection"):
        assert np.all(np.diff(data[name]) < 0), (name, data[name])
        assert fitted_rate(data["elements"], data[name]) > 1.8      # measured 2.1-2.2
    # at 20 elements the tip deflections agree within 0.5 % of the peak (measured 0.17 %)
    assert data["tip_deflection"][-1] < 0.005 * data["tip_deflection_peak"][-1]


def test_cantilever_reference_engine_converges_to_the_elastica():
    data = cantilever_study(counts=(8, 16, 32))
    worst = data["reference"].max(axis=1)
    assert np.all(np.diff(worst) < 0), worst                      # measured 4.7e-2, 6.6e-3, 5.7e-4
    assert worst[-1] < 1e-3
    assert data["exudyn"].max(axis=1)[1] < 1e-3                   # 16 elements: measured 5.1e-5


def test_exudyn_frequencies_match_reference_and_euler_bernoulli():
    import exudyn
    from exudyn.solver import ComputeODE2Eigenvalues

    from ancf_models.engines.exudyn_engine.build import build
    from reference_solver.linear import bending_frequencies

    spec = Pendulum()
    model = build(spec.mechanism())
    squared = np.sort(np.abs(ComputeODE2Eigenvalues(model.mbs, exudyn.SimulationSettings())[0]))
    omega = np.sqrt(squared[squared > 1.0])[:3]        # drop the rigid rotation about the pin
    theory = euler_bernoulli_pinned_free(spec)
    reference = bending_frequencies(spec.mechanism(), 3)
    assert np.allclose(omega, theory, rtol=1e-3), (omega, theory)
    assert np.allclose(reference, theory, rtol=1e-3), (reference, theory)
    assert np.allclose(omega, reference, rtol=1e-3), (omega, reference)
