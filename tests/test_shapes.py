"""Pictures of the motion: the drawn curves are the beams of eq. 2 through their nodes, the
elastic part is magnified about the chord, the files are written whole, for every engine."""
import math

import numpy as np
import pytest
from PIL import Image

from ancf_models import NodeRef, Pendulum, SliderCrank, SpinUpBeam, simulate
from ancf_models.cli import main
from ancf_models.engines import ENGINES
from ancf_models.reports import shapes


@pytest.fixture(scope="module")
def falling():
    return Pendulum().mechanism(), simulate(Pendulum(), t_end=0.4, all_nodes=True)


def test_curves_pass_through_the_nodes_and_follow_eq2(falling):
    mech, result = falling
    k = len(result.times) - 1
    curve = shapes.beam_curves(mech, result.coordinates, k)[0]
    per = shapes.POINTS + 1
    nodes = np.array([result.coordinates[NodeRef("beam", i)][k, :2] for i in range(11)])
    assert np.allclose(curve[::per], nodes[:-1], atol=1e-15) and np.allclose(curve[per - 1::per], nodes[1:], atol=1e-15)
    # inside an element the curve is the Hermite interpolation, not the chord between the nodes
    middle = curve[per // 2]
    assert np.linalg.norm(middle - 0.5 * (nodes[0] + nodes[1])) > 0.0


def test_magnifying_scales_only_the_elastic_part(falling):
    mech, result = falling
    k = len(result.times) - 1
    true, big = (shapes.beam_curves(mech, result.coordinates, k, m)[0] for m in (1.0, 20.0))
    start, end = true[0], true[-1]
    chord = (end - start) / np.linalg.norm(end - start)
    normal = np.array([-chord[1], chord[0]])
    # the ends stay where they are; the deflection from the chord grows 20 times
    assert np.allclose(big[0], start) and np.abs(big[-1] - end).max() < 1e-3 * np.linalg.norm(end - start)
    assert ((big - start) @ normal).max() == pytest.approx(20 * ((true - start) @ normal).max(), rel=1e-6)
    # a rigid motion has no elastic part: it is drawn as it is
    rigid = {ref: mech.reference(ref)[None, :] for ref in mech.all_nodes()}
    assert np.allclose(shapes.beam_curves(mech, rigid, 0, 50.0)[0], shapes.beam_curves(mech, rigid, 0)[0])


def test_shapes_picture_is_written(falling, tmp_path):
    mech, result = falling
    shapes.draw_shapes(mech, result, tmp_path / "s.png", magnify=20)
    with Image.open(tmp_path / "s.png") as picture:
        assert picture.size[0] == 840 and 360 <= picture.size[1] <= 925      # 7 in wide at 120 dpi, height to fit
    assert [p.name for p in tmp_path.iterdir()] == ["s.png"]                # no temporary file left


@pytest.mark.slow   # a GIF of 21 frames (the everyday tier checks an animation's first frame: tests/test_figures.py)
def test_animation_is_written(falling, tmp_path):
    mech, result = falling
    frames = shapes.animate(mech, result, tmp_path / "m.gif", speed=0.5)
    assert frames == round(0.4 / 0.5 * shapes.FRAMES_PER_SECOND) + 1        # 25 frames per second of playback
    with Image.open(tmp_path / "m.gif") as movie:
        assert movie.n_frames == frames and movie.size[0] == 600
    assert [p.name for p in tmp_path.iterdir()] == ["m.gif"]                # no temporary file left


def _drawn(mech, result, frames):
    """The joints of ``mech`` drawn on a fresh panel at the sample indices ``frames``: ``(label, marker,
    points)`` of each line drawn."""
    fig, ax = shapes.plt.subplots()
    try:
        shapes.draw_joints(ax, mech, result.coordinates, frames)
        return [(line.get_label(), line.get_marker(), line.get_xydata()) for line in ax.lines]
    finally:
        shapes.plt.close(fig)


def test_joints_are_drawn_where_they_are():
    """Ground pins, pins between beams and sliders on their guide at the drawn instants; a driven clamp as a hub."""
    spec = SliderCrank()
    result = simulate(spec, "reference", t_end=0.2, sample=0.01, all_nodes=True)
    frames = [0, 10, 20]
    drawn = _drawn(spec.mechanism(), result, frames)
    labelled = {label: points for label, _, points in drawn if not label.startswith("_")}
    assert set(labelled) == {"ground pin", "pin", "slider guide", "slider"}
    assert labelled["ground pin"].tolist() == [[0.0, 0.0]]                         # the crank's ground end
    assert np.allclose(labelled["pin"], result.coordinates[NodeRef("crank", 3)][frames, :2])   # crank tip
    guide = labelled["slider guide"]
    assert np.allclose(guide[:, 1], 0.0) and guide[0, 0] < 0.0 < 0.456 < guide[1, 0]   # the x axis, both ways
    blocks = np.array([points[0] for _, marker, points in drawn if marker == "s"])
    assert np.allclose(blocks, result.coordinates[NodeRef("rod", 8)][frames, :2])     # one per instant, on the node
    spin = SpinUpBeam()
    drawn = _drawn(spin.mechanism(), simulate(spin, "reference", t_end=0.1, all_nodes=True), [0])
    assert [(label, marker) for label, marker, _ in drawn] == [("driven clamp (hub)", "o")]


#: The drawing reads a Result's nodal coordinates, which every engine reports (the engine contract,
#: tests/test_engine_contract.py, every tier); the command line's pictures and GIFs of every engine are
#: the full tier's (the everyday tier draws the reference engine's in test_every_benchmark_is_drawn).
@pytest.mark.slow
@pytest.mark.parametrize("engine", sorted(ENGINES))
def test_cli_shapes_and_animation_on_every_engine(engine, in_tmp):
    assert main(["run", "slider-crank", "--engine", engine, "--t-end", "0.2", "--shapes", "s.png",
                 "--animate", "m.gif", "--speed", "0.4", "--magnify", "5"]) == 0
    assert (in_tmp / "s.png").stat().st_size > 10_000
    with Image.open(in_tmp / "m.gif") as movie:
        assert movie.n_frames == 13


@pytest.mark.parametrize("spec", [Pendulum(), SliderCrank(), SpinUpBeam()], ids=["pendulum", "slider-crank", "spin-up"])
def test_every_benchmark_is_drawn(spec, tmp_path):
    result = simulate(spec, "reference", t_end=0.1 if not isinstance(spec, SpinUpBeam) else 2.0, all_nodes=True)
    shapes.draw_shapes(spec.mechanism(), result, tmp_path / "s.png")
    assert (tmp_path / "s.png").stat().st_size > 10_000


def test_bad_picture_arguments(capsys):
    assert main(["run", "pendulum", "--animate", "m.gif", "--speed", "0"]) == 2
    assert main(["run", "pendulum", "--shapes", "/no/such/folder/s.png"]) == 2
    assert capsys.readouterr().err.count("error:") == 2


@pytest.mark.slow   # the hub's outline traced on a run of the hub and beam; the everyday tier draws the beams
def test_bodies_are_drawn_as_circles_and_point_masses_as_dots(tmp_path):
    from ancf_models.problems.hub import HubBeam

    spec = HubBeam()
    mech = spec.mechanism()
    result = simulate(spec, t_end=0.3, all_nodes=True)
    k = len(result.times) - 1
    outline, = shapes.body_outlines(mech, result.coordinates, k)
    angle = result["hub_angle"][k]
    # from the centre along the body's turned x axis to its rim, round the rim, out to the beam's root
    assert np.allclose(outline[0], 0.0, atol=1e-12) and np.allclose(outline[1], spec.hub.radius * np.array(
        [math.cos(angle), math.sin(angle)]))
    assert np.allclose(np.hypot(*outline[1:shapes.OUTLINE_POINTS + 2].T), spec.hub.radius)
    assert np.allclose(outline[-2], result.coordinates[NodeRef("beam", 0)][k, :2], atol=1e-9)
    shapes.draw_shapes(mech, result, tmp_path / "s.png")
    assert (tmp_path / "s.png").stat().st_size > 10_000
    heavy = Pendulum(tip_mass=2.0)
    swing = simulate(heavy, t_end=0.2, all_nodes=True)
    assert np.array_equal(shapes.point_masses(heavy.mechanism(), swing.coordinates, 5),
                          swing.coordinates[NodeRef("beam", 10)][5:6, :2])
    assert shapes.animate(heavy.mechanism(), swing, tmp_path / "m.gif") == 6     # 6 frames
