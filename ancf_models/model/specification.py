"""The declared interface of a specification: what every model the package runs provides.

A specification describes one problem (the paper's ``Pendulum()``, a mechanism read from a
file, a :class:`~ancf_models.model.mechanism.Mechanism` itself) and makes its
:class:`~ancf_models.model.mechanism.Mechanism`.  Every specification is a
:class:`Specification`; the studies, the API and the command line rely on this interface
and never probe a specification for attributes.  :func:`mechanism_of` is the one way from a
specification to its mechanism.
"""
from __future__ import annotations

from typing import TYPE_CHECKING

from ..errors import BadInput
from .values import Value

if TYPE_CHECKING:
    from .mechanism import Mechanism


class Specification(Value):
    """Base of every specification (an immutable value, see :class:`~.values.Value`).

    A subclass implements :meth:`mechanism` and sets, where it has them, ``kind`` (its name in
    the model catalogue, e.g. ``"pendulum"``) and the defaults of a run: ``default_t_end``,
    ``default_step`` and ``default_sample`` (s; None: the run must give the end time, and the
    step and sample interval are the package's defaults).
    """

    #: The specification's name in the model catalogue (``run MODEL``).
    kind = "mechanism"

    @property
    def name(self) -> str:
        """The specification's name: its kind (a subclass may add what tells its variants apart,
        e.g. ``"slider-crank-eq45"``); a named case's specification has the case's name."""
        return self.kind

    @property
    def default_t_end(self) -> float | None:
        """The end time (s) of a run when none is given; None: a run must give one."""
        return None

    @property
    def default_step(self) -> float | None:
        """The time step (s) of a run when none is given; None: the package's default."""
        return None

    @property
    def default_sample(self) -> float | None:
        """The sample interval (s) of a run when none is given; None: the package's default."""
        return None

    def load_path(self) -> tuple[str, float] | None:
        """How a static load path is labelled: ``(label, value)``, the load factors then scaled by
        ``value`` (e.g. the cantilever's ``("load_parameter", P L^2 / EI)``); None: the load factors."""
        return None

    def mechanism(self) -> Mechanism:
        """The specification as a :class:`~ancf_models.model.mechanism.Mechanism`."""
        raise NotImplementedError(f"{type(self).__name__} does not implement Specification.mechanism")


def mechanism_of(spec: Specification) -> Mechanism:
    """The mechanism a specification describes.

    Parameters
    ----------
    spec : Specification
        A model (e.g. ``Pendulum()``), a file's model or a Mechanism (which is its own).

    Returns
    -------
    Mechanism
        The planar mechanism of beams, bodies, joints, loads and outputs.

    Raises
    ------
    BadInput
        (a ValueError) for anything but a :class:`Specification`.
    """
    if not isinstance(spec, Specification):
        raise BadInput(f"spec must be a Mechanism or a model specification, got {type(spec).__name__}")
    return spec.mechanism()
