"""Pictures of the motion: the mechanism's beams drawn as the curves of eq. 2, its rigid
bodies as shapes, its point masses as dots.

:func:`beam_curves` evaluates each beam between its nodes with the shape
functions of eq. 2 (not straight segments), optionally with the elastic part of
the deformation magnified relative to the beam's chord frame; :func:`body_outlines`
draws each rigid body as the circle of its radius of gyration with a radius along its
x axis (which shows it turn) and a spoke to each point a joint or a load uses;
:func:`draw_shapes` draws several instants on one picture (stroboscopic,
coloured by time, with a colour bar) and :func:`animate` writes a GIF; both draw
the joints (:func:`draw_joints`: ground pins, clamps, sliders on their guides, pins)
and need the coordinates of every node and body (``simulate(..., all_nodes=True)``).
"""
from __future__ import annotations

import math
from typing import Any

import matplotlib
import numpy as np
from matplotlib.animation import FuncAnimation, PillowWriter
from matplotlib.colors import BoundaryNorm, ListedColormap
from matplotlib.lines import Line2D
from matplotlib.path import Path
from matplotlib.transforms import Bbox

from ..errors import BadInput
from ..model.bodies import frame_point
from ..model.joints import Clamp, ClampToBody, Pin, PinToGround, Slider, joined
from ..model.kinematics import point_position
from ..model.mechanism import loaded
from ..model.outputs import point_history
from ..model.refs import BodyPoint, BodyRef, NodeRef
from ..runtime.atomic import atomic_path, save_figure
from .figures import PALETTE, SMALLEST_FONT, TIME_COLOURS, WIDTH, legend_outside, plt, styled, text_extent, title_of

#: Points drawn per element.
POINTS = 12
#: Frames per second of playback of an animation.
FRAMES_PER_SECOND = 25
#: Points on a body's outline.
OUTLINE_POINTS = 48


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


def body_outlines(mechanism, coordinates: dict, sample: int) -> list:
    """Every rigid body at sample index ``sample`` as one polyline (points, 2) (m): from its centre out
    along its x axis, round the circle of radius :attr:`~ancf_models.model.bodies.RigidBody.radius`
    (its radius of gyration) and back, then out to each point of it a joint or a load uses and back.
    ``coordinates``: BodyRef -> frames ``[x, y, cos, sin]`` per sample."""
    used: dict[str, list] = {b.name: [] for b in mechanism.bodies}
    for place in [p for j in mechanism.joints for p in joined(j)] + [p for ld in mechanism.loads for p in loaded(ld)]:
        if isinstance(place, BodyPoint) and place.local not in used[place.body]:
            used[place.body].append(place.local)
    outlines = []
    turn = np.linspace(0.0, 2.0 * math.pi, OUTLINE_POINTS + 1)
    for body in mechanism.bodies:
        frame = coordinates[BodyRef(body.name)][sample]
        r = body.radius
        local = [(0.0, 0.0)] + [(r * math.cos(a), r * math.sin(a)) for a in turn] + [(0.0, 0.0)]
        for point in used[body.name]:
            local += [tuple(point), (0.0, 0.0)]
        outlines.append(frame_point(frame, np.array(local).T))
    return outlines


def point_masses(mechanism, coordinates: dict, sample: int) -> np.ndarray:
    """Positions (m) of the mechanism's point masses at sample index ``sample``, shape (masses, 2)."""
    return np.array([point_history(mechanism, m.where, coordinates)[sample] for m in mechanism.point_masses]
                    ).reshape(-1, 2)


def _parts(mechanism, coordinates: dict, sample: int, magnify: float) -> list:
    """The beams' curves, then the bodies' outlines, at sample index ``sample``."""
    return beam_curves(mechanism, coordinates, sample, magnify) + body_outlines(mechanism, coordinates, sample)


def _frames(result, instants: int) -> np.ndarray:
    """Sample indices of ``instants`` instants evenly spread over the run, first and last included."""
    return np.unique(np.round(np.linspace(0, len(result.times) - 1, max(2, instants))).astype(int))


def _limits(mechanism, result, frames, magnify):
    """Axis limits (x0, x1, y0, y1) holding every drawn curve of ``frames``, with a margin."""
    points = np.concatenate([c for k in frames for c in _parts(mechanism, result.coordinates, k, magnify)])
    low, high = points.min(axis=0), points.max(axis=0)
    margin = 0.08 * max(high - low) + 1e-9   # room for the instants' time labels
    return low[0] - margin, high[0] + margin, low[1] - margin, high[1] + margin


def _figure(limits, width: float):
    """A figure ``width`` inches wide whose one panel fits ``limits`` at equal scale (constrained layout),
    with room for a colour bar beside it and a title and a legend around it."""
    x0, x1, y0, y1 = limits
    height = min(max((width - 1.6) * (y1 - y0) / (x1 - x0) + 1.6, 3.0), 1.1 * width)
    fig, ax = plt.subplots(figsize=(width, height), layout="constrained")
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    return fig, ax


def _label(ax, result, magnify: float, title: str) -> None:
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(True)
    ax.set_title(title_of(title) + f" ({result.engine}"
                 + (f", elastic deformation x {magnify:g})" if magnify != 1.0 else ")"))


#: How each kind of joint is drawn: matplotlib marker keywords (a ground pin is a pin on a support).
_TRIANGLE = Path([(0.0, 0.0), (-0.6, -1.0), (0.6, -1.0), (0.0, 0.0)], closed=True)   # apex at the pin
_SUPPORT = dict(marker=_TRIANGLE, ms=18, mfc="0.75", mec="k", mew=0.8, ls="none", zorder=4)
_PIN = dict(marker="o", ms=5, mfc="white", mec="k", mew=0.9, ls="none", zorder=5)
_CLAMP = dict(marker="s", ms=8, mfc="k", mec="k", ls="none", zorder=5)
_BODY_CLAMP = dict(marker="s", ms=4, mew=0.6, mec="k", ls="none", zorder=5)
_HUB = dict(marker="o", ms=9, mfc="k", mec="k", ls="none", zorder=5)
_SLIDER = dict(marker="s", ms=7, mfc="white", mew=1.2, ls="none", zorder=5)
#: A slider's guide: a light band beneath the mechanism, which a configuration on it shows on.
_GUIDE = dict(color="0.86", lw=5.0, ls="-", solid_capstyle="butt", zorder=1)
#: A rigid body's and a point mass's entries in a legend.
_BODY_KEY: dict[str, Any] = dict(marker="o", ms=9, mfc="none", mec="0.3", mew=1.0, ls="none")
_MASS_KEY: dict[str, Any] = dict(marker="o", ms=5, mfc="0.3", mec="0.3", ls="none")


def draw_joints(ax, mechanism, coordinates: dict, frames, colours=None) -> None:
    """Draw the joints of ``mechanism`` on ``ax``: ground pins on a support, clamps as black squares
    (a driven clamp as a black hub), sliders as their guide (a light band) and a block at the slider's
    place in each of the instants ``frames`` (sample indices of ``coordinates``, coloured by ``colours``;
    none on a body, whose outline is the slider), pins between beams and bodies as small open circles,
    beams clamped to bodies as small squares in the instants' colours.  A joint's place is a node or a
    body point.  The symbols are labelled once, for a legend."""
    colours = ["k"] * len(frames) if colours is None else colours
    seen = set()

    def once(kind: str):
        if kind in seen:
            return None
        seen.add(kind)
        return kind

    for joint in mechanism.joints:
        if isinstance(joint, PinToGround):
            x, y = mechanism.position(joint.node)
            ax.plot([x], [y], **_SUPPORT, label=once("ground pin"))
            ax.plot([x], [y], **_PIN)
        elif isinstance(joint, Clamp):
            x, y = mechanism.position(joint.node)
            ax.plot([x], [y], **(_HUB if joint.driven else _CLAMP),
                    label=once("driven clamp (hub)" if joint.driven else "clamp"))
        elif isinstance(joint, Slider):
            x, y = mechanism.position(joint.node)
            reach = 4.0 * sum(b.beam.length for b in mechanism.beams)
            tx, ty = joint.tangent
            ax.plot([x - reach * tx, x + reach * tx], [y - reach * ty, y + reach * ty], **_GUIDE,
                    label=once("slider guide"))
            if isinstance(joint.node, BodyPoint):   # a slider of mass: its body's outline
                continue
            track = point_history(mechanism, joint.node, coordinates)
            for k, colour in zip(frames, colours):
                ax.plot([track[k, 0]], [track[k, 1]], **_SLIDER, mec=colour, label=once("slider"))
        elif isinstance(joint, Pin):
            track = point_history(mechanism, joined(joint)[0], coordinates)
            ax.plot(track[frames, 0], track[frames, 1], **_PIN, label=once("pin"))
        elif isinstance(joint, ClampToBody):
            track = point_history(mechanism, joint.node, coordinates)
            for k, colour in zip(frames, colours):
                ax.plot([track[k, 0]], [track[k, 1]], **_BODY_CLAMP, mfc=colour, label=once("beam clamped to a body"))


def _keys(ax, mechanism) -> list:
    """The legend's entries of ``ax`` (its joints', :func:`draw_joints`), then the rigid bodies' (a slider's
    body named so) and the point masses'."""
    handles = [h for h, label in zip(*ax.get_legend_handles_labels()) if label]
    sliding = {j.node.body for j in mechanism.joints if isinstance(j, Slider) and isinstance(j.node, BodyPoint)}
    if mechanism.bodies:
        label = "slider (rigid body)" if {b.name for b in mechanism.bodies} <= sliding else \
            "rigid body (its radius of gyration)"
        handles.append(Line2D([], [], **_BODY_KEY, label=label))
    if mechanism.point_masses:
        handles.append(Line2D([], [], **_MASS_KEY, label="point mass"))
    return handles


def _spread_point(points: np.ndarray) -> int:
    """The index of the point of ``points`` (instants, points, 2) whose places at the instants spread
    farthest (the diagonal of the box round them; the last of equals, a beam's free end)."""
    spread = np.linalg.norm(np.ptp(points, axis=0), axis=-1)
    return int(len(spread) - 1 - np.argmax(spread[::-1] >= spread.max() * (1 - 1e-9)))


def _marker_boxes(ax) -> list:
    """The display boxes (pixels) of every marker drawn on ``ax``: joints, sliders' blocks, point masses."""
    half = 0.5 * ax.figure.dpi / 72.0
    boxes = []
    for line in ax.lines:
        marker = line.get_marker()
        if isinstance(marker, str) and marker in ("None", "none", "", " "):
            continue
        size = half * line.get_markersize()
        points = ax.transData.transform(np.column_stack([line.get_xdata(), line.get_ydata()]))
        boxes += [Bbox.from_extents(x - size, y - size, x + size, y + size) for x, y in points]
    return boxes


def _time_labels(ax, mechanism, result, frames, colours, magnify) -> None:
    """Write each instant's time beside the point of the beams whose places at the instants lie farthest
    apart (:func:`_spread_point`), each label where it overlaps no other label and no marker
    (:func:`_marker_boxes`) and stays in the panel (tried at growing distances round the point, a leader
    line from the farther ones); an instant without such a place is told by the colour bar alone."""
    points = np.array([np.concatenate(beam_curves(mechanism, result.coordinates, k, magnify)) for k in frames])
    if not len(points[0]):
        return
    track = points[:, _spread_point(points)]
    centre = track.mean(axis=0)
    fig = ax.figure
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    panel = ax.get_window_extent(renderer)
    mark = 4.0 * fig.dpi / 72.0   # the labelled places themselves stay readable: 4 pt round each
    taken = [Bbox.from_extents(*(xy - mark), *(xy + mark)) for xy in ax.transData.transform(track)]
    taken += _marker_boxes(ax)
    for k, colour, place in zip(frames, colours, track):
        away = ax.transData.transform(place) - ax.transData.transform(centre)
        away = away / (np.linalg.norm(away) or 1.0) if np.linalg.norm(away) > 1e-9 else np.array([0.0, 1.0])
        ink = 0.7 * np.asarray(matplotlib.colors.to_rgb(colour))     # darker: a light colour reads on white
        for radius, turn in ((r, t) for r in (10, 18, 28, 40, 54, 70, 90)
                             for t in (0, 30, -30, 60, -60, 90, -90, 120, -120, 150, -150, 180)):
            c, s = math.cos(math.radians(turn)), math.sin(math.radians(turn))
            offset = radius * np.array([c * away[0] - s * away[1], s * away[0] + c * away[1]])
            label = ax.annotate(_instant(result, k), place, xytext=tuple(offset), textcoords="offset points",
                                color=ink, ha="center", va="center", fontsize=SMALLEST_FONT, zorder=6,
                                bbox=dict(boxstyle="square,pad=0.05", fc="white", ec="none", alpha=0.9),
                                arrowprops=dict(arrowstyle="-", color=ink, lw=0.6, shrinkA=1, shrinkB=1)
                                if radius > 10 else None)
            label.set_in_layout(False)
            box = text_extent(label, renderer)   # the text's, not its leader line's
            if (panel.x0 <= box.x0 and box.x1 <= panel.x1 and panel.y0 <= box.y0 and box.y1 <= panel.y1
                    and not any(box.overlaps(other) for other in taken)):
                taken.append(box)
                break
            label.remove()


@styled
def _instant(result, k: int) -> str:
    """Sample ``k``'s label: ``0.25 s`` of a run, ``turns 0.3`` of a load path (its ``time_label``)."""
    if result.step:
        return f"{result.times[k]:.3g} s"
    return f"{result.time_label.replace('_', ' ')} {result.times[k]:.3g}"


def draw_shapes(mechanism, result, path, instants: int = 9, magnify: float = 1.0, title: str = "") -> None:
    """The mechanism at ``instants`` instants of ``result`` on one picture to ``path`` (PNG): each beam
    as its curve of eq. 2 (``magnify`` as in :func:`beam_curves`), each body as its outline
    (:func:`body_outlines`), each point mass as a dot, coloured by time (:data:`~.figures.TIME_COLOURS`,
    neighbours apart; a colour bar, s), its joints drawn (:func:`draw_joints`), a legend beneath, and
    each instant's time beside the beams where it can be read (:func:`_time_labels`)."""
    frames = _frames(result, instants)
    limits = _limits(mechanism, result, frames, magnify)
    fig, ax = _figure(limits, WIDTH)
    colours = [TIME_COLOURS[i % len(TIME_COLOURS)] for i in range(len(frames))]
    beams = len(mechanism.beams)
    for colour, k in zip(colours, frames):
        for n, curve in enumerate(_parts(mechanism, result.coordinates, k, magnify)):
            ax.plot(curve[:, 0], curve[:, 1], color=colour, lw=1.6 if n < beams else 1.0, zorder=3)
        dots = point_masses(mechanism, result.coordinates, k)
        ax.plot(dots[:, 0], dots[:, 1], "o", color=colour, ms=5, zorder=4)
    draw_joints(ax, mechanism, result.coordinates, frames, colours)
    _label(ax, result, magnify, title or "configurations")
    times = result.times[frames]
    edges = np.concatenate([[times[0]], 0.5 * (times[1:] + times[:-1]), [times[-1]]])
    edges[0], edges[-1] = times[0] - 0.5 * (edges[1] - times[0]), times[-1] + 0.5 * (times[-1] - edges[-2])
    bar = fig.colorbar(plt.cm.ScalarMappable(BoundaryNorm(edges, len(frames)), ListedColormap(colours)), ax=ax,
                       ticks=times, shrink=0.9, pad=0.02)
    bar.ax.set_yticklabels([f"{t:.3g}" for t in times])
    bar.set_label("time (s)" if result.step else result.time_label.replace("_", " "))
    legend_outside(fig, [ax], handles=_keys(ax, mechanism))
    _time_labels(ax, mechanism, result, frames, colours, magnify)
    save_figure(fig, path)


@styled
def animate(mechanism, result, path, speed: float = 1.0, magnify: float = 1.0, title: str = "") -> int:
    """An animated GIF of ``result`` to ``path``: about :data:`FRAMES_PER_SECOND` frames per second
    of playback, ``speed`` simulated seconds per second of playback, fixed axes, each beam in a colour of
    its own named in the legend beneath, the joints drawn (:func:`draw_joints`, the sliders at the current
    instant), a time label; written atomically.  Returns the number of frames."""
    if not (speed > 0 and math.isfinite(speed)):
        raise BadInput(f"--speed must be a finite number > 0, got {speed!r}")
    duration = (result.times[-1] - result.times[0]) / speed
    frames = _frames(result, int(round(duration * FRAMES_PER_SECOND)) + 1)
    fig, ax = _figure(_limits(mechanism, result, frames, magnify), 6.0)
    _label(ax, result, magnify, title or "motion")
    lines = [ax.plot([], [], lw=2.0, zorder=3, color=PALETTE[k % len(PALETTE)], label=f"beam {placed.name}")[0]
             for k, placed in enumerate(mechanism.beams)] + [
        ax.plot([], [], lw=1.2, color="0.3", zorder=3)[0] for _ in mechanism.bodies]
    dots = ax.plot([], [], "o", color="0.1", ms=6, zorder=4)[0]
    clock = ax.text(0.02, 0.95, "", transform=ax.transAxes, va="top")
    fixed = len(ax.lines)
    draw_joints(ax, mechanism, result.coordinates, frames[:1])
    legend_outside(fig, [ax], handles=_keys(ax, mechanism))
    fig.canvas.draw()
    fig.set_layout_engine("none")   # laid out once: the axes do not move between frames

    def draw(k):
        for line, curve in zip(lines, _parts(mechanism, result.coordinates, k, magnify)):
            line.set_data(curve[:, 0], curve[:, 1])
        positions = point_masses(mechanism, result.coordinates, k)
        dots.set_data(positions[:, 0], positions[:, 1])
        for extra in list(ax.lines)[fixed:]:
            extra.remove()
        draw_joints(ax, mechanism, result.coordinates, [k])
        clock.set_text(f"t = {result.times[k]:.3f} s")
        return lines + [dots, clock]

    movie = FuncAnimation(fig, draw, frames=frames, blit=False)
    try:
        with atomic_path(path, "--animate") as tmp:
            movie.save(tmp, writer=PillowWriter(fps=FRAMES_PER_SECOND))
    finally:
        plt.close(fig)
    return len(frames)
