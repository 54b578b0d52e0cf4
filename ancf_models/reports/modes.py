"""Pictures of natural modes: the first mode shapes of a mechanism, and a Campbell diagram.

:func:`draw_modes` draws each of the first modes on its own panel: the configuration
linearised about (grey) and, over it, the configuration moved along the mode's shape,
each beam drawn with the shape functions of eq. 2 (:func:`~.shapes.beam_curves`).  A
shape is scaled to a largest nodal displacement of 1 m (:class:`~ancf_models.result.Modes`);
the drawing scales it to :data:`SHAPE_SCALE` of the mechanism's size.  :func:`draw_campbell`
draws the frequencies of modes computed at several spin rates against the spin rate, with
the lines of once and twice the spin rate (where a mode meets one, a load turning with the
hub excites it).
"""
from __future__ import annotations

import math

import numpy as np

from ..errors import BadInput
from ..model.specification import mechanism_of
from ..runtime.atomic import save_figure
from .figures import PALETTE, WIDTH, legend_outside, plt, styled
from .shapes import beam_curves

#: The largest displacement of a drawn mode, over the mechanism's largest extent.
SHAPE_SCALE = 0.15


def _moved(modes, k: int, scale: float) -> dict:
    """NodeRef -> ``[[configuration], [configuration + scale * shape k]]`` (two "samples")."""
    return {ref: np.stack([modes.configuration[ref], modes.configuration[ref] + scale * modes.shapes[ref][k]])
            for ref in modes.shapes}


@styled
def draw_modes(modes, path, count: int = 4) -> None:
    """Draw the first ``count`` (at least 1; at most the modes there are) of ``modes`` (a
    :class:`~ancf_models.result.Modes`), one panel each, side by side, and save the figure to ``path``
    (PNG): each panel titled with the mode's number, kind and frequency (Hz)."""
    if not (isinstance(count, int) and count >= 1):
        raise BadInput(f"count must be an integer >= 1 (modes drawn), got {count!r}")
    count = min(count, len(modes.omega))
    mechanism = mechanism_of(modes.run["specification"])
    still = beam_curves(mechanism, {ref: c[None] for ref, c in modes.configuration.items()}, 0)
    points = np.concatenate(still)
    extent = float(max(np.ptp(points, axis=0).max(), 1e-9))
    scale = SHAPE_SCALE * extent
    fig, axes = plt.subplots(1, count, figsize=(WIDTH, 0.42 * WIDTH if count > 1 else 0.6 * WIDTH),
                             layout="constrained", squeeze=False)
    for k, ax in enumerate(axes[0]):
        for curve in still:
            ax.plot(curve[:, 0], curve[:, 1], color="0.65", lw=1.0)
        for curve in beam_curves(mechanism, _moved(modes, k, scale), 1):
            ax.plot(curve[:, 0], curve[:, 1], color=PALETTE[0], lw=1.6)
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_title(f"mode {k + 1}: {modes.kinds[k]}\n{modes.hertz[k]:.4g} Hz")
        ax.set_xlabel("x (m)")
        if k == 0:
            ax.set_ylabel("y (m)")
    legend_outside(fig, axes[0], handles=[
        plt.Line2D([], [], color="0.65", lw=1.0, label=f"configuration linearised about ({modes.about})"),
        plt.Line2D([], [], color=PALETTE[0], lw=1.6, label=f"mode shape, largest displacement drawn {scale:.2g} m")])
    fig.suptitle(f"natural modes, engine {modes.engine}")
    save_figure(fig, path)


@styled
def draw_campbell(spins, frequencies, path, engine: str, title: str = "") -> None:
    """The Campbell diagram: ``frequencies`` (Hz, shape (spins, modes): each mode's frequency in the
    spinning frame at each spin rate of ``spins``, rad/s) against the spin rate, with the lines of
    once and twice the spin rate (in Hz, ``n spin / (2 pi)``); saved to ``path`` (PNG)."""
    spins, frequencies = np.asarray(spins, dtype=float), np.asarray(frequencies, dtype=float)
    if spins.ndim != 1 or len(spins) < 2 or frequencies.shape[0] != len(spins):
        raise BadInput(f"spins must be at least two rates with a row of frequencies each, got {spins.shape} "
                       f"and {frequencies.shape}")
    fig, ax = plt.subplots(figsize=(WIDTH, 0.55 * WIDTH), layout="constrained")
    for k in range(frequencies.shape[1]):
        ax.plot(spins, frequencies[:, k], color=PALETTE[k % len(PALETTE)], marker="o", ms=3,
                label=f"mode {k + 1}")
    for n, style in ((1, "--"), (2, ":")):
        ax.plot(spins, n * spins / (2 * math.pi), color="0.4", ls=style, lw=1.0, label=f"{n} x spin rate")
    ax.set_xlabel("spin rate (rad/s)")
    ax.set_ylabel("frequency in the spinning frame (Hz)")
    ax.set_ylim(bottom=0.0)
    legend_outside(fig, [ax])
    fig.suptitle(title or f"Campbell diagram, engine {engine}")
    save_figure(fig, path)
