"""Validated ANCF flexible-beam models: the benchmarks of Escalona, Hussien &
Shabana (1998) in Exudyn, cross-checked by an independent NumPy engine.

Quick use::

    from ancf_models import Pendulum, simulate
    result = simulate(Pendulum(), engine="exudyn")
    result["angle"]        # rad, one value per sample of result.times (s)

The top level is :mod:`.api` (``simulate``, ``solve_static``), :mod:`.result`, :mod:`.settings`
and :mod:`.errors`; the packages, bottom floor first (each imports only those below it):
:mod:`.runtime` (signals, progress, files, records, pools), :mod:`.model` (the mechanism
description), :mod:`.problems` (the paper's specifications, named cases, exact solutions),
:mod:`.engines` (the contract, the plain run and the three engines), :mod:`.accuracy`
(converged solutions, estimates, the work-precision table), :mod:`.studies` (validate,
converge, stress, bench), :mod:`.reports` (figures, tables, texts) and :mod:`.cli`; the shipped
data is in ``data/``.  See ``docs/architecture.md``.
"""
from .api import natural_frequencies, simulate, solve_static
from .errors import SimulationError
from .model.laws import Constant, ExponentialRise, Linear, Piecewise, SpinUp
from .model.mechanism import (
    Beam,
    Clamp,
    ClampToBody,
    Mechanism,
    Moment,
    Pin,
    PinToGround,
    PlacedBeam,
    PointForce,
    PointMass,
    RigidBody,
    RigidMotion,
    Slider,
    SpringDamper,
)
from .model.outputs import (
    AngularVelocity,
    AxialDisplacement,
    BodyAngle,
    ChordAngle,
    ChordDeflection,
    Coordinate,
    Displacement,
    SlopeAngle,
    TransverseDeflection,
)
from .model.refs import BeamPoint, BodyPoint, BodyRef, NodeRef
from .model.specification import Specification, mechanism_of
from .problems.catalog import MODELS, make_model
from .problems.kane import SpinUpBeam
from .problems.paper import Cantilever, Pendulum, SliderCrank
from .result import Modes, Result
from .runtime import moved_modules
from .settings import RunSettings, StaticSettings

__all__ = [
    "simulate", "solve_static", "SimulationError", "Constant", "ExponentialRise", "Piecewise",
    "Beam", "BeamPoint", "Clamp", "Mechanism", "Moment", "NodeRef", "Pin", "PinToGround",
    "PlacedBeam", "PointForce", "Slider", "SpringDamper", "ChordAngle", "ChordDeflection",
    "Coordinate", "TransverseDeflection", "Result", "MODELS", "Pendulum", "SliderCrank",
    "make_model", "RunSettings", "StaticSettings", "Linear", "SpinUp", "RigidMotion", "AxialDisplacement",
    "SlopeAngle", "SpinUpBeam", "save_model", "load_model", "read_model", "Cantilever", "Displacement",
    "Specification", "mechanism_of", "RigidBody", "PointMass", "ClampToBody", "BodyPoint", "BodyRef", "BodyAngle",
    "AngularVelocity", "natural_frequencies", "Modes",
]

#: The old names of the modules that moved (``ancf_models.estimate``, ...) still import, with a warning.
moved_modules.install()


def __getattr__(name):
    """The mechanism-file functions of :mod:`.model.mechanism_files`, imported when first used."""
    if name in ("load_model", "read_model", "save_model"):
        from .model import mechanism_files  # deferred: a run reads no file (tomllib; tests/test_cli.py)

        return getattr(mechanism_files, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
