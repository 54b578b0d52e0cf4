"""Mechanisms in files: :func:`save_model` writes a :class:`~.mechanism.Mechanism` as TOML,
:func:`load_model` reads it back, equal to the original (floats are written with ``repr``,
so they come back bit for bit).

A specification such as ``Pendulum()`` is saved as its mechanism, with its end time, step
and sample interval (``default_t_end`` ... where it has them) in ``[run]``: the file holds
beams, joints and loads, not the specification's fields, so a file's fields are addressed
by key path (``beams.beam.length``), never by the specification's names (``length``).

The layout (SI units: m, kg, s, N, rad; angles counter-clockwise from +x)::

    gravity = [0.0, -9.81]                  # m/s^2; default [0, 0]

    [run]                                   # optional: end time, step, sample interval (s)
    t_end = 1.0

    [beams.crank]                           # one table per beam, in order; the key is its name
    start = [0.0, 0.0]                      # m, default [0, 0]
    angle = 0.0                             # rad, default 0
    length = 0.152                          # and every field of Beam, as in Beam
    area = 7.854e-05
    second_moment_of_area = 4.909e-10
    density = 2770.0
    youngs_modulus = 1000000000.0
    elements = 3

    [bodies.hub]                            # optional: one table per rigid body; the key is its name
    mass = 2.0                              # kg
    inertia = 0.01                          # kg m^2, about the centre of mass
    position = [0.152, 0.0]                 # m, the centre of mass; default [0, 0]
    angle = 0.0                             # rad, default 0

    [[point_masses]]                        # optional: one per point mass
    where = { beam = "crank", index = -1 }  # a node or a point along a beam
    mass = 0.5                              # kg

    [[joints]]                              # one per joint, in order; loads and outputs alike
    type = "Clamp"                          # PinToGround, Clamp, Pin, Slider or ClampToBody
    node = { beam = "crank", index = 0 }    # a node (index -1: the last)
    angle = { type = "SpinUp", final_rate = 6.0, duration = 0.0 }    # a law (optional here)

    [[joints]]
    type = "Pin"
    node_a = { body = "hub", local = [0.0, 0.0] }   # a point of a body, in its frame (m)
    node_b = { beam = "crank", index = -1 }

    [[loads]]
    type = "PointForce"                     # Moment, PointForce or SpringDamper
    node = { beam = "crank", fraction = 0.5 }   # a point along a beam (0: start, 1: end)
    vector = [0.0, -1.0]
    law = { type = "Piecewise", pieces = [{ type = "Constant", value = 1.0 },
            { type = "Constant", value = 0.0 }], breakpoints = [0.7] }   # (on one line)

    [[outputs]]
    type = "ChordAngle"                     # any of ancf_models.model.outputs.OUTPUTS
    name = "crank_angle"
    start = { beam = "crank", index = 0 }
    end = { beam = "crank", index = -1 }

    [initial_motion]                        # optional: a RigidMotion; default at rest
    angular_velocity = 6.0                  # rad/s, as the clamp's law starts

Every joint, load, law and output is a table whose ``type`` names its class and whose other
keys are that class's fields (a field left out takes its default; None is left out).
A bad file raises ValueError with one line: the file, the key path and the problem, e.g.
``m.toml: joints[2].node.beam: no beam named 'rodd'; beams are crank, rod``; it quotes at most
a short part of a bad value.  A file has at most :data:`~.limits.MAX_FILE_BYTES` bytes and
nests arrays and inline tables at most :data:`~.limits.MAX_NESTING` deep (a ``--set`` value too).
"""
from __future__ import annotations

import dataclasses
import os
import tomllib
from collections.abc import Sequence
from dataclasses import MISSING, fields

from ..errors import BadInput
from ..runtime import path_checks
from . import checks
from .bodies import PointMass, RigidBody
from .input_limits import MAX_FILE_BYTES
from .laws import LAWS
from .mechanism import JOINTS, LOADS, Beam, Mechanism, PlacedBeam, RigidMotion
from .nesting import check_nesting
from .outputs import OUTPUTS
from .refs import BeamPoint, BodyPoint, NodeRef
from .specification import Specification, mechanism_of
from .toml_writer import toml_lines

#: The kinds of typed tables: key -> (label, the classes its ``type`` may name).
KINDS = {"joints": ("joint", JOINTS), "loads": ("load", LOADS), "outputs": ("output", OUTPUTS), "law": ("law", LAWS)}
#: The top-level keys of a file, in the order they are written.
TOP_KEYS = ("gravity", "run", "beams", "bodies", "point_masses", "joints", "loads", "outputs", "initial_motion")
#: The keys of ``[run]``: end time, step and sample interval (s), each optional.
RUN_KEYS = ("t_end", "step", "sample")
_PLACEMENT = ("start", "angle")
_PLACE_FIELDS = {"node", "node_a", "node_b", "base", "start", "end", "tip", "point", "where"}
_LAW_FIELDS = {"law", "angle", "position"}
_VECTOR_FIELDS = {"vector", "center", "velocity", "position", "local"}
_INTEGER_FIELDS = {"elements", "modes", "axis", "index"}
_STRING_FIELDS = {"name", "unit", "beam", "body"}
#: The place types by name, as field annotations name them.
_PLACES = {cls.__name__: cls for cls in (NodeRef, BeamPoint, BodyPoint)}
_HEADER = "# A planar mechanism of ANCF beams (ancf_models); SI units, angles in rad.\n"
#: The most characters of a key that an error message shows.
_KEY_SHOWN = 40


class ModelFile(Specification):
    """A mechanism read from a file with its ``[run]`` settings (s, None where the file has none).

    It is a specification (kind ``"file"``): :func:`~ancf_models.simulate` takes it and uses the
    file's end time, step and sample interval unless given others.
    """

    model: Mechanism
    default_t_end: float | None = None
    default_step: float | None = None
    default_sample: float | None = None

    kind = "file"

    def mechanism(self) -> Mechanism:
        """The mechanism the file describes."""
        return self.model


# ---------------------------------------------------------------- writing
def save_model(model: Specification, path: str | os.PathLike, *, t_end: float | None = None,
               step: float | None = None, sample: float | None = None) -> None:
    """Write ``model`` to the TOML file ``path`` (a specification is saved as its mechanism).

    Parameters
    ----------
    model : Specification
        A Mechanism, a specification (e.g. ``Pendulum()``) or a :class:`ModelFile`.
    path : str or os.PathLike
    t_end, step, sample : float, optional
        Written under ``[run]`` (s); by default the model's ``default_t_end``, ``default_step``, ``default_sample``.

    Raises
    ------
    BadInput
        (a ValueError) if the folder is missing or read-only.
    """
    text = model_text(model, t_end=t_end, step=step, sample=sample)
    with open(path_checks.writable_file("path", path), "w", encoding="utf-8") as fh:
        fh.write(text)


def model_text(model: Specification, *, t_end: float | None = None, step: float | None = None,
               sample: float | None = None) -> str:
    """The TOML text :func:`save_model` writes (arguments as there)."""
    mech = mechanism_of(model)
    run = {}
    defaults = (model.default_t_end, model.default_step, model.default_sample)
    for key, value, default in zip(RUN_KEYS, (t_end, step, sample), defaults):
        value = default if value is None else value
        if value is not None:
            run[key] = checks.positive(key, value)
    data = {"gravity": list(mech.gravity), "run": run,
            "beams": {b.name: {"start": list(b.start), "angle": b.angle, **encode(b.beam)} for b in mech.beams},
            "bodies": {b.name: {k: v for k, v in encode(b).items() if k != "name"} for b in mech.bodies},
            "point_masses": [encode(m) for m in mech.point_masses],
            **{key: [encode(item) for item in getattr(mech, key)] for key in ("joints", "loads", "outputs")},
            "initial_motion": encode(mech.initial_motion)}
    return _HEADER + "\n".join(toml_lines({k: v for k, v in data.items() if v})) + "\n"


def encode(value):
    """``value`` as plain TOML data: a dataclass as a dict of its fields (None left out), with its
    class name as ``type`` first for joints, loads, laws and outputs; tuples as lists."""
    if dataclasses.is_dataclass(value):
        typed = isinstance(value, JOINTS + LOADS + OUTPUTS + LAWS)
        return {**({"type": type(value).__name__} if typed else {}),
                **{f.name: encode(getattr(value, f.name)) for f in fields(value) if getattr(value, f.name) is not None}}
    if isinstance(value, (tuple, list)):
        return [encode(v) for v in value]
    return value


# ---------------------------------------------------------------- reading
def load_model(path: str | os.PathLike) -> Mechanism:
    """The mechanism of the TOML file ``path`` (its ``[run]`` settings: :func:`read_model`)."""
    return read_model(path).model


def read_model(path: str | os.PathLike, assignments: Sequence[str] = ()) -> ModelFile:
    """The TOML file ``path`` as a :class:`ModelFile`: its mechanism ``.model`` and ``[run]`` settings.

    Parameters
    ----------
    path : str or os.PathLike
    assignments : sequence of str, default ()
        ``--set`` texts ``"KEY.PATH=VALUE"`` (:func:`assign`) applied to the file's data first.

    Raises
    ------
    BadInput
        (a ValueError) for a bad file: one line beginning with ``path`` and naming the key path.
    OSError
        If the file cannot be read.
    """
    with open(path, "rb") as fh:
        raw = fh.read(MAX_FILE_BYTES + 1)
    if len(raw) > MAX_FILE_BYTES:
        raise BadInput(f"{checks.shown(os.fspath(path), checks.PATH_SHOWN)}: larger than {MAX_FILE_BYTES} bytes, "
                         f"the most a mechanism file may have")
    return parse_model(raw.decode("utf-8", errors="replace"), os.fspath(path), assignments)


def parse_model(text: str, source: str = "<text>", assignments=()) -> ModelFile:
    """A :class:`ModelFile` from TOML ``text``; ``source`` names it in error messages."""
    try:
        check_nesting(text)
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise BadInput(f"{source}: TOML syntax error: {error}") from None
    except ValueError as error:
        raise BadInput(f"{source}: {error}") from None
    try:
        for assignment in assignments:
            assign(data, assignment)
        return decode(data)
    except ValueError as error:
        raise BadInput(f"{source}: {error}") from None


def assign(data: dict, text: str) -> None:
    """Apply one ``--set`` text ``"KEY.PATH=VALUE"`` to the file's ``data``.

    The key path is that of error messages (``beams.rod.youngs_modulus``, ``joints[2].direction``,
    ``gravity[1]``, ``run.t_end``); its last key may be new, and so may a top-level table (``run``,
    ``initial_motion``).  VALUE is read as a TOML value (``1e8``, ``20``, ``[0, -1.62]``,
    ``{ type = "Constant", value = 2.0 }``), else as text (``rod``).
    """
    key_path, sep, value = text.partition("=")
    key_path, value = key_path.strip(), value.strip()
    if not sep or not key_path or not value:
        raise BadInput(f"--set expects KEY.PATH=VALUE, got {checks.shown(text)}")
    steps = _steps(key_path)
    check_nesting(value, f"--set {checks.cut(key_path)}: ")
    try:
        parsed = tomllib.loads(f"v = {value}")
        value = parsed["v"] if len(parsed) == 1 else value
    except tomllib.TOMLDecodeError:
        pass
    node, where = data, ""
    for step, following in zip(steps, steps[1:] + [None]):
        if not isinstance(node, list if isinstance(step, int) else dict):
            raise BadInput(f"--set {checks.cut(key_path)}: {where or 'the file'} is not a "
                             f"{'list' if isinstance(step, int) else 'table'}")
        if isinstance(step, int) and not -len(node) <= step < len(node):
            raise BadInput(f"--set {checks.cut(key_path)}: {where} has {len(node)} entries, no [{step}]")
        if following is None:
            node[step] = value
        elif node is data:
            node = node.setdefault(step, [] if isinstance(following, int) else {})
        elif isinstance(node, dict) and step not in node:
            raise BadInput(f"--set {checks.cut(key_path)}: {where} has no key {checks.shown(step)}; "
                             f"it has {checks.cut(', '.join(map(str, node)))}")
        else:
            node = node[step]
        where = _join(where, step)


def _steps(key_path: str) -> list:
    """``"joints[2].node.beam"`` -> ``["joints", 2, "node", "beam"]``; ValueError if malformed."""
    steps: list[str | int] = []
    for part in key_path.split("."):
        name, *indices = part.split("[")
        if name:
            steps.append(name)
        for index in indices:
            if not index.endswith("]") or not index[:-1].lstrip("-").isdigit():
                raise BadInput(f"--set {checks.cut(key_path)}: a list index is [N], got [{checks.cut(index)}")
            steps.append(int(index[:-1]))
        if not name and (not indices or not steps):
            raise BadInput(f"--set {checks.cut(key_path)}: empty key")
    return steps


def _join(path: str, step) -> str:
    """``path`` extended by a key (``.key``, cut to its first characters when long) or a list
    index (``[n]``)."""
    if isinstance(step, int):
        return f"{path}[{step}]"
    step = checks.cut(str(step), _KEY_SHOWN)
    return f"{path}.{step}" if path else step


def decode(data: dict) -> ModelFile:
    """A :class:`ModelFile` from a file's parsed data; ValueError naming the key path of the problem."""
    _known_keys(data, TOP_KEYS, "", "a mechanism file")
    if "beams" not in data:
        raise BadInput("beams: missing: a mechanism needs at least one [beams.NAME] table")
    beams = _table(data["beams"], "beams")
    if not beams:
        raise BadInput("beams: a mechanism needs at least one [beams.NAME] table")
    placed = tuple(_beam(name, table, _join("beams", name)) for name, table in beams.items())
    bodies = tuple(_body(name, table, _join("bodies", name)) for name, table in _table(data.get("bodies", {}),
                                                                                       "bodies").items())
    reader = _Reader(_build(Mechanism, dict(beams=placed, bodies=bodies), "bodies"))
    masses = tuple(reader.construct(PointMass, table, f"point_masses[{k}]")
                   for k, table in enumerate(_list(data.get("point_masses", []), "point_masses")))
    items = {key: reader.items(data.get(key, []), key) for key in ("joints", "loads", "outputs")}
    names = [o.name for o in items["outputs"]]
    for k, name in enumerate(names):
        if name in names[:k]:
            raise BadInput(f"outputs[{k}].name: another output is called {checks.shown(name)}")
    motion = data.get("initial_motion")
    motion = None if motion is None else reader.construct(RigidMotion, motion, "initial_motion")
    gravity = _vector(data.get("gravity", [0.0, 0.0]), "gravity")
    run = _table(data.get("run", {}), "run")
    _known_keys(run, RUN_KEYS, "run", "[run]")
    try:
        mech = Mechanism(beams=placed, bodies=bodies, point_masses=masses, gravity=gravity, initial_motion=motion,
                         **items)
    except ValueError as error:   # named by its key path where the message does not name it
        named = str(error).startswith(("outputs[", "joints[", "loads[", "redundant joints", "beams", "bodies"))
        raise BadInput(str(error) if named else f"{'initial_motion' if motion is not None else 'joints'}: "
                                                  f"{error}") from None
    return ModelFile(mech, **{f"default_{k}": _build(checks.positive, dict(name=k, value=_number(v, _join("run", k))),
                                                     _join("run", k)) for k, v in run.items()})


def _known_keys(table: dict, allowed, path: str, what: str) -> None:
    """ValueError naming the first key of ``table`` not in ``allowed``."""
    for key in table:
        if key not in allowed:
            raise BadInput(f"{_join(path, key)}: unknown key in {what}; allowed: {', '.join(allowed)}")


def _beam(name: str, table, path: str) -> PlacedBeam:
    """The placed beam ``name`` from its table (``start``, ``angle`` and the Beam fields)."""
    table = _table(table, path)
    _known_keys(table, _PLACEMENT + tuple(f.name for f in fields(Beam)), path, f"beam {checks.shown(name)}")
    beam = _Reader(None).construct(Beam, {k: v for k, v in table.items() if k not in _PLACEMENT}, path)
    return _build(PlacedBeam, dict(name=name, beam=beam,
                                   start=_vector(table.get("start", [0.0, 0.0]), _join(path, "start")),
                                   angle=_number(table.get("angle", 0.0), _join(path, "angle"))), path)


def _body(name: str, table, path: str) -> RigidBody:
    """The rigid body ``name`` from its table (the RigidBody fields but its name)."""
    table = _table(table, path)
    _known_keys(table, tuple(f.name for f in fields(RigidBody) if f.name != "name"), path, f"body {name!r}")
    return _Reader(None).construct(RigidBody, {**table, "name": name}, path)


def _build(cls, kwargs: dict, path: str):
    """``cls(**kwargs)``, its ValueError prefixed with ``path``."""
    try:
        return cls(**kwargs)
    except ValueError as error:
        raise BadInput(f"{path}: {error}") from None


def _table(value, path: str) -> dict:
    """``value`` if it is a table, else ValueError."""
    if not isinstance(value, dict):
        raise BadInput(f"{path}: must be a table, got {checks.shown(value)}")
    return value


def _number(value, path: str) -> float:
    """``value`` as float if it is a number (not a boolean), else ValueError."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise BadInput(f"{path}: must be a number, got {checks.shown(value)}")
    try:
        return float(value)
    except OverflowError:        # an integer beyond the floats
        raise BadInput(f"{path}: must be a number of at most about 1.8e308, got {checks.shown(value)}") from None


def _integer(value, path: str) -> int:
    """``value`` if it is an integer (not a boolean), else ValueError."""
    if isinstance(value, bool) or not isinstance(value, int):
        raise BadInput(f"{path}: must be an integer, got {checks.shown(value)}")
    return value


def _string(value, path: str) -> str:
    """``value`` if it is a string, else ValueError."""
    if not isinstance(value, str):
        raise BadInput(f"{path}: must be a string, got {checks.shown(value)}")
    return value


def _list(value, path: str) -> list:
    """``value`` if it is a list (array), else ValueError."""
    if not isinstance(value, list):
        raise BadInput(f"{path}: must be a list, got {checks.shown(value)}")
    return value


def _vector(value, path: str) -> tuple:
    """``value`` as a pair of floats if it is a list of two numbers, else ValueError."""
    if not isinstance(value, list) or len(value) != 2:
        raise BadInput(f"{path}: must be a pair [x, y] of numbers, got {checks.shown(value)}")
    return tuple(_number(v, f"{path}[{i}]") for i, v in enumerate(value))


class _Reader:
    """Reads tables into the model's dataclasses, checking places against the beams of ``frame``."""

    def __init__(self, frame: Mechanism | None):
        """``frame``: a mechanism of the file's beams alone (None where no place is read)."""
        self._frame = frame

    @property
    def frame(self) -> Mechanism:
        """The mechanism of the file's beams; places are read only where there is one."""
        assert self._frame is not None, "a place read without the file's beams"
        return self._frame

    def items(self, value, key: str) -> tuple:
        """The joints, loads or outputs (``key``) from their list of tables."""
        return tuple(self.typed(table, f"{key}[{k}]", key) for k, table in enumerate(_list(value, key)))

    def typed(self, table, path: str, kind: str):
        """The object a table with a ``type`` key describes, of the classes of ``KINDS[kind]``."""
        label, classes = KINDS[kind]
        table = dict(_table(table, path))
        if "type" not in table:
            raise BadInput(f"{path}: missing key 'type' (the {label} type: {_names(classes)})")
        name = table.pop("type")
        by_name = {cls.__name__: cls for cls in classes}
        if not isinstance(name, str) or name not in by_name:
            raise BadInput(f"{path}.type: unknown {label} type {checks.shown(name)}; one of {_names(classes)}")
        return self.construct(by_name[name], table, path)

    def construct(self, cls, table, path: str):
        """``cls`` from ``table``: every key a field, every field without a default given."""
        table = _table(table, path)
        _known_keys(table, [f.name for f in fields(cls)], path, cls.__name__)
        for f in fields(cls):
            if f.name not in table and f.default is MISSING and f.default_factory is MISSING:
                raise BadInput(f"{_join(path, f.name)}: missing ({cls.__name__} needs "
                                 f"{', '.join(g.name for g in fields(cls) if g.default is MISSING)})")
        kwargs = {f.name: self.value(f, table[f.name], _join(path, f.name)) for f in fields(cls) if f.name in table}
        return _build(cls, kwargs, path)

    def value(self, f, value, path: str):
        """The value of field ``f`` from the file's ``value``."""
        if f.name in _PLACE_FIELDS:
            return self.place(value, path, [cls for name, cls in _PLACES.items() if name in str(f.type)])
        if f.name in _LAW_FIELDS and "Law" in str(f.type):   # a body's angle and position are numbers
            return self.typed(value, path, "law")
        if f.name == "pieces":
            return tuple(self.typed(v, f"{path}[{k}]", "law") for k, v in enumerate(_list(value, path)))
        if f.name == "breakpoints":
            return tuple(_number(v, f"{path}[{k}]") for k, v in enumerate(_list(value, path)))
        reader = (_vector if f.name in _VECTOR_FIELDS else _integer if f.name in _INTEGER_FIELDS
                  else _string if f.name in _STRING_FIELDS else _number)
        return reader(value, path)

    def place(self, value, path: str, allowed):
        """A node ``{ beam, index }``, a point ``{ beam, fraction }`` on a beam or a point
        ``{ body, local }`` of a body of the frame, of the place types ``allowed`` (all when empty)."""
        table = _table(value, path)
        allowed = allowed or list(_PLACES.values())
        cls = (BodyPoint if "body" in table else NodeRef if "index" in table or allowed == [NodeRef]
               else BeamPoint)
        if cls not in allowed:
            forms = {NodeRef: "a node { beam = NAME, index = N }", BeamPoint: "a point { beam = NAME, fraction = F }",
                     BodyPoint: "a body point { body = NAME, local = [X, Y] }"}
            raise BadInput(f"{path}: must be {' or '.join(forms[c] for c in allowed)}")
        place = self.construct(cls, table, path)
        if cls is BodyPoint:
            if place.body not in {b.name for b in self.frame.bodies}:
                raise BadInput(f"{path}.body: no body named {place.body!r}; bodies are "
                                 f"{', '.join(b.name for b in self.frame.bodies) or 'none'}")
            return place
        if place.beam not in {b.name for b in self.frame.beams}:
            raise BadInput(f"{path}.beam: no beam named {checks.shown(place.beam)}; beams are "
                             f"{checks.cut(', '.join(b.name for b in self.frame.beams))}")
        if cls is NodeRef:
            _build(self.frame.node, dict(ref=place), _join(path, "index"))
        return place


def _names(classes) -> str:
    """The classes' names, comma separated."""
    return ", ".join(cls.__name__ for cls in classes)
