"""Options of the Exudyn engine (``RunSettings.options`` / ``StaticSettings.options``).

- ``reduced_integration`` (0, 1 or 2, default 0): Exudyn's ``useReducedOrderIntegration``
  of ``ObjectANCFCable2D`` (Gauss 5/3 points, 4/2, or Lobatto 3 axial + Gauss 2 bending).
- ``linear_solver`` ("sparse" or "dense", default "sparse").
- ``modified_newton`` (bool, default True).
- ``solver`` ("generalized-alpha", default, or one of Exudyn's fixed-step explicit
  methods :data:`EXPLICIT_SOLVERS`, dynamic runs only).  Exudyn's explicit solvers
  cannot keep constraints (they zero constrained coordinates after each step and
  converge to a wrong answer), so under an explicit solver every joint coordinate
  is a stiff linear spring instead (a penalty joint); the penalty adds a model error
  of order (joint force / stiffness) and the step is limited by the stiffest mode.
- ``penalty_stiffness`` (N/m, explicit solvers only, default None: the largest
  element axial stiffness ``E a / l`` of the mechanism).
- ``newton_residual`` ("auto", default, "increment" or "force"; dynamic runs),
  ``jacobian_update`` ("auto", default, "step" or "contraction"; dynamic runs with modified Newton)
  and ``newton_absolute_tolerance`` (default None), the Newton criterion (docs/limits.md, "Newton's
  criterion").  With "increment" (Exudyn's ``newton.residualMode`` 1) Newton converges when the
  norm of its increment (accelerations, m/s^2 and 1/s^2) has dropped by the relative Newton
  tolerance from the step's first increment, or is below the absolute tolerance (default 1e-10).
  With "force" it converges when the residual of the equations of motion has dropped by the
  relative tolerance from its value at the step's start, or its norm is below the absolute
  tolerance (N, default :func:`round_off_tolerance`, at least Exudyn's own 1e-10); on very stiff
  beams that start is dominated by elastic forces, and "converged" runs drift far from the true
  motion.  ``jacobian_update`` "step" evaluates the Jacobian afresh at the start of every step
  (Exudyn's ``modifiedNewtonJacUpdatePerStep``); "contraction" keeps it across steps until Newton
  contracts too slowly (Exudyn's own), which on very stiff beams lets a stale Jacobian's slow
  contraction pass for convergence.  "auto" chooses from the mechanism's axial stiffness
  and the step (:func:`newton_criterion`): Exudyn's own "force" with "contraction" (the cheaper)
  where the largest axial element frequency :func:`axial_frequency` is at most
  :data:`AUTO_FORCE_FREQUENCY` and that frequency times the step lies in
  :data:`AUTO_FORCE_STEP_ANGLE`, else "increment" with "step".  docs/limits.md gives the
  stiffnesses and steps over which the defaults were measured to be right or to fail loudly.
"""
from __future__ import annotations

from ...model import checks
from ...model.mechanism import Mechanism

#: The engine's name.
NAME = "exudyn"
_OPTIONS = {"reduced_integration": 0, "linear_solver": "sparse", "modified_newton": True,
            "solver": "generalized-alpha", "penalty_stiffness": None, "newton_absolute_tolerance": None,
            "newton_residual": "auto", "jacobian_update": "auto"}
#: Exudyn's fixed-step explicit solvers accepted by the ``solver`` option.
EXPLICIT_SOLVERS = ("RK44", "RK67", "RK33", "ExplicitMidpoint", "ExplicitEuler")


def engine_options(options: dict) -> dict:
    """The Exudyn options with defaults filled in; unknown names raise BadInput."""
    for key in options:
        checks.one_of("Exudyn engine option", key, tuple(_OPTIONS))
    merged = {**_OPTIONS, **options}
    checks.one_of("reduced_integration", merged["reduced_integration"], (0, 1, 2))
    checks.one_of("linear_solver", merged["linear_solver"], ("sparse", "dense"))
    checks.one_of("modified_newton", merged["modified_newton"], (False, True))
    checks.one_of("solver", merged["solver"], ("generalized-alpha",) + EXPLICIT_SOLVERS)
    checks.one_of("newton_residual", merged["newton_residual"], ("auto", "increment", "force"))
    checks.one_of("jacobian_update", merged["jacobian_update"], ("auto", "step", "contraction"))
    for name in ("penalty_stiffness", "newton_absolute_tolerance"):
        if merged[name] is not None:
            merged[name] = checks.positive(name, merged[name])
    return merged


#: Exudyn's default absolute Newton tolerance (residual norm, N).
EXUDYN_ABSOLUTE_TOLERANCE = 1e-10


def round_off_tolerance(mechanism: Mechanism) -> float:
    """1e-13 times the largest axial stiffness E a (N) of ``mechanism``.

    The elastic forces carry a round-off of about 1e-16 E a; a Newton
    residual a thousand times larger is as converged as it can get.
    """
    return 1e-13 * max(b.beam.axial_stiffness for b in mechanism.beams)


def default_penalty_stiffness(mechanism: Mechanism) -> float:
    """The largest element axial stiffness ``E a / l`` (N/m) of ``mechanism``."""
    return max(b.beam.axial_stiffness / b.beam.element_length for b in mechanism.beams)


#: The largest axial element frequency (rad/s, :func:`axial_frequency`) at which the "auto" Newton
#: criterion may be Exudyn's own ("force" residual, Jacobian kept across steps): on stiffer beams its
#: relative residual passes wrong motions (docs/limits.md, "Newton's criterion").
AUTO_FORCE_FREQUENCY = 3e4
#: The range of the axial element frequency times the step, ``omega h`` (rad), in which "auto" is
#: Exudyn's own criterion: below it the step's error falls under that criterion's Newton error, above
#: it the Jacobian kept across steps is evaluated again so often that the Jacobian at every step costs
#: less (docs/limits.md, "Newton's criterion").
AUTO_FORCE_STEP_ANGLE = (5.0, 25.0)


def axial_frequency(mechanism: Mechanism) -> float:
    """The largest axial element frequency ``sqrt(E / rho) / l`` (rad/s) over the beams of
    ``mechanism`` (``l`` the element length, m): the axial wave's speed over an element's length.
    0 for a mechanism without beams."""
    return max(((b.beam.youngs_modulus / b.beam.density) ** 0.5 / b.beam.element_length
                for b in mechanism.beams), default=0.0)


def newton_criterion(mechanism: Mechanism, step: float, options: dict) -> tuple:
    """``(newton_residual, jacobian_update)`` of a dynamic run of ``mechanism`` at ``step`` (s) with
    the checked engine ``options``, "auto" resolved: "force" and "contraction" where the axial element
    frequency ``omega`` (:func:`axial_frequency`, rad/s) is at most :data:`AUTO_FORCE_FREQUENCY` and
    ``omega * step`` lies in :data:`AUTO_FORCE_STEP_ANGLE`, else "increment" and "step"."""
    omega = axial_frequency(mechanism)
    low, high = AUTO_FORCE_STEP_ANGLE
    soft = omega <= AUTO_FORCE_FREQUENCY and low <= omega * step <= high
    residual = options["newton_residual"]
    update = options["jacobian_update"]
    if residual == "auto":
        residual = "force" if soft else "increment"
    if update == "auto":
        update = "contraction" if soft else "step"
    return residual, update
