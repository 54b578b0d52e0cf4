"""Validated ANCF flexible-beam models: the benchmarks of Escalona, Hussien &
Shabana (1998) in Exudyn, cross-checked by an independent NumPy engine.

Quick use::

    from ancf_models import Pendulum, simulate
    result = simulate(Pendulum(), engine="exudyn")
    result["angle"]        # rad, one value per sample of result.times (s)
"""
from .api import simulate, solve_static
from .errors import SimulationError
from .laws import Constant, ExponentialRise, Piecewise
from .mechanism import (Beam, BeamPoint, Clamp, Mechanism, Moment, NodeRef, Pin, PinToGround,
                        PlacedBeam, PointForce, Slider, SpringDamper)
from .outputs import ChordAngle, ChordDeflection, Coordinate, TransverseDeflection
from .result import Result
from .scenarios import MODELS, Pendulum, SliderCrank, make_model
from .settings import RunSettings, StaticSettings

__all__ = [
    "simulate", "solve_static", "SimulationError", "Constant", "ExponentialRise", "Piecewise",
    "Beam", "BeamPoint", "Clamp", "Mechanism", "Moment", "NodeRef", "Pin", "PinToGround",
    "PlacedBeam", "PointForce", "Slider", "SpringDamper", "ChordAngle", "ChordDeflection",
    "Coordinate", "TransverseDeflection", "Result", "MODELS", "Pendulum", "SliderCrank",
    "make_model", "RunSettings", "StaticSettings",
]
