"""The linear joints of section 4, eliminated once: ``q = q_ref + T z``.

``q`` holds the absolute coordinates ``[x, y, x', y']`` of every node of every
beam (beam order, then node order), ``z`` the independent coordinates, zero
in the reference configuration; ``z`` also holds the three coordinates of each rigid body
(the displacement of its centre of mass and its rotation, :attr:`CoordinateMap.body_columns`),
which no absolute coordinate uses.  A joint on a rigid body is not linear in them and is
not eliminated here (:mod:`~reference_solver.bodies` keeps it with multipliers).  The joints between beams
are linear in ``q`` (eqs. 25-27):

- :class:`PinToGround`: the node's position is fixed;
- :class:`Clamp`: its position and slope are fixed; a driven clamp's slope
  stays free here, its direction is a rheonomic constraint with a multiplier
  (:mod:`.driven`);
- :class:`Pin`: two nodes share one position (their slopes stay free);
- :class:`Slider`: the position moves only along the guide (its displacement
  along the guide's normal is zero); a driven slider's position stays free
  here and is prescribed by rows with multipliers (:mod:`.driven`).

Nodes pinned together form a position group; the group's position has two,
one (along the common guide) or no free directions.  Every row of ``T`` has
at most one nonzero entry, so ``T`` is stored as a column index and a scale
per absolute coordinate (both 0 for a fixed coordinate).

The independent coordinates come in pairs ``(2k, 2k + 1)``, each a plane
vector: the position of a group or the slope of a node, a body's centre of mass.  A group
that moves along a guide has one coordinate, and a body's rotation is one; each is paired
with a *ghost* coordinate that no absolute coordinate uses.  Pairs let a solver rotate vectors of independent
coordinates node by node (:attr:`CoordinateMap.pair_node`).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .description import BodyPoint, Clamp, ClampToBody, Node, Pin, PinToGround, Problem, Slider
from .failure import InvalidInput

#: Coordinates per node: x, y, x', y'.
NODE_COORDINATES = 4


@dataclass(frozen=True)
class CoordinateMap:
    """``q = reference + T z``; row r of T is ``scale[r]`` at column ``column[r]``.

    - ``reference``: absolute reference coordinates (m, dimensionless slopes), shape (N,).
    - ``column``, ``scale``: the single nonzero of each row of T (0 and 0.0 if fixed).
    - ``size``: number of independent coordinates n (even: pairs, ghosts included).
    - ``pair_node``: for each pair, the global node whose slope turns with it, or -1
      for a pair that does not turn (a coordinate along a fixed guide, a body's).
    - ``ghost``: bool mask of the ghost coordinates, shape (n,).
    - ``body_columns``: the columns of each rigid body's ``(x, y, angle)`` in ``z``, shape (bodies, 3).
    - ``body_reference``: each body's reference ``(x, y, angle)`` (m, rad), shape (bodies, 3).
    """

    reference: np.ndarray
    column: np.ndarray
    scale: np.ndarray
    size: int
    pair_node: np.ndarray
    ghost: np.ndarray
    body_columns: np.ndarray
    body_reference: np.ndarray

    def rows(self, indices) -> np.ndarray:
        """The rows ``indices`` of T as a dense array, shape ``(len(indices), n)``."""
        indices = np.asarray(indices, dtype=int)
        t = np.zeros((len(indices), self.size))
        t[np.arange(len(indices)), self.column[indices]] = self.scale[indices]
        return t

    def absolute(self, z) -> np.ndarray:
        """Absolute coordinates ``q`` for independent coordinates ``z`` (shape (..., n))."""
        return self.reference + np.asarray(z)[..., self.column] * self.scale

    def permuted(self, pair_order) -> "CoordinateMap":
        """The same map with pair ``pair_order[k]`` renumbered k."""
        pair_order = np.asarray(pair_order)
        order = (2 * pair_order[:, None] + np.arange(2)).ravel()
        new = np.empty(self.size, dtype=int)
        new[order] = np.arange(self.size)
        column = np.where(self.scale != 0.0, new[self.column], 0)
        return CoordinateMap(self.reference, column, self.scale, self.size, self.pair_node[pair_order],
                             self.ghost[order], new[self.body_columns], self.body_reference)


class _Groups:
    """Union-find of global node numbers."""

    def __init__(self, count):
        self.parent = list(range(count))

    def find(self, k):
        while self.parent[k] != k:
            self.parent[k] = self.parent[self.parent[k]]
            k = self.parent[k]
        return k

    def join(self, a, b):
        self.parent[self.find(a)] = self.find(b)


def _free_directions(normals, fixed):
    """Orthonormal free directions (k, 2) of a position group."""
    if fixed:
        return np.zeros((0, 2))
    if not normals:
        return np.eye(2)
    stacked = np.array(normals)
    if np.linalg.matrix_rank(stacked, tol=1e-9) == 2:
        return np.zeros((0, 2))
    n = stacked[0]
    return np.array([[n[1], -n[0]]])


def joins_a_body(joint) -> bool:
    """Whether ``joint`` joins a rigid body (its rows are kept with multipliers, :mod:`reference_solver.bodies`)."""
    if isinstance(joint, ClampToBody):
        return True
    places = (joint.place_a, joint.place_b) if isinstance(joint, Pin) else (joint.place,)
    return any(isinstance(p, BodyPoint) for p in places)


def coordinate_map(problem: Problem) -> CoordinateMap:
    """The map ``q = q_ref + T z`` eliminating the problem's joints between beams.

    Independent coordinates are numbered node by node: a position group when
    its first node comes, then each node's free slope coordinates.
    """
    reference = np.concatenate([b.nodes for b in problem.beams]).ravel()
    count = len(reference) // NODE_COORDINATES
    groups = _Groups(count)
    fixed_position: set[int] = set()
    fixed_slope: set[int] = set()
    normals: dict[int, list] = {}
    for joint in problem.joints:
        if joins_a_body(joint):
            continue
        if isinstance(joint, Pin) and isinstance(joint.place_a, Node) and isinstance(joint.place_b, Node):
            groups.join(joint.place_a.index, joint.place_b.index)
        elif isinstance(joint, (PinToGround, Clamp, Slider)) and isinstance(joint.place, Node):
            node = joint.place.index
            if isinstance(joint, Slider):
                if not joint.driven:   # a driven slider's node is placed by rows with multipliers (.driven)
                    normals.setdefault(node, []).append(joint.normal)
            else:
                fixed_position.add(node)
                if isinstance(joint, Clamp) and not joint.driven:
                    fixed_slope.add(node)
        else:
            raise InvalidInput(f"joints: unsupported joint {joint!r}")
    group_fixed: dict[int, bool] = {}
    group_normals: dict[int, list] = {}
    for node in range(count):
        root = groups.find(node)
        group_fixed[root] = group_fixed.get(root, False) or node in fixed_position
        group_normals.setdefault(root, []).extend(normals.get(node, []))

    column = np.zeros(len(reference), dtype=int)
    scale = np.zeros(len(reference))
    pair_node, ghosts, group_columns = [], [], {}

    def new_pair(node):
        pair_node.append(node)
        return 2 * len(pair_node) - 2

    for node in range(count):
        root = groups.find(node)
        if root not in group_columns:
            directions = _free_directions(group_normals[root], group_fixed[root])
            if len(directions):
                first = new_pair(node if len(directions) == 2 else -1)
                group_columns[root] = [(first + k, d) for k, d in enumerate(directions)]
                if len(directions) == 1:
                    ghosts.append(first + 1)
            else:
                group_columns[root] = []
        for col, direction in group_columns[root]:
            for axis in range(2):
                if direction[axis] != 0.0:
                    column[NODE_COORDINATES * node + axis] = col
                    scale[NODE_COORDINATES * node + axis] = direction[axis]
        if node not in fixed_slope:
            first = new_pair(node)
            for k, axis in enumerate((2, 3)):
                column[NODE_COORDINATES * node + axis] = first + k
                scale[NODE_COORDINATES * node + axis] = 1.0
    body_columns = []
    for _ in problem.bodies:   # (x, y) and (angle, ghost): pairs that do not turn
        position, angle = new_pair(-1), new_pair(-1)
        body_columns.append((position, position + 1, angle))
        ghosts.append(angle + 1)
    if not pair_node:
        raise InvalidInput("joints: the mechanism has no free coordinate left")
    size = 2 * len(pair_node)
    ghost = np.zeros(size, dtype=bool)
    ghost[ghosts] = True
    body_reference = np.array([[*b.position, b.angle] for b in problem.bodies]).reshape(-1, 3)
    return CoordinateMap(reference, column, scale, size, np.array(pair_node, dtype=int), ghost,
                         np.array(body_columns, dtype=int).reshape(-1, 3), body_reference)
