"""The catalogue of models by name, as the command line's ``run MODEL`` and ``static MODEL`` take them."""
from __future__ import annotations

from ..model import checks
from ..model.specification import Specification
from .classic import FlexiblePendulum, RollUp
from .hub import HubBeam
from .kane import SpinUpBeam
from .paper import Cantilever, Pendulum, SliderCrank

#: Model name (as on the command line) -> specification class, for dynamic runs.
MODELS = {"pendulum": Pendulum, "slider-crank": SliderCrank, "spin-up-beam": SpinUpBeam, "hub-beam": HubBeam,
          "flexible-pendulum": FlexiblePendulum}
#: Model name -> specification class, for static solves.
STATIC_MODELS = {"cantilever": Cantilever, "roll-up": RollUp}


def make_model(name: str, **fields) -> Specification:
    """The specification of a named model, with fields changed from its defaults (the paper's values).

    Parameters
    ----------
    name : str
        One of :data:`MODELS` (``"pendulum"``, ``"slider-crank"``, ...) or of the static models
        (``"cantilever"``, ``"roll-up"``).
    **fields
        Fields of the model's specification to change, e.g. ``elements=20``.

    Returns
    -------
    Specification
        The model's specification.

    Raises
    ------
    BadInput
        (a ValueError) for an unknown name or a bad field value.
    """
    registry = {**MODELS, **STATIC_MODELS}
    checks.one_of("model", name, tuple(registry))
    return registry[name](**fields)
