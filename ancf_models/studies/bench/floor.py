"""The floor beside every time: the arithmetic one time step needs by its engine's formulation.

A run's time per step (s) is set beside the floating-point operations (flops) that its
formulation needs for that step.  The engine counts them
(:meth:`~ancf_models.engines.base.Engine.arithmetic`, conventions in
:mod:`ancf_models.engines.arithmetic`: a multiply-add is two flops, what a run forms once
costs nothing per step, no pivoting) from the sizes of the run's own problem, one
evaluation of each part of a step, with the run's counters; :func:`step_floor` multiplies
them into the flops per step of each of :data:`PARTS`:

- ``residual``: residuals per step (one per Newton iteration) times a residual's flops;
- ``iteration_matrix``: iteration matrices per step times a matrix's flops, plus the
  matrices updated rather than formed (``turns``) times their flops;
- ``solve``: factorisations per step times the LU's flops, plus substitutions per step
  (one per Newton iteration) times theirs.

:func:`attainable_rate` measures the rate (flops/s) at which this machine does dense
arithmetic, so that the floor reads in seconds too (:func:`floor_time`).  The engines'
small matrices and element loops do not reach that rate: a floor time is a lower bound,
not a prediction.  Measured floors and times: docs/performance.md.
"""
from __future__ import annotations

import time

import numpy as np

from ...engines import get_engine
from ...errors import BadInput

#: The parts of a step, in the order they are reported.
PARTS = ("residual", "iteration_matrix", "solve")


def step_floor(result) -> dict | None:
    """The floor of one step of ``result`` (a :class:`~ancf_models.result.Result` of a dynamic run):
    its engine's count (:meth:`~ancf_models.engines.base.Engine.arithmetic`: the sizes and the
    flops of one evaluation of each part), ``per_step`` (its counters over ``result.steps``),
    ``flops`` per step of each of :data:`PARTS` and their ``total``; None if the engine does not
    count its formulation.  ValueError for a run of no step or one its engine's count does not cover."""
    if result.steps < 1:
        raise BadInput(f"the floor is per step; the run took {result.steps} steps")
    counted = get_engine(result.engine).arithmetic(result)
    if counted is None:
        return None
    per_step = {name: value / result.steps for name, value in counted.pop("counters").items()}
    flops = {"residual": per_step["residuals"] * counted["residual"],
             "iteration_matrix": per_step["matrices"] * counted["matrix"] + per_step["turns"] * counted["turn"],
             "solve": per_step["factorisations"] * counted["factorisation"]
             + per_step["substitutions"] * counted["substitution"]}
    return {"engine": result.engine, **counted, "per_step": per_step, "flops": flops, "total": sum(flops.values())}


def attainable_rate(size: int = 64, products: int = 20, rounds: int = 5) -> float:
    """This machine's attainable rate of dense arithmetic (flops/s): the fastest of ``rounds`` batches
    of ``products`` NumPy products of two ``size x size`` matrices (``2 size^3`` flops each).  At 64
    a product is 0.5 Mflop, so NumPy's call overhead is a few per cent of it at most; it is one core's
    rate where the BLAS does not thread products of that size (docs/performance.md)."""
    if size < 1 or products < 1 or rounds < 1:
        raise BadInput(f"size, products and rounds must be >= 1, got {size}, {products}, {rounds}")
    rng = np.random.default_rng(0)
    a, b = rng.standard_normal((size, size)), rng.standard_normal((size, size))
    out = np.empty((size, size))
    best = float("inf")
    for _ in range(rounds):
        start = time.perf_counter()
        for _ in range(products):
            np.dot(a, b, out=out)
        best = min(best, time.perf_counter() - start)
    return 2.0 * size**3 * products / best


def floor_time(flops: float, rate: float) -> float:
    """The time (s) of ``flops`` at ``rate`` (flops/s)."""
    if not rate > 0:
        raise BadInput(f"rate must be positive (flops/s), got {rate!r}")
    return flops / rate
