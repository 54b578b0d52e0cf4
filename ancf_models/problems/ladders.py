"""The cases the ``converge`` study converges, each with its :class:`Ladder`.

A :class:`Ladder` names mesh factors (every beam's elements multiplied by each)
and steps (halving).  The runs of one engine are the step ladder on the finest
mesh, the mesh ladder at the finest step, and one run more for the cross term
(the second-finest mesh at the second-finest step): see
:mod:`ancf_models.studies.converge.richardson`.  A static case has no step ladder.

Every named case (:data:`~ancf_models.problems.cases.CASES`) under its own name, the
spin-up beam started at constant spin, the very flexible pendulum, the cantilever at several load parameters and
slenderness ratios (against the exact extensible elastica as well), the cantilever rolled up by an
end moment (against its exact circle), and the flexible
four-bar of ``examples/four_bar.toml``.  The ladders were chosen from measured costs and
observed orders (docs/accuracy.md); ``quick`` ladders only exercise the machinery.
"""
from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Callable

import numpy as np

from ..errors import BadInput
from ..model.outputs import Coordinate
from ..model.refs import BeamPoint, NodeRef
from ..model.specification import Specification
from ..model.values import Value
from ..settings import RunSettings
from .cases import case
from .classic import FlexiblePendulum, RollUp, roll_up_exact
from .elastica import tip_displacement
from .kane import SpinUpBeam
from .paper import Cantilever, Pendulum, SliderCrank

#: The four-bar's file, in a source checkout (the study is run from one; its result ships).
FOUR_BAR = Path(__file__).resolve().parents[2] / "examples" / "four_bar.toml"


class Ladder(Value):
    """Mesh factors (increasing, each twice the last) and steps (s, decreasing, each half the
    last; empty for a static case) of a converged solution; ``newton_tolerance`` of its runs.

    ``tolerances`` (optional, decreasing, each a tenth of the last): the relative tolerances of
    the time ladder of an engine with an error-controlled integrator of high order (its
    profile's :attr:`~ancf_models.engines.profile.EngineProfile.adaptive`), which replaces the
    step ladder on that engine; the other engines keep the steps."""

    meshes: tuple
    steps: tuple = ()
    newton_tolerance: float = 1e-8
    tolerances: tuple = ()

    def __post_init__(self):
        meshes, steps = tuple(int(m) for m in self.meshes), tuple(float(h) for h in self.steps)
        tolerances = tuple(float(t) for t in self.tolerances)
        if len(meshes) < 2 or any(b != 2 * a for a, b in zip(meshes, meshes[1:])) or meshes[0] < 1:
            raise BadInput(f"meshes must be at least two factors >= 1, each twice the last, got {self.meshes!r}")
        if steps and (len(steps) < 2 or any(abs(b - a / 2) > 1e-12 * a for a, b in zip(steps, steps[1:]))):
            raise BadInput(f"steps must be at least two, each half the last, got {self.steps!r}")
        if tolerances and (not steps or len(tolerances) < 2 or not 0.0 < tolerances[-1] < tolerances[0] < 1.0
                           or any(abs(b - a / 10) > 1e-9 * a for a, b in zip(tolerances, tolerances[1:]))):
            raise BadInput(f"tolerances must be at least two in (0, 1), each a tenth of the last, beside steps "
                           f"(for the engines without an adaptive integrator), got {self.tolerances!r}")
        object.__setattr__(self, "meshes", meshes)
        object.__setattr__(self, "steps", steps)
        object.__setattr__(self, "tolerances", tolerances)

    @property
    def static(self) -> bool:
        """Whether the ladder has no steps (a static solve)."""
        return not self.steps

    def rungs(self, adaptive: bool = False) -> tuple:
        """The time ladder of an engine: its tolerances where it has an ``adaptive`` integrator and
        the ladder has tolerances, else the steps (s; empty when static)."""
        return self.tolerances if adaptive and self.tolerances else self.steps

    def time_meshes(self, adaptive: bool = False) -> tuple:
        """``(time mesh, cross mesh)``: the mesh factors of an engine's time ladder and of its cross
        run.  With steps: the finest mesh and the second-finest.  With tolerances (an ``adaptive``
        engine) on three meshes or more: the second-finest and the third-finest, a quarter of the
        cost, because an explicit error-controlled integrator's steps only shrink on a finer mesh
        (its stability bounds them there), so its time error does not grow; the cross term measures
        how much it changes from one mesh to the next."""
        if adaptive and self.tolerances and len(self.meshes) >= 3:
            return self.meshes[-2], self.meshes[-3]
        return self.meshes[-1], self.meshes[-2]

    def settings(self, adaptive: bool = False) -> list:
        """``(mesh factor, time rung)`` of every run of an engine, each once: the time ladder
        (:meth:`rungs`) on the time mesh (:meth:`time_meshes`), the mesh ladder at the finest rung
        and the cross run (the cross mesh at the second-finest rung); rung None when static."""
        if self.static:
            return [(m, None) for m in self.meshes]
        rungs = self.rungs(adaptive)
        time_mesh, cross_mesh = self.time_meshes(adaptive)
        runs = [(time_mesh, h) for h in rungs] + [(m, rungs[-1]) for m in self.meshes]
        runs.append((cross_mesh, rungs[-2]))
        return list(dict.fromkeys(runs))


class ConvergeCase(Value):
    """A case to converge: ``spec`` over 0..``t_end`` (s) sampled every ``sample`` s (both
    None for a static case, solved in ``load_steps`` steps), refined along ``ladder``;
    ``quick``: a small ladder that only exercises the machinery; ``exact``: None, or
    ``f(spec, load_values) -> {output: values}``, an exact solution to compare with."""

    name: str
    spec: Specification | Callable[[], Specification]
    ladder: Ladder
    quick: Ladder
    t_end: float | None = None
    sample: float | None = None
    load_steps: int = 10
    exact: Callable | None = None

    def __post_init__(self):
        # every run of both ladders must be a valid run, checked before the first one starts
        for step in () if self.t_end is None else self.ladder.steps + self.quick.steps:
            try:
                RunSettings(t_end=self.t_end, step=step, sample=self.sample)
            except ValueError as error:
                raise BadInput(f"converge case {self.name!r}: {error}") from None

    @property
    def static(self) -> bool:
        """Whether the case is a static load path."""
        return self.t_end is None

    def specification(self) -> Specification:
        """The case's specification (read from its file for the four-bar)."""
        return self.spec() if callable(self.spec) and not isinstance(self.spec, Specification) else self.spec


def _named(name: str, ladder: Ladder, quick: Ladder, sample: float) -> ConvergeCase:
    """The named case ``name`` of the registry, over its own span."""
    named = case(name)
    return ConvergeCase(name, named.spec, ladder, quick, t_end=named.t_end, sample=sample)


def _four_bar() -> Specification:
    """The four-bar of ``examples/four_bar.toml`` (ValueError outside a source checkout)."""
    if not FOUR_BAR.is_file():
        raise BadInput(f"the four-bar case reads {FOUR_BAR}, which only a source checkout has")
    from ..model.mechanism_files import read_model  # deferred: only this case reads a file (tomllib)

    return read_model(FOUR_BAR)


def _positions(spec: Specification, drop: tuple = (), add: tuple = ()) -> Specification:
    """``spec``'s mechanism with outputs any code has, slopes or not: its own outputs but those
    named in ``drop`` (measured from a nodal slope, which a chain of rigid links or a Cosserat rod
    does not have), and the positions ``add`` (m, in the global frame)."""
    mechanism = spec.mechanism()
    kept = tuple(o for o in mechanism.outputs if o.name not in drop)
    return dataclasses.replace(mechanism, outputs=kept + tuple(add))


#: The pendulum's tip in the global frame, the pin at the origin (for ``tip_deflection``, from the slope at the pin).
_TIP = NodeRef("beam", -1)
_PENDULUM_TIP = dict(drop=("tip_deflection",),
                     add=(Coordinate("tip_x", _TIP, axis=0), Coordinate("tip_y", _TIP, axis=1)))
#: The slider-crank's rod mid-point in the global frame (beside its outputs, positions and chords already).
_MIDPOINT = BeamPoint("rod", 0.5)
_ROD_MIDPOINT = dict(add=(Coordinate("rod_midpoint_x", _MIDPOINT, axis=0),
                          Coordinate("rod_midpoint_y", _MIDPOINT, axis=1)))


def elastica(spec: Cantilever, load_values) -> dict:
    """The extensible elastica's tip displacements (m) of ``spec`` at each load parameter of
    ``load_values``: ``{"tip_x_displacement": ..., "tip_y_displacement": ...}``."""
    slenderness = spec.length * math.sqrt(spec.area / spec.second_moment_of_area)
    tips = np.array([tip_displacement(k, slenderness) for k in load_values])
    return {"tip_x_displacement": -tips[:, 0] * spec.length, "tip_y_displacement": -tips[:, 1] * spec.length}


def _cantilever(load_parameter: float, slenderness: float | None = None, newton_tolerance: float = 1e-10
                ) -> ConvergeCase:
    """The cantilever at ``load_parameter`` (P L^2 / EI), of the default section or a square one
    of ``slenderness`` L sqrt(a / I), solved to ``newton_tolerance`` (Exudyn's static Newton stops
    early at 1e-9 on the slender one's finest mesh, 4e-6 m off the elastica, and stalls at 1e-10 on
    the thick one's: docs/accuracy.md)."""
    spec = Cantilever(load_parameter=load_parameter, elements=4)
    name = f"cantilever-k{load_parameter:g}"
    if slenderness is not None:
        side = math.sqrt(12.0) * spec.length / slenderness
        spec = dataclasses.replace(spec, area=side**2, second_moment_of_area=side**4 / 12.0)
        name += f"-slenderness{slenderness:g}"
    return ConvergeCase(name, spec, Ladder((1, 2, 4, 8, 16), newton_tolerance=newton_tolerance), Ladder((1, 2, 4)),
                        load_steps=10, exact=elastica)


#: The relative tolerances of the time ladders on an engine with an adaptive integrator: its error at
#: 1e-7 is 1e-7 of the outputs' peaks or less (docs/accuracy.md), below every mesh ladder's differences.
ADAPTIVE = (1e-6, 1e-7)
#: Those of the quick ladders, which only exercise the machinery.
QUICK_ADAPTIVE = (1e-4, 1e-5)

#: The cases, in the order ``converge`` runs them by default.
CONVERGE = (
    # the reference engine's time ladders in DOP853's tolerance (docs/accuracy.md "Time ladders in tolerances")
    _named("pendulum", Ladder((1, 2, 4, 8, 16), (1e-5, 5e-6, 2.5e-6), tolerances=ADAPTIVE),
           Ladder((1, 2), (1e-3, 5e-4), tolerances=QUICK_ADAPTIVE), 1e-3),
    # eq. 45 over its default span on four meshes, so that a second observed mesh order checks the first
    _named("slider-crank-eq45", Ladder((1, 2, 4, 8), (2e-5, 1e-5, 5e-6)), Ladder((1, 2), (1e-3, 5e-4)), 1e-3),
    # the pendulum's code-neutral outputs (every other named case's outputs are positions and chords already)
    ConvergeCase("pendulum-positions", _positions(Pendulum(), **_PENDULUM_TIP), Ladder((1, 2, 4), (2e-5, 1e-5, 5e-6)),
                 Ladder((1, 2), (1e-3, 5e-4)), t_end=1.0, sample=1e-3),
    ConvergeCase("slider-crank-eq45-positions", _positions(SliderCrank(), **_ROD_MIDPOINT),
                 Ladder((1, 2, 4, 8), (2e-5, 1e-5, 5e-6)), Ladder((1, 2), (1e-3, 5e-4)), t_end=2.0, sample=1e-3),
    ConvergeCase("slider-crank-eq46-positions", _positions(SliderCrank(moment="eq46"), **_ROD_MIDPOINT),
                 Ladder((1, 2, 4, 8), (2e-5, 1e-5, 5e-6), tolerances=ADAPTIVE),
                 Ladder((1, 2), (1e-3, 5e-4), tolerances=QUICK_ADAPTIVE), t_end=2.0, sample=1e-3),
    _named("slider-crank-eq46", Ladder((1, 2, 4, 8), (2e-5, 1e-5, 5e-6), tolerances=ADAPTIVE),
           Ladder((1, 2), (1e-3, 5e-4), tolerances=QUICK_ADAPTIVE), 1e-3),
    _named("spin-up-beam", Ladder((1, 2, 4), (2e-3, 1e-3, 5e-4)), Ladder((1, 2), (1e-2, 5e-3)), 1e-2),
    ConvergeCase("spin-up-beam-constant-spin", SpinUpBeam(spin_up_time=0.0),
                 Ladder((1, 2, 4, 8), (2e-5, 1e-5, 5e-6), tolerances=ADAPTIVE),
                 Ladder((1, 2), (1e-2, 5e-3), tolerances=QUICK_ADAPTIVE), t_end=2.0, sample=1e-2),
    _cantilever(1.0), _cantilever(5.0), _cantilever(10.0), _cantilever(10.0, slenderness=50.0, newton_tolerance=1e-9),
    # the very flexible pendulum of Berzeri & Shabana (problems/classic.py): its tip's global position
    ConvergeCase("flexible-pendulum", FlexiblePendulum(elements=16), Ladder((1, 2, 4, 8), (1e-4, 5e-5, 2.5e-5)),
                 Ladder((1, 2), (1e-3, 5e-4)), t_end=1.0, sample=1e-3),
    # the cantilever rolled up into a full circle by an end moment: exact (problems/classic.py)
    ConvergeCase("roll-up", RollUp(elements=4), Ladder((1, 2, 4, 8, 16), newton_tolerance=1e-10), Ladder((1, 2, 4)),
                 load_steps=10, exact=roll_up_exact),
    ConvergeCase("four-bar", _four_bar, Ladder((1, 2, 4, 8), (2e-5, 1e-5, 5e-6)), Ladder((1, 2), (1e-3, 5e-4)),
                 t_end=1.0, sample=1e-3),
    # with rigid parts (docs/rigid-bodies.md), over their named spans: ladders within about 10 minutes of
    # one core each (both engines, every rung; from the measured cost of one rung).  The slider-crank's
    # steps stop at 25 us: at 10 us the reference engine's Newton stalls at round-off on the coarsest mesh
    # (a correction of 9.4e-15 against a floor of 4.3e-15 at t = 0.09 s)
    _named("pendulum-tip-mass", Ladder((1, 2, 4, 8), (2e-5, 1e-5, 5e-6), tolerances=ADAPTIVE),
           Ladder((1, 2), (1e-3, 5e-4), tolerances=QUICK_ADAPTIVE), 1e-3),
    ConvergeCase("pendulum-tip-mass-positions", _positions(case("pendulum-tip-mass").spec, **_PENDULUM_TIP),
                 Ladder((1, 2, 4), (2e-5, 1e-5, 5e-6)), Ladder((1, 2), (1e-3, 5e-4)), t_end=1.0, sample=1e-3),
    _named("hub-beam", Ladder((1, 2, 4, 8), (2e-3, 1e-3, 5e-4)), Ladder((1, 2), (1e-2, 5e-3)), 1e-2),
    _named("slider-crank-eq45-slider-mass", Ladder((1, 2, 4), (1e-4, 5e-5, 2.5e-5)), Ladder((1, 2), (1e-3, 5e-4)),
           1e-3),
)
#: Their names, in order.
CONVERGE_NAMES = tuple(c.name for c in CONVERGE)


def converge_case(name: str) -> ConvergeCase:
    """The converge case ``name``; ValueError naming the choices otherwise."""
    for c in CONVERGE:
        if c.name == name:
            return c
    raise BadInput(f"case must be one of {', '.join(CONVERGE_NAMES)}, got {name!r}")
