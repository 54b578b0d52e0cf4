"""Natural frequencies against exact ones beyond the cantilever (issue 27): the free-free and the
pinned-free beam, the cantilever with a tip mass (its transcendental frequency equation), the convergence
of the frequencies with the mesh at the cubic element's order, and the Campbell diagram of Kane's beam
against the linear theory of a spinning cantilever; ``modes --plot`` and ``--campbell`` draw them."""
import dataclasses
import math
import pathlib

import numpy as np
import pytest
from scipy.optimize import brentq

from ancf_models import (
    Beam,
    Displacement,
    Mechanism,
    NodeRef,
    PinToGround,
    PlacedBeam,
    PointMass,
    make_model,
    mechanism_of,
    natural_frequencies,
)
from ancf_models.cli import main
from ancf_models.problems.exact import spinning_cantilever_frequency
from ancf_models.reports import figures
from ancf_models.reports import modes as modes_report

ENGINES = ["exudyn", "reference", "ffr"]
#: beta_i L of the first three bending modes, free-free and pinned-free (Blevins, table 8-1).
FREE_FREE = np.array([4.7300408, 7.8532046, 10.9956078])
PINNED_FREE = np.array([3.9266023, 7.0685835, 10.2101761])
#: Relative errors at 8 elements, about twice the largest measured on the three engines
#: (free-free 1.04e-4, 6.7e-4, 2.8e-3; pinned-free 3.9e-5, 4.0e-4, 1.7e-3).
FREE_FREE_TOLERANCE = np.array([2.1e-4, 1.4e-3, 5.6e-3])
PINNED_FREE_TOLERANCE = np.array([8e-5, 8e-4, 3.4e-3])
#: The cantilever's tip mass over the beam's mass, and the relative errors of its first three bending
#: frequencies at 8 elements, twice those measured on every engine (2.2e-7, 4.1e-5, 4.2e-4).
TIP_MASS_RATIO = 0.5
TIP_MASS_TOLERANCE = np.array([4.4e-7, 8.3e-5, 8.4e-4])


def _free_beam(joints=(), elements=8) -> Mechanism:
    beam = Beam(length=1.0, area=1e-4, second_moment_of_area=8.333e-10, density=7850.0, youngs_modulus=2.1e11,
                elements=elements)
    return Mechanism(beams=(PlacedBeam("b", beam),), joints=joints, gravity=(0.0, 0.0),
                     outputs=(Displacement("tip_y", NodeRef("b", -1), axis=1),))


def _bending(modes, count=3) -> np.ndarray:
    return np.array([w for w, kind in zip(modes.omega, modes.kinds) if kind == "bending"])[:count]


def _unit(beam) -> float:
    """sqrt(EI / (rho A L^4)) (rad/s): omega_i = (beta_i L)^2 times it."""
    return math.sqrt(beam.bending_stiffness / (beam.mass_per_length * beam.length ** 4))


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("supports, beta_l, tolerance, rigid",
                         [((), FREE_FREE, FREE_FREE_TOLERANCE, 3), ("pin", PINNED_FREE, PINNED_FREE_TOLERANCE, 1)],
                         ids=["free-free", "pinned-free"])
def test_free_and_pinned_beams(engine, supports, beta_l, tolerance, rigid):
    """The free-free beam leaves three rigid modes, the pinned one one; then the bending frequencies
    (beta_i L)^2 sqrt(EI / (rho A L^4)) within the element's error at 8 elements."""
    mech = _free_beam((PinToGround(NodeRef("b", 0)),) if supports else ())
    modes = natural_frequencies(mech, engine=engine, count=rigid + 3)
    assert modes.kinds[:rigid] == ("rigid",) * rigid
    error = _bending(modes) / (beta_l ** 2 * _unit(mech.beams[0].beam)) - 1
    assert np.all(np.abs(error) < tolerance), error


def _tip_mass_roots(ratio: float, count: int = 3) -> np.ndarray:
    """The first ``count`` roots beta L of 1 + cos cosh + ratio beta L (cos sinh - sin cosh) = 0, the
    cantilever with a tip mass ``ratio`` times its own (no rotary inertia)."""
    def f(x):
        return 1 + math.cos(x) * math.cosh(x) + ratio * x * (math.cos(x) * math.sinh(x) - math.sin(x) * math.cosh(x))

    grid = np.linspace(0.1, 12.0, 2400)
    values = [f(x) for x in grid]
    roots = [brentq(f, a, b) for a, b, fa, fb in zip(grid, grid[1:], values, values[1:]) if fa * fb < 0]
    return np.array(roots[:count])


@pytest.mark.parametrize("engine", ENGINES)
def test_a_cantilever_with_a_tip_mass(engine):
    spec = make_model("cantilever", elements=8)
    beam = spec.beam
    mech = mechanism_of(spec)
    mech = dataclasses.replace(mech, loads=(), point_masses=(
        PointMass(NodeRef(mech.beams[0].name, -1), TIP_MASS_RATIO * beam.mass_per_length * beam.length),))
    roots = _tip_mass_roots(TIP_MASS_RATIO)
    assert roots[0] == pytest.approx(1.41996443, rel=1e-8)     # 1.8751 without the mass
    error = _bending(natural_frequencies(mech, engine=engine, count=3)) / (roots ** 2 * _unit(beam)) - 1
    assert np.all(np.abs(error) < TIP_MASS_TOLERANCE), error


@pytest.mark.parametrize("engine", ENGINES)
def test_frequencies_converge_at_the_cubic_elements_order(engine):
    """The cantilever's first three frequencies on 4, 8 and 16 elements: each halving of the elements
    divides their error by 2^p with p from 3.5 to 4.5 (measured 3.67-4.39 on every engine: the cubic
    Hermite element's h^4)."""
    exact = np.array([1.8751041, 4.6940911, 7.8547574]) ** 2
    errors = []
    for elements in (4, 8, 16):
        spec = make_model("cantilever", elements=elements)
        errors.append(natural_frequencies(spec, engine=engine, count=3).omega / (exact * _unit(spec.beam)) - 1)
    orders = np.log2(np.abs(np.array(errors[:-1]) / np.array(errors[1:])))
    assert np.all((orders > 3.5) & (orders < 4.5)), orders


def test_the_campbell_diagram_of_kanes_beam_follows_the_spinning_cantilever_theory():
    """Kane's beam (20 elements) at 0, 1, ..., 6 rad/s on the reference engine: the first in-plane bending
    frequency in the spinning frame within 2.6e-3 of the linear theory at every rate (1.26e-3 below it at
    6 rad/s measured, growing with the spin), stiffened by 19 % at 6 rad/s as the theory says."""
    spec = make_model("spin-up-beam", elements=20)
    rates = np.linspace(0.0, 6.0, 7)
    found = np.array([natural_frequencies(spec, engine="reference", count=1, about="spin", spin=float(s)).omega[0]
                      for s in rates])
    theory = np.array([spinning_cantilever_frequency(spec.beam, float(s)) for s in rates])
    assert np.all(np.abs(found / theory - 1) < 2.6e-3), found / theory - 1
    assert found[-1] / found[0] == pytest.approx(theory[-1] / theory[0], rel=2.6e-3)
    assert found[-1] / found[0] > 1.15


def test_modes_draws_its_modes_and_a_campbell_diagram(tmp_path, capsys, monkeypatch):
    """``modes --plot`` and ``--campbell`` write their figures (no text over another, none outside), and
    ``--campbell`` without a spin rate is one line, status 2."""
    faults: dict = {}

    def check(fig, path):
        faults[pathlib.Path(path).name] = figures.text_faults(fig)
        figures.plt.close(fig)

    monkeypatch.setattr(modes_report, "save_figure", check)
    argv = ["modes", "spin-up-beam", "--engine", "reference", "--set", "elements=8", "--count", "3",
            "--about", "spin=6", "--plot", str(tmp_path / "m.png"), "--campbell", str(tmp_path / "c.png")]
    assert main(argv) == 0
    assert faults == {"m.png": [], "c.png": []}
    assert main(["modes", "examples/four_bar.toml", "--plot", str(tmp_path / "f.png")]) == 0
    assert faults["f.png"] == []
    capsys.readouterr()
    assert main(["modes", "pendulum", "--campbell", str(tmp_path / "x.png")]) == 2
    assert "--about spin=OMEGA" in capsys.readouterr().err
