"""Natural frequencies and mode shapes (``natural_frequencies``, ``ancf-models modes``) against exact ones."""
import csv
import json
import math
import pathlib

import numpy as np
import pytest

from ancf_models import (
    Beam,
    Clamp,
    Displacement,
    Mechanism,
    NodeRef,
    PinToGround,
    PlacedBeam,
    PointForce,
    SimulationError,
    make_model,
    natural_frequencies,
    save_model,
)
from ancf_models.cli import main
from ancf_models.engines.base import Engine
from ancf_models.engines.reference_engine import ReferenceEngine
from ancf_models.errors import BadInput
from ancf_models.problems.exact import spinning_bar_tip_stretch, spinning_cantilever_frequency
from messages import assert_names, raises

#: beta_i L of the clamped-free Euler-Bernoulli beam's first three bending modes.
BETA_L = np.array([1.8751041, 4.6940911, 7.8547574])
#: Relative error of each of the three at 8 elements, twice what was measured on every engine
#: (2.05e-6, 8.0e-5, 6.08e-4: the cubic Hermite element's convergence at 8 elements).
BENDING_TOLERANCE = np.array([4.1e-6, 1.6e-4, 1.22e-3])
#: Relative error of the first three axial frequencies of the pinned-free rod at 8 elements, twice what
#: was measured on both ANCF engines (8.2e-10, 5.5e-7, 1.0e-5).
AXIAL_TOLERANCE = np.array([2e-9, 1.1e-6, 2e-5])


def _cantilever(elements=8):
    return make_model("cantilever", elements=elements)


def _of_kind(modes, kind):
    return np.array([w for w, k in zip(modes.omega, modes.kinds) if k == kind])


@pytest.mark.parametrize("engine", ["exudyn", "reference", "ffr"])
def test_cantilever_bending_frequencies_and_first_shape(engine):
    """omega_i = (beta_i L)^2 sqrt(EI / (rho A L^4)) of the clamped-free beam, within the element's error at
    8 elements; the first mode's shape at the nodes is Euler-Bernoulli's, scaled to 1 at the tip (agreed to
    3.9e-9 on every engine; tolerance 8e-9)."""
    spec = _cantilever()
    beam = spec.beam
    modes = natural_frequencies(spec, engine=engine, count=3)
    exact = BETA_L ** 2 * math.sqrt(beam.bending_stiffness / (beam.mass_per_length * beam.length ** 4))
    assert modes.kinds == ("bending",) * 3
    assert np.all(np.abs(modes.omega / exact - 1) < BENDING_TOLERANCE), modes.omega / exact - 1
    assert np.allclose(modes.hertz, modes.omega / (2 * math.pi))
    bl = BETA_L[0]
    sigma = (math.cosh(bl) + math.cos(bl)) / (math.sinh(bl) + math.sin(bl))
    x = np.linspace(0.0, 1.0, beam.elements + 1)
    phi = np.cosh(bl * x) - np.cos(bl * x) - sigma * (np.sinh(bl * x) - np.sin(bl * x))
    dy = np.array([modes.shapes[NodeRef("beam", i)][0, 1] for i in range(beam.elements + 1)])
    assert np.abs(dy - phi / phi[-1]).max() < 8e-9
    with pytest.raises(ValueError):     # unchangeable once built, as a Result
        modes.omega[0] = 0.0


def _rod(elements=8, angle=0.0, gravity=(0.0, 0.0), youngs_modulus=2.1e11):
    beam = Beam(length=1.0, area=1e-4, second_moment_of_area=8.333e-10, density=7850.0,
                youngs_modulus=youngs_modulus, elements=elements)
    return Mechanism(beams=(PlacedBeam("rod", beam, angle=angle),), joints=(PinToGround(NodeRef("rod", 0)),),
                     gravity=gravity, outputs=(Displacement("tip_x", NodeRef("rod", -1), axis=0),))


@pytest.mark.parametrize("engine", ["exudyn", "reference"])
def test_rod_axial_frequencies(engine):
    """omega_k = (2k - 1) pi / (2 L) sqrt(E / rho) of the rod held at one end (a pin: the slope's length,
    the axial strain, is free there as in the continuum), within the element's error at 8 elements; the pin
    leaves one rigid mode."""
    mech = _rod()
    modes = natural_frequencies(mech, engine=engine, count=30)
    exact = (2 * np.arange(1, 4) - 1) * math.pi / 2 * math.sqrt(2.1e11 / 7850.0)
    axial = _of_kind(modes, "axial")[:3]
    assert modes.kinds[0] == "rigid" and len(axial) == 3
    assert np.all(np.abs(axial / exact - 1) < AXIAL_TOLERANCE), axial / exact - 1


@pytest.mark.parametrize("engine", ["exudyn", "reference"])
def test_about_static_the_hanging_rod_swings_as_a_pendulum(engine):
    """About its static equilibrium under gravity the stiff rod hanging from a pin swings at the compound
    pendulum's sqrt(3 g / (2 L)) (the tension's geometric stiffness; measured 2.6e-5 below it on both
    engines, the beam's flexibility; tolerance 5.3e-5); about the unstressed reference configuration the
    swing is a rigid mode."""
    mech = _rod(angle=-math.pi / 2, gravity=(0.0, -9.81))
    swing = natural_frequencies(mech, engine=engine, count=2, about="static", load_steps=1)
    assert swing.omega[0] == pytest.approx(math.sqrt(3 * 9.81 / 2), rel=5.3e-5)
    assert swing.about == "static" and swing.omega[1] > 50 * swing.omega[0]
    assert natural_frequencies(mech, engine=engine, count=1).kinds == ("rigid",)


def test_bad_input():
    """count, about, an engine that cannot (the FFR about a static equilibrium, an engine without modes)
    and a static equilibrium of a load that is a law of time are refused as bad input, naming them."""
    spec = _cantilever(2)
    with raises(BadInput, "count", 0):
        natural_frequencies(spec, count=0)
    with raises(BadInput, "count", 12, 13):
        natural_frequencies(spec, engine="reference", count=13)
    with raises(BadInput, "about", "turn", "reference", "static"):
        natural_frequencies(spec, about="turn")
    with raises(BadInput, "about", "ffr", "reference"):
        natural_frequencies(spec, engine="ffr", about="static")

    class Without(ReferenceEngine):
        name = "without"
        modes = Engine.modes

    with raises(BadInput, "without"):
        natural_frequencies(spec, engine=Without)
    rising = make_model("slider-crank")
    with raises(BadInput, "loads[0].law", "Constant"):
        natural_frequencies(rising, engine="reference", about="static")


def test_modes_command(in_tmp, capsys):
    """``modes FILE.toml --output`` prints each mode in Hz and rad/s and writes them with their shapes and
    a record; bad arguments exit with status 2 naming them."""
    save_model(_rod(elements=2), "rod.toml")
    assert main(["modes", "rod.toml", "--engine", "reference", "--count", "3", "--output", "m.csv"]) == 0
    assert_names(capsys.readouterr().out, "Hz", "rad/s", "rigid", "bending", "m.csv")
    with open("m.csv") as fh:
        rows = list(csv.reader(fh))
    assert rows[0][:5] == ["mode", "kind", "frequency_hz", "angular_frequency", "rod[0].dx"] and len(rows) == 4
    record = json.loads(pathlib.Path("m.csv.json").read_text())
    assert record["function"] == "natural_frequencies" and record["about"] == "reference"
    assert record["command"][:3] == ["ancf-models", "modes", "rod.toml"]
    for argv, facts in ((["cantilevr"], ["cantilever", "NAME.toml"]), (["cantilever", "--count", "0"], ["--count"]),
                        (["cantilever", "--about", "turn"], ["--about", "static", "spin=OMEGA"]),
                        (["cantilever", "--about", "spin"], ["--about", "spin=OMEGA"]),
                        (["cantilever", "--engine", "ffr", "--about", "static"], ["ffr", "about"])):
        assert main(["modes", *argv]) == 2, argv
        assert_names(capsys.readouterr().err, *facts)


def test_engines_agree_on_a_mechanism_with_pins_and_a_slider():
    """The slider-crank's joints (a pin to the ground, a pin between the beams, a slider) kept on every engine:
    its rigid mode at 0 and the next four frequencies agree, the exudyn engine's with the reference engine's to
    round-off (8e-12 measured; 1e-9 allowed), the FFR's with its paper's modes to 3.6e-4 (7.3e-4 allowed)."""
    spec = make_model("slider-crank")
    found = {engine: natural_frequencies(spec, engine=engine, count=5) for engine in ("exudyn", "reference", "ffr")}
    reference = found["reference"].omega
    assert all(modes.kinds == ("rigid",) + ("bending",) * 4 for modes in found.values())
    assert np.abs(found["exudyn"].omega[1:] / reference[1:] - 1).max() < 1e-9
    assert np.abs(found["ffr"].omega[1:] / reference[1:] - 1).max() < 7.3e-4


@pytest.mark.parametrize("engine", ["exudyn", "reference"])
def test_a_buckled_column_is_an_unstable_equilibrium(engine):
    """About the straight equilibrium of a column under 2.5 times Euler's load pi^2 EI / (4 L^2) the linearised
    equations have a negative eigenvalue: a SimulationError naming the engine, never a frequency; under half
    of it the first bending frequency has dropped (below sqrt(1 - P / P_cr) omega_0 * 1.05, Galef's estimate)."""
    beam = Beam(length=1.0, area=1e-4, second_moment_of_area=8.333e-10, density=7850.0, youngs_modulus=2.1e11,
                elements=4)
    critical = math.pi ** 2 * beam.bending_stiffness / 4

    def column(share):
        return Mechanism(beams=(PlacedBeam("col", beam, angle=math.pi / 2),), joints=(Clamp(NodeRef("col", 0)),),
                         loads=(PointForce(NodeRef("col", -1), (0.0, -share * critical)),),
                         outputs=(Displacement("tip_x", NodeRef("col", -1), axis=0),))

    with raises(SimulationError, engine, "unstable"):
        natural_frequencies(column(2.5), engine=engine, count=2, about="static", load_steps=1)
    unloaded = natural_frequencies(column(0.5), engine=engine, count=1).omega[0]
    loaded = natural_frequencies(column(0.5), engine=engine, count=1, about="static", load_steps=1).omega[0]
    assert math.sqrt(0.5) * unloaded < loaded < 1.05 * math.sqrt(0.5) * unloaded


def test_spinning_beam_in_its_spinning_frame():
    """Kane's beam (L = 10 m, EI = 1.4e4 N m^2, rho a = 1.2 kg/m, 20 elements) spinning at 6 rad/s about its
    clamp, on the reference engine: its steady stretch is rho Omega^2 L^3 / (3 E) (6.2e-5 above it measured,
    tolerance 1.3e-4), and its first in-plane bending frequency in the spinning frame that of the linear
    theory of a spinning cantilever, ``spinning_cantilever_frequency`` (centrifugal stiffening and softening;
    1.26e-3 below it measured, tolerance 2.6e-3); at 0 rad/s it is the clamped-free beam's."""
    spec = make_model("spin-up-beam", elements=20)
    spinning = natural_frequencies(spec, engine="reference", count=2, about="spin", spin=6.0)
    stretch = spinning.configuration[NodeRef("beam", spec.elements)][0] - spec.length
    assert stretch == pytest.approx(spinning_bar_tip_stretch(spec.beam, 6.0), rel=1.3e-4)
    assert spinning.omega[0] == pytest.approx(spinning_cantilever_frequency(spec.beam, 6.0), rel=2.6e-3)
    assert spinning.about == "spin" and spinning.spin == 6.0 and spinning.kinds == ("bending", "bending")
    still = natural_frequencies(spec, engine="reference", count=1, about="spin", spin=0.0)
    assert still.omega[0] == pytest.approx(natural_frequencies(spec, engine="reference", count=1).omega[0], rel=1e-9)
    with raises(BadInput, "exudyn", "reference"):
        natural_frequencies(spec, about="spin", spin=6.0)
    with raises(BadInput, "spin"):
        natural_frequencies(spec, engine="reference", about="spin")
    with raises(BadInput, "gravity"):
        natural_frequencies(_rod(gravity=(0.0, -9.81)), engine="reference", about="spin", spin=1.0)
