"""Pictures of the motion: the mechanism's beams drawn as the curves of eq. 2.

:func:`beam_curves` evaluates each beam between its nodes with the shape
functions of eq. 2 (not straight segments), optionally with the elastic part of
the deformation magnified relative to the beam's chord frame;
:func:`draw_shapes` draws several instants on one picture (stroboscopic,
coloured by time) and :func:`animate` writes a GIF.  Both need the coordinates
of every node (``simulate(..., all_nodes=True)``).
"""
from __future__ import annotations

import math

import numpy as np

from ..model.kinematics import point_position
from ..model.refs import NodeRef
from .figures import plt
from .files import atomic_path, save_figure

#: Points drawn per element.
POINTS = 12
#: Frames per second of playback of an animation.
FRAMES_PER_SECOND = 25


def _turn(vectors: np.ndarray, angle) -> np.ndarray:
    """Plane vectors (..., 2) turned by ``angle`` (rad)."""
    c, s = np.cos(angle), np.sin(angle)
    return np.stack([c * vectors[..., 0] - s * vectors[..., 1], s * vectors[..., 0] + c * vectors[..., 1]], axis=-1)


def beam_curves(mechanism, coordinates: dict, sample: int, magnify: float = 1.0) -> list:
    """The centre line of every beam at sample index ``sample``: a list of (points, 2) arrays (m).

    ``coordinates``: NodeRef -> ``[x, y, x', y']`` per sample, every node.  With
    ``magnify`` K the drawn point is ``rigid + K (actual - rigid)``, ``rigid`` the
    undeformed beam moved onto its current chord (its first node and the direction
    from its first to its last node): the elastic part of the deformation magnified.
    """
    curves = []
    xi = np.linspace(0.0, 1.0, POINTS + 1)
    for placed in mechanism.beams:
        beam = placed.beam
        nodes = np.array([coordinates[NodeRef(placed.name, i)][sample] for i in range(beam.elements + 1)])
        points = np.concatenate([point_position(nodes[k], nodes[k + 1], xi[:, None], beam.element_length)
                                 for k in range(beam.elements)])
        if magnify != 1.0:
            reference = placed.reference_nodes()
            arc = np.concatenate([(k + xi) * beam.element_length for k in range(beam.elements)])
            chord, reference_chord = nodes[-1, :2] - nodes[0, :2], reference[-1, :2] - reference[0, :2]
            turn = math.atan2(chord[1], chord[0]) - math.atan2(reference_chord[1], reference_chord[0])
            along = np.stack([np.cos(placed.angle) * arc, np.sin(placed.angle) * arc], axis=1)
            rigid = nodes[0, :2] + _turn(along, turn)
            points = rigid + magnify * (points - rigid)
        curves.append(points)
    return curves


def _frames(result, instants: int) -> np.ndarray:
    """Sample indices of ``instants`` instants evenly spread over the run, first and last included."""
    return np.unique(np.round(np.linspace(0, len(result.times) - 1, max(2, instants))).astype(int))


def _limits(mechanism, result, frames, magnify):
    """Axis limits (x0, x1, y0, y1) holding every drawn curve of ``frames``, with a margin."""
    points = np.concatenate([c for k in frames for c in beam_curves(mechanism, result.coordinates, k, magnify)])
    low, high = points.min(axis=0), points.max(axis=0)
    margin = 0.05 * max(high - low) + 1e-9
    return low[0] - margin, high[0] + margin, low[1] - margin, high[1] + margin


def _label(ax, result, magnify: float, title: str) -> None:
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(True, alpha=0.3)
    ax.set_title(title + f" ({result.engine}" + (f", elastic deformation x {magnify:g})" if magnify != 1.0 else ")"))


def draw_shapes(mechanism, result, path, instants: int = 9, magnify: float = 1.0, title: str = "") -> None:
    """The mechanism at ``instants`` instants of ``result`` on one picture to ``path`` (PNG),
    each beam as its curve of eq. 2, coloured by time, ``magnify`` as in :func:`beam_curves`."""
    frames = _frames(result, instants)
    fig, ax = plt.subplots(figsize=(7.0, 5.5))
    colours = plt.cm.viridis(np.linspace(0.0, 1.0, len(frames)))
    for colour, k in zip(colours, frames):
        for n, curve in enumerate(beam_curves(mechanism, result.coordinates, k, magnify)):
            ax.plot(curve[:, 0], curve[:, 1], color=colour, lw=1.6,
                    label=f"t = {result.times[k]:.3g} s" if n == 0 else None)
    x0, x1, y0, y1 = _limits(mechanism, result, frames, magnify)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    _label(ax, result, magnify, title or "configurations")
    ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    save_figure(fig, path)


def animate(mechanism, result, path, speed: float = 1.0, magnify: float = 1.0, title: str = "") -> int:
    """An animated GIF of ``result`` to ``path``: about :data:`FRAMES_PER_SECOND` frames per second
    of playback, ``speed`` simulated seconds per second of playback, fixed axes, a time label;
    written atomically.  Returns the number of frames."""
    from matplotlib.animation import FuncAnimation, PillowWriter

    if not (speed > 0 and math.isfinite(speed)):
        raise ValueError(f"--speed must be a finite number > 0, got {speed!r}")
    duration = (result.times[-1] - result.times[0]) / speed
    frames = _frames(result, int(round(duration * FRAMES_PER_SECOND)) + 1)
    fig, ax = plt.subplots(figsize=(6.0, 4.8))
    x0, x1, y0, y1 = _limits(mechanism, result, frames, magnify)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    _label(ax, result, magnify, title or "motion")
    lines = [ax.plot([], [], lw=2.0)[0] for _ in mechanism.beams]
    clock = ax.text(0.02, 0.95, "", transform=ax.transAxes)

    def draw(k):
        for line, curve in zip(lines, beam_curves(mechanism, result.coordinates, k, magnify)):
            line.set_data(curve[:, 0], curve[:, 1])
        clock.set_text(f"t = {result.times[k]:.3f} s")
        return lines + [clock]

    movie = FuncAnimation(fig, draw, frames=frames, blit=False)
    try:
        with atomic_path(path, "--animate") as tmp:
            movie.save(tmp, writer=PillowWriter(fps=FRAMES_PER_SECOND))
    finally:
        plt.close(fig)
    return len(frames)
