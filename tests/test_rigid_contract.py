"""Rigid bodies and point masses on every engine, against exact answers: the stiff pendulum with
a tip mass (a point, a pinned body, a clamped body with inertia; a point mass inside an element)
and the rigid compound pendulum, the angular momentum of a free hub and beam, a stiff beam on a hub
under a torque and the rigid rotor, the slider-crank's slider mass tending to zero, energy, a free
body falling, the joints of bodies kept, and a force at a body point turning its body.  Tolerances
came from measurements, quoted beside them (Exudyn / reference / FFR where they differ)."""
import dataclasses
import math

import numpy as np
import pytest

from ancf_models import (
    AngularVelocity,
    Beam,
    BeamPoint,
    BodyAngle,
    BodyPoint,
    BodyRef,
    ChordAngle,
    Clamp,
    ClampToBody,
    Constant,
    Coordinate,
    Mechanism,
    NodeRef,
    Pendulum,
    Pin,
    PinToGround,
    PlacedBeam,
    PointForce,
    PointMass,
    RigidBody,
    RigidMotion,
    Slider,
    SliderCrank,
    SpinUp,
    TransverseDeflection,
    simulate,
)
from ancf_models.accuracy import metrics
from ancf_models.engines import get_engine
from ancf_models.model.laws import evaluate
from ancf_models.problems.hub import HubBeam
from ancf_models.studies.sweeps import Case, run_cases
from conftest import STEEL

#: The paper's pendulum made practically rigid, and its beam's mass (kg).
STIFF = Pendulum(youngs_modulus=1e12)
BEAM_MASS = STIFF.beam.mass_per_length * STIFF.length


def _compound_pendulum(times, inertia: float, moment: float) -> np.ndarray:
    """Angle (rad) of a rigid pendulum pinned at the origin, released from rest along +x:
    ``I theta'' = -moment g cos(theta)`` with ``inertia`` I (kg m^2) about the pin and
    ``moment`` (kg m, the mass times the distance of its centre from the pin), integrated tightly."""
    from scipy.integrate import solve_ivp

    w2 = 9.81 * moment / inertia
    return solve_ivp(lambda t, y: (y[1], -w2 * math.cos(y[0])), (0.0, float(times[-1])), (0.0, 0.0),
                     method="DOP853", rtol=1e-12, atol=1e-14, t_eval=times).y[0]


def _tip_parts(pendulum: Pendulum, kind: str, name: str = "", y: float = 0.0) -> dict:
    """The parts of ``pendulum`` (horizontal, its pin at (0, ``y``), its beam and body names prefixed with
    ``name``) with a tip mass equal to its beam's: a point mass, a body pinned at its centre (it turns
    freely, so it swings as a point), or a disc clamped 5 cm beyond the tip (its inertia adds), whose
    angle it reports too; or that mass at 0.55 of the beam, inside an element; outputs ``angle`` and
    ``tip_deflection`` (prefixed)."""
    beam, body = f"{name}beam", f"{name}tip"
    pin, tip, mass = NodeRef(beam, 0), NodeRef(beam, -1), pendulum.beam.mass_per_length * pendulum.length
    parts = dict(beams=[PlacedBeam(beam, pendulum.beam, start=(0.0, y))], joints=[PinToGround(pin)], bodies=[],
                 point_masses=[], outputs=[ChordAngle(f"{name}angle", pin, tip),
                                           TransverseDeflection(f"{name}tip_deflection", pin, tip)])
    if kind == "point mass":
        parts["point_masses"].append(PointMass(tip, mass))
    elif kind == "mass inside an element":
        parts["point_masses"].append(PointMass(BeamPoint(beam, 0.55), mass))
    elif kind == "pinned body":
        parts["bodies"].append(RigidBody(body, mass, 1e-3, position=(0.4, y)))
        parts["joints"].append(Pin(tip, BodyPoint(body)))
    else:
        parts["bodies"].append(RigidBody(body, mass, 1e-3, position=(0.45, y)))
        parts["joints"].append(ClampToBody(tip, BodyPoint(body, (-0.05, 0.0))))
        parts["outputs"].append(BodyAngle(f"{name}disc_angle", body))
    return parts


def _with_tip(pendulum: Pendulum, kind: str) -> Mechanism:
    """``pendulum`` with a tip mass of :func:`_tip_parts`."""
    return Mechanism(gravity=(0.0, -pendulum.gravity), **_tip_parts(pendulum, kind))


#: The masses of :func:`_tip_parts`: the distance (m) of their centres from the pin, and the bound
#: (rad) on the angle's difference from the rigid compound pendulum, from the measured (Exudyn /
#: reference / FFR) 7.6e-6, 7.6e-6, 7.7e-6 / 7.6e-6, 7.6e-6, 7.7e-6 / 1.9e-6, 5.9e-6, 8.0e-6 and, inside
#: an element (a faster pendulum, its step error larger), 1.17e-5 / 1.17e-5 / 5.8e-6; the issue asks 1e-4.
TIPS = {"point mass": (0.4, 1.6e-5), "pinned body": (0.4, 1.6e-5), "clamped body": (0.45, 1.6e-5),
        "mass inside an element": (0.22, 2.4e-5)}


def test_stiff_pendulum_with_a_tip_mass_follows_the_rigid_compound_pendulum(engine):
    # the four side by side, 1 m apart, in one run: they move independently
    parts = [_tip_parts(STIFF, kind, f"{kind}/", -float(k)) for k, kind in enumerate(TIPS)]
    mech = Mechanism(gravity=(0.0, -9.81), **{key: tuple(v for p in parts for v in p[key]) for key in parts[0]})
    result = simulate(mech, engine, t_end=0.5, step=5e-4)
    exact = {}
    for kind, (distance, bound) in TIPS.items():
        inertia = BEAM_MASS * (0.4**2 / 3 + distance**2) + (1e-3 if kind == "clamped body" else 0.0)
        exact[kind] = _compound_pendulum(result.times, inertia, BEAM_MASS * (0.2 + distance))
        assert np.abs(result[f"{kind}/angle"] - exact[kind]).max() < bound, kind
    slope = result.coordinates[NodeRef("clamped body/beam", 10)][:, 2:]
    # the disc turns with the beam's tip: its angle is the tip slope's direction, kept to Newton's
    # tolerance by an engine with multipliers (measured 1.3e-13 / 4.4e-16 / 0); the slope's elastic turn 2.7e-5
    assert np.abs(result["clamped body/disc_angle"] - np.arctan2(slope[:, 1], slope[:, 0])).max() < 1e-10
    assert np.abs(result["clamped body/disc_angle"] - exact["clamped body"]).max() < 6e-5


# On the ANCF engines generalized-alpha keeps linear momentum but not angular momentum: the drift
# shrinks at second order in the step (measured 1.63e-6 -> 4.14e-7 over 0.25 s at 1 and 0.5 ms on
# both; over 0.5 s 1.9e-8 / 1.7e-8 at 0.1 ms), so the 1e-8 needs 0.05 ms (the full tier).
# The FFR, whose gross rotation is a coordinate, keeps it to Newton's tolerance (3.3e-10, 8.2e-11).
def _spinning_hub(engine, steps, t_end) -> list:
    """The relative drift of the angular momentum of Kane's beam on its hub, spinning at 2 rad/s from
    the start, no torque, no gravity, at each of ``steps`` (s) over 0..``t_end`` (s), Newton to 1e-10
    (at the default 1e-6 the FFR's drift is its Newton error, 1e-6) under the conservative options."""
    mech = dataclasses.replace(HubBeam(torque=0.0).mechanism(), initial_motion=RigidMotion(2.0))
    settings = dict(t_end=t_end, sample=1e-2, velocities=True, newton_tolerance=1e-10,
                    options=get_engine(engine).conservative_options)
    runs = run_cases([Case(mech, engine, dict(settings, step=h)) for h in steps])
    return [float(np.abs(L / L[0] - 1.0).max()) for L in (metrics.angular_momentum(mech, r) for r in runs)]


def test_hub_and_beam_keep_their_angular_momentum_to_second_order(engine):
    coarse, fine = _spinning_hub(engine, (1e-3, 5e-4), 0.25)
    assert coarse < 3.3e-6 and fine < coarse / 3.5, (coarse, fine)


@pytest.mark.slow
def test_hub_and_beam_keep_their_angular_momentum_to_1e_8(engine):
    # at 1 ms or 0.05 ms (measured 1.6e-6 and 4.3e-9 / 4.2e-9 on the ANCF engines, 3.3e-10 at 1 ms on the FFR)
    drifts = _spinning_hub(engine, (1e-3, 5e-5), 0.25)
    assert min(drifts) < 1e-8, drifts


def test_stiff_beam_on_a_hub_follows_the_rigid_rotor(engine):
    stiff = HubBeam(youngs_modulus=7e13)
    result = simulate(stiff, engine, t_end=3.0)    # before the torque's cut-off at 4 s
    beam, r, tau = stiff.beam, stiff.hub_radius, stiff.torque_time_constant
    inertia = stiff.hub_inertia + beam.mass_per_length * ((r + beam.length)**3 - r**3) / 3
    t = result.times
    angle = stiff.torque / inertia * (t**2 / 2 - tau * t + tau**2 * (1 - np.exp(-t / tau)))
    rate = stiff.torque / inertia * (t - tau * (1 - np.exp(-t / tau)))
    assert np.abs(result["hub_angle"] - angle).max() < 5e-5    # of 0.87 rad; measured 2.5e-5 / 1.6e-5 / 1.6e-5
    assert np.abs(result["hub_rate"] - rate).max() < 5e-4      # of 0.8 rad/s; measured 2.4e-4 / 3.6e-5 / 3.6e-5


def test_slider_mass_tending_to_zero_tends_to_the_paper_case(engine):
    specs = [SliderCrank()] + [SliderCrank(slider_mass=m) for m in (1e-3, 1e-4)]
    paper, heavy, light = run_cases([Case(s, engine, dict(t_end=0.6)) for s in specs])
    # linear in the mass: measured ratios 9.85-9.90, the lighter 5.0e-4 rad, 8.4e-5 m, 1.7e-6 m off (0-0.6 s)
    for output, bound in (("crank_angle", 1e-3), ("slider_x", 1.7e-4), ("rod_midpoint_deflection", 3.5e-6)):
        a, b = metrics.max_difference(heavy[output], paper[output]), metrics.max_difference(light[output], paper[output])
        assert 9.0 < a / b < 11.0 and b < bound, (output, a, b)


def test_undamped_mechanism_with_a_rigid_body_keeps_its_energy(engine):
    mech = _with_tip(Pendulum(), "clamped body")
    options = get_engine(engine).conservative_options
    runs = run_cases([Case(mech, engine, dict(t_end=0.5, step=h, sample=1e-2, spectral_radius=1.0, velocities=True,
                                              options=options)) for h in (1e-3, 5e-4)])
    coarse, fine = (metrics.energy_drift(metrics.energies(mech, r)) for r in runs)
    # relative to the largest kinetic energy, without numerical damping: the trapezoidal rule's error,
    # at least second order and not accumulating, as the pendulum's own (tests/test_engine_contract.py);
    # measured 1.89e-5 -> 4.7e-6 on the ANCF engines (1.92e-5 at the default spectral radius over 1 s),
    # 3.7e-5 -> 5.0e-6 on the linear FFR
    assert coarse < 7.5e-5 and fine < 1e-5 and fine < coarse / 3.5, (coarse, fine)


def test_a_free_body_falls(engine):
    # no joint, no initial motion, gravity alone: generalized-alpha integrates a constant
    # acceleration exactly (measured 1.4e-14 / 1.0e-14 / 1.1e-14 m)
    stone = RigidBody("stone", 0.3, 2e-4, position=(1.0, 0.5), angle=0.4)
    mech = Mechanism(beams=(PlacedBeam("post", Beam(0.3, elements=2, **STEEL)),), bodies=(stone,),
                     joints=(Clamp(NodeRef("post", 0)),), gravity=(0.0, -9.81),
                     outputs=(Coordinate("y", BodyPoint("stone", (0.1, 0.0)), axis=1), BodyAngle("angle", "stone")))
    result = simulate(mech, engine, t_end=0.5, sample=1e-2)
    assert np.abs(result["y"] - (0.5 + 0.1 * math.sin(0.4) - 0.5 * 9.81 * result.times**2)).max() < 1e-13
    assert np.all(result["angle"] == 0.4)


def _linkage() -> Mechanism:
    """A rigid crank turned about its pivot by a law (a driven body), a flexible rod pinned to it, a
    slider block pinned to the rod's end on a guide, and a flexible flag clamped to the block."""
    crank = RigidBody("crank", 0.2, 2e-4, position=(0.05, 0.0))
    block = RigidBody("block", 0.3, 1e-4, position=(0.35, 0.0), angle=0.1)
    rod = PlacedBeam("rod", Beam(0.25, 1e-4, 1e-10, 2770.0, 7e10, 4), start=(0.1, 0.0))
    flag = PlacedBeam("flag", Beam(0.15, 2e-5, 1e-12, 2770.0, 7e10, 3),
                      start=(0.35 - 0.02 * math.sin(0.1), 0.02 * math.cos(0.1)), angle=1.0)
    return Mechanism(beams=(rod, flag), bodies=(crank, block), gravity=(0.0, -9.81),
                     joints=(Clamp(BodyPoint("crank", (-0.05, 0.0)), angle=LINKAGE_DRIVE),
                             Pin(BodyPoint("crank", (0.05, 0.0)), NodeRef("rod", 0)),
                             Pin(NodeRef("rod", -1), BodyPoint("block")), Slider(BodyPoint("block"), direction=0.0),
                             ClampToBody(NodeRef("flag", 0), BodyPoint("block", (0.0, 0.02)))),
                     outputs=(BodyAngle("crank_angle", "crank"), AngularVelocity("crank_rate", "crank"),
                              BodyAngle("block_angle", "block")))


#: The crank's drive: 10 rad/s after 0.3 s.
LINKAGE_DRIVE = SpinUp(10.0, 0.3)


def test_joints_of_bodies_hold(engine):
    result = simulate(_linkage(), engine, t_end=0.6, all_nodes=True)
    q, t = result.coordinates, result.times

    def point(body, local):
        frame = q[BodyRef(body)]
        return np.stack([frame[:, 0] + frame[:, 2] * local[0] - frame[:, 3] * local[1],
                         frame[:, 1] + frame[:, 3] * local[0] + frame[:, 2] * local[1]], axis=1)

    root = q[NodeRef("flag", 0)]
    residuals = {"driven angle": result["crank_angle"] - evaluate(LINKAGE_DRIVE, t),
                 "pivot": point("crank", (-0.05, 0.0)), "crank pin": point("crank", (0.05, 0.0)) - q[NodeRef("rod", 0)][:, :2],
                 "block pin": point("block", (0.0, 0.0)) - q[NodeRef("rod", 4)][:, :2],
                 "guide": q[BodyRef("block")][:, 1], "flag root": point("block", (0.0, 0.02)) - root[:, :2],
                 "flag slope": np.unwrap(np.arctan2(root[:, 3], root[:, 2])) - result["block_angle"] - 0.9}
    # kept to round-off and Newton's tolerance (measured below 4.1e-14 m and 2.1e-12 rad on every engine)
    assert all(np.abs(r).max() < 1e-10 for r in residuals.values()), {k: np.abs(r).max() for k, r in residuals.items()}
    if get_engine(engine).axial_deformation:      # the clamp leaves the axial strain free
        assert np.abs(np.hypot(root[:, 2], root[:, 3]) - 1.0).max() > 1e-7
    assert np.abs(result["block_angle"] - 0.1).max() > 1.0                      # the block turns on its pin
    # the rate of a prescribed angle, from generalized-alpha's velocities: measured 5.9e-5 rad/s of 10 on all
    assert np.abs(result["crank_rate"] - evaluate(LINKAGE_DRIVE, t, 1)).max() < 1.2e-4


def test_a_force_at_a_body_point_turns_the_body(engine):
    # a wheel pinned at its centre, a dead force F along -y at its rim point (r, 0): the torque
    # -r F cos(theta) turns with it, J theta'' = -r F cos(theta), a pendulum's equation
    wheel = RigidBody("wheel", 2.0, 0.05, position=(1.0, 0.5))
    mech = Mechanism(beams=(PlacedBeam("post", Beam(0.3, elements=2, **STEEL)),), bodies=(wheel,),
                     joints=(Clamp(NodeRef("post", 0)), PinToGround(BodyPoint("wheel"))),
                     loads=(PointForce(BodyPoint("wheel", (0.2, 0.0)), (0.0, -1.0), Constant(3.0)),),
                     outputs=(BodyAngle("angle", "wheel"),))
    result = simulate(mech, engine, t_end=0.5, sample=1e-2)
    exact = _compound_pendulum(result.times, 0.05, 0.2 * 3.0 / 9.81)
    # measured 1.55e-6 rad on all three (the step's error; it swings to -1.40 rad)
    assert exact.min() < -1.0 and np.abs(result["angle"] - exact).max() < 3e-6, np.abs(result["angle"] - exact).max()
