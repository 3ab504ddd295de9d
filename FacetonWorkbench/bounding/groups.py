"""Faceton groups and group-tree bounding: section 5.2 of the paper, made precise.

A scene is a tree: a :class:`Group` holds facetons and groups, and names one faceton of
its subtree as its *kernel* (the handle the user moves it by). :func:`bound_group` bounds
the tree bottom-up and returns the same :class:`~.mesh.Mesh` as the plain kernel, every
face still owned by a faceton.

The paper calls its group algorithm exploratory. Every decision this implementation
takes is listed here; the tests in ``tests/unit/groups`` pin each one down.

Decisions
---------
G1. **Region and tolerances of the whole tree.** The scene box, the ground and the
    tolerances (``eps``, ``merge``, distance quantum) are computed once, exactly as the
    plain kernel computes them, from *all* facetons of the tree, and every group of the
    tree is bounded inside that same region. A subgroup is therefore not influenced by how
    big its own point cloud is.
G2. **Leaves.** A group whose children are all facetons is bounded with the plain kernel
    (5.1) inside the tree's region. A root that is such a group gives exactly
    ``bound_plain`` of its facetons.
G3. **Units.** In a group with group children, each child group's mesh is one *unit*.
    The group's own (loose) facetons are bounded together with the plain kernel and form
    one more unit, the *loose unit*: a loose faceton is a group of one whose kernel is
    itself, so the loose unit's kernels are all its facetons. (Bounding each loose faceton
    as its own unit would let a plane pass through a plane whenever their current polygons
    only partly overlap, which is not 5.1 and not what a user of plain facetons expects.)
G4. **Pair order.** The distance of two units is the smallest distance between a kernel
    point of one and a kernel point of the other (a group has one kernel point, the loose
    unit has all its points); for two single facetons this is 5.1's distance. It is the
    point the user sees and moves, and it does not depend on the meshes, which themselves
    depend on the order (the closest points of two touching meshes would be 0 for every
    touching pair). Pairs are processed closest first; distances are compared in units of
    the kernel's quantum and ties are broken by the units' geometric rank (the lowest rank,
    by point and normal, of their kernel facetons), never by input order.
G5. **Pair of meshes: segmentation.** Every face of one unit is intersected with every
    face of the other whose bounding box it meets. Two non-parallel faces meet along the
    *intersection* ``S``: the stretch of their planes' common line inside both faces
    (positive length required). A face is split along the full line of ``S`` (not only along
    ``S``), but only the pieces that ``S`` enters are split, so every piece stays convex and
    a face is not chopped by lines that never touch it. A piece edge lying on the line is a
    *barrier* when it lies within ``S``; the part of a cut beyond the end of ``S`` is an
    ordinary edge (a vertex is put at every end of ``S`` on the cut edges, so an edge lies
    within one ``S`` or outside all). Cuts of one face by one plane (several faces of the
    partner faceton, or coplanar facetons such as the ceilings of a row of rooms) make one
    line, and a barrier on it belongs to all of its intersections. A face's cuts are made
    in a fixed geometric order (by the midpoint of S), except that on the side opposite
    passive components (G6a) the cuts with their faces come after the others, unless one
    of the others lies on the same plane (one line, one group): a beam's faces are split by
    the walls of its own room first, then by those of rooms it passes far away. Parallel
    faces of two units do not intersect; coplanar ones that overlap are in *contact* (G5a).
G5a. **Coplanar contact.** Two faces of the two units on one plane (normals parallel, either
    way; offsets within ``merge``) whose polygons overlap over more than a sliver (area
    above ``merge`` times perimeter) are in contact. After the splitting of G5, each face
    in contact is also split along the lines of the partner face's edges where they run
    through it (mostly these are cuts already: a pillar's sides cut the wall along the
    pillar's back edges; not where the partner's edge is a seam, or the planes are more
    than ``eps`` apart), so that the overlap is made of whole pieces on both sides: a piece
    lying wholly (within ``merge``) inside the partner face is a *contact piece*.
    **Contact pieces are dropped from both units**, whatever the flood: the coincident
    overlap is where the two units touch, and a surface there would be inside the other.
    The contact wins over G6: a contact piece is dropped even when it holds a faceton's
    point (a pillar placed over a wall's point takes that strip of the wall).
    For the flood, contact pieces are ordinary pieces (they may be seeds: the pillar's
    kernel point lies in its back face) but for the edges next to them, which are made
    what they would be if the *inner* unit were moved off the plane by a vanishing
    distance, toward the side it lies on, the *outer* one staying (then the coincident
    faces are dropped):
    (a) *Sides and roles.* Each unit lies on one side of the plane next to its face (the
        faces sharing an edge with it vote for the side of their farthest vertex, with the
        edge's length; a tie makes no contact). The outer unit is the one whose mesh, as
        it came to the group, is closed when only one is (a room; a preset alone is open),
        else the one whose mesh as it came has the larger bounding box (ties: the unit of
        lower rank). On one side (a pillar against a wall: both lie in the room) the
        inner unit moves into the outer one; on opposite sides (two rooms sharing a wall)
        the units move apart.
    (b) An edge between a contact piece and another piece of its faceton stops being a
        barrier of the intersections whose partner face no longer meets the moved plane:
        on the outer unit, a partner face reaching only the side the inner unit moves to
        (the pillar's sides, which cut the wall along the pillar's back edges); on the
        inner unit, a partner face not reaching that side. A partner face crossing the
        plane (a beam's bottom passing behind the wall) still cuts it.
    (c) A fold between a contact piece and a piece p of another faceton, lying within an
        intersection S of p's face with a partner face coplanar with the contact piece,
        becomes a barrier of S, and the contact piece touches S (G6 arrival), when the
        moved partner cuts p just beside the fold: on the outer unit when p reaches the
        side the inner unit moves to (the roof, cut by the pillar's back along the roof's
        edge with the wall), on the inner unit when p reaches the other side (a beam's
        bottom, of the pillar's own group, passing behind the wall). So the pillar's back
        is closed at the roof (it no longer goes up through it), the floor and roof do not
        keep the pillar's footprint through the wall's contact strip, and the pillar's
        group does not flood out behind the wall over its back face.
    A pair with a contact is flooded in full (no passive components).
    Why: a feature flush against a wall, in a corner, or lying on a wall or ceiling gives
    one closed shell, the wall notched and the feature without its back, wherever it
    sits, in either tree order. Partial overlap: only the overlap goes, the rest of each
    face is what G5-G8 give (a pillar with a top below the ceiling leaves the wall above
    it; a pillar sticking out through the next wall keeps its inside part; two room groups
    sharing part of a wall open into each other there; two box groups side by side, or
    stacked, lose their touching faces too). Not covered: two open features (presets: a
    pillar alone is an open tube) touching each other, each then trimmed by a third unit in
    its own pair (two touching pillars in a room: the floor under their union is enclosed
    by neither alone and stays); a feature
    wider than the room, whose G6 region is its contact face (the room is left open
    there); features crossing each other as separate units, as without contact.
G6. **Propagation.** Each unit floods its pieces from its *seeds*: the piece of each kernel
    faceton that holds the kernel's point (or is nearest to it). A unit whose mesh has
    connected components without a kernel seeds each of them with the faceton of that
    component nearest to the kernel point (ties by rank), so a group made of two separate
    boxes keeps both. The flood crosses ordinary edges freely; inside the region bounded
    by barriers it is instantaneous. A unit *arrives* at an intersection when it floods a
    piece that touches ``S`` (an edge of the piece overlaps ``S``, cut or original edge).
    At a barrier the front pauses and is queued with its geodesic distance from the
    kernel. The front with the smallest distance is taken next: if the other unit has
    arrived at that intersection, the intersection is *closed* and the front stops;
    otherwise it is *open* and the flood goes on beyond it (instantly again, queuing new
    fronts). When the queue is empty, the pieces not reached are dropped.
    Contact pieces are flooded but never kept (G5a).
G6a. **Components left whole.** A connected component of a unit's mesh (over all edges)
    that keeps every piece, at none of whose intersections the other unit arrived, and with
    no face in contact (G5a) with the other unit, is left as it was, unsplit: nothing of the other unit meets it, so its cuts are not an
    edge of anything (a beam reaching across the scene box passes through the walls of
    rooms far from its own; they are not chopped by it, as G5 alone would). Since such a
    result is known in advance for the *passive* components (those whose box holds no
    kernel point of the other unit, on the side with more faces) as long as the other unit
    never arrives at one of their intersections, they are left out of the splitting and
    the flood altogether; if the other unit does arrive at one, the pair is done again in
    full. Their cuts, last on the other side (G5), are left out there too: they could only
    split pieces that the flood drops, unless a plane of theirs comes within ``merge`` of a
    piece that it keeps, which is checked after the flood (then the pair is done again in
    full). A faceton of a loose unit with faces in a passive and another component (its
    seed is then a matter of distances) and pairs in contact (G5a) take no shortcut.
    Consequence: two meshes crossing once (an X) where both kernels' regions reach the
    crossing give an L (both trimmed), as two plain facetons would; a crossing only one
    side reaches is passed through. Only the connected components of a unit that some
    intersection touches take part; the others are seeded and would be kept whole anyway.
G7. **Geodesic distance** is approximated on the dual graph: from the seed point to the
    seed piece's centroid, then centroid -> shared-edge midpoint -> centroid; a front's
    distance is its piece's distance plus the way from the centroid to the barrier edge's
    midpoint; a component seeded as in G6 starts at the straight distance from the kernel
    point. Fronts are compared in quanta, ties broken by the barrier midpoint (lexicographic)
    and then the unit's rank.
G8. **Contacts along existing edges.** Cuts through a face make barriers, and so do
    *seams*: existing edges between two faces of one faceton (left by an earlier pair's cut)
    lying within ``S``, since they are a cut through that faceton's surface. A fold between
    two different facetons lying on the other's face (a pillar's bottom on the floor) does
    not stop the flood; the edge still counts for arriving (G6), so a floor under a pillar
    that stands on the ground closes around it. (Next to a contact piece a fold may be a
    barrier, G5a (c).)
G9. **Assembly of a group's mesh.** The trimmed units are put together: vertices closer
    than ``merge`` fused, vertices lying on another face's edge along an intersection line
    inserted (T-junctions), coplanar pieces of one faceton that share an edge used by no
    other face merged back while their union is convex (every corner turning left and every
    vertex inside every edge's line, within ``merge``), windings made consistent and closed
    shells turned outwards. Faces stay convex; a faceton may own several faces when what is
    left of it is not convex.

Figure 12 of the paper (meshes that intersect many times) is reproduced in the tests: the
result is what G6 says, not what a user may want; see ``docs/groups.md``.
"""

from __future__ import annotations

import gc
import heapq
from bisect import bisect_left, bisect_right
import math
import time
from collections import defaultdict
from contextlib import contextmanager
from itertools import accumulate, chain, compress, filterfalse
from operator import gt
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence

import numpy as np

from . import kernel as K
from .assemble import assemble_sets
from .faceton import Faceton
from .mesh import Mesh
from .spatial import clusters, triu_pairs
from .transform import Pose, check_rotation

BOX_SOURCE = ""

# Passive faces (G6a, _passive_faces): a speed-up that never changes a result; False
# splits and floods them like the others (the tests compare both).
PASSIVE = True


# -- small-vector helpers (pure Python: the polygons have 3 to ~12 vertices, and per-call
# numpy overhead would dominate)
def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _norm(a):
    return math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])


def _bbox(pts):
    xs, ys, zs = zip(*pts)
    return ((min(xs), min(ys), min(zs)), (max(xs), max(ys), max(zs)))


def _centroid(pts):
    """Mean of the points, summed in order from 0 (as ``sum`` does on Python 3.11)."""
    s0 = s1 = s2 = 0.0
    for p0, p1, p2 in pts:
        s0 += p0
        s1 += p1
        s2 += p2
    m = len(pts)
    return (s0 / m, s1 / m, s2 / m)


def _inward(pts, n):
    """Per edge k of a convex polygon: (p_k, unit in-plane normal pointing inside)."""
    return list(_edge_normals(pts, n, _centroid(pts)))


def _edge_normals(pts, n, c):
    """:func:`_inward`'s pairs one edge at a time (``c``: the polygon's centroid), for the
    tests that may stop at the first edge: a zero-length edge has none."""
    c0, c1, c2 = c
    n0, n1, n2 = n
    for p, q in zip(pts, pts[1:] + pts[:1]):
        p0, p1, p2 = p
        e0, e1, e2 = q[0] - p0, q[1] - p1, q[2] - p2
        w0, w1, w2 = n1 * e2 - n2 * e1, n2 * e0 - n0 * e2, n0 * e1 - n1 * e0  # n x (q - p)
        ln = math.sqrt(w0 * w0 + w1 * w1 + w2 * w2)
        if ln == 0.0:
            continue
        if w0 * (c0 - p0) + w1 * (c1 - p1) + w2 * (c2 - p2) < 0:
            ln = -ln
        yield p, (w0 / ln, w1 / ln, w2 / ln)


# ------------------------------------------------------------------------------------------
# the tree
# ------------------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class Group:
    """A node of the scene tree: ``children`` are :class:`Faceton` and :class:`Group`.

    ``kernel`` names a faceton of the subtree (at any depth): the group's handle, where its
    propagation starts (module docstring, G6). Only the root may have no kernel (the root
    is never a unit of a larger group). ``preset`` carries, for predefined groups, the
    generator's kind and parameters (see :mod:`.presets`); the kernel ignores it.

    Construction validates: names non-empty strings, unique across every faceton and group
    of the subtree (each item is in at most one group), kernel a faceton of the subtree.
    """

    name: str
    children: tuple = ()
    kernel: Optional[str] = None
    preset: Optional[dict] = field(default=None, compare=False)

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"group name must be a non-empty string, got {self.name!r}")
        kids = tuple(self.children)
        for i, c in enumerate(kids):
            if not isinstance(c, (Faceton, Group)):
                raise ValueError(f"group {self.name!r}: child {i} is not a Faceton or Group: {c!r}")
        object.__setattr__(self, "children", kids)
        seen: Dict[str, str] = {self.name: "group"}
        for node in self._walk():
            if node is self:
                continue
            kind = "group" if isinstance(node, Group) else "faceton"
            if node.name in seen:
                raise ValueError(f"group {self.name!r}: name {node.name!r} is used twice "
                                 f"({seen[node.name]} and {kind}); each item belongs to one group")
            seen[node.name] = kind
        if self.kernel is not None:
            if not isinstance(self.kernel, str):
                raise ValueError(f"group {self.name!r}: kernel must be a faceton name, got {self.kernel!r}")
            if seen.get(self.kernel) != "faceton":
                what = "is a group" if seen.get(self.kernel) == "group" else "is not in the group"
                raise ValueError(f"group {self.name!r}: kernel {self.kernel!r} {what}")

    # -- queries --------------------------------------------------------------------------
    def _walk(self):
        stack = [self]
        while stack:
            node = stack.pop()
            yield node
            if isinstance(node, Group):
                stack.extend(reversed(node.children))

    def facetons(self) -> List[Faceton]:
        """All facetons of the subtree, depth first."""
        return [n for n in self._walk() if isinstance(n, Faceton)]

    def groups(self) -> List["Group"]:
        """This group and all groups below it, depth first."""
        return [n for n in self._walk() if isinstance(n, Group)]

    def find(self, name: str):
        """The faceton or group called ``name`` in the subtree; KeyError if there is none."""
        for n in self._walk():
            if n.name == name:
                return n
        raise KeyError(f"group {self.name!r} has no member {name!r}")

    def kernel_faceton(self) -> Faceton:
        if self.kernel is None:
            raise ValueError(f"group {self.name!r}: has no kernel")
        return self.find(self.kernel)

    @property
    def is_leaf(self) -> bool:
        """True when every child is a faceton (bounded with the plain kernel)."""
        return all(isinstance(c, Faceton) for c in self.children)

    def depth(self) -> int:
        return 1 + max((c.depth() for c in self.children if isinstance(c, Group)), default=0)

    # -- editing (groups are values: every edit returns a new tree) -----------------------
    def transformed(self, motion: Pose, about: Optional[Sequence[float]] = None) -> "Group":
        """The group moved as one rigid body: rotated by ``motion.rotation`` about ``about``
        (default: the kernel's point, the handle the user holds), then translated by
        ``motion.position``. Names, kernel and preset data are kept."""
        if about is None:
            about = self.kernel_faceton().point
        m = motion.about(about)
        return _map_facetons(self, lambda f: Faceton(f.name, m.point(f.point), m.direction(f.normal)))

    def moved(self, translation=(0.0, 0.0, 0.0), rotation=None) -> "Group":
        """Shorthand for :meth:`transformed` with a translation and a 3x3 rotation matrix."""
        R = np.eye(3) if rotation is None else check_rotation(rotation)
        return self.transformed(Pose(translation, R))

    def without(self, name: str) -> "Group":
        """The tree with member ``name`` deleted; deleting a group deletes all its members.

        Deleting the kernel faceton of a group that stays raises ValueError (delete the
        group, or give it another kernel first); deleting the group itself is not possible
        from inside it."""
        if name == self.name:
            raise ValueError(f"group {self.name!r}: cannot delete itself")
        self.find(name)  # KeyError when absent

        def rec(g: Group) -> Group:
            kids = []
            for c in g.children:
                if c.name == name:
                    continue
                kids.append(rec(c) if isinstance(c, Group) else c)
            if g.kernel == name or (g.kernel is not None and not _contains(kids, g.kernel)):
                raise ValueError(f"group {g.name!r}: deleting {name!r} would delete its kernel "
                                 f"{g.kernel!r}; delete the group or choose another kernel")
            return Group(g.name, tuple(kids), g.kernel, g.preset)

        return rec(self)

    def with_child(self, child, into: Optional[str] = None) -> "Group":
        """The tree with ``child`` (a faceton or group) added to group ``into`` (default:
        this group)."""
        target = self.name if into is None else into

        def rec(g: Group) -> Group:
            kids = [rec(c) if isinstance(c, Group) else c for c in g.children]
            if g.name == target:
                kids.append(child)
            return Group(g.name, tuple(kids), g.kernel, g.preset)

        if not isinstance(self.find(target), Group):
            raise ValueError(f"group {self.name!r}: {target!r} is a faceton, not a group")
        return rec(self)


def _contains(children, name) -> bool:
    for c in children:
        if c.name == name:
            return True
        if isinstance(c, Group) and _contains(c.children, name):
            return True
    return False


def _map_facetons(g: Group, fn) -> Group:
    kids = tuple(_map_facetons(c, fn) if isinstance(c, Group) else fn(c) for c in g.children)
    return Group(g.name, kids, g.kernel, g.preset)


# ------------------------------------------------------------------------------------------
# context shared by the whole tree (G1)
# ------------------------------------------------------------------------------------------
def _row_ids(A: np.ndarray) -> np.ndarray:
    """Per row of ``A``, the index of its value among the distinct rows in lexicographic
    order: ``np.unique(A, axis=0, return_inverse=True)[1]``, by one lexsort (np.unique
    sorts the rows as records, several times slower). Rows compare as numbers there and
    here (0.0 equals -0.0), so the ids are the same."""
    order = np.lexsort(A.T[::-1])
    S = A.take(order, 0)
    ids = np.zeros(len(A), dtype=np.int64)
    ids[order[1:]] = np.cumsum((S[1:] != S[:-1]).any(axis=1))
    return ids


class _Context:
    def __init__(self, root: Group, ground: float, margin, facetons=None):
        """``facetons``: ``root.facetons()`` when the caller has it (one walk of the tree)."""
        fs = root.facetons() if facetons is None else facetons
        self.setup = K.Setup(fs, ground, margin)  # the plain kernel's region and tolerances
        s = self.setup
        self.ground = s.ground
        self.names = s.names
        self.index = {n: i for i, n in enumerate(s.names)}
        self.P, self.N, self.D = s.P, s.N, s.D
        self.rank = s.rank
        self.eps, self.merge, self.quantum = s.eps, s.merge, s.quantum
        self.Pt = [tuple(x) for x in self.P.tolist()]  # points and normals as tuples
        self.Nt = [tuple(x) for x in self.N.tolist()]
        # facetons on one plane (normal and offset equal bit for bit) share a plane id
        self.plane_id = _row_ids(np.concatenate([self.N, self.D[:, None]], axis=1))
        self.nplanes = int(self.plane_id.max()) + 1 if len(self.plane_id) else 0
        self.plane_of = self.plane_id.tolist()  # (the same ids as Python ints, for loops)
        self.stats = defaultdict(float)
        self._plane_keys = None

    def plane_keys(self):
        """Per faceton, computed once for the tree: the key of its plane (normal to 1e-9,
        offset in units of ``merge``; coplanar cutting facetons share their cut vertices),
        its normal as a tuple (``Nt``) and its offset as a float."""
        if self._plane_keys is None:
            keys = np.concatenate([np.rint(self.N * 1e9), np.rint(self.D / self.merge)[:, None]], axis=1)
            keys = keys.astype(np.int64)
            self._plane_keys = ([tuple(r) for r in keys.tolist()], self.Nt, self.D.tolist())
            # the same keys as small integers (equal keys, equal codes), for array work
            self._plane_codes = _row_ids(keys)
        return self._plane_keys

    def plane_codes(self) -> np.ndarray:
        """Per faceton, its plane's key (:meth:`plane_keys`) as a small integer."""
        self.plane_keys()
        return self._plane_codes

    def leaf_setup(self, facetons):
        """A kernel Setup for a subset, with the tree's region and tolerances."""
        return K.Setup(facetons, self.ground, None, region=self.setup)


def _plain_in_region(ctx: _Context, facetons: List[Faceton]) -> Mesh:
    """The plain kernel (5.1) on ``facetons`` inside the tree's region (G1, G2), through
    the kernel's ``bound_setup`` hook (the loop and assembly for a prepared Setup)."""
    return K.bound_setup(ctx.leaf_setup(facetons))


def _plain_batch(ctx: _Context, sets: List[List[Faceton]]) -> List[Mesh]:
    """:func:`_plain_in_region` for many disjoint sets at once (the leaves of a tree).

    One Setup (the tree's rows of all the sets' facetons), one set of initial polygons and
    one pair loop for all sets, with pairs only inside each set; then one assembly for all
    sets. The sets do not interact, and the pairs of each set are processed in its own
    order (distance, then geometric rank: the global rank orders a set's facetons as its
    own rank does), so every mesh is the one :func:`_plain_in_region` gives. Uses the
    kernel's list-based loop when it has one, otherwise bounds the sets one by one; the
    meshes are assembled by the kernel's ``assemble_sets`` (one vectorised pass, each mesh
    exactly its own ``assemble``)."""
    if len(sets) < 2 or not hasattr(K, "ListState") or sum(len(x) for x in sets) > 4000 \
            or max(len(x) for x in sets) > K.ALL_PAIRS_MAX:
        return [_plain_in_region(ctx, x) for x in sets]
    index = ctx.index
    setup = ctx.setup.take([index[f.name] for x in sets for f in x])  # = ctx.leaf_setup
    state = K.ListState.initial(setup)
    # every pair inside each set, for all the sets of one size at once (a tree's leaves
    # are mostly a few sizes; the loop sorts the pairs, so their order here is free)
    sizes = [len(x) for x in sets]
    starts = defaultdict(list)
    o = 0
    for n in sizes:
        starts[n].append(o)
        o += n
    ii, jj = [], []
    for n, offs in starts.items():
        a, b = triu_pairs(n)
        offs = np.array(offs, dtype=np.int64)[:, None]
        ii.append((offs + a).ravel())
        jj.append((offs + b).ravel())
    ii = np.concatenate(ii)
    jj = np.concatenate(jj)
    # (the floor and ceiling of a room, its opposite walls: parallel planes, which never
    # interact, but within reach of each other and so tried by the loop)
    keep = ~K.parallel_apart(setup, ii, jj)
    ii, jj = ii[keep], jj[keep]
    diff = setup.P.take(ii, 0) - setup.P.take(jj, 0)  # (take: the same rows, quicker)
    dist = np.sqrt(np.einsum("ij,ij->i", diff, diff))
    state.run_bands(ii, jj, dist, np.rint(dist / setup.quantum).astype(np.int64),
                    defaultdict(int))
    return assemble_sets(setup, sizes, state.polys, state.labels)


# ------------------------------------------------------------------------------------------
# units: a mesh being trimmed, with its kernels
# ------------------------------------------------------------------------------------------
class _Unit:
    """One child of a group during the group's pair loop (G3).

    ``V`` vertex coordinates (list of 3-tuples), ``faces`` vertex-id lists (convex, on the
    owner's plane, conforming within the unit), ``owner`` faceton indices, ``src`` per-edge
    source names. ``kernels`` are faceton indices: one for a group, all for the loose unit.
    """

    def __init__(self, ctx: _Context, mesh: Mesh, kernels: List[int], loose: bool, name: str,
                 members: List[int]):
        self.ctx = ctx
        self.members = members
        self.name = name
        self.loose = loose
        self.kernels = sorted(kernels, key=lambda i: int(ctx.rank[i]))
        self._inw_cache: Dict[tuple, list] = {}
        self.kp = ctx.P.take(self.kernels, 0)
        self.rank = int(ctx.rank[self.kernels[0]])
        self.set_mesh(mesh.vertices.tolist(), [list(f) for f in mesh.faces],
                      [ctx.index[o] for o in mesh.owners],
                      [list(s) if s else [BOX_SOURCE] * len(f)
                       for f, s in zip(mesh.faces, mesh.edge_sources or [()] * len(mesh.faces))],
                      Va=np.asarray(mesh.vertices, dtype=float))
        # the mesh as the unit came (for the roles of a contact, G5a): faces and box
        self.faces0, self.box0 = self.faces, (self.lo, self.hi)
        self._closed0 = None

    def set_mesh(self, V, faces, owner, src, boxes=None, Va=None, comp=None):
        """Install a mesh; ``boxes`` (per-face lo, hi arrays) and ``Va`` (``V`` as an array)
        when the caller has them; ``comp``: a function giving the faces' connected
        components (as :attr:`comp` gives them, or None for "from the whole mesh"), called
        when they are first asked for."""
        self.V = V if (V and isinstance(V[0], tuple)) else list(map(tuple, V))
        self.faces, self.owner, self.src = faces, owner, src
        if faces:
            Va = np.asarray(self.V, dtype=float) if Va is None else Va
            self.Va = Va
            if boxes is not None:
                self._fbox = boxes
                lo, hi = boxes
            else:
                # the faces' vertices, one face after the other (rows by take: [] costs more
                # on a unit's few faces); their boxes are made when first asked for (most
                # small units never get past the unit box test of _find_cuts), the unit's
                # box from the vertices now (min and max are exact: the same bits)
                starts = list(accumulate(map(len, faces[:-1]), initial=0))
                P = Va.take(np.fromiter(chain.from_iterable(faces), dtype=np.int64,
                                        count=starts[-1] + len(faces[-1])), 0)
                self._fbox, self._fpts = None, (P, starts)
                lo, hi = P, P
        else:
            self.Va = np.zeros((0, 3))
            lo = hi = np.zeros((0, 3))
            self._fbox = (lo, hi)
        self.lo = lo.min(axis=0) if len(lo) else np.full(3, np.inf)
        self.hi = hi.max(axis=0) if len(hi) else np.full(3, -np.inf)
        # the box as lists, its top grown by merge (for the first test of _find_cuts)
        self.reach = (self.lo.tolist(), (self.hi + self.ctx.merge).tolist())
        self._comp = None
        self._comp_of = comp
        self._members = None

    @property
    def flo(self) -> np.ndarray:
        """Per face, the low corner of its box (over its vertices)."""
        return (self._fbox or self._face_boxes())[0]

    @property
    def fhi(self) -> np.ndarray:
        """Per face, the high corner of its box."""
        return (self._fbox or self._face_boxes())[1]

    def _face_boxes(self):
        """The faces' boxes from the vertices :meth:`set_mesh` kept, in one reduceat each
        (starts by accumulate: cumsum costs more on a unit's few faces)."""
        P, starts = self._fpts
        self._fbox = (np.minimum.reduceat(P, starts), np.maximum.reduceat(P, starts))
        self._fpts = None
        return self._fbox

    def inward(self, ids, pts, n):
        """:func:`_inward` of the polygon ``ids`` (points ``pts``) with its owner's normal
        ``n``, kept for the unit's lifetime: vertex ids never change their coordinates (new
        vertices are appended), so a face left as it was by a pair is not redone."""
        key = (n, tuple(ids))
        w = self._inw_cache.get(key)
        if w is None:
            w = self._inw_cache[key] = _inward(pts, n)
        return w

    def forget_new(self):
        """Drop the kept inward normals of polygons with vertices the unit does not have:
        made by a trimming that was given up (:func:`_trim_pair` returning None), whose
        vertex ids the next try gives to other vertices."""
        nv = len(self.V)
        self._inw_cache = {k: w for k, w in self._inw_cache.items() if max(k[1]) < nv}

    @property
    def comp(self) -> List[int]:
        """Connected component (through shared edges) of each face, computed once per mesh
        (labels only tell the components apart)."""
        if self._comp is None and self._comp_of is not None:
            self._comp, self._comp_of = self._comp_of(), None
        if self._comp is None:
            faces = self.faces
            nf = len(faces)
            if nf <= SMALL_COMPONENTS:
                self._comp = _edge_components(faces)
                return self._comp
            L = np.fromiter(map(len, faces), dtype=np.int64, count=nf)
            E = int(L.sum())
            a = np.fromiter(chain.from_iterable(faces), dtype=np.int64, count=E)
            starts = np.cumsum(L) - L
            nxt = np.arange(1, E + 1)
            nxt[starts + L - 1] = starts
            b = a[nxt]
            nv = max(len(self.V), int(a.max()) + 1)
            key = np.minimum(a, b) * nv + np.maximum(a, b)
            order = np.argsort(key, kind="stable")
            same = key[order][1:] == key[order][:-1]
            fid = np.repeat(np.arange(nf), L)
            self._comp = _components(nf, fid[order][:-1][same], fid[order][1:][same]).tolist()
        return self._comp


SMALL_COMPONENTS = 64  # up to this many faces, components by the loop (numpy's per-call cost)


def _edge_components(polys, nv0=None, origin=None, outside=None) -> Optional[List[int]]:
    """Connected components of polygons (vertex-id lists) through shared edges (vertex
    pairs), by union-find in plain Python: one label per polygon (labels only tell the
    components apart; here the first polygon of each component).

    With ``nv0`` and ``origin`` (per polygon, the vertex ids of the face it was cut from),
    None when an edge between two vertices older than ``nv0`` is not an edge of its origin
    face (a cut through two corners): such an edge might be shared with a face outside
    ``polys``, so the caller computes the components of the whole mesh instead. Given
    those faces (``outside``), None only when one of them has both ends of such an edge: a
    face's diagonal is seldom another face's edge, and the whole mesh's components cost
    several times the polygons' (the benchmark's house asked for them every fifth pair)."""
    parent = list(range(len(polys)))
    first: Dict[tuple, int] = {}
    sides: Dict[int, set] = {}
    for k, f in enumerate(polys):
        for a, b in zip(f, f[1:] + f[:1]):
            key = (a, b) if a < b else (b, a)
            if nv0 is not None and b < nv0 and a < nv0:
                o = origin[k]
                es = sides.get(id(o))
                if es is None:
                    es = sides[id(o)] = {(x, y) if x < y else (y, x) for x, y in zip(o, o[1:] + o[:1])}
                if key not in es and (outside is None or any(b in g for g in outside if a in g)):
                    return None
            j = first.setdefault(key, k)
            if j == k:  # the edge's first polygon
                continue
            while parent[j] != j:
                j = parent[j]
            r = k
            while parent[r] != r:
                r = parent[r]
            if j != r:
                parent[max(j, r)] = min(j, r)
    # a parent comes before its children (parent[k] <= k): in one pass in order, each
    # polygon's parent already holds its root
    for k, p in enumerate(parent):
        parent[k] = parent[p]
    return parent


def _members(U: "_Unit") -> Dict[int, List[int]]:
    """The faces of each connected component of the unit (label -> face indices in
    order), computed once per mesh."""
    if U._members is None:
        m: Dict[int, List[int]] = defaultdict(list)
        for fi, c in enumerate(U.comp):
            m[c].append(fi)
        U._members = m
    return U._members


def _faces_of(U: "_Unit", labels) -> List[int]:
    """The faces of the components ``labels``, in face order."""
    m = _members(U)
    if len(labels) == 1:
        return list(m[next(iter(labels))])
    return sorted(chain.from_iterable(m[c] for c in labels))


def _components(n: int, i: np.ndarray, j: np.ndarray) -> np.ndarray:
    """Connected components of the graph on ``n`` nodes with edges ``(i[k], j[k])``: one label
    per node (the smallest node of its component)."""
    parent = np.arange(n)
    while True:
        ri, rj = parent[i], parent[j]
        diff = ri != rj
        if not diff.any():
            return parent
        ri, rj = ri[diff], rj[diff]
        parent[np.maximum(ri, rj)] = np.minimum(ri, rj)  # hook a root onto a smaller root
        while True:
            pp = parent[parent]
            if (pp == parent).all():
                break
            parent = pp


def _unit_distances(units: List[_Unit]) -> List[List[float]]:
    """For each unit but the last, the distance between its kernel points and those of
    each later unit (the nearest two), in order: one array per unit rather than per pair
    (numpy's per-call cost), with each squared distance summed by einsum as for the two
    units alone and the same min and sqrt (exact, and correctly rounded): the same bits."""
    K = np.concatenate([u.kp for u in units])
    first = list(accumulate((len(u.kp) for u in units), initial=0))  # (no cumsum: its cost)
    out = []
    for a in range(len(units) - 1):
        d = units[a].kp[:, None, :] - K[None, first[a + 1]:, :]
        near = np.einsum("ijk,ijk->ij", d, d).min(axis=0)
        starts = [f - first[a + 1] for f in first[a + 1:-1]]  # of each later unit in near
        out.append(np.sqrt(np.minimum.reduceat(near, starts)).tolist())
    return out


# ------------------------------------------------------------------------------------------
# bounding a tree
# ------------------------------------------------------------------------------------------
def bound_group(root: Group, ground: float = 0.0, margin: float | None = None,
                stats: dict | None = None) -> Mesh:
    """Bound a group tree (section 5.2, decisions G1-G9 above); return the root's mesh.

    ``ground`` and ``margin`` mean what they mean for plain facetons and apply to the whole
    tree. ``stats`` (optional dict) receives counters: groups bounded, unit pairs, pairs that
    intersected, intersections, fronts closed and open (of the pieces flooded one by one),
    faces left out as passive and pairs done again in full (``passive_faces``,
    ``passive_retries``, G6a), late cuts taken out of a shortcut pair
    (``late_cuts_left_out``), seconds spent in leaves (plain kernel) and in
    group work, coplanar contacts (``contacts``: face pairs in contact, G5a), and the group
    work by stage (``stage_find_cuts``, ``stage_split`` (pieces, ends and breaks),
    ``stage_graph``, ``stage_flood`` (seeds and propagation), ``stage_rebuild``,
    ``stage_assembly``; seconds).
    Raises ValueError for bad input, naming the group.
    """
    if not isinstance(root, Group):
        raise ValueError(f"bound_group: expected a Group, got {root!r}")
    ground = float(ground)
    if not math.isfinite(ground):
        raise ValueError(f"bound: ground must be finite, got {ground!r}")
    groups, facetons = _walk_tree(root)
    for g in groups:
        if g is not root and g.kernel is None:
            raise ValueError(f"group {g.name!r}: has no kernel (only the root may omit it)")
    if not facetons:
        return Mesh(np.zeros((0, 3)), [], [])
    t0 = time.perf_counter()
    if root.is_leaf:
        mesh = K.bound_plain(list(root.children), ground=ground, margin=margin)
        if stats is not None:
            stats.update({"groups": 1, "leaf_seconds": time.perf_counter() - t0})
        return mesh
    with _no_cyclic_gc():
        return _bound_tree(root, ground, margin, stats, t0, groups, facetons)


def _walk_tree(root: Group):
    """``root.groups()`` and ``root.facetons()`` (both depth first) from one walk of the
    tree: each walk goes through a generator node by node, a good part of a millisecond
    for the benchmark's tree when done for each list."""
    groups, facetons = [], []
    for n in root._walk():
        (groups if isinstance(n, Group) else facetons).append(n)
    return groups, facetons


@contextmanager
def _no_cyclic_gc():
    """Python's cyclic garbage collector paused for the duration (and restored as it was).

    Bounding a tree allocates hundreds of thousands of small tuples and lists (pieces,
    labels, graph entries) that are all alive until the group's mesh is built; the collector
    would walk them again and again (about a tenth of the benchmark's time) and find
    little, since the code makes few reference cycles. Reference counting still frees
    everything as usual; only the cycle search waits until the call returns."""
    was = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was:
            gc.enable()


def _bound_tree(root: Group, ground: float, margin, stats, t0, groups, facetons) -> Mesh:
    """:func:`bound_group` for a tree that is not a leaf; ``groups`` and ``facetons``: the
    tree's (:func:`_walk_tree`)."""
    ctx = _Context(root, ground, margin, facetons)
    ctx.members = {}  # id(group) -> its facetons' indices, depth first (set by _bound_node)
    # every leaf of the tree (leaf groups, and the loose facetons of the other groups) is
    # bounded by the plain kernel first, all in one batch
    leaves = []
    for g in groups:
        loose = [c for c in g.children if isinstance(c, Faceton)]
        if loose:
            leaves.append((g, loose))
    t = time.perf_counter()
    meshes = _plain_batch(ctx, [x for _, x in leaves])
    ctx.leaf = {id(g): m for (g, _), m in zip(leaves, meshes)}
    ctx.stats["leaf_seconds"] += time.perf_counter() - t
    mesh = _bound_node(ctx, root)
    if stats is not None:
        stats.update(ctx.stats)
        stats["seconds"] = time.perf_counter() - t0
    return mesh


def _bound_node(ctx: _Context, g: Group) -> Mesh:
    """The mesh of group ``g``: leaves by the plain kernel (G2), others by pairs of units.
    Also sets ``ctx.members[id(g)]``: the indices of ``g.facetons()``, built from those of
    its child groups (rather than a walk of each child's subtree)."""
    ctx.stats["groups"] += 1
    index = ctx.index
    if g.is_leaf:
        ctx.members[id(g)] = [index[f.name] for f in g.children]
        return ctx.leaf[id(g)]
    loose = [c for c in g.children if isinstance(c, Faceton)]
    units = []
    if loose:
        m = ctx.leaf[id(g)]
        idx = [index[f.name] for f in loose]
        units.append(_Unit(ctx, m, idx, True, g.name, idx))
    members = []  # in the order of g.facetons(): children in order, each group's depth first
    for c in g.children:
        if isinstance(c, Group):
            m = _bound_node(ctx, c)
            cm = ctx.members[id(c)]
            members += cm
            units.append(_Unit(ctx, m, [index[c.kernel]], False, c.name, cm))
        else:
            members.append(index[c.name])
    ctx.members[id(g)] = members
    t = time.perf_counter()
    only = m if len(units) == 1 else None
    units.sort(key=lambda u: u.rank)
    if len(units) == 1:
        mesh = only  # one child: its mesh is the group's mesh, unchanged
    else:
        pairs = [(0, 1)]  # two units (most groups): one pair, no distances to order it by
        if len(units) > 2:
            order = []
            for a, dist in enumerate(_unit_distances(units)):
                for b, x in enumerate(dist, a + 1):
                    order.append((int(round(x / ctx.quantum)), units[a].rank, units[b].rank, a, b))
            order.sort()
            pairs = [(a, b) for _, _, _, a, b in order]
        lines = []
        for a, b in pairs:
            ctx.stats["unit_pairs"] += 1
            _bound_pair(ctx, units[a], units[b], lines)
        ta = time.perf_counter()
        mesh = _assemble(ctx, units, lines)
        ctx.stats["stage_assembly"] += time.perf_counter() - ta
    ctx.stats["group_seconds"] += time.perf_counter() - t
    return mesh


# ------------------------------------------------------------------------------------------
# a pair of units (G5-G8)
# ------------------------------------------------------------------------------------------
def _closed_columns(polys) -> np.ndarray:
    """Vertex ids of ``polys`` as a (cap + 1, k) array, one column per polygon: padded with
    its last vertex to the length ``cap`` of the longest, then closed with its first
    vertex, so that its edges are the row pairs (v, v + 1) (the padding adds zero-length
    edges, which change no chord). Polygons along the last axis: numpy's loops are slow on
    a short inner axis (the vertices)."""
    k = len(polys)
    L = np.fromiter(map(len, polys), dtype=np.int64, count=k)
    flat = np.fromiter(chain.from_iterable(polys), dtype=np.int64, count=int(L.sum()))
    row = np.arange(int(L.max()) + 1)
    row[-1] = 0
    return flat.take((np.cumsum(L) - L) + np.minimum(row[:, None], L - 1))


def _chords(P: np.ndarray, n: np.ndarray, d: np.ndarray, u: np.ndarray, eps: float):
    """Vectorised chords: interval along ``u[k]`` of each closed padded polygon ``P[:, k]``
    (:func:`_closed_columns`) on the plane ``n[k] . x = d[k]`` (closed: vertices within eps
    count); lo = inf, hi = -inf where they miss. (``P``, ``n`` and ``u`` C-contiguous:
    einsum's sum of three products depends on the layout.)"""
    s = np.einsum("vkc,kc->vk", P, n) - d
    t = np.einsum("vkc,kc->vk", P, u)
    sa, sb, ta, tb = s[:-1], s[1:], t[:-1], t[1:]  # each edge's two ends
    on = np.abs(sa) <= eps
    pos, neg = s > eps, s < -eps
    cross = (pos[:-1] & neg[1:]) | (neg[:-1] & pos[1:])
    # (the division only where an edge crosses: no 0 / 0 to silence elsewhere)
    tx = ta + (tb - ta) * np.divide(sa, sa - sb, out=np.zeros_like(sa), where=cross)
    # a vertex is on the plane or its edge crosses it, never both: one value per vertex,
    # whose min and max are those of the two sets (min and max round nothing)
    val, ok = np.where(on, ta, tx), on | cross
    return np.where(ok, val, np.inf).min(axis=0), np.where(ok, val, -np.inf).max(axis=0)


# np.cross's products, column by column (same bits, without its cost on small arrays; take,
# not [:, _NEXT], keeps the rows contiguous, as np.cross gives them: einsum and matmul sum a
# row's products in an order that depends on the layout)
_NEXT, _PREV = np.array([1, 2, 0]), np.array([2, 0, 1])


def _find_cuts(ctx: _Context, A: _Unit, B: _Unit):
    """Every intersection S between a face of A and a face of B (G5), vectorised over the
    face pairs whose bounding boxes meet: a :class:`_Found`, or [] when there is none."""
    if not len(A.faces) or not len(B.faces):
        return []
    m = ctx.merge
    # the units' boxes first: A.lo > B.hi + m or B.lo > A.hi + m somewhere, on Python
    # floats (numpy's per-call cost is most of this test, and most pairs are far apart)
    (alo, ahi), (blo, bhi) = A.reach, B.reach
    if any(map(gt, alo, bhi)) or any(map(gt, blo, ahi)):
        return []
    # the face pairs whose boxes meet, as a (3, B's faces, A's faces) test: A's faces along
    # the last axis, contiguous (numpy's loops are slow on a short inner axis); nonzero
    # goes through the transposed result in A's order, then B's, as through an (A, B) one
    flo = np.ascontiguousarray(A.flo.T)[:, None, :]
    fhi = np.ascontiguousarray((A.fhi + m).T)[:, None, :]
    ov = ((flo <= (B.fhi + m).T[:, :, None]) & (B.flo.T[:, :, None] <= fhi)).all(axis=0)
    ia, ib = np.nonzero(ov.T)
    if not len(ia):
        return []
    oa = np.asarray(A.owner)[ia]
    ob = np.asarray(B.owner)[ib]
    # (rows by take, here and below: several times faster than [] on small 2-D arrays)
    na, nb = ctx.N.take(oa, 0), ctx.N.take(ob, 0)
    u = na.take(_NEXT, 1) * nb.take(_PREV, 1) - na.take(_PREV, 1) * nb.take(_NEXT, 1)  # np.cross
    ln = np.sqrt((u * u).sum(axis=1))  # np.linalg.norm(u, axis=1), as it computes it
    keep = ln >= 1e-12
    if not keep.all():
        contacts = _find_contacts(ctx, A, B, ia, ib, oa, ob, keep)
        if not keep.any():
            return []
        ia, ib, oa, ob, na, nb, u, ln = (x[keep] for x in (ia, ib, oa, ob, na, nb, u, ln))
    else:
        contacts = []
    u = u / ln[:, None]
    da, db = ctx.D[oa], ctx.D[ob]
    # both sides' chords in one call: the faces of both as one array of closed columns
    k = len(ia)
    ids = _closed_columns([A.faces[i] for i in ia.tolist()] + [B.faces[j] for j in ib.tolist()])
    P = np.concatenate((A.Va.take(ids[:, :k], 0), B.Va.take(ids[:, k:], 0)), axis=1)
    lo, hi = _chords(P, np.concatenate((nb, na)), np.concatenate((db, da)), np.concatenate((u, u)), ctx.eps)
    t0 = np.maximum(lo[:k], lo[k:])
    t1 = np.minimum(hi[:k], hi[k:])
    # (a side that misses has lo = inf and hi = -inf: t1 - t0 = -inf there)
    hit = np.flatnonzero(t1 - t0 > m)
    if not len(hit):
        return []  # (a contact needs the cuts along its boundary: none, no contact)
    na, nb, da, db = na.take(hit, 0), nb.take(hit, 0), da[hit], db[hit]
    c = np.einsum("ij,ij->i", na, nb)
    det = ln[hit] ** 2  # = 1 - c^2, without the cancellation for nearly parallel planes
    x0 = ((da - db * c) / det)[:, None] * na + ((db - da * c) / det)[:, None] * nb
    # the cuts' points (midpoint and ends of S: x0 + u (t - u . x0)), for all at once
    uh, th0, th1 = u.take(hit, 0), t0[hit], t1[hit]
    base = np.matmul(uh[:, None, :], x0[:, :, None])[:, 0, 0]  # u @ x0 row by row, as 1-D @
    mid = x0 + uh * (0.5 * (th0 + th1) - base)[:, None]
    PA = x0 + uh * (th0 - base)[:, None]
    PB = x0 + uh * (th1 - base)[:, None]
    return _Found((ia[hit], ib[hit]), (oa[hit], ob[hit]), x0, uh, th0, th1, mid, PA, PB, m, contacts)


def _find_contacts(ctx: _Context, A: _Unit, B: _Unit, ia, ib, oa, ob, nonpar) -> list:
    """The coplanar contacts of a pair (G5a): the pairs (face of A, face of B) among the
    parallel face pairs ``~nonpar`` (boxes meeting) that lie on one plane (normals equal or
    opposite, offsets within ``merge``) and overlap over an area (more than ``merge`` times
    the overlap's perimeter, as :func:`_clean` measures slivers)."""
    par = np.flatnonzero(~nonpar)
    c = np.einsum("ij,ij->i", ctx.N[oa[par]], ctx.N[ob[par]])
    off = np.abs(ctx.D[oa[par]] - np.sign(c) * ctx.D[ob[par]])
    par = par[off <= ctx.merge]
    out = []
    for k in par.tolist():
        fa, fb = int(ia[k]), int(ib[k])
        n = ctx.Nt[int(oa[k])]
        pa = [A.V[i] for i in A.faces[fa]]
        pb = [B.V[i] for i in B.faces[fb]]
        if _overlap(pa, pb, n, ctx.merge):
            out.append((fa, fb))
    return out


def _overlap(pa, pb, n, merge) -> bool:
    """True when the convex polygons ``pa`` and ``pb`` (on one plane with normal ``n``)
    overlap over more than a sliver: ``pa`` clipped by ``pb``'s edges shrunk by ``merge``
    keeps an area larger than ``merge`` times its perimeter."""
    poly = list(pa)
    for p, w in _inward(pb, n):
        if len(poly) < 3:
            return False
        s = [w[0] * (x[0] - p[0]) + w[1] * (x[1] - p[1]) + w[2] * (x[2] - p[2]) - merge for x in poly]
        out = []
        for i in range(len(poly)):
            j = i + 1 if i + 1 < len(poly) else 0
            if s[i] >= 0:
                out.append(poly[i])
            if (s[i] >= 0) != (s[j] >= 0):
                t = s[i] / (s[i] - s[j])
                a, b = poly[i], poly[j]
                out.append((a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, a[2] + (b[2] - a[2]) * t))
        poly = out
    if len(poly) < 3:
        return False
    x = _cross_sum(poly)
    per = sum(_norm(_sub(b, a)) for a, b in zip(poly, poly[1:] + poly[:1]))
    return abs(0.5 * _dot(x, n)) > merge * per


def _cross_sum(P):
    x0 = x1 = x2 = 0.0
    for (a0, a1, a2), (b0, b1, b2) in zip(P, P[1:] + P[:1]):
        x0 += a1 * b2 - a2 * b1
        x1 += a2 * b0 - a0 * b2
        x2 += a0 * b1 - a1 * b0
    return (x0, x1, x2)


def _inside(pts, inward, merge) -> bool:
    """True when every point of ``pts`` lies in the convex polygon given by its edges'
    inward normals (:func:`_inward`), within ``merge``."""
    for p, w in inward:
        for x in pts:
            if w[0] * (x[0] - p[0]) + w[1] * (x[1] - p[1]) + w[2] * (x[2] - p[2]) < -merge:
                return False
    return True


class _Found:
    """The intersections of a pair as found, as arrays (one row per cut): faces
    (``face_arr``: A's, B's) and their owners (``owner_arr``, and ``owners`` as lists), a
    point and the direction of each S's line (``x0_arr``, ``ut_arr``), its ends along it
    (``t0_arr``, ``t1_arr``), midpoint and end points; ``contacts`` (G5a). :meth:`cuts`
    gives those the pair works with as :class:`_Cuts` (the shortcut of G6a leaves most of
    a house's far cuts out)."""

    def __init__(self, face_arr, owner_arr, x0, ut, t0, t1, mid, PA, PB, merge, contacts):
        self.face_arr, self.owner_arr = face_arr, owner_arr
        self.owners = (owner_arr[0].tolist(), owner_arr[1].tolist())
        self.x0_arr, self.ut_arr, self.t0_arr, self.t1_arr = x0, ut, t0, t1
        self._mid, self._PA, self._PB, self._merge = mid, PA, PB, merge
        self.contacts = contacts

    def __len__(self):
        return len(self.t0_arr)

    def cuts(self, idx: Optional[List[int]] = None) -> "_Cuts":
        """The cuts ``idx`` (ascending; default all) as a :class:`_Cuts`, numbered in order."""
        if idx is None:
            face, owner, x0, ut, t0, t1 = (self.face_arr, self.owner_arr, self.x0_arr, self.ut_arr,
                                           self.t0_arr, self.t1_arr)
            mid, PA, PB = self._mid, self._PA, self._PB
        else:
            ix = np.asarray(idx, dtype=np.int64)
            face = (self.face_arr[0][ix], self.face_arr[1][ix])
            owner = (self.owner_arr[0][ix], self.owner_arr[1][ix])
            # (rows by take: faster than [], as in _find_cuts)
            x0, ut, mid, PA, PB = (X.take(ix, 0)
                                   for X in (self.x0_arr, self.ut_arr, self._mid, self._PA, self._PB))
            t0, t1 = self.t0_arr[ix], self.t1_arr[ix]
        out = _Cuts()
        # the per-cut values as columns of Python floats and tuples (zip runs in C: no loop
        # in Python, and no object per cut)
        out.fa, out.fb = face[0].tolist(), face[1].tolist()
        out.t0, out.t1 = t0.tolist(), t1.tolist()
        out.key, out.A, out.B, out.ut = (list(zip(*X.T.tolist())) for X in (mid, PA, PB, ut))
        out.face_arr, out.owner_arr = face, owner
        out.owners = (owner[0].tolist(), owner[1].tolist()) if idx is not None else self.owners
        out.x0_arr, out.ut_arr, out.t0_arr, out.t1_arr = x0, ut, t0, t1
        out.slo = (np.minimum(PA, PB) - self._merge).tolist()
        out.shi = (np.maximum(PA, PB) + self._merge).tolist()
        out.contacts = self.contacts
        return out


class _Cuts:
    """The intersections S a pair works with (made by :meth:`_Found.cuts`), cut k of each
    as row k of columns (lists): its faces ``fa`` (of unit A) and ``fb`` (of B), the ends
    of S along its line's direction ``ut`` (``t0``, ``t1``), its end points ``A``, ``B``
    and midpoint ``key`` (3-tuples), the owners of the two faces (``owners``: A's, B's) and
    the box of S grown by ``merge`` (``slo``, ``shi``); and the arrays of :class:`_Found`
    for them (``face_arr``, ``owner_arr``, ``x0_arr``, ``ut_arr``, ``t0_arr``, ``t1_arr``).
    Columns rather than an object per cut: a pair's few hundred cuts are made from the
    arrays in a few C-level calls, and the loops read only the columns they need."""

    def __len__(self):
        return len(self.t0)


class _Pieces:
    """The pieces of one unit's faces after splitting along the cuts (G5)."""

    def __init__(self, ctx: _Context, U: _Unit, cuts: _Cuts, side: int, other_owner, cut_src,
                 subset: List[int], contact_lines=None, skip=None, last=None, late=None,
                 drop_late=False, face_order=None):
        """``skip``: faces left out of the pair (passive, G6a): their cuts are not applied;
        ``last``: faces whose cuts are applied after all others'; ``late``: cuts (on the
        other unit's passive faces) applied to a face after its other cuts, unless one of
        those lies on the same plane (one line, one group); with ``drop_late`` they are
        not applied at all (:func:`_dropped` lists them). ``face_order``: the
        order in which faces are split, when not that of their first cuts (the cuts given
        are a part of the pair's, :func:`_trim_pair`)."""
        self.ctx, self.U = ctx, U
        self.subset = subset
        self.other_owner, self.cut_src = other_owner, cut_src
        self.V = list(U.V)
        self._Va = None
        self.cache: Dict[tuple, int] = {}
        self.breaks: Dict[tuple, List[int]] = defaultdict(list)
        # every face starts as one piece: (ids, labels, sources, face index)
        self.pieces: List[list] = []
        self.box: List[tuple] = []  # per piece: (lo, hi) corners of its bounding box
        self.face_cuts: Dict[int, List[int]] = defaultdict(list)
        fc = self.face_cuts
        for f in face_order or ():
            fc[f] = []
        if cuts:  # each face's cuts (face_arr[side]: fa or fb of every cut)
            if skip is None:
                for k, f in enumerate(cuts.face_arr[side].tolist()):
                    fc[f].append(k)
            else:
                for k, f in enumerate(cuts.face_arr[side].tolist()):
                    if f not in skip:
                        fc[f].append(k)
        if last:
            fc = self.face_cuts
            self.face_cuts = defaultdict(list, [(f, ks) for f, ks in fc.items() if f not in last] +
                                         [(f, ks) for f, ks in fc.items() if f in last])
        self.cuts = cuts
        self.side = side
        by_face: Dict[int, List[int]] = {}
        faces, fsrc = U.faces, U.src
        pieces, box = self.pieces, self.box
        # the faces' boxes as tuples, converted for the subset only (a unit has many faces;
        # rows by take: faster than [] on small arrays)
        lo_l, hi_l = ((U.flo.take(subset, 0).tolist(), U.fhi.take(subset, 0).tolist())
                      if subset else ((), ()))
        for fi, lo, hi in zip(subset, lo_l, hi_l):
            f = faces[fi]
            labs = [("e", a, b) if a < b else ("e", b, a) for a, b in zip(f, f[1:] + f[:1])]
            by_face[fi] = [len(pieces)]
            # (the unit's own lists: a piece's lists are replaced, never changed in place)
            pieces.append([f, labs, fsrc[fi], fi])
            box.append((tuple(lo), tuple(hi)))
        # cuts of one face by one plane (several faces of the partner faceton, e.g. pieces
        # left by an earlier pair, or coplanar facetons) share a line: ``line_group[k]``
        self.line_group: Dict[int, List[int]] = {}
        # the cutting plane of each intersection, as a key: coplanar partner facetons (the
        # ceilings of a row of rooms) cut along one line and make one vertex per edge
        if cuts:
            pkey, Nt, Dl = ctx.plane_keys()
            self.pk = list(map(pkey.__getitem__, other_owner))
            self.cn = list(map(Nt.__getitem__, other_owner))   # cutting plane n . x = d per cut
            self.cd = list(map(Dl.__getitem__, other_owner))
            self.slo, self.shi = cuts.slo, cuts.shi  # box of S, grown by merge
        else:
            self.pk = []
        owner = U.owner
        ckey = cuts.key.__getitem__
        Nt = ctx.Nt  # the owners' normals as tuples (N.tolist() rows)
        if late:
            pk = self.pk
            for fi, ks in self.face_cuts.items():
                early = {pk[k] for k in ks if k not in late}
                tail = [k for k in ks if k in late and pk[k] not in early]
                if tail:
                    head = [k for k in ks if not (k in late and pk[k] not in early)]
                    head.sort(key=ckey)
                    if drop_late:
                        ks[:] = head
                    else:
                        tail.sort(key=ckey)
                        ks[:] = head + tail
                else:
                    ks.sort(key=ckey)
        pk, line_group = self.pk, self.line_group
        for fi, ks in list(self.face_cuts.items()):
            if not ks:
                continue
            if not late:
                ks.sort(key=ckey)
            fn = Nt[owner[fi]]
            self._apply(fi, ks, by_face, fn)
            groups: Dict[tuple, List[int]] = {}  # cuts by plane (line), in cut order
            for k in ks:
                g = groups.get(pk[k])
                if g is None:
                    groups[pk[k]] = [k]
                else:
                    g.append(k)
            # the cut edges of the face's pieces by line, in piece and edge order (the
            # labels ("k", k) of the face's pieces are its cuts')
            on_line: Dict[tuple, list] = {}
            for pi in by_face[fi]:
                for i, lab in enumerate(pieces[pi][1]):
                    if lab[0] == "k":
                        e = on_line.get(pk[lab[1]])
                        if e is None:
                            on_line[pk[lab[1]]] = [(pi, i)]
                        else:
                            e.append((pi, i))
            for key, g in groups.items():
                for k in g:
                    line_group[k] = g
                edges = on_line.get(key)
                if edges:
                    self._mark_ends(g, edges)
        self.by_face = by_face
        self._cdir: Dict[int, tuple] = {}
        if contact_lines:
            for fi in sorted(contact_lines):
                self._contact_split(fi, contact_lines[fi], Nt[owner[fi]])
        self._insert_breaks()

    def face_pieces(self, fi):
        return self.by_face[fi]

    def _contact_split(self, fi, lines, fn):
        """Split the pieces of face ``fi`` (normal ``fn``) in contact (G5a) along the lines
        of the partner faces' edges ``lines`` ((P, Q, source) each), where an edge runs
        through a piece: so that the overlap is made of whole pieces even where the
        partner's edge is not a cut (a seam of the partner, or planes apart by more than
        ``eps``). The new edges are labelled ``("c", j)``: ordinary edges."""
        m = self.ctx.merge
        pieces, split = self.pieces, self._split
        known = None
        for P, Q, src in lines:
            w = _cross(fn, _sub(Q, P))
            ln = _norm(w)
            if ln == 0.0:
                continue
            n = (w[0] / ln, w[1] / ln, w[2] / ln)
            d = _dot(n, P)
            kv = len(self.pk)
            # the plane's key as a cutting faceton's (plane_keys), either way round: the
            # vertices are shared with the cuts and splits on the same plane
            key = (round(n[0] * 1e9), round(n[1] * 1e9), round(n[2] * 1e9), round(d / m))
            flip = (-key[0], -key[1], -key[2], -key[3])
            if known is None:
                known = set(self.pk)
            self.pk.append(flip if flip in known else key)
            e = _sub(Q, P)
            le = _norm(e)
            self._cdir[kv] = (e[0] / le, e[1] / le, e[2] / le)
            lab = ("c", kv)
            out = []
            for pi in self.by_face[fi]:
                sd = self._entered(pi, n[0], n[1], n[2], d, P, Q, fn)
                if sd is None:
                    out.append(pi)
                    continue
                ids, labs, srcs, _ = pieces[pi]
                pos, neg = split(ids, labs, srcs, sd, n, d, kv, src)
                pos[1][:] = [lab if x == ("k", kv) else x for x in pos[1]]
                neg[1][:] = [lab if x == ("k", kv) else x for x in neg[1]]
                self._replace(pi, fi, pos, neg, out)
            self.by_face[fi] = out

    def _entered(self, pi, n0, n1, n2, d, A, B, fn):
        """Piece ``pi``'s signed vertex distances to the plane ``n . x = d`` when the plane
        cuts it (vertices beyond ``eps`` on both sides) and the segment AB runs through its
        interior (:func:`_enters`); else None."""
        ids = self.pieces[pi][0]
        V = self.V
        pts = [V[i] for i in ids]
        s = [v[0] * n0 + v[1] * n1 + v[2] * n2 - d for v in pts]
        eps = self.ctx.eps
        if max(s) <= eps or min(s) >= -eps:
            return None
        if not _enters(pts, fn, A, B, self.ctx.merge):
            return None
        return s

    def _replace(self, pi, fi, pos, neg, out):
        """Piece ``pi`` of face ``fi`` becomes its two sides (:meth:`_split`): ``pos`` in its
        place, ``neg`` appended; both go to ``out`` (the face's pieces, in order)."""
        V, box, pieces = self.V, self.box, self.pieces
        pieces[pi] = [pos[0], pos[1], pos[2], fi]
        box[pi] = _bbox([V[i] for i in pos[0]])
        out.append(pi)
        pieces.append([neg[0], neg[1], neg[2], fi])
        box.append(_bbox([V[i] for i in neg[0]]))
        out.append(len(pieces) - 1)

    def vertex_array(self) -> np.ndarray:
        """``V`` as an array: the unit's array and the vertices made since (same values)."""
        if self._Va is None or len(self._Va) != len(self.V):
            Va = self.U.Va
            if len(self.V) == len(Va):
                self._Va = Va
            else:
                new = self.V[len(Va):]  # (fromiter: faster than np.array on a list of tuples)
                self._Va = np.concatenate([Va, np.fromiter(chain.from_iterable(new), dtype=float,
                                                           count=3 * len(new)).reshape(-1, 3)])
        return self._Va

    def _apply(self, fi, ks, by_face, fn):
        """Split the pieces of face ``fi`` (normal ``fn``) by the planes of its intersections
        ``ks``, in that order: each cut splits the pieces that its S enters.

        One call per face (not per cut): the loop invariants are looked up once, and a
        piece is skipped as soon as its box misses S or lies on one side of the plane.
        The tests of :meth:`_entered` are inlined (plain Python on a few vertices, where a
        call per piece costs as much as the arithmetic), the entering test in one pass
        (:func:`_enters`).

        Once the face's starting piece is split, the box test is tighter along the axes
        lying in the face's plane (``fn[j] == 0``): S enters a (convex) piece only at points
        at least ``merge`` inside every edge (:func:`_enters`), and such a point's
        coordinate j (kept by the projection onto the plane) lies ``merge`` inside the
        piece's extent in j, and within S's extent (``slo + merge``, ``shi - merge``): so
        S's grown box must overlap the piece's box by ``2 merge`` there; ``1.5 merge`` is
        tested, leaving room for rounding. It rejects early (before the vertex distances)
        the pieces that S only touches along their side, where :func:`_enters` would say no
        (a third of its calls, the same decisions). The boxes must hold their pieces'
        vertices: those made by a split do (from the vertices), while the starting piece's
        is the unit's (made before the previous pair's _insert_breaks added vertices up to
        ``merge`` off an edge: it may be short by that); a face starts as one piece, so
        after its first split all its boxes are exact."""
        eps, merge = self.ctx.eps, self.ctx.merge
        half = 0.5 * eps
        cn, cd, slo, shi, cut_src = self.cn, self.cd, self.slo, self.shi, self.cut_src
        ends_a, ends_b = self.cuts.A, self.cuts.B
        box, pieces, split, V = self.box, self.pieces, self._split, self.V
        m15 = 1.5 * merge
        in0, in1, in2 = fn[0] == 0.0, fn[1] == 0.0, fn[2] == 0.0  # the axes in the face's plane
        exact = False  # the face's pieces all come from splits (their boxes are exact)
        for k in ks:
            A, B = ends_a[k], ends_b[k]
            e0, e1, e2 = B[0] - A[0], B[1] - A[1], B[2] - A[2]
            ab = math.sqrt(e0 * e0 + e1 * e1 + e2 * e2)  # _norm(_sub(B, A))
            n = cn[k]
            n0, n1, n2 = n
            d = cd[k]
            slo0, slo1, slo2 = slo[k]
            shi0, shi1, shi2 = shi[k]
            if exact:  # (the tighter test along the face's axes)
                if in0:
                    slo0, shi0 = slo0 + m15, shi0 - m15
                if in1:
                    slo1, shi1 = slo1 + m15, shi1 - m15
                if in2:
                    slo2, shi2 = slo2 + m15, shi2 - m15
            a0, a1, a2 = 0.5 * abs(n0), 0.5 * abs(n1), 0.5 * abs(n2)
            out = []
            for pi in by_face[fi]:
                (l0, l1, l2), (h0, h1, h2) = box[pi]
                # S can only enter a piece whose bounding box it meets (by 1.5 merge along
                # the face's axes, once exact)
                if (l0 > shi0 or l1 > shi1 or l2 > shi2 or
                        h0 < slo0 or h1 < slo1 or h2 < slo2):
                    out.append(pi)
                    continue
                # a box on one side of the plane beyond eps / 2 holds a piece that the side
                # test below skips (its vertices' distances are within the box's, up to
                # rounding)
                sc = ((l0 + h0) * n0 + (l1 + h1) * n1 + (l2 + h2) * n2) * 0.5 - d
                r = (h0 - l0) * a0 + (h1 - l1) * a1 + (h2 - l2) * a2
                if sc + r <= half or sc - r >= -half:
                    out.append(pi)
                    continue
                piece = pieces[pi]
                ids = piece[0]
                pts = [V[i] for i in ids]
                s = [v0 * n0 + v1 * n1 + v2 * n2 - d for v0, v1, v2 in pts]
                if max(s) <= eps or min(s) >= -eps:
                    out.append(pi)
                    continue
                if not _enters(pts, fn, A, B, merge, ab):
                    out.append(pi)
                    continue
                pos, neg = split(ids, piece[1], piece[2], s, n, d, k, cut_src[k])
                # (_replace, inlined)
                pieces[pi] = [pos[0], pos[1], pos[2], fi]
                xs, ys, zs = zip(*[V[i] for i in pos[0]])
                box[pi] = ((min(xs), min(ys), min(zs)), (max(xs), max(ys), max(zs)))
                out.append(pi)
                out.append(len(pieces))
                pieces.append([neg[0], neg[1], neg[2], fi])
                xs, ys, zs = zip(*[V[i] for i in neg[0]])
                box.append(((min(xs), min(ys), min(zs)), (max(xs), max(ys), max(zs))))
                exact = True
            by_face[fi] = out

    def _vertex(self, lab, k, a, b, sa, sb, n, d):
        # keyed by the cutting *plane*: pieces of neighbouring faces cut by the same plane
        # (intersections with several faces of one faceton, or with coplanar facetons)
        # share the vertex on their edge
        key = (lab, self.pk[k])
        vid = self.cache.get(key)
        if vid is not None:
            return vid
        if lab[0] == "e":  # on an original edge: intersect the whole edge, for sharing
            p, q = self.V[lab[1]], self.V[lab[2]]
            sp = p[0] * n[0] + p[1] * n[1] + p[2] * n[2] - d
            sq = q[0] * n[0] + q[1] * n[1] + q[2] * n[2] - d
            if (sp > 0) != (sq > 0) and sp != sq:
                w = sp / (sp - sq)
            else:  # should not happen; fall back to the sub-edge
                p, q, w = self.V[a], self.V[b], sa / (sa - sb)
        else:
            p, q, w = self.V[a], self.V[b], sa / (sa - sb)
        x = (p[0] + (q[0] - p[0]) * w, p[1] + (q[1] - p[1]) * w, p[2] + (q[2] - p[2]) * w)
        vid = len(self.V)
        self.V.append(x)
        self.cache[key] = vid
        self.breaks[lab].append(vid)
        return vid

    def _split(self, ids, labs, srcs, s, n, d, k, cut_src):
        """Both sides of a convex piece cut by a plane (two-sided Sutherland-Hodgman on vertex
        ids): vertices within eps belong to both sides, crossing points come from
        :meth:`_vertex` (shared with neighbours), the new edge is labelled ``("k", k)`` and
        its source is the partner faceton."""
        eps = self.ctx.eps
        m = len(ids)
        cls = [1 if x > eps else (-1 if x < -eps else 0) for x in s]
        cut = ("k", k)
        p_ids, p_labs, p_src = [], [], []
        n_ids, n_labs, n_src = [], [], []
        # one walk for both sides; a crossing point is made (or found) once per crossing
        # edge, in edge order, as the walk of the positive side alone would make it
        for i in range(m):
            j = i + 1 if i + 1 < m else 0
            ca, cb = cls[i], cls[j]
            a, lab, sr = ids[i], labs[i], srcs[i]
            if ca > 0:
                p_ids.append(a); p_labs.append(lab); p_src.append(sr)
                if cb < 0:
                    x = self._vertex(lab, k, a, ids[j], s[i], s[j], n, d)
                    p_ids.append(x); p_labs.append(cut); p_src.append(cut_src)
                    n_ids.append(x); n_labs.append(lab); n_src.append(sr)
            elif ca < 0:
                n_ids.append(a); n_labs.append(lab); n_src.append(sr)
                if cb > 0:
                    x = self._vertex(lab, k, a, ids[j], s[i], s[j], n, d)
                    n_ids.append(x); n_labs.append(cut); n_src.append(cut_src)
                    p_ids.append(x); p_labs.append(lab); p_src.append(sr)
            else:  # on the plane: on both sides
                if cb >= 0:
                    p_ids.append(a); p_labs.append(lab); p_src.append(sr)
                else:
                    p_ids.append(a); p_labs.append(cut); p_src.append(cut_src)
                if cb <= 0:
                    n_ids.append(a); n_labs.append(lab); n_src.append(sr)
                else:
                    n_ids.append(a); n_labs.append(cut); n_src.append(cut_src)
        return (p_ids, p_labs, p_src), (n_ids, n_labs, n_src)

    def _mark_ends(self, g, edges):
        """Put a vertex on the cut edges at every end of the intersections in ``g`` (one
        line), so that each piece edge on the line lies within one S or outside all.
        ``edges``: the (piece, edge index) of the cut edges of ``g``, in order."""
        merge = self.ctx.merge
        cuts = self.cuts
        T0, T1 = cuts.t0, cuts.t1
        k = g[0]
        u0, u1, u2 = cuts.ut[k]
        if len(g) == 1:
            t0, t1 = T0[k], T1[k]
            ends = (t0, t1) if t0 <= t1 else (t1, t0)
        else:
            ends = sorted(t for k in g for t in (T0[k], T1[k]))
        uniq = []
        for t in ends:
            if not uniq or t - uniq[-1] > merge:
                uniq.append(t)
        V, pieces, cache, breaks = self.V, self.pieces, self.cache, self.breaks
        for pi, i in edges:
            ids, labs = pieces[pi][0], pieces[pi][1]
            lab = labs[i]
            pa = V[ids[i]]
            pb = V[ids[i + 1] if i + 1 < len(ids) else ids[0]]
            ta = pa[0] * u0 + pa[1] * u1 + pa[2] * u2
            tb = pb[0] * u0 + pb[1] * u1 + pb[2] * u2
            lo, hi = (ta + merge, tb - merge) if ta < tb else (tb + merge, ta - merge)
            # the ends with lo < t < hi, in order (uniq is sorted; a few ends: no bisection)
            for t in uniq:
                if t <= lo:
                    continue
                if t >= hi:
                    break
                key = (lab, "end", int(round(t / merge)))
                if key in cache:
                    continue
                # a vertex already made on this line there (by a crossing cut) is
                # inserted into this edge by _insert_breaks
                near = False
                for x in breaks.get(lab, ()):
                    v = V[x]
                    if abs(v[0] * u0 + v[1] * u1 + v[2] * u2 - t) <= merge:
                        near = True
                        break
                if near:
                    continue
                w = (t - ta) / (tb - ta)
                x = (pa[0] + (pb[0] - pa[0]) * w, pa[1] + (pb[1] - pa[1]) * w,
                     pa[2] + (pb[2] - pa[2]) * w)
                vid = len(V)
                V.append(x)
                cache[key] = vid
                breaks[lab].append(vid)

    def _insert_breaks(self):
        """Make the pieces conforming: every vertex made on a line (an original edge or a
        cut) is inserted into every piece edge on that line that holds it strictly inside.

        A vertex goes into an edge only when it lies on it (within ``merge`` of the edge's
        line), not just between its ends along the line: the edges labelled with one cut
        need not be collinear when the cutting plane is nearly parallel to the face (the
        side test is a distance to the *plane*, and within ``eps`` of a plane at a small
        angle is a wide band of the face; vertices may also be off their own plane by up
        to ``merge``), and inserting by position alone made non-convex pieces."""
        breaks = self.breaks
        if not breaks:
            return
        V = self.V
        merge = self.ctx.merge
        # per line: direction u (an original edge's q - p, the subtractions numpy would
        # do, in Python floats; a cut's unit direction), tolerance (merge |u|), (position,
        # vertex) of its vertices sorted, the positions alone (for bisection), and its
        # vertex when it has only one (most lines: an edge split once, whose two parts end
        # at that vertex, is then passed at once)
        cuts, cdir = self.cuts, self._cdir
        info = {}
        for lab, br in breaks.items():
            tag = lab[0]
            if tag == "e":
                p, q = V[lab[1]], V[lab[2]]
                u0, u1, u2 = float(q[0] - p[0]), float(q[1] - p[1]), float(q[2] - p[2])
            else:
                u0, u1, u2 = cdir[lab[1]] if tag == "c" else cuts.ut[lab[1]]
            tol = merge * math.sqrt(u0 * u0 + u1 * u1 + u2 * u2)  # (_norm)
            if len(br) == 1:
                x = br[0]
                v = V[x]
                tx = v[0] * u0 + v[1] * u1 + v[2] * u2
                info[lab] = (u0, u1, u2, tol, [(tx, x)], [tx], x)
            else:
                proj = sorted([(V[x][0] * u0 + V[x][1] * u1 + V[x][2] * u2, x) for x in br])
                info[lab] = (u0, u1, u2, tol, proj, [tx for tx, _ in proj], -1)
        get = info.get
        mm = merge * merge
        for pi, piece in enumerate(self.pieces):
            ids, labs = piece[0], piece[1]
            m = len(ids)
            add = None  # (edge index, vertices to put into it in order from its start)
            for i, lab in enumerate(labs):
                inf = get(lab)
                if inf is None:
                    continue
                u0, u1, u2, tol, proj, ts, solo = inf
                a = ids[i]
                b = ids[i + 1] if i + 1 < m else ids[0]
                if solo == a or solo == b:
                    continue  # the line's only vertex ends this edge
                pa, pb = V[a], V[b]
                ta = pa[0] * u0 + pa[1] * u1 + pa[2] * u2
                tb = pb[0] * u0 + pb[1] * u1 + pb[2] * u2
                # the vertices with lo + tol < position < hi - tol, in order along the line
                if ta < tb:
                    j0, j1 = bisect_right(ts, ta + tol), bisect_left(ts, tb - tol)
                else:
                    j0, j1 = bisect_right(ts, tb + tol), bisect_left(ts, ta - tol)
                if j0 >= j1:
                    continue
                # those off the edge's line by at most merge (_off_segment2, inlined)
                e0, e1, e2 = pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]
                L2 = e0 * e0 + e1 * e1 + e2 * e2
                inner = []
                for tx, x in proj[j0:j1]:
                    if x == a or x == b:
                        continue
                    q = V[x]
                    w0, w1, w2 = q[0] - pa[0], q[1] - pa[1], q[2] - pa[2]
                    t = (w0 * e0 + w1 * e1 + w2 * e2) / L2 if L2 > 0 else 0.0
                    f0, f1, f2 = w0 - e0 * t, w1 - e1 * t, w2 - e2 * t
                    if f0 * f0 + f1 * f1 + f2 * f2 <= mm:
                        inner.append((tx, x))
                if not inner:
                    continue
                if ta > tb:
                    inner.reverse()
                last = ta
                put = []
                for tx, x in inner:
                    if abs(tx - last) <= tol:
                        continue  # one vertex per place
                    put.append(x)
                    last = tx
                if put:
                    if add is None:
                        add = []
                    add.append((i, put))
            if add is None:
                continue
            srcs = piece[2]
            n_ids, n_labs, n_src = ids[:], labs[:], srcs[:]
            for i, put in reversed(add):  # from the last edge, so that the indices hold
                n_ids[i + 1:i + 1] = put
                n_labs[i + 1:i + 1] = [labs[i]] * len(put)
                n_src[i + 1:i + 1] = [srcs[i]] * len(put)
            piece[0], piece[1], piece[2] = n_ids, n_labs, n_src


def _off_segment2(pa, pb, x) -> float:
    """Squared distance from ``x`` to the line through ``pa`` and ``pb``."""
    e0, e1, e2 = pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]
    w0, w1, w2 = x[0] - pa[0], x[1] - pa[1], x[2] - pa[2]
    L2 = e0 * e0 + e1 * e1 + e2 * e2
    t = (w0 * e0 + w1 * e1 + w2 * e2) / L2 if L2 > 0 else 0.0
    f0, f1, f2 = w0 - e0 * t, w1 - e1 * t, w2 - e2 * t
    return f0 * f0 + f1 * f1 + f2 * f2


def _enters(pts, normal, A, B, merge, ab=None) -> bool:
    """True when the segment AB runs through the interior of the convex polygon ``pts``
    over more than ``merge`` (clipped against every edge's inward half-plane, shrunk by
    ``merge`` so that a segment along the boundary does not count); ``ab``: the length of
    AB when the caller has it.

    One pass, each edge's inward normal computed as :func:`_inward` does, stopping at the
    first edge that decides. The result does not depend on the order of the edges (False
    when one edge has A and B outside, else the length of AB between the largest entry
    and the smallest exit decides), so the edges are taken from the closing one (last
    vertex -> first) on, without rotating the list."""
    s0 = s1 = s2 = 0.0  # the centroid, as _centroid sums it
    for p0, p1, p2 in pts:
        s0 += p0
        s1 += p1
        s2 += p2
    m = len(pts)
    c0, c1, c2 = s0 / m, s1 / m, s2 / m
    n0, n1, n2 = normal
    a0, a1, a2 = A
    b0, b1, b2 = B
    t0, t1 = 0.0, 1.0
    p = pts[-1]
    for q in pts:
        p0, p1, p2 = p
        p = q
        # the edge's inward normal w (_inward)
        e0, e1, e2 = q[0] - p0, q[1] - p1, q[2] - p2
        w0, w1, w2 = n1 * e2 - n2 * e1, n2 * e0 - n0 * e2, n0 * e1 - n1 * e0  # n x (q - p)
        ln = math.sqrt(w0 * w0 + w1 * w1 + w2 * w2)
        if ln == 0.0:
            continue
        if w0 * (c0 - p0) + w1 * (c1 - p1) + w2 * (c2 - p2) < 0:
            ln = -ln
        w0, w1, w2 = w0 / ln, w1 / ln, w2 / ln
        # AB clipped by its half-plane
        x = w0 * (a0 - p0) + w1 * (a1 - p1) + w2 * (a2 - p2)
        y = w0 * (b0 - p0) + w1 * (b1 - p1) + w2 * (b2 - p2)
        if x <= merge and y <= merge:
            return False
        if x < merge:
            t = (merge - x) / (y - x)
            if t > t0:  # t0 = max(t0, t)
                t0 = t
        elif y < merge:
            t = (merge - x) / (y - x)
            if t < t1:  # t1 = min(t1, t)
                t1 = t
        if t1 <= t0:
            return False
    return (t1 - t0) * (_norm(_sub(B, A)) if ab is None else ab) > merge


def _bound_pair(ctx: _Context, A: _Unit, B: _Unit, lines: list) -> bool:
    """Trim units A and B against each other (G5-G8). Returns True when something changed.

    Wall-clock time of each stage goes to ``ctx.stats`` (``stage_*`` keys, seconds)."""
    st = ctx.stats
    t0 = time.perf_counter()
    found = _find_cuts(ctx, A, B)
    t1 = time.perf_counter()
    st["stage_find_cuts"] += t1 - t0
    if not found:
        return False
    st["intersecting_pairs"] += 1
    st["intersections"] += len(found)
    passive = _passive_faces(ctx, (A, B), found)
    changed = _trim_pair(ctx, A, B, found, passive if PASSIVE else None, t1, passive)
    if changed is None:  # the other unit arrived at a passive face's intersection
        st["passive_retries"] += 1
        A.forget_new()
        B.forget_new()
        changed = _trim_pair(ctx, A, B, found, None, time.perf_counter(), passive)
    lines.append((found.x0_arr, found.ut_arr))  # the cuts' lines (x0, u), as arrays
    return changed


def _passive_faces(ctx: _Context, units, cuts):
    """The *passive* faces of a pair (G6a), as (side, set of faces), or None.

    The side with more faces in the touched components is looked at (the house, not the
    beam). Its touched components whose bounding box (grown by ``merge``) holds no kernel
    point of the other unit are passive, unless none or all are (the other unit then likely
    reaches them anyway), or a faceton of that unit has faces both in a passive component
    and in another touched one (then its seed is a matter of distances: no shortcut)."""
    if cuts.contacts:
        return None
    hits, sizes = [], []
    for side, U in enumerate(units):
        comp, members = U.comp, _members(U)
        hit = set(map(comp.__getitem__, cuts.face_arr[side].tolist()))
        hits.append(hit)
        sizes.append(sum(len(members[c]) for c in hit))
    big = 0 if sizes[0] >= sizes[1] else 1
    U, members = units[big], _members(units[big])
    roots = sorted(hits[big])
    fs = np.fromiter(chain.from_iterable(members[c] for c in roots), dtype=np.int64, count=sizes[big])
    starts = list(accumulate((len(members[c]) for c in roots[:-1]), initial=0))
    lo = np.minimum.reduceat(U.flo.take(fs, 0), starts, axis=0) - ctx.merge
    hi = np.maximum.reduceat(U.fhi.take(fs, 0), starts, axis=0) + ctx.merge
    kp = np.asarray(units[1 - big].kp, dtype=float)
    inside = ((kp[None, :, :] >= lo[:, None, :]) & (kp[None, :, :] <= hi[:, None, :])).all(axis=2).any(axis=1)
    if inside.all() or not inside.any():
        return None
    quiet = [c for c, x in zip(roots, inside.tolist()) if not x]
    if U.loose:
        # every faceton is a kernel: a passive component is kept when one of its facetons
        # has all its faces there (its seed is there); mixed facetons (faces in two
        # passive components, or in one and in another touched one): no shortcut
        quiet_set = set(quiet)
        where: Dict[int, int] = {}
        owner = U.owner
        for c in roots:
            w = c if c in quiet_set else -1
            for fi in members[c]:
                if where.setdefault(owner[fi], w) != w:
                    return None
    return big, set(chain.from_iterable(members[c] for c in quiet))


def _trim_pair(ctx: _Context, A: _Unit, B: _Unit, found: "_Found", passive, t1, quiet=None):
    """Split, flood and rebuild the two units of a pair (G5-G8, G6a). ``passive``: (side,
    faces) left out of the work (:func:`_passive_faces`). Returns whether a unit changed,
    or None when the other unit arrived at an intersection of a passive face, or a late
    cut left out comes near a kept piece (:func:`_late_meet_kept`) (nothing is changed
    then; the caller trims the pair again without passive faces).

    ``quiet``: the passive faces when they are worked on all the same (``passive`` None):
    they are split after the others, so that the other faces get the same vertices and
    pieces, in the same order, as when they are left out (the shortcut changes no bit)."""
    st = ctx.stats
    contacts = found.contacts
    units = (A, B)
    # the cuts on the passive faces split the other side's faces last (G5), and are left
    # out there too when the passive faces are
    info = passive if passive is not None else quiet
    late = None
    if info is not None:
        fa = found.face_arr[info[0]].tolist()
        late = frozenset(compress(range(len(fa)), map(info[1].__contains__, fa)))
    # only the connected components that an intersection touches can change: the others
    # keep every face (they are seeded, G6), so they are left out of the work
    subsets = []
    for side, U in enumerate(units):
        comp = U.comp
        hit = set(map(comp.__getitem__, found.face_arr[side].tolist()))
        hit.update(comp[fc[side]] for fc in contacts)
        subsets.append(_faces_of(U, hit))
    dropped = order = cuts = None
    if passive is not None:
        # the late cuts the other side leaves out (G6a) take no further part in the pair:
        # they split nothing, the passive faces never arrive at them, and the other side
        # arriving at one is found after the flood (_late_meet_kept); so the pair goes on
        # with the other cuts only (renumbered in order, the faces split in the same
        # order), unless a seam of their faces could make one a barrier (G8)
        other_side = 1 - passive[0]
        out = _dropped(ctx, found, other_side, late)
        faces = found.face_arr[other_side].tolist()
        dropped = [(faces[k], found.owners[passive[0]][k]) for k in out]
        if out and not _seam_faces(units[other_side], {faces[k] for k in out}):
            gone = set(out)
            keep = list(filterfalse(gone.__contains__, range(len(found))))
            new = dict(zip(keep, range(len(keep))))
            late = frozenset(map(new.__getitem__, late.difference(gone)))
            order = list(dict.fromkeys(faces))
            cuts = found.cuts(keep)
            st["late_cuts_left_out"] += len(out)
    if cuts is None:
        cuts = found.cuts()
    sides = []
    for side, U in enumerate(units):
        other = cuts.owners[1 - side]  # the partner faceton of each intersection
        subset = subsets[side]
        last = None
        if passive is not None and passive[0] == side:
            subset = list(filterfalse(passive[1].__contains__, subset))
        elif quiet is not None and quiet[0] == side:
            last = quiet[1]
            subset = [fi for fi in subset if fi not in last] + [fi for fi in subset if fi in last]
        edges = None
        if contacts:  # the partner faces' edges, to split the faces in contact along (G5a)
            P = units[1 - side]
            edges = defaultdict(list)
            for fc in contacts:
                f = P.faces[fc[1 - side]]
                name = ctx.names[P.owner[fc[1 - side]]]
                edges[fc[side]].extend((P.V[a], P.V[b], name) for a, b in zip(f, f[1:] + f[:1]))
        small = info is not None and info[0] != side
        sides.append(_Pieces(ctx, U, cuts, side, other, [ctx.names[o] for o in other], subset, edges,
                             skip=passive[1] if passive is not None and passive[0] == side else None,
                             last=last, late=late if small else None,
                             drop_late=small and passive is not None,
                             face_order=order if small else None))
    t2 = time.perf_counter()
    graphs = [_Graph(ctx, pc) for pc in sides]
    if passive is not None:
        graphs[passive[0]].passive_cuts = late
    outer = _outer(ctx, A, B) if contacts else None
    touching = _contact_pieces(ctx, (A, B), sides, contacts, outer) if contacts else None
    if touching is not None:
        for u in (0, 1):
            _contact_graph(ctx, sides[u], graphs[u], touching[u], sides[1 - u].U, u == outer)
        st["contacts"] += len(contacts)
    t3 = time.perf_counter()
    seeds = [_seeds(ctx, U, pc, gr) for U, pc, gr in zip(units, sides, graphs)]
    if not _flood(ctx, [A, B], sides, graphs, cuts, seeds) or (
            passive is not None and _late_meet_kept(ctx, sides[1 - passive[0]], graphs[1 - passive[0]], dropped)):
        st["stage_split"] += t2 - t1
        st["stage_graph"] += t3 - t2
        return None
    if passive is not None:
        st["passive_faces"] += len(passive[1])
    t4 = time.perf_counter()
    changed = False
    for u, (U, pc, gr) in enumerate(zip(units, sides, graphs)):
        keep = gr.reached
        if touching is not None and touching[u]:
            keep = [r and pi not in touching[u] for pi, r in enumerate(keep)]
        whole = _left_whole(U, pc, keep, cuts.face_arr[u].tolist(), graphs[1 - u].arrived,
                            [fc[u] for fc in contacts])
        if len(whole) == len(pc.subset):
            continue
        changed = True
        _rebuild(U, pc, keep, whole)
    t5 = time.perf_counter()
    st["stage_split"] += t2 - t1
    st["stage_graph"] += t3 - t2
    st["stage_flood"] += t4 - t3
    st["stage_rebuild"] += t5 - t4
    return changed


def _dropped(ctx: _Context, cuts, small: int, late) -> List[int]:
    """The late cuts (``late``: on the other unit's passive faces, G6a) that the side
    ``small`` leaves out of its splitting: those of a face none of whose other cuts lies
    on their plane (else they split it with those, one line). As :class:`_Pieces` drops
    them with ``drop_late``."""
    if not late:
        return []
    code = ctx.plane_codes()
    # one key per (face, cutting plane's key); a late cut is kept with the face's others
    # when a cut that is not late has its key (sets: np.isin costs more on a pair's cuts)
    key = (cuts.face_arr[small] * (int(code.max()) + 1) + code[cuts.owner_arr[1 - small]]).tolist()
    kept = {x for k, x in enumerate(key) if k not in late}
    return [k for k in sorted(late) if key[k] not in kept]


def _seam_faces(U: _Unit, faces) -> bool:
    """True when one of ``faces`` shares an edge with another face of its faceton (a seam,
    where an intersection lying along it is a barrier, G8)."""
    by_owner: Dict[int, List[int]] = defaultdict(list)
    for fi, o in enumerate(U.owner):
        by_owner[o].append(fi)
    for fi in faces:
        others = [g for g in by_owner[U.owner[fi]] if g != fi]
        if not others:
            continue
        f = U.faces[fi]
        mine = {(a, b) if a < b else (b, a) for a, b in zip(f, f[1:] + f[:1])}
        for g in others:
            h = U.faces[g]
            if any(((a, b) if a < b else (b, a)) in mine for a, b in zip(h, h[1:] + h[:1])):
                return True
    return False


def _late_meet_kept(ctx: _Context, pc: "_Pieces", gr: "_Graph", dropped) -> bool:
    """True when the plane of a cut left out of the splitting (``dropped``: (face, partner
    faceton) of the late cuts, on the other unit's passive faces, :func:`_dropped`) comes
    within ``merge`` of a piece of its face that the flood kept: splitting last by it would
    then have changed a kept piece (or a kept piece touches it, the other unit arriving at
    a passive face), so the pair is done again in full. Otherwise it would only have split
    pieces that are dropped."""
    if not dropped:
        return False
    merge = ctx.merge
    reached, pieces, V = gr.reached, pc.pieces, pc.V
    Nt, D = ctx.Nt, ctx.plane_keys()[2]  # (D as floats)
    kept: Dict[int, list] = {}  # face -> the points of its kept pieces (once: ~20 cuts per face)
    # partner facetons on one plane (normal and offset equal as numbers) give the same
    # test: one per (face, plane) (the benchmark: 309 of 779; the answer is an any, so the
    # order and repeats do not change it, nor does the sign of a zero in s)
    plane_of, tested = ctx.plane_of, set()
    for fi, o in dropped:
        key = (fi, plane_of[o])
        if key in tested:
            continue
        tested.add(key)
        polys = kept.get(fi)
        if polys is None:
            polys = kept[fi] = [[V[i] for i in pieces[pi][0]] for pi in pc.by_face[fi] if reached[pi]]
        n0, n1, n2 = Nt[o]
        d = D[o]
        for pts in polys:
            s = [x0 * n0 + x1 * n1 + x2 * n2 - d for x0, x1, x2 in pts]
            if min(s) <= merge and max(s) >= -merge:
                return True
    return False


def _left_whole(U: _Unit, pc: _Pieces, keep, cut_faces, arrived, contact_faces=()) -> set:
    """The faces of the touched components that keep every piece, at none of whose
    intersections the other unit arrived and none of whose faces is in contact with the
    other unit (G6a): they are left as they were, unsplit."""
    comp = U.comp
    changed = {comp[p[3]] for p, k in zip(pc.pieces, keep) if not k}  # a piece dropped
    changed.update(comp[cut_faces[k]] for k in arrived)
    # (and the faces in contact: the partner's coplanar face ends on the split lines)
    changed.update(comp[f] for f in contact_faces)
    return {fi for fi in pc.subset if comp[fi] not in changed}


def _contact_pieces(ctx: _Context, units, sides, contacts, outer: int):
    """Per side, its *contact pieces* (G5a): the pieces of a face in contact that lie
    wholly (within ``merge``) inside the coplanar face of the other unit, each mapped to
    ``(n, d, s)``: the contact plane ``n . x = d`` and the side ``s`` (+1, -1) of it toward
    which the inner unit is moved (the side on which it lies). None when no piece is one
    (the contact's boundary was not cut)."""
    merge = ctx.merge
    out = [dict(), dict()]
    A = units[0]
    plane = {}
    for fa, fb in contacts:
        o = A.owner[fa]
        n, d = ctx.Nt[o], float(ctx.D[o])
        sa, sb = _side(A, fa, n, d, merge), _side(units[1], fb, n, d, merge)
        if sa and sb:
            plane[(fa, fb)] = (n, d, sb if outer == 0 else sa)
    for u in (0, 1):
        pc, other = sides[u], units[1 - u]
        partners: Dict[int, list] = defaultdict(list)
        for fc, pl in plane.items():
            partners[fc[u]].append((fc[1 - u], pl))
        for fi, fos in partners.items():
            n = ctx.Nt[other.owner[fos[0][0]]]
            inws = [(_inward([other.V[i] for i in other.faces[fo]], n), pl) for fo, pl in fos]
            for pi in pc.face_pieces(fi):
                pts = [pc.V[i] for i in pc.pieces[pi][0]]
                for w, pl in inws:
                    if _inside(pts, w, merge):
                        out[u][pi] = pl
                        break
    return out if (out[0] or out[1]) else None


def _side(U: _Unit, fi: int, n, d: float, merge: float) -> int:
    """The side of the plane ``n . x = d`` (through face ``fi`` of unit U) on which the
    unit's mesh lies next to the face: +1 or -1, or 0 when undecided. Each face sharing an
    edge with ``fi`` votes, with the edge's length, for the side of its vertex farthest
    from the plane (beyond ``merge``); the side with the larger vote wins. (A group's mesh
    may go on beyond the face at some of its edges, such as a beam's bottom passing a
    pillar's back: the pillar's sides, along its long edges, outvote it.)"""
    f0 = U.faces[fi]
    V = U.V
    length = {}
    for a, b in zip(f0, f0[1:] + f0[:1]):
        length[(a, b) if a < b else (b, a)] = _norm(_sub(V[a], V[b]))
    ids = set(f0)
    vote = [0.0, 0.0]
    for g, f in enumerate(U.faces):
        if g == fi or ids.isdisjoint(f):
            continue
        w = 0.0
        for a, b in zip(f, f[1:] + f[:1]):
            w += length.get((a, b) if a < b else (b, a), 0.0)
        if not w:
            continue
        far = 0.0
        for i in f:
            x = V[i]
            t = x[0] * n[0] + x[1] * n[1] + x[2] * n[2] - d
            if abs(t) > abs(far):
                far = t
        if far > merge:
            vote[0] += w
        elif far < -merge:
            vote[1] += w
    if vote[0] > vote[1]:
        return 1
    if vote[1] > vote[0]:
        return -1
    return 0


def _closed(U: _Unit) -> bool:
    """True when every edge of the unit's mesh as it came (before the group's pairs) is
    used by exactly two faces."""
    if U._closed0 is None:
        cnt: Dict[tuple, int] = defaultdict(int)
        for f in U.faces0:
            for a, b in zip(f, f[1:] + f[:1]):
                cnt[(a, b) if a < b else (b, a)] += 1
        U._closed0 = bool(cnt) and all(c == 2 for c in cnt.values())
    return U._closed0


def _outer(ctx: _Context, A: _Unit, B: _Unit) -> int:
    """Which unit of a pair in contact is the *outer* one (G5a): 0 for A, 1 for B. The one
    whose mesh, as it came to the group, is closed when only one is (a room, against
    which a feature is placed); otherwise the one whose mesh, as it came, has the larger
    bounding box (volume; ties: A, the lower rank). (As it came: a room trimmed by an
    earlier feature is open, and a beam's faces alone span the scene box.)"""
    ca, cb = _closed(A), _closed(B)
    if ca != cb:
        return 0 if ca else 1
    va = float(np.prod(np.maximum(A.box0[1] - A.box0[0], 0.0)))
    vb = float(np.prod(np.maximum(B.box0[1] - B.box0[0], 0.0)))
    return 1 if vb > va else 0


def _contact_graph(ctx: _Context, pc: "_Pieces", gr: "_Graph", touching: dict, other: _Unit,
                   outer: bool):
    """A unit's graph changed around its contact pieces (G5a (b), (c)): the edges next to
    them as they are once the inner unit is moved off the contact plane, by a vanishing
    distance, toward the side it lies on (the outer unit stays).

    ``touching``: contact piece -> (n, d, s) (:func:`_contact_pieces`). (b) An edge between
    a contact piece and another piece of its faceton stops being a barrier of the
    intersections whose partner face no longer meets the moved plane: on the outer unit, a
    partner face with nothing on the side opposite to s (it only touches the plane, from
    the side the inner unit moves to); on the inner unit, one with nothing on side s.
    (c) A fold between a contact piece and a piece p of another faceton, lying within an
    intersection S of p's face whose partner face is coplanar with the contact piece,
    becomes a barrier of S, and the contact piece touches S, when the moved partner cuts
    p beside the fold: on the outer unit when p reaches side s, on the inner unit when p
    reaches the side opposite to s."""
    merge = ctx.merge
    U = pc.U
    owner = U.owner
    pieces, adj, cuts = pc.pieces, gr.adj, pc.cuts
    N, D = ctx.N, ctx.D
    partner_face = cuts.fb if pc.side == 0 else cuts.fa  # per cut, the other unit's face
    V = pc.V

    def coplanar(o1, o2):
        c = float(N[o1] @ N[o2])
        return abs(c) >= 1.0 - 1e-9 and abs(float(D[o1]) - math.copysign(1.0, c) * float(D[o2])) <= merge

    def reaches(pts, pl, sign):
        """True when a point of ``pts`` lies beyond ``merge`` on side ``sign * s``."""
        (n0, n1, n2), d, si = pl
        k = si * sign
        return any((x[0] * n0 + x[1] * n1 + x[2] * n2 - d) * k > merge for x in pts)

    def set_bar(p, entry, bar):
        qj, _, mid = entry[0], entry[1], entry[2]
        adj[p] = [(e[0], bar) + e[2:] if e is entry else e for e in adj[p]]
        adj[qj] = [(e[0], bar) + e[2:] if (e[0] == p and e[2] is mid) else e for e in adj[qj]]

    # (b): the side a partner face must reach to still cut; (c): the side p must reach
    cut_side = -1 if outer else 1
    fold_side = 1 if outer else -1
    for q in sorted(touching):
        pl = touching[q]
        ids_q = pieces[q][0]
        oq = owner[pieces[q][3]]
        eq = {}
        for a, b in zip(ids_q, ids_q[1:] + ids_q[:1]):
            eq[(a, b) if a < b else (b, a)] = (a, b)
        for entry in list(adj[q]):
            p, bar = entry[0], entry[1]
            op = owner[pieces[p][3]]
            if op == oq:  # (b)
                if bar is not None:
                    keep = tuple(k for k in bar if reaches(
                        [other.V[i] for i in other.faces[partner_face[k]]], pl, cut_side))
                    if keep != bar:
                        set_bar(q, entry, keep or None)
                continue
            if p in touching or bar is not None:  # (c)
                continue
            ids_p = pieces[p][0]
            if not reaches([V[i] for i in ids_p], pl, fold_side):
                continue
            shared = [eq[k] for k in ((a, b) if a < b else (b, a) for a, b in zip(ids_p, ids_p[1:] + ids_p[:1]))
                      if k in eq]
            if len(shared) != 1:
                continue  # (convex pieces share one edge)
            a, b = shared[0]
            pa, pb = V[a], V[b]
            ks, ts = [], []
            for k in pc.face_cuts.get(pieces[p][3], ()):
                if not coplanar(other.owner[partner_face[k]], oq):
                    continue
                A, B, u, t0, t1 = cuts.A[k], cuts.B[k], cuts.ut[k], cuts.t0[k], cuts.t1[k]
                if _off_segment2(A, B, pa) > merge * merge or _off_segment2(A, B, pb) > merge * merge:
                    continue
                ta, tb = _dot(pa, u), _dot(pb, u)
                lo, hi = min(ta, tb), max(ta, tb)
                if min(hi, t1) - max(lo, t0) <= merge:
                    continue
                ts.append(k)
                if lo >= t0 - merge and hi <= t1 + merge:
                    ks.append(k)
            if ts:
                gr.touch[q] = sorted(set(gr.touch[q]) | set(ts))
            if ks:
                set_bar(q, entry, tuple(sorted(set(ks))))


# units of up to this many pieces build their graph with plain loops, larger ones with
# array operations: numpy's fixed cost per call dominates below (~20 pieces: loops ~2x
# cheaper), its lower cost per edge above (~400 pieces: arrays ~1.4x cheaper)
_GRAPH_LOOPS_MAX = 100


class _Graph:
    """Adjacency of a unit's pieces, with barriers and intersection contacts (G5, G6, G8).

    ``adj[p]`` lists ``(q, barrier, midpoint)`` (of the shared edge): ``barrier`` is the
    tuple of intersections whose S holds the shared edge (a cut edge, or a seam between two
    faces of one faceton), else None. ``cent[p]``: the centroid of piece p.
    ``touch[p]``: the intersections piece p touches (for arriving). ``comp[p]``: connected
    component over all edges (computed when asked).

    ``passive_cuts``: the intersections on the unit's passive faces (G6a, set by the
    caller), where the other unit must not arrive; ``arrived``: the intersections the unit
    arrived at (set by :func:`_flood`)."""

    def __init__(self, ctx: _Context, pc: _Pieces):
        self.ctx = ctx
        self.passive_cuts = frozenset()
        self.arrived = set()
        self.V = pc.V
        npieces = len(pc.pieces)
        self.adj: List[list] = [[] for _ in range(npieces)]
        self.reached = [False] * npieces
        self.dist = [math.inf] * npieces
        self._comp = None
        if npieces > _GRAPH_LOOPS_MAX:
            self._build_arrays(ctx, pc)
        else:
            self._build_loops(ctx, pc)

    def _build_loops(self, ctx: _Context, pc: _Pieces):
        """The graph with plain loops, for small units (at ~20 pieces numpy's per-call cost
        dominates): the same values, in the same order, as :meth:`_build_arrays`."""
        V, pieces, cuts, merge = pc.V, pc.pieces, pc.cuts, ctx.merge
        nv = len(V)
        npieces = len(pieces)
        touch = [()] * npieces
        barriers: Dict[int, set] = {}  # edge key -> intersections whose S holds the edge
        shared: Dict[int, List[int]] = {}  # edge key -> the pieces with that edge, in edge order
        planes: Dict[int, list] = {}  # face -> its cutting planes: (n0, n1, n2, d, cuts on it)
        if cuts:
            lg = pc.line_group
            # the cuts by face and cutting plane: one plane test per plane, as _build_arrays
            # (partners on one plane: normal and offset equal as numbers, the same test)
            no, plane_of = ctx.nplanes, ctx.plane_of
            by_plane: Dict[int, List[int]] = {}
            for k, fo in enumerate(zip(cuts.face_arr[pc.side].tolist(), cuts.owners[1 - pc.side])):
                key = fo[0] * no + plane_of[fo[1]]
                ks = by_plane.get(key)
                if ks is None:
                    by_plane[key] = [k]
                else:
                    ks.append(k)
            cn, cd = pc.cn, pc.cd
            for key, ks in by_plane.items():
                pl = cn[ks[0]] + (cd[ks[0]], ks)
                fl = planes.get(key // no)
                if fl is None:
                    planes[key // no] = [pl]
                else:
                    fl.append(pl)
            seg = [u + (t0, t1) for u, t0, t1 in zip(cuts.ut, cuts.t0, cuts.t1)]  # S's direction, span
        met: Dict[int, tuple] = {}  # edge key -> (the cuts it was tested with, those it overlaps)
        cent = []
        for pi, pce in enumerate(pieces):
            ids, labs = pce[0], pce[1]
            fpl = planes.get(pce[3])
            tp = []
            s0 = s1 = s2 = 0.0  # the centroid, summed in order from 0 as _centroid does
            # (an edge's far end is looked up only for the tests that need it)
            for a, b, lab in zip(ids, ids[1:] + ids[:1], labs):
                x0, x1, x2 = V[a]
                s0 += x0
                s1 += x1
                s2 += x2
                key = a * nv + b if a < b else b * nv + a
                s = shared.get(key)
                if s is None:
                    shared[key] = [pi]
                else:
                    s.append(pi)
                if lab[0] == "k":  # a cut edge: every intersection on its line (G8)
                    ks = lg[lab[1]]
                    m = met.get(key)
                    if m is not None and m[0] is ks:  # the piece across the cut: the same tests
                        tp += m[1]
                        continue
                    y0, y1, y2 = V[b]
                elif fpl:  # an original edge: the intersections of its face whose plane holds it
                    ks = []
                    y0, y1, y2 = V[b]
                    for n0, n1, n2, d, g in fpl:
                        # (summed as _build_arrays' einsum('ij,ij->i') sums 3 products:
                        # (x0 n0 + x2 n2) + x1 n1, checked bit for bit)
                        if abs(x0 * n0 + x2 * n2 + x1 * n1 - d) <= merge and \
                                abs(y0 * n0 + y2 * n2 + y1 * n1 - d) <= merge:
                            ks += g
                    if not ks:
                        continue
                else:
                    continue
                over = []
                for k in ks:  # overlap with S_k beyond merge: a contact; within S_k: a barrier
                    u0, u1, u2, t0, t1 = seg[k]  # the edge's span [lo, hi] on S's line
                    lo = x0 * u0 + x1 * u1 + x2 * u2
                    hi = y0 * u0 + y1 * u1 + y2 * u2
                    if hi < lo:
                        lo, hi = hi, lo
                    if (hi if hi < t1 else t1) - (lo if lo > t0 else t0) > merge:
                        over.append(k)
                        if lo >= t0 - merge and hi <= t1 + merge:
                            bs = barriers.get(key)
                            if bs is None:
                                barriers[key] = {k}
                            else:
                                bs.add(k)
                tp += over
                met[key] = (ks, over)
            m = len(ids)
            cent.append((s0 / m, s1 / m, s2 / m))
            if tp:
                touch[pi] = sorted(set(tp))
        self.cent = cent  # per piece: centroid (x, y, z) (for the seeds and the flood)
        self.touch = touch
        # pieces sharing an edge: edges held by two pieces by key, then those held by more
        # (every pair once, in edge order); (the keys are sorted alone: ints compare faster
        # than (key, pieces) tuples)
        pairs, more = [], []
        for key in sorted(shared):
            s = shared[key]
            if len(s) == 2:
                pairs.append((key, s))
            elif len(s) > 2:
                more.append((key, s))
        for key, s in more:
            pairs += [(key, (s[x], s[y])) for x in range(len(s)) for y in range(x + 1, len(s))]
        adj = self.adj
        owner = pc.U.owner
        po = [owner[pce[3]] for pce in pieces]  # per piece: its faceton
        for key, (p, q) in pairs:
            if p == q:
                continue
            bar = None
            bs = barriers.get(key)
            if bs and po[p] == po[q]:  # (one faceton: the same face or a seam)
                bar = tuple(sorted(bs))
            # (midpoints stay lists: the flood only compares them)
            pa, pb = V[key // nv], V[key % nv]
            mid = [0.5 * (pa[0] + pb[0]), 0.5 * (pa[1] + pb[1]), 0.5 * (pa[2] + pb[2])]
            adj[p].append((q, bar, mid))
            adj[q].append((p, bar, mid))

    def _build_arrays(self, ctx: _Context, pc: _Pieces):
        """The graph with array operations, for large units (plain loops cost more there)."""
        V = pc.V
        pieces = pc.pieces
        npieces = len(pieces)
        merge = ctx.merge
        cuts = pc.cuts
        touch_p, touch_k = [], []  # (piece, intersection) contact pairs, as arrays
        adj = self.adj
        # every piece edge as arrays: piece, ends (a -> b as wound)
        L = np.array([len(p[0]) for p in pieces], dtype=np.int64)
        E = int(L.sum())
        ea = np.fromiter(chain.from_iterable([p[0] for p in pieces]), dtype=np.int64, count=E)
        starts = np.cumsum(L) - L
        nxt = np.arange(1, E + 1)
        nxt[starts + L - 1] = starts
        eb = ea[nxt]
        epi = np.repeat(np.arange(npieces), L)
        Vn = pc.vertex_array()
        fo = np.array([p[3] for p in pieces], dtype=np.int64)
        nv = len(V)
        ekey = np.minimum(ea, eb) * nv + np.maximum(ea, eb)
        # pieces sharing an edge (a vertex pair): every pair once, edge x before edge y
        order = np.argsort(ekey, kind="stable")
        sk = ekey[order]
        brk = np.nonzero(np.diff(sk))[0] + 1
        gs = np.diff(np.concatenate(([0], brk, [E])))
        gst = np.concatenate(([0], brk))
        multi = np.nonzero(gs >= 2)[0]
        two = multi[gs[multi] == 2]
        ex, ey = order[gst[two]], order[gst[two] + 1]
        more = multi[gs[multi] > 2]
        if len(more):
            mx, my = [], []
            for g in more.tolist():
                es = order[gst[g]:gst[g] + gs[g]].tolist()
                for x in range(len(es)):
                    for y in range(x + 1, len(es)):
                        mx.append(es[x])
                        my.append(es[y])
            ex = np.concatenate([ex, np.array(mx, dtype=np.int64)])
            ey = np.concatenate([ey, np.array(my, dtype=np.int64)])
        p, q = epi[ex], epi[ey]
        keep = p != q
        ex, p, q = ex[keep], p[keep], q[keep]
        # cut label of every edge (-1: none) and the pieces' centroids, summed vertex by
        # vertex in order as _centroid does (add.accumulate is sequential along its axis;
        # + 0.0 as Python's sum, which starts from 0)
        lk = np.array([l[1] if l[0] == "k" else -1 for l in chain.from_iterable([p[1] for p in pieces])],
                      dtype=np.int64)
        rows_c = np.arange(npieces)
        Ls = L[rows_c]
        if len(rows_c):
            idx = starts[rows_c][:, None] + np.minimum(np.arange(int(Ls.max()))[None, :], (Ls - 1)[:, None])
            acc = np.add.accumulate(Vn[ea[idx]], axis=1)[np.arange(len(rows_c)), Ls - 1] + 0.0
        else:
            acc = np.zeros((0, 3))
        C = acc / L[:, None]
        # per piece: centroid (x, y, z) (for the seeds and the flood)
        self.cent = [tuple(c) for c in C.tolist()]
        if cuts:
            UT, T0, T1 = cuts.ut_arr, cuts.t0_arr, cuts.t1_arr

        def on_cuts(a, b, k):
            """Per (edge, cut): overlap length with S_k beyond merge, and whether the edge
            lies within S_k (the scalar arithmetic, column by column)."""
            pa, pb, u = Vn[a], Vn[b], UT[k]
            ta = pa[:, 0] * u[:, 0] + pa[:, 1] * u[:, 1] + pa[:, 2] * u[:, 2]
            tb = pb[:, 0] * u[:, 0] + pb[:, 1] * u[:, 1] + pb[:, 2] * u[:, 2]
            lo = np.minimum(ta, tb)
            hi = np.maximum(ta, tb)
            t0, t1 = T0[k], T1[k]
            ov = np.minimum(hi, t1) - np.maximum(lo, t0)
            return ov > merge, (lo >= t0 - merge) & (hi <= t1 + merge)

        barriers: Dict[int, set] = {}
        if cuts:
            # contacts of original edges with the intersections of their face (G8). An edge
            # lies on a cut's plane or not whatever the cut: it is tested once per distinct
            # cutting plane of its face (planes equal bit for bit, so the same arithmetic as
            # per cut), and only the (edge, cut) pairs on the plane go on
            nf = len(pc.U.faces)
            oo = cuts.owner_arr[1 - pc.side]
            cf = cuts.face_arr[pc.side]
            key = cf * (ctx.nplanes + 1) + ctx.plane_id[oo]
            order = np.argsort(key, kind="stable")  # cuts by (face, plane)
            sk = key[order]
            gst = np.flatnonzero(np.r_[True, sk[1:] != sk[:-1]])  # one group per (face, plane)
            g_len = np.diff(np.r_[gst, len(sk)])
            g_first = gst
            g_plane = oo[order[gst]]
            g_ks = order
            fng = np.bincount(cf[order[gst]], minlength=nf)  # per face: its planes, first one
            fgo = np.cumsum(fng) - fng
            eng = fng[fo[epi]]
            rsel = np.nonzero((lk == -1) & (eng > 0))[0]
            if len(rsel):
                ng = eng[rsel]
                rows = np.repeat(rsel, ng)
                first = np.cumsum(ng) - ng
                gg = np.arange(len(rows)) - np.repeat(first, ng) + np.repeat(fgo[fo[epi[rsel]]], ng)
                o = g_plane[gg]
                n, d = ctx.N[o], ctx.D[o]
                ra, rb = ea[rows], eb[rows]
                on = (np.abs(np.einsum("ij,ij->i", Vn[ra], n) - d) <= merge) & \
                     (np.abs(np.einsum("ij,ij->i", Vn[rb], n) - d) <= merge)
                sel = np.nonzero(on)[0]
                if len(sel):
                    rows, gg = rows[sel], gg[sel]
                    nk = g_len[gg]
                    first = np.cumsum(nk) - nk
                    kk = g_ks[np.arange(int(nk.sum())) - np.repeat(first, nk) + np.repeat(g_first[gg], nk)]
                    rows = np.repeat(rows, nk)
                    over, within = on_cuts(ea[rows], eb[rows], kk)
                    rows, kk, within = rows[over], kk[over], within[over]
                    touch_p.append(epi[rows])
                    touch_k.append(kk)
                    # a seam (an edge between two faces of one faceton) within S: a barrier
                    for key, k in zip(ekey[rows[within]].tolist(), kk[within].tolist()):
                        s = barriers.get(key)
                        if s is None:
                            barriers[key] = {k}
                        else:
                            s.add(k)
            # cut edges: contacts with every intersection on their line
            csel = np.nonzero(lk >= 0)[0]
            if len(csel):
                K = len(cuts)
                lg = pc.line_group
                k0 = lk[csel]
                # every line group of these edges' cuts once (cuts of one group share its list)
                flat, where = [], {}
                glen = np.zeros(K, dtype=np.int64)
                goff = np.zeros(K, dtype=np.int64)
                for k in np.unique(k0).tolist():
                    grp = lg[k]
                    o = where.get(id(grp))
                    if o is None:
                        o = where[id(grp)] = len(flat)
                        flat.extend(grp)
                    glen[k] = len(grp)
                    goff[k] = o
                gflat = np.array(flat, dtype=np.int64)
                nk = glen[k0]
                rows = np.repeat(csel, nk)
                first = np.cumsum(nk) - nk
                kk = gflat[np.arange(len(rows)) - np.repeat(first, nk) + np.repeat(goff[k0], nk)]
                over, within = on_cuts(ea[rows], eb[rows], kk)
                touch_p.append(epi[rows[over]])
                touch_k.append(kk[over])
                for key in set(ekey[csel].tolist()):
                    if key not in barriers:
                        barriers[key] = set()
                w = over & within
                for key, k in zip(ekey[rows[w]].tolist(), kk[w].tolist()):
                    barriers[key].add(k)
        # touch[p]: the intersections piece p touches, each once
        touch = [()] * npieces
        if touch_p:
            K1 = len(cuts)
            both = np.unique(np.concatenate(touch_p) * K1 + np.concatenate(touch_k))
            tp, tk = both // K1, (both % K1).tolist()
            cnt = np.bincount(tp, minlength=npieces)
            has = np.flatnonzero(cnt)
            ends = np.cumsum(cnt)[has]
            for pi, b0, b1 in zip(has.tolist(), (ends - cnt[has]).tolist(), ends.tolist()):
                touch[pi] = tk[b0:b1]
        self.touch = touch
        # adjacency over shared edges; an edge within several
        # intersections on one line (one plane, several faces) is one barrier: closed when
        # the other unit arrived at any
        if not len(p):
            return
        owner = np.asarray(pc.U.owner, dtype=np.int64)
        fp, fq = fo[p], fo[q]
        same = (fp == fq) | (owner[fp] == owner[fq])
        a, b = np.minimum(ea[ex], eb[ex]), np.maximum(ea[ex], eb[ex])
        M = 0.5 * (Vn[a] + Vn[b])
        bar_of: Dict[int, Optional[tuple]] = {}
        for key, s in barriers.items():
            bar_of[key] = tuple(sorted(s)) or None
        # (midpoints stay lists: the flood only compares them, as tuples would compare)
        for key, pp, qq, sm, mid in zip(ekey[ex].tolist(), p.tolist(), q.tolist(), same.tolist(), M.tolist()):
            bar = bar_of.get(key) if sm else None
            adj[pp].append((qq, bar, mid))
            adj[qq].append((pp, bar, mid))

    def centroid(self, pi):
        """The centroid of piece ``pi`` (the same bits as _centroid gives)."""
        return self.cent[pi]

    @property
    def comp(self) -> List[int]:
        """Connected component of each piece over all edges, barriers included (G6); labels
        only tell the components apart (each is its smallest piece, as _components gives)."""
        if self._comp is None:
            adj = self.adj
            comp = [-1] * len(adj)
            for s in range(len(adj)):  # s: the smallest piece not reached yet
                if comp[s] >= 0:
                    continue
                comp[s] = s
                stack = [s]
                while stack:
                    for e in adj[stack.pop()]:
                        if comp[e[0]] < 0:
                            comp[e[0]] = s
                            stack.append(e[0])
            self._comp = comp
        return self._comp


def _point_poly_dist(p, pts, n, c=None) -> float:
    """Distance from ``p`` to the convex polygon ``pts`` (in the plane with normal ``n``);
    ``c``: the polygon's centroid (:func:`_centroid`) when the caller has it."""
    h = _dot(_sub(p, pts[0]), n)
    q0, q1, q2 = p[0] - n[0] * h, p[1] - n[1] * h, p[2] - n[2] * h
    # inside every edge's half-plane: the distance to the plane (an edge the point lies
    # outside of ends the test)
    for (a0, a1, a2), (w0, w1, w2) in _edge_normals(pts, n, _centroid(pts) if c is None else c):
        if not w0 * (q0 - a0) + w1 * (q1 - a1) + w2 * (q2 - a2) >= 0:
            break
    else:
        return abs(h)
    q = (q0, q1, q2)
    best = math.inf
    m = len(pts)
    for k in range(m):
        a, b = pts[k], pts[(k + 1) % m]
        e = _sub(b, a)
        L2 = _dot(e, e)
        t = 0.0 if L2 == 0 else min(1.0, max(0.0, _dot(_sub(q, a), e) / L2))
        f = (a[0] + e[0] * t, a[1] + e[1] * t, a[2] + e[2] * t)
        best = min(best, _norm(_sub(f, p)))
    return best


def _seeds(ctx: _Context, U: _Unit, pc: _Pieces, gr: _Graph):
    """Seed pieces of a unit with their starting distances (G6, G7)."""
    by_owner: Dict[int, List[int]] = defaultdict(list)
    owner = U.owner
    for pi, p in enumerate(pc.pieces):
        by_owner[owner[p[3]]].append(pi)
    V = gr.V

    tol = ctx.merge

    def dist(p, pi, n):
        # (the inward normals are computed here and not kept: later splits ask for few of
        # these polygons, 8 of 140 in the benchmark)
        return _point_poly_dist(p, [V[i] for i in pc.pieces[pi][0]], n, gr.centroid(pi))

    def piece_of(f, cand):
        """The piece holding the faceton's point, else the nearest one (ties: lowest index)."""
        if len(cand) == 1:
            return cand[0]
        p = ctx.Pt[f]
        n = ctx.Nt[f]
        p0, p1, p2 = p
        box = pc.box
        for pi in cand:  # pieces whose box holds the point are tried first
            lo, hi = box[pi]
            if lo[0] - tol <= p0 <= hi[0] + tol and lo[1] - tol <= p1 <= hi[1] + tol and \
                    lo[2] - tol <= p2 <= hi[2] + tol and dist(p, pi, n) <= tol:
                return pi
        return min(cand, key=lambda pi: (dist(p, pi, n), pi))

    seeds = []
    for f in [f for f in U.kernels if f in by_owner]:  # (the loose unit has ~100 kernels)
        pi = piece_of(f, by_owner[f])
        seeds.append((_norm(_sub(ctx.Pt[f], gr.centroid(pi))), pi))
    if not U.loose:
        gcomp = gr.comp
        seeded = {gcomp[pi] for _, pi in seeds}
        comps: Dict[int, set] = defaultdict(set)
        for pi, p in enumerate(pc.pieces):
            comps[gcomp[pi]].add(owner[p[3]])
        rest = [c for c in comps if c not in seeded]
        if not rest:
            return seeds
        kp = ctx.P[U.kernels[0]]
        rank = ctx.rank
        gaps: Dict[int, float] = {}

        def gap(o):
            """|P[o] - kp| as np.linalg.norm computes it (the square root of BLAS's dot),
            without its checks; once per faceton."""
            g = gaps.get(o)
            if g is None:
                v = ctx.P[o] - kp
                g = gaps[o] = math.sqrt(v.dot(v))
            return g

        for comp in sorted(rest, key=lambda c: min(int(rank[o]) for o in comps[c])):
            f = min(comps[comp], key=lambda o: (int(round(gap(o) / ctx.quantum)), int(rank[o])))
            cand = [q for q in by_owner[f] if gcomp[q] == comp]
            pi = piece_of(f, cand)
            seeds.append((gap(f) + _norm(_sub(ctx.Pt[f], gr.centroid(pi))), pi))
    return seeds


class _Passive(Exception):
    """A unit arrived at an intersection of the other unit's passive faces (_flood)."""


def _flood(ctx: _Context, units, sides, graphs, cuts, seeds=None) -> bool:
    """The propagation of G6: instantaneous floods inside barrier-bounded regions, fronts
    at barriers taken in order of geodesic distance. The intersections each unit arrived
    at are left in ``graphs[u].arrived``. Returns False, with nothing decided, when a unit
    arrives at an intersection of the other unit's passive faces (``passive_cuts``, G6a):
    those faces were left out of the work on the promise that it never would."""
    if seeds is None:
        seeds = [_seeds(ctx, units[u], sides[u], graphs[u]) for u in (0, 1)]
    arrived = [set(), set()]
    closed = opened = 0
    fronts = []
    q = ctx.quantum

    def flood(u, starts):
        gr = graphs[u]
        heap = list(starts)
        heapq.heapify(heap)
        reached, adj, touch, dist, cent = gr.reached, gr.adj, gr.touch, gr.dist, gr.cent
        got = arrived[u]
        rank = units[u].rank
        watch = graphs[1 - u].passive_cuts
        pop, push = heapq.heappop, heapq.heappush
        sqrt = math.sqrt
        while heap:
            d, pi = pop(heap)
            if reached[pi]:
                continue
            reached[pi] = True
            dist[pi] = d
            tp = touch[pi]
            if tp:
                got.update(tp)
                if watch and not watch.isdisjoint(tp):
                    raise _Passive  # arrived at a passive intersection of the other unit
            c0, c1, c2 = cent[pi]
            for qj, bar, mid in adj[pi]:  # neighbour, barrier, midpoint of the shared edge
                if reached[qj]:
                    continue
                # the steps centroid -> midpoint -> neighbour's centroid (as _norm(_sub(.))
                # computes them), made here for the edges the flood takes (~60 % of them)
                m0, m1, m2 = mid
                d0, d1, d2 = m0 - c0, m1 - c1, m2 - c2
                dm = d + sqrt(d0 * d0 + d1 * d1 + d2 * d2)
                e0, e1, e2 = cent[qj]
                d0, d1, d2 = m0 - e0, m1 - e1, m2 - e2
                w2 = sqrt(d0 * d0 + d1 * d1 + d2 * d2)
                if bar is None:
                    push(heap, (dm + w2, qj))
                else:
                    # the front's key: distance, then midpoint, in quanta (computed here,
                    # for the few edges that become fronts, not for every edge of the graph)
                    mq = [round(mid[0] / q), round(mid[1] / q), round(mid[2] / q)]
                    push(fronts, ((round(dm / q), mq, rank, u, qj), qj, bar, dm, mid, w2))

    try:
        for u in (0, 1):
            flood(u, seeds[u])
        while fronts:
            key, qj, bar, dm, mid, w2 = heapq.heappop(fronts)
            u = key[3]
            gr = graphs[u]
            if gr.reached[qj]:
                continue
            if not arrived[1 - u].isdisjoint(bar):
                closed += 1
                continue  # closed intersection
            opened += 1
            flood(u, [(dm + w2, qj)])
    except _Passive:
        return False
    for u in (0, 1):
        graphs[u].arrived = arrived[u]
    ctx.stats["closed_fronts"] += closed
    ctx.stats["open_fronts"] += opened
    return True


def _rebuild(U: _Unit, pc: _Pieces, keep, whole=frozenset()):
    """The unit's new mesh: the faces left out of the pair (untouched components, passive
    faces, and the faces ``whole`` left as they were, G6a) and the pieces reached by the
    propagation. Vertex ids stay (new vertices were appended), so the untouched faces are
    reused as they are; unused vertices are left to the assembly."""
    inside = set(pc.subset).difference(whole)
    rest = list(filterfalse(inside.__contains__, range(len(U.faces))))
    faces = list(map(U.faces.__getitem__, rest))
    owner = list(map(U.owner.__getitem__, rest))
    src = list(map(U.src.__getitem__, rest))
    # (take with an index array: several times faster than indexing with the list)
    at = np.fromiter(rest, dtype=np.int64, count=len(rest))
    lo, hi = [U.flo.take(at, 0)], [U.fhi.take(at, 0)]
    plo, phi, origin = [], [], []
    for pi, (ids, labs, srcs, fi) in enumerate(pc.pieces):
        if keep[pi] and fi in inside:
            faces.append(ids)
            owner.append(U.owner[fi])
            src.append(list(srcs))
            plo.append(pc.box[pi][0])
            phi.append(pc.box[pi][1])
            origin.append(U.faces[fi])
    if plo:  # (fromiter: faster than np.array on a list of tuples, same values)
        n = 3 * len(plo)
        lo.append(np.fromiter(chain.from_iterable(plo), dtype=float, count=n).reshape(-1, 3))
        hi.append(np.fromiter(chain.from_iterable(phi), dtype=float, count=n).reshape(-1, 3))
    # components: the faces left out keep theirs (the touched components are whole ones,
    # and the new pieces' edges are their faces' edges or new), the kept pieces get theirs;
    # worked out only when the unit is asked for them (half the units meet no later pair)
    old, nv0, new = U.comp, len(U.V), faces[len(rest):]

    def comp():
        kept = _edge_components(new, nv0, origin, faces[:len(rest)])
        if kept is None:
            return None
        base = max(old) + 1 if old else 0
        return list(map(old.__getitem__, rest)) + [base + c for c in kept]

    U.set_mesh(pc.V, faces, owner, src, (np.concatenate(lo), np.concatenate(hi)),
               pc.vertex_array(), comp)


# ------------------------------------------------------------------------------------------
# assembly of a group's mesh (G9)
# ------------------------------------------------------------------------------------------
def _assemble(ctx: _Context, units: List[_Unit], lines) -> Mesh:
    merge = ctx.merge
    # the units' used vertices, numbered in order of first use (unit by unit, face by face:
    # dict.fromkeys keeps the first insertion's order, in one call), their rows picked from
    # all the units' vertex arrays at once
    arrays, picks, firsts = [], [], []
    base = 0
    for U in units:
        if U.faces:
            arrays.append(U.Va)
            first = list(dict.fromkeys(chain.from_iterable(U.faces)))
            picks.extend([base + v for v in first])
            firsts.append((U, first))
            base += len(U.Va)
    group_names = sorted({ctx.names[k] for U in units for k in U.members})
    if not firsts:
        return Mesh(np.zeros((0, 3)), [], [], empty=tuple(group_names))
    flat = np.concatenate(arrays).take(picks, 0)  # (take: some 3x cheaper than [picks] here)
    if len(flat) <= 64:  # (every pair compared, as close_pairs does for so few points)
        uniq, inv = _fuse_few(flat.tolist(), merge)
    else:
        # np.unique(lab, return_inverse=True) without its sort: each cluster's label is its
        # smallest index, which labels itself; a label's rank counts the labels below it
        lab = clusters(flat, merge)
        head = lab == np.arange(len(lab))
        uniq = np.flatnonzero(head)
        inv = (np.cumsum(head) - 1)[lab].tolist()
    # the faces by their fused vertices (a unit's vertex -> its pick -> its cluster), made
    # once; the edge sources shared with the units (faces that change get new lists: none
    # is changed in place)
    faces, owners, srcs = [], [], []
    at = 0
    for U, first in firsts:
        fused = dict(zip(first, inv[at:at + len(first)]))
        at += len(first)
        faces += [[fused[v] for v in f] for f in U.faces]
        owners += U.owner
        srcs += U.src
    # (uniq ascending: as many as the points only when every point is its own cluster)
    verts = flat if len(uniq) == len(flat) else flat.take(uniq, 0)
    vt = verts.tolist()  # (rows of three floats, for the loops over few vertices)
    out_f, out_o, out_s, out_c = _clean_all(ctx, faces, owners, srcs, verts, vt)
    cleaned = list(out_f)
    _t_junctions(ctx, verts, out_f, out_s, lines)
    # the windings _clean found, for the faces _t_junctions left as they were (it replaces
    # the lists of those it changes)
    out_c = [cw if f is g else None for cw, f, g in zip(out_c, out_f, cleaned)]
    table = _merge_coplanar(ctx, verts, vt, out_f, out_o, out_s, out_c)
    # canonical order: by owner rank, then by smallest vertex (lexicographic)
    if len(out_f) < 64:  # few faces: plain min and indexing (numpy's cost per call dominates)
        low = [tuple(map(min, zip(*[vt[v] for v in f]))) for f in out_f]
        rank = ctx.rank
        rk = [int(rank[o]) for o in out_o]
    else:
        # each face's smallest corner: the minima of its vertices' rows, face by face (the
        # faces as arrays from the edge table of _merge_coplanar's last pass, on these
        # faces, else made here: _orient reads it too)
        if table is None:
            table = _edge_table(out_f, len(verts))
        L, ids = table[:2]
        low = np.minimum.reduceat(verts[ids], np.cumsum(L) - L, axis=0).tolist()
        rk = ctx.rank[np.asarray(out_o, dtype=np.int64)].tolist()
    # (sorting the keys with the index, which breaks ties as a stable sort does, without a
    # key function's call per face)
    order = [i for _, _, i in sorted(zip(rk, low, range(len(out_f))))]
    out_f = [out_f[i] for i in order]
    out_o = [out_o[i] for i in order]
    out_s = [out_s[i] for i in order]
    used = set(chain.from_iterable(out_f))
    if len(used) < len(verts):  # (else every vertex is used: the numbering stays)
        used = sorted(used)
        re = {v: k for k, v in enumerate(used)}
        verts = verts[used]
        out_f = [[re[v] for v in f] for f in out_f]
    _orient(verts, out_f, out_s, None if table is None else _uses_reordered(table, order))
    names = [ctx.names[o] for o in out_o]
    present = set(names)
    box = tuple(fi for fi, s in enumerate(out_s) if BOX_SOURCE in s)
    empty = tuple(n for n in group_names if n not in present)
    return Mesh._trusted(verts, out_f, names, box_faces=box,  # (it makes the faces tuples)
                         edge_sources=list(map(tuple, out_s)), empty=empty)


def _fuse_few(P, radius):
    """For a few points ``P`` (rows of three floats): (uniq, inv) as
    np.unique(clusters(P, radius), return_inverse=True) gives them (as lists), in plain
    Python.

    The pairs within ``radius`` by the test of spatial._within, (d0^2 + d2^2) + d1^2 <= r^2
    (einsum's order for three products), looked at only where the x's differ by at most
    2 r (farther, d0^2 alone exceeds r^2); each cluster labelled with its smallest index."""
    n = len(P)
    r2 = radius * radius
    if not r2 > 1e-280:  # (a square that could underflow: numpy's way)
        lab = clusters(np.asarray(P, dtype=float).reshape(-1, 3), radius)
        uniq, inverse = np.unique(lab, return_inverse=True)
        return uniq.tolist(), inverse.tolist()
    far = 2.0 * radius
    root = list(range(n))
    joined = False

    def find(i):
        while root[i] != i:
            i = root[i]
        return i

    by_x = sorted(range(n), key=[p[0] for p in P].__getitem__)
    for k, i in enumerate(by_x):
        p0, p1, p2 = P[i]
        for j in by_x[k + 1:]:
            q0, q1, q2 = P[j]
            if q0 - p0 > far:
                break
            d0, d1, d2 = p0 - q0, p1 - q1, p2 - q2
            if d0 * d0 + d2 * d2 + d1 * d1 <= r2:
                a, b = find(i), find(j)
                if a != b:  # the smaller index stays the root
                    if a < b:
                        root[b] = a
                    else:
                        root[a] = b
                    joined = True
    if not joined:  # (every point its own cluster)
        return root, list(root)
    lab = [find(i) for i in range(n)]
    uniq = sorted(set(lab))
    at = {v: k for k, v in enumerate(uniq)}
    return uniq, [at[v] for v in lab]


def _clean_all(ctx, faces, owners, srcs, verts, vt):
    """_clean of every face (its vertex ids after fusion), in order: (faces, owners, srcs,
    cws), ``cws`` whether each face runs clockwise about its owner's normal.

    Many faces (of 3 vertices or more): the faces with distinct vertices (nearly all) are
    tested at once, the area and perimeter summed edge by edge in the same order
    (add.accumulate along a row is sequential; the padding adds zeros), the others
    one by one."""
    merge = ctx.merge
    out_f, out_o, out_s, out_c = [], [], [], []
    L = np.fromiter(map(len, faces), dtype=np.int64, count=len(faces))
    if len(faces) < 200 or L.min() < 3:
        for f, o, s in zip(faces, owners, srcs):
            for ids, ss, cw in _clean(f, s, vt, ctx.Nt[o], merge):
                out_f.append(ids); out_o.append(o); out_s.append(ss); out_c.append(cw)
        return out_f, out_o, out_s, out_c
    k = np.arange(int(L.max()))[None, :]
    valid = k < L[:, None]
    # the faces' vertex ids, each row padded with the face's first vertex: an edge's end is
    # then the next in the row (the first after the last), and the padding's edges, with
    # equal ends, add exactly 0.0 (a1 * a2 - a2 * a1, a length of 0)
    flat = np.fromiter(chain.from_iterable(faces), dtype=np.int64, count=int(L.sum()))
    pid = flat[(np.cumsum(L) - L)[:, None] + np.where(valid, k, 0)]
    # a repeated vertex: equal neighbours in the sorted row (the padding made distinct)
    srt = np.sort(np.where(valid, pid, -1 - k), axis=1)
    simple = (~(srt[:, 1:] == srt[:, :-1]).any(axis=1)).tolist()
    nxt = np.concatenate([pid[:, 1:], pid[:, :1]], axis=1)
    # (the coordinates one at a time: rows of floats, cheaper than the last axis of 3)
    a0, a1, a2 = (verts[:, j][pid] for j in range(3))
    b0, b1, b2 = (verts[:, j][nxt] for j in range(3))
    e0, e1, e2 = b0 - a0, b1 - a1, b2 - a2

    def total(t):  # the row's terms summed left to right
        return np.add.accumulate(t, axis=1)[:, -1]

    x0 = total(a1 * b2 - a2 * b1)
    x1 = total(a2 * b0 - a0 * b2)
    x2 = total(a0 * b1 - a1 * b0)
    per = total(np.sqrt(e0 * e0 + e1 * e1 + e2 * e2))
    N = ctx.N[np.asarray(owners, dtype=np.int64)]
    dot = x0 * N[:, 0] + x1 * N[:, 1] + x2 * N[:, 2]
    keep = (~(np.abs(0.5 * dot) <= merge * per)).tolist()
    for f, o, s, ok, kp, cw in zip(faces, owners, srcs, simple, keep, (dot < 0).tolist()):
        if ok:
            if kp:
                out_f.append(f); out_o.append(o); out_s.append(s); out_c.append(cw)
            continue
        for ids, ss, cw in _clean(f, s, vt, ctx.Nt[o], merge):
            out_f.append(ids); out_o.append(o); out_s.append(ss); out_c.append(cw)
    return out_f, out_o, out_s, out_c


def _clean(ids, srcs, vt, normal, merge):
    """A face after vertex fusion: collapsed edges dropped, a face pinched at a repeated
    vertex split into its loops, loops thinner than ``merge`` dropped (as the plain
    kernel's assembly does). ``normal``: the owner's normal as a tuple of floats. The
    loops kept as (ids, srcs, cw), ``cw`` whether the loop runs clockwise about the normal
    (its area's sign, as _wound finds it)."""
    if len(set(ids)) == len(ids):  # nothing fused here: no collapsed edge, no pinch
        loops = [(ids, srcs)]
    else:
        loops = _loops(ids, srcs)
    out = []
    n0, n1, n2 = normal
    for f, s in loops:
        if len(f) < 3:
            continue
        P = [vt[i] for i in f]
        # area about n and perimeter (_cross, _norm(_sub) and _dot inlined, same order)
        x0 = x1 = x2 = 0.0
        per = 0.0
        for (a0, a1, a2), (b0, b1, b2) in zip(P, P[1:] + P[:1]):
            x0 += a1 * b2 - a2 * b1
            x1 += a2 * b0 - a0 * b2
            x2 += a0 * b1 - a1 * b0
            e0, e1, e2 = b0 - a0, b1 - a1, b2 - a2
            per += math.sqrt(e0 * e0 + e1 * e1 + e2 * e2)
        dot = x0 * n0 + x1 * n1 + x2 * n2
        if abs(0.5 * dot) <= merge * per:
            continue
        out.append((f, s, dot < 0))
    return out


def _loops(ids, srcs):
    """The loops of a face whose vertex ids repeat: collapsed edges (an id twice in a row)
    dropped, then split at each repeated vertex."""
    m = len(ids)
    n_ids, n_s = [], []
    for k in range(m):
        if ids[k] != ids[(k + 1) % m]:
            n_ids.append(ids[k]); n_s.append(srcs[k])
    loops = []
    stack = [(n_ids, n_s)]
    while stack:
        f, s = stack.pop()
        seen = {}
        split = None
        for k, v in enumerate(f):
            if v in seen:
                split = (seen[v], k)
                break
            seen[v] = k
        if split is None:
            loops.append((f, s))
            continue
        i, j = split
        stack.append((f[i:j], s[i:j]))
        stack.append((f[:i] + f[j:], s[:i] + s[j:]))
    return loops


def _t_junctions(ctx, verts, faces, srcs, lines):
    """Insert vertices lying inside edges along the intersection lines (G9). ``lines``:
    chunks (X0, U) of lines x0 + t u, one row per line."""
    if not lines:
        return
    tol = ctx.merge
    # one key per line: lines equal within the tolerances (direction to 1e-9, the foot of
    # the origin to ``tol``), whichever way their direction points, have one key, and the
    # first of equal keys is kept, in order. (Lines given twice bit for bit, nine in ten:
    # the cuts of one pair of planes found by several pairs of units, have one key, so
    # their first is the row kept: one _first_rows of the keys, on all the rows, keeps
    # what a first one of the rows' bits, then of the keys, kept)
    X0 = np.concatenate([x for x, _ in lines])
    U = np.concatenate([u for _, u in lines])
    k = np.argmax(np.abs(U), axis=1)
    U = np.where((U[np.arange(len(U)), k] < 0)[:, None], -U, U)
    ux = np.matmul(U[:, None, :], X0[:, :, None])[:, 0, 0]  # u @ x0, row by row
    # (+ 0.0: a rounded -0.0 is the key 0.0, as Python compares them)
    keep = _first_rows(np.hstack([np.round(U / 1e-9), np.round((X0 - U * ux[:, None]) / tol)]) + 0.0).tolist()
    # the vertices on each line (within tol) and their positions along it, for all lines
    # in a few batches (the same arithmetic as line by line), kept in the lines' order (as
    # lists: slices of a list are cheaper than of an array, and the loops below want lists)
    found = {}

    def record(sel, rows, cols, tv):  # the lines of ``sel`` with three vertices or more
        cols, tv = cols.tolist(), tv.tolist()
        b = 0
        for li, e in zip(sel, np.cumsum(np.bincount(rows, minlength=len(sel))).tolist()):
            if e - b >= 3:
                found[li] = (cols[b:e], tv[b:e])
            b = e

    # the lines along a coordinate axis k (u = e_k exactly, nearly all of them in scenes of
    # boxes) without the matmul: there T = w_k and the offset is w with its k-th component
    # zeroed, exactly (u's zeros make zero products and its 1 an exact one, whatever order
    # or fused multiply-add the matmul uses), so D2 is the sum of the other two squares bit
    # for bit (adding the zero changes nothing); only a zero T's sign could differ, which
    # none of the comparisons below sees
    Uk = U[keep]
    ax = np.argmax(Uk, axis=1)
    ax = np.where(((Uk == 0.0).sum(axis=1) == 2) & (Uk.max(axis=1) == 1.0), ax, -1).tolist()
    by = [None] * 3  # per coordinate: the vertices' order along it and their coordinates
    for k in range(3):
        sel = [li for li, a in zip(keep, ax) if a == k]
        if sel:
            for c in range(3):
                if c != k and by[c] is None:
                    order = np.argsort(verts[:, c], kind="stable")
                    by[c] = (order, verts[order, c])
            record(sel, *_axis_hits(verts, X0[sel], k, tol, by))
    # the other lines in batches of some 20,000 (line, vertex) pairs: arrays of a few
    # hundred kB, which the allocator reuses (batches ten times larger were mapped afresh
    # each time, twice as slow); each line's arithmetic is the same whatever the batch. A
    # batch's lines share the coordinate j in which their direction is smallest: the
    # offset's j-th component alone (o_j, as below) already rules out nearly every vertex,
    # since |o_j| > 2 tol makes D2 >= o_j^2 > tol^2 (a rounded sum of non-negative terms
    # is at least each)
    step = max(1, 20000 // max(1, len(verts)))
    jmin = np.argmin(np.abs(Uk), axis=1).tolist()
    screen = 2.0 * tol if tol * tol > 1e-280 else np.inf  # (a square that could underflow)
    for jj in range(3):
        group = [li for li, j, a in zip(keep, jmin, ax) if j == jj and a < 0]
        for c in range(0, len(group), step):
            sel = group[c:c + step]
            Xs, Us = X0[sel], U[sel]
            # W = verts - x0 per line, filled one coordinate at a time (the same subtractions
            # as the broadcast over the last axis of 3, which is several times slower); T
            W = np.empty((len(sel), len(verts), 3))
            for j in range(3):
                np.subtract(verts[:, j], Xs[:, j, None], out=W[:, :, j])
            T = np.matmul(W, Us[:, :, None])[:, :, 0]
            rows, cols = np.nonzero(np.abs(W[:, :, jj] - T * Us[:, jj, None]) <= screen)
            # D2 = |W - T u|^2 as einsum("lij,lij->li") of the offsets sums it, (o0^2 +
            # o2^2) + o1^2, for the pairs left
            Wc, tv, Uc = W[rows, cols], T[rows, cols], Us[rows]
            o0, o1, o2 = (Wc[:, j] - tv * Uc[:, j] for j in range(3))
            ok = o0 * o0 + o2 * o2 + o1 * o1 <= tol * tol
            record(sel, rows[ok], cols[ok], tv[ok])  # (ascending per line)
    on_lines = [found[li] for li in keep if li in found]
    if not on_lines:
        return
    # every edge of the faces as they came, to find for all lines at once the faces with an
    # edge on a line that has a vertex of the line inside; only those, and the faces changed
    # by an earlier line, are looked at edge by edge (the others would be left as they are)
    cand_of = _edge_line_faces(faces, on_lines, len(verts), tol)
    changed_at: Dict[int, set] = {}  # vertex -> the faces changed so far that hold it
    for li, (onl, tl) in enumerate(on_lines):
        cand = cand_of.get(li, set())
        # (the line's vertices held by changed faces, few of them: one set intersection
        # instead of a look-up per vertex)
        for v in changed_at.keys() & onl:
            cand |= changed_at[v]
        if not cand:
            continue
        onset = set(onl)
        tv = dict(zip(onl, tl))
        along = sorted(zip(tl, onl))  # (position, vertex) in order along the line
        ts = [x for x, _ in along]
        for fi in sorted(cand):
            f = faces[fi]
            m = len(f)
            ins = None  # edge index -> the vertices inside it, in order from its start
            fset = None
            for k in range(m):
                a = f[k]
                if a not in onset:
                    continue
                b = f[k + 1] if k + 1 < m else f[0]
                if b not in onset:
                    continue
                if fset is None:
                    fset = set(f)
                ta, tb = tv[a], tv[b]
                lo, hi = min(ta, tb), max(ta, tb)
                inner = [v for x, v in along[bisect_right(ts, lo + tol):bisect_left(ts, hi - tol)]
                         if v not in fset]
                if inner:
                    if ta > tb:
                        inner.reverse()
                    if ins is None:
                        ins = {}
                    ins[k] = inner
                    # a vertex goes into one edge only (a face folded back onto the line,
                    # within tol, has two edges around it)
                    fset.update(inner)
            if ins is None:
                continue
            sf = srcs[fi]
            new_f, new_s = [], []
            for k in range(m):
                new_f.append(f[k]); new_s.append(sf[k])
                put = ins.get(k)
                if put:
                    for v in put:
                        new_f.append(v); new_s.append(sf[k])
            faces[fi] = new_f
            srcs[fi] = new_s
            for v in new_f:  # (a face only gains vertices: once held, held for good)
                changed_at.setdefault(v, set()).add(fi)


def _axis_hits(verts, X, k, tol, by):
    """The (line, vertex) pairs within ``tol`` for lines x + t e_k (``X``: their points), as
    _t_junctions tests them (D2 the sum of the squares of the offset's two other
    components): (rows, cols, t) ascending by line, then by vertex. ``by[c]``: the
    vertices' order along coordinate c and their coordinates in that order.

    Only the vertices whose c-th coordinate lies in a window about the line's are tested,
    for the one of the two other coordinates c with fewer of them (found by bisection in
    the sorted coordinates): a pair within tol has |w_c| <= 2 tol (its square alone is at
    most tol^2, and 4 tol^2 exceeds that), and the window is wider by 2 tol and by far
    more than the roundings of w_c and of the window's ends."""
    best = None
    for c in ((k + 1) % 3, (k + 2) % 3):
        order, vc = by[c]
        # (no window where squares could underflow)
        w = 4.0 * tol + 1e-12 * np.abs(X[:, c]) if tol * tol > 1e-280 else np.inf
        lo = np.searchsorted(vc, X[:, c] - w, "left")
        count = np.searchsorted(vc, X[:, c] + w, "right") - lo
        if best is None or count.sum() < best[2].sum():
            best = (order, lo, count)
    order, lo, count = best
    rows = np.repeat(np.arange(len(X)), count)
    cols = order[np.arange(len(rows)) - np.repeat(np.cumsum(count) - count - lo, count)]
    i, j = (k + 1) % 3, (k + 2) % 3
    wi = verts[cols, i] - X[rows, i]
    wj = verts[cols, j] - X[rows, j]
    ok = wi * wi + wj * wj <= tol * tol
    key = np.sort(rows[ok] * len(verts) + cols[ok])  # (the window's vertices: in order along c)
    rows, cols = key // len(verts), key % len(verts)
    return rows, cols, verts[cols, k] - X[rows, k]


def _edge_line_faces(faces, on_lines, nv, tol):
    """For each line (index into ``on_lines``: (its vertices, their positions), lists), the
    faces with an edge whose two ends are on the line and which holds a vertex of the line
    strictly inside (positions within ``tol`` of the ends excluded): {line: faces}.

    All lines at once (a few numpy calls in all, instead of some ten per line): each
    edge is joined to the lines through its first end, kept where its other end is on the
    line too, and compared with every position on the line (in rows padded with NaN,
    which compares false)."""
    EL = np.fromiter(map(len, faces), dtype=np.int64, count=len(faces))
    EA = np.fromiter(chain.from_iterable(faces), dtype=np.int64, count=int(EL.sum()))
    nxt = np.arange(1, len(EA) + 1)
    nxt[np.cumsum(EL) - 1] = np.cumsum(EL) - EL
    EB = EA[nxt]
    EF = np.repeat(np.arange(len(faces)), EL)
    n_on = [len(on) for on, _ in on_lines]
    LID = np.repeat(np.arange(len(on_lines)), n_on)  # the lines' vertices, line by line
    VID = np.fromiter(chain.from_iterable(on for on, _ in on_lines), dtype=np.int64, count=len(LID))
    TT = np.fromiter(chain.from_iterable(t for _, t in on_lines), dtype=float, count=len(LID))
    key = LID * nv + VID  # ascending: each line's vertices are ascending
    by_v = np.argsort(VID, kind="stable")
    vcount = np.bincount(VID, minlength=nv)
    vstart = np.cumsum(vcount) - vcount
    # (edge, line through its first end) pairs, kept where the other end is on the line
    e = np.flatnonzero((vcount[EA] > 0) & (vcount[EB] > 0))
    c = vcount[EA[e]]
    pe = np.repeat(e, c)
    ma = by_v[np.arange(len(pe)) - np.repeat(np.cumsum(c) - c, c) + np.repeat(vstart[EA[e]], c)]
    L = LID[ma]
    kb = L * nv + EB[pe]
    if len(on_lines) * nv <= 4000000:  # (line, vertex) -> its row, looked up in a table
        at = np.full(len(on_lines) * nv, -1, dtype=np.int64)
        at[key] = np.arange(len(key))
        mb = at[kb]
        hit = mb >= 0
    else:
        mb = np.minimum(np.searchsorted(key, kb), len(key) - 1)
        hit = key[mb] == kb
    pe, L, ta, tb = pe[hit], L[hit], TT[ma[hit]], TT[mb[hit]]
    # a position x on the line with min(ta, tb) + tol < x < max(ta, tb) - tol (as the
    # searchsorted counts of positions below both bounds differ); pairs in chunks of
    # about a million comparisons
    width = max(n_on)
    TP = np.full((len(on_lines), width), np.nan)
    TP[LID, np.arange(len(LID)) - np.repeat(np.cumsum(n_on) - n_on, n_on)] = TT
    lo, hi = np.minimum(ta, tb) + tol, np.maximum(ta, tb) - tol
    step = max(1, 1000000 // width)
    inner = np.concatenate([((TP[L[i:i + step]] > lo[i:i + step, None]) &
                             (TP[L[i:i + step]] < hi[i:i + step, None])).any(axis=1)
                            for i in range(0, len(pe), step)] or [np.zeros(0, dtype=bool)])
    cand_of: Dict[int, set] = {}
    for li, fi in zip(L[inner].tolist(), EF[pe[inner]].tolist()):
        cand_of.setdefault(li, set()).add(fi)
    return cand_of


def _first_rows(A: np.ndarray) -> np.ndarray:
    """Indices of the first of each set of rows of ``A`` equal bit for bit, ascending.

    The rows' bits as integers, sorted column by column (lexsort is stable: equal rows
    keep their order, the first leads), which is cheaper than np.unique of the rows as
    opaque records."""
    A = np.ascontiguousarray(A)
    bits = A.view(np.dtype("i%d" % A.dtype.itemsize))
    order = np.lexsort(bits.T[::-1])
    S = bits[order]
    lead = np.ones(len(S), dtype=bool)
    lead[1:] = (S[1:] != S[:-1]).any(axis=1)
    return np.sort(order[lead])


def _merge_coplanar(ctx, verts, vt, faces, owners, srcs, cws):
    """Merge two faces of one faceton sharing an edge used by no other face, while the
    union stays convex (G9). Faces are removed in place (lists shrink). ``verts``: the
    vertices, ``vt`` the same as lists of floats; ``cws``: whether each face runs
    clockwise about its owner's normal, where known (else None). Returns the edge table (_edge_table) of the faces left, if
    the last search for pairs made one."""
    if len(set(owners)) == len(owners):  # no two faces of one faceton: no pair to merge
        return None
    nrm = ctx.Nt  # the owners' normals as tuples
    # pairs of faces (as they were) whose union is not convex: not retried. The faces are
    # named by numbers, a new one when a face changes: cheaper keys than the faces'
    # vertices, and the same pairs skipped (two faces equal to a refused pair but named
    # otherwise would only be refused again: a refusal depends on the vertices alone)
    failed = set()
    name = list(range(len(faces)))
    fresh = len(faces)
    # each face wound counter-clockwise (_wound) when first tried, kept until it changes
    wound: List[Optional[tuple]] = [None] * len(faces)
    first_pass = True
    while True:
        merged = False
        dead = set()
        changed = set()  # the faces merged into during this pass
        pairs, table, uses = _merge_pairs(faces, owners, len(vt))
        # the first pass's pairs that _refused_at refuses, found for all at once (most
        # pairs are refused there); a pair with a face changed since is tested as it is
        sure = [False] * len(pairs)
        if first_pass and uses is not None:
            sure = _refused_all(verts, table, uses, cws, ctx.N[np.asarray(owners, dtype=np.int64)], ctx.merge)
        first_pass = False
        for (p, q, edge), refused in zip(pairs, sure):
            if p in dead or q in dead:
                continue
            fk = (name[p], name[q])
            if fk in failed:
                continue
            if refused and p not in changed and q not in changed:
                failed.add(fk)
                continue
            n = nrm[owners[p]]
            wa = wound[p]
            if wa is None:
                wa = wound[p] = _wound(vt, faces[p], srcs[p], n, cws[p])
            wb = wound[q]
            if wb is None:
                wb = wound[q] = _wound(vt, faces[q], srcs[q], n, cws[q])
            res = None
            if not _refused_at(vt, wa[0], wb[0], edge, n, ctx.merge):
                res = _union(vt, wa, wb, n, ctx.merge)
            if res is None:
                failed.add(fk)
                continue
            faces[p], srcs[p] = res
            wound[p] = cws[p] = None
            changed.add(p)
            name[p] = fresh
            fresh += 1
            dead.add(q)
            merged = True
        if not merged:
            return table
        keep = [i for i in range(len(faces)) if i not in dead]
        faces[:] = [faces[i] for i in keep]
        owners[:] = [owners[i] for i in keep]
        srcs[:] = [srcs[i] for i in keep]
        wound = [wound[i] for i in keep]
        cws = [cws[i] for i in keep]
        name = [name[i] for i in keep]


def _merge_pairs(faces, owners, nv):
    """The pairs (p, q), p < q, of faces of one faceton sharing an edge used by no other
    face, in the order of the edges' first use (face by face, edge by edge), each with
    that edge: (p, q, (a, b)), a < b; and, if made, the faces' edge table (_edge_table)
    and the pairs' two uses of their edges in it (arrays), else None, None."""
    ne = sum(map(len, faces))
    if ne < 400:
        # few edges: a dict of the edges' users (numpy's fixed cost per call would dominate)
        edge_users: Dict[tuple, List[int]] = defaultdict(list)
        for fi, f in enumerate(faces):
            for a, b in zip(f, f[1:] + f[:1]):
                edge_users[(a, b) if a < b else (b, a)].append(fi)
        return [(u[0], u[1], e) for e, u in edge_users.items()
                if len(u) == 2 and u[0] != u[1] and owners[u[0]] == owners[u[1]]], None, None
    # each key's users are its first two uses, the pairs ordered by the key's first use
    table = _edge_table(faces, nv)
    _, EA, EB, EF, u, w = table
    P, Q = EF[u], EF[w]
    ow = np.asarray(owners)
    ok = np.flatnonzero((P != Q) & (ow[P] == ow[Q]))
    ok = ok[np.argsort(u[ok], kind="stable")]
    first = u[ok]
    pairs = zip(P[ok].tolist(), Q[ok].tolist(),
                zip(np.minimum(EA, EB)[first].tolist(), np.maximum(EA, EB)[first].tolist()))
    return list(pairs), table, (first, w[ok])


def _edge_table(faces, nv):
    """Every edge of ``faces`` (face by face, edge by edge) as arrays, and the edges whose
    key (their ends, unordered) is used exactly twice: (L, EA, EB, EF, u, w), the faces'
    lengths, each edge's ends and face, and the first and second use of each such key,
    by sorting the keys stably."""
    L = np.fromiter(map(len, faces), dtype=np.int64, count=len(faces))
    ne = int(L.sum())
    EA = np.fromiter(chain.from_iterable(faces), dtype=np.int64, count=ne)
    nxt = np.arange(1, ne + 1)
    nxt[np.cumsum(L) - 1] = np.cumsum(L) - L
    EB = EA[nxt]
    key = np.minimum(EA, EB) * nv + np.maximum(EA, EB)
    order = np.argsort(key, kind="stable")
    ks = key[order]
    new = np.ones(ne, dtype=bool)  # where each key's run of uses starts, in sorted order
    new[1:] = ks[1:] != ks[:-1]
    starts = np.flatnonzero(new)
    two = starts[np.diff(np.append(starts, ne)) == 2]  # the keys used exactly twice
    return L, EA, EB, np.repeat(np.arange(len(faces)), L), order[two], order[two + 1]


def _uses_reordered(table, order):
    """What _face_neighbours reads of the edge table ``table`` (_edge_table), for its faces
    taken in ``order`` (each face's edges move with it) and renumbered by an increasing
    map (which keeps a < b of every edge): (EF, u, w, fwd), fwd = a < b per edge.

    Some ten numpy calls: cheaper than a table made afresh (its keys' sort above all)."""
    L, EA, EB, EF, u, w = table
    rank = np.empty(len(order), dtype=np.int64)
    rank[order] = np.arange(len(order))
    Ln = L[order]
    shift = (np.cumsum(Ln) - Ln)[rank] - (np.cumsum(L) - L)  # per face: its edges' move
    pos = np.arange(len(EA)) + shift[EF]  # each edge's new place
    fwd = np.empty(len(EA), dtype=bool)
    fwd[pos] = EA < EB
    return np.repeat(np.arange(len(order)), Ln), pos[u], pos[w], fwd


def _wound(verts, f, s, n, cw=None):
    """Face ``f`` (edge sources ``s``) wound counter-clockwise about ``n``: the sum of
    cross(P[k], P[k + 1]) and its dot with n, as _cross and _dot compute them (unless
    ``cw`` already tells whether that dot is negative). A face wound so already is returned
    as it is, not copied (faces and their sources are replaced, never changed in place)."""
    if cw is None:
        n0, n1, n2 = n
        P = [verts[i] for i in f]
        x0 = x1 = x2 = 0.0
        for (a0, a1, a2), (b0, b1, b2) in zip(P, P[1:] + P[:1]):
            x0 += a1 * b2 - a2 * b1
            x1 += a2 * b0 - a0 * b2
            x2 += a0 * b1 - a1 * b0
        cw = x0 * n0 + x1 * n1 + x2 * n2 < 0
    if cw:
        return f[::-1], s[::-1][1:] + s[::-1][:1]
    return f, s


def _union(verts, a, b, n, tol):
    """Union of two convex faces that share one chain of edges, if it is convex; else None.

    ``a``, ``b``: the faces and their edge sources, wound counter-clockwise about ``n``
    (_wound); the union's boundary is a's path from the chain's first vertex round to its
    last, then b's path back."""
    n0, n1, n2 = n
    fa, sa = a
    fb, sb = b
    ma, mb = len(fa), len(fb)
    a_edges = set(zip(fa, fa[1:] + fa[:1]))
    sh = [(q, p) in a_edges for p, q in zip(fb, fb[1:] + fb[:1])]  # b's edge i shared (reversed)
    starts = [i for i in range(mb) if sh[i] and not sh[i - 1]]
    if len(starts) != 1 or all(sh):
        return None
    s0 = starts[0]
    e = s0
    while sh[(e + 1) % mb]:
        e = (e + 1) % mb
    first, last = fb[s0], fb[(e + 1) % mb]  # chain runs first -> last on b, last -> first on a
    pos_a = {v: i for i, v in enumerate(fa)}
    if first not in pos_a or last not in pos_a:
        return None
    if len(pos_a) == ma and first != last:
        # the union is most often refused at the corners at the ends of the chain: tested
        # first, from their neighbours on a and b (as the union's boundary has them, when
        # a's vertices are distinct; the test of every corner below repeats them)
        i0, il = pos_a[first], pos_a[last]
        if _turns_right(verts, fb[s0 - 1], first, fa[(i0 + 1) % ma], n, tol) or \
                _turns_right(verts, fa[il - 1], last, fb[(e + 2) % mb], n, tol):
            return None
    out, out_s = [], []
    i = pos_a[first]
    while fa[i] != last:
        out.append(fa[i]); out_s.append(sa[i])
        i = (i + 1) % ma
    j = (e + 1) % mb
    while j != s0:
        out.append(fb[j]); out_s.append(sb[j])
        j = (j + 1) % mb
    if len(out) < 3 or len(set(out)) != len(out):
        return None
    P = [verts[i] for i in out]
    # every corner turns left within tol (_sub, _norm, _cross and _dot inlined, same order)
    E = [(q0 - p0, q1 - p1, q2 - p2) for (p0, p1, p2), (q0, q1, q2) in zip(P, P[1:] + P[:1])]
    L = [math.sqrt(e0 * e0 + e1 * e1 + e2 * e2) for e0, e1, e2 in E]
    for (a0, a1, a2), (b0, b1, b2), la, lb in zip(E, E[1:] + E[:1], L, L[1:] + L[:1]):
        if (a1 * b2 - a2 * b1) * n0 + (a2 * b0 - a0 * b2) * n1 + (a0 * b1 - a1 * b0) * n2 < -tol * (la + lb):
            return None
    # and every vertex lies inside every edge's line within tol: corners alone miss a notch
    # spread over edges shorter than a few tol (near-coincident vertices), where each turn
    # is tiny (found by the fuzz suite: a folded face that later cuts crossed four times).
    # The edge's own two ends are skipped: they give exactly 0.0 (w = 0, or w = e whose
    # products cancel exactly), never below the limit -tol * le <= 0
    m = len(P)
    PP = P + P
    for k, ((p0, p1, p2), (e0, e1, e2), le) in enumerate(zip(P, E, L)):
        lim = -tol * le
        for r0, r1, r2 in PP[k + 2:k + m]:
            w0, w1, w2 = r0 - p0, r1 - p1, r2 - p2
            if (e1 * w2 - e2 * w1) * n0 + (e2 * w0 - e0 * w2) * n1 + (e0 * w1 - e1 * w0) * n2 < lim:
                return None
    return out, out_s


def _turns_right(verts, p, q, r, n, tol) -> bool:
    """Whether the corner p -> q -> r turns right about ``n`` by more than ``tol``, as
    _union tests the corners of a union (_sub, _norm, _cross and _dot inlined)."""
    n0, n1, n2 = n
    (p0, p1, p2), (q0, q1, q2), (r0, r1, r2) = verts[p], verts[q], verts[r]
    a0, a1, a2 = q0 - p0, q1 - p1, q2 - p2
    b0, b1, b2 = r0 - q0, r1 - q1, r2 - q2
    la = math.sqrt(a0 * a0 + a1 * a1 + a2 * a2)
    lb = math.sqrt(b0 * b0 + b1 * b1 + b2 * b2)
    return (a1 * b2 - a2 * b1) * n0 + (a2 * b0 - a0 * b2) * n1 + (a0 * b1 - a1 * b0) * n2 < -tol * (la + lb)


def _refused_at(verts, fa, fb, edge, n, tol) -> bool:
    """Whether _union is sure to refuse faces ``fa`` and ``fb`` (wound counter-clockwise,
    of distinct vertices, as _clean leaves them) that shared ``edge`` (two vertex ids)
    when the pairs were found: when the edge is still in both, and alone their shared
    chain, the corners at its ends as _union tests them first (most unions are refused
    there; this finds them without _union's sets of edges and vertices)."""
    u, v = edge
    if u not in fa or v not in fb or v not in fa or u not in fb:
        return False
    ma, mb = len(fa), len(fb)
    i = fa.index(u)
    if fa[(i + 1) % ma] == v:  # a runs x -> y
        x, y = u, v
    elif fa[i - 1] == v:
        x, y = v, u
    else:
        return False
    j = fb.index(y)
    if fb[(j + 1) % mb] != x:  # b does not run back along it
        return False
    iy, ix = fa.index(y), fa.index(x)
    before, after = fb[j - 1], fb[(j + 2) % mb]  # b's vertices before y and after x
    if fa[(iy + 1) % ma] == before or fa[ix - 1] == after:  # the chain goes on
        return False
    return _turns_right(verts, before, y, fa[(iy + 1) % ma], n, tol) or \
        _turns_right(verts, fa[ix - 1], x, after, n, tol)


def _refused_all(verts, table, uses, cws, N, tol) -> List[bool]:
    """_refused_at of every pair of _merge_pairs at once (the faces as the edge table
    ``table`` has them; ``uses``: each pair's uses of its edge, in faces p and q), as a
    list: False where a face's winding is not known (``cws`` None) and where _refused_at
    would not be sure. ``N``: the faces' owners' normals, row by row.

    The faces' vertices have no repeat (as _clean leaves them), so the neighbours of the
    edge's ends are those of the edge's use in each face, read backwards in a face that
    runs clockwise; the corners are tested with _turns_right's arithmetic, element by
    element in the same order (the same bits)."""
    L, EA, EB, EF, _, _ = table
    eu, ew = uses
    ne = len(EA)
    starts = np.cumsum(L) - L
    nxt = np.arange(1, ne + 1)
    nxt[starts + L - 1] = starts
    prv = np.arange(-1, ne - 1)
    prv[starts] = starts + L - 1
    fp, fq = EF[eu], EF[ew]
    c = np.array(cws, dtype=float)  # (1.0 for True, 0.0 for False, NaN for None)
    known = c == c
    ca, cb = c[fp] == 1.0, c[fq] == 1.0
    # face p counter-clockwise runs x -> y, its vertex after y and before x
    x = np.where(ca, EB[eu], EA[eu])
    y = np.where(ca, EA[eu], EB[eu])
    a_next = np.where(ca, EA[prv[eu]], EB[nxt[eu]])
    a_prev = np.where(ca, EB[nxt[eu]], EA[prv[eu]])
    # face q counter-clockwise must run y -> x; its vertices before y and after x
    runs_back = np.where(cb, EB[ew], EA[ew]) == y
    before = np.where(cb, EB[nxt[ew]], EA[prv[ew]])
    after = np.where(cb, EA[prv[ew]], EB[nxt[ew]])
    ok = known[fp] & known[fq] & runs_back & (a_next != before) & (a_prev != after)
    # both corners of every pair, (before, y, a's next) then (a's previous, x, after), in
    # one go: each of p -> q -> r's coordinates as a row
    (p0, p1, p2), (q0, q1, q2), (r0, r1, r2) = (
        verts.take(np.concatenate(ends), 0).T for ends in ((before, a_prev), (y, x), (a_next, after)))
    n0, n1, n2 = np.concatenate([N.take(fp, 0)] * 2).T
    a0, a1, a2 = q0 - p0, q1 - p1, q2 - p2
    b0, b1, b2 = r0 - q0, r1 - q1, r2 - q2
    la = np.sqrt(a0 * a0 + a1 * a1 + a2 * a2)
    lb = np.sqrt(b0 * b0 + b1 * b1 + b2 * b2)
    right = (a1 * b2 - a2 * b1) * n0 + (a2 * b0 - a0 * b2) * n1 + (a0 * b1 - a1 * b0) * n2 < -tol * (la + lb)
    return (ok & (right[:len(ok)] | right[len(ok):])).tolist()


def _orient(verts, faces, srcs, uses=None):
    """Consistent winding across manifold edges; closed components outwards. ``uses``:
    the faces' edge uses as _face_neighbours reads them, if known."""
    other, same, start = _face_neighbours(faces, len(verts), uses)
    flip = [None] * len(faces)
    closed_comps = []
    for seed in range(len(faces)):
        if flip[seed] is not None:
            continue
        flip[seed] = False
        comp = [seed]  # (also the queue: faces are taken in the order they join)
        closed = True
        k = 0
        while k < len(comp):
            fi = comp[k]
            k += 1
            ffi = flip[fi]
            for e in range(start[fi], start[fi + 1]):
                g = other[e]
                if g < 0:
                    closed = False
                elif flip[g] is None:
                    # g's winding opposite fi's along the edge: flipped unless fi's is
                    flip[g] = ffi ^ same[e]
                    comp.append(g)
        if closed:
            closed_comps.append(comp)
    for comp, inward in zip(closed_comps, _shells_inward(verts, faces, flip, closed_comps)):
        if inward:
            for fi in comp:
                flip[fi] = not flip[fi]
    for fi, fl in enumerate(flip):
        if fl:
            faces[fi] = faces[fi][::-1]
            s = srcs[fi]
            srcs[fi] = s[::-1][1:] + s[::-1][:1]


def _face_neighbours(faces, nv, uses=None):
    """For every edge of every face (face by face, edge by edge; face fi's edges at
    ``start[fi]:start[fi + 1]``): the other face using it if exactly two faces do (else
    -1, also for an edge used twice by one face), and whether that face runs along it
    the same way: (other, same, start) as lists. ``uses``: (EF, u, w, fwd) of the faces'
    edge table (each edge's face, the two uses of each key used twice, a < b per edge),
    if known."""
    ne = sum(map(len, faces))
    start = [0, *accumulate(map(len, faces))]
    if uses is None and ne < 400:
        # few edges: each key's uses (edge numbers) in a dict, then the two uses of each
        # key used twice paired, as from the edge table below (numpy's fixed cost per call
        # would dominate)
        ends = [e for f in faces for e in zip(f, f[1:] + f[:1])]
        EF = [fi for fi, f in enumerate(faces) for _ in f]
        key_uses: Dict[int, list] = defaultdict(list)
        for e, (a, b) in enumerate(ends):
            key_uses[a * nv + b if a < b else b * nv + a].append(e)
        other, same = [-1] * ne, [False] * ne
        for es in key_uses.values():
            if len(es) == 2:
                u, w = es
                if EF[u] != EF[w]:
                    other[u], other[w] = EF[w], EF[u]
                    (a, b), (c, d) = ends[u], ends[w]
                    same[u] = same[w] = (a < b) == (c < d)
        return other, same, start
    # the same from the edge table: an edge used twice pairs its two uses
    if uses is None:
        _, EA, EB, EF, u, w = _edge_table(faces, nv)
        fwd = EA < EB
    else:
        EF, u, w, fwd = uses
    good = EF[u] != EF[w]
    u, w = u[good], w[good]
    other = np.full(ne, -1, dtype=np.int64)
    other[u] = EF[w]
    other[w] = EF[u]
    same = np.zeros(ne, dtype=bool)
    same[u] = same[w] = fwd[u] == fwd[w]
    return other.tolist(), same.tolist(), start


def _shells_inward(verts, faces, flip, comps):
    """For each closed component (faces, each wound as ``flip`` says), whether its volume
    is negative, the volume summed as ``_fan_volume`` sums it.

    Only the sign matters: it is read from an estimate (any summation order) wherever the
    estimate is farther from zero than the rounding errors of both sums could make up (the
    classic bound: (N + 8) u per triangle's sum of absolute products, doubled with room to
    spare); ``_fan_volume`` decides the others (a flat or tiny component)."""
    if not comps:
        return []
    fs = [[faces[fi][::-1] if flip[fi] else faces[fi] for fi in comp] for comp in comps]
    ntri = [sum(map(len, c)) - 2 * len(c) for c in fs]  # (faces of three vertices or more)
    u = 2.0 ** -53
    if sum(ntri) < 64:
        # few triangles: plain floats (numpy's fixed cost per call would dominate)
        vt = verts.tolist()
        est = []
        for c, nt in zip(fs, ntri):
            vol = mag = 0.0
            for f in c:
                p0, p1, p2 = vt[f[0]]
                for i, j in zip(f[1:-1], f[2:]):
                    q0, q1, q2 = vt[i]
                    r0, r1, r2 = vt[j]
                    d0, d1, d2 = q0 - p0, q1 - p1, q2 - p2
                    e0, e1, e2 = r0 - p0, r1 - p1, r2 - p2
                    vol += (d1 * e2 - d2 * e1) * p0 + (d2 * e0 - d0 * e2) * p1 + (d0 * e1 - d1 * e0) * p2
                    mag += (abs(d1 * e2) + abs(d2 * e1)) * abs(p0) + (abs(d2 * e0) + abs(d0 * e2)) * abs(p1) \
                        + (abs(d0 * e1) + abs(d1 * e0)) * abs(p2)
            est.append((vol, mag))
    else:
        # every face's fan of triangles (f[0], f[j + 1], f[j + 2]), from the faces end to end
        flat = [f for c in fs for f in c]
        L = np.fromiter(map(len, flat), dtype=np.int64, count=len(flat))
        FA = np.fromiter(chain.from_iterable(flat), dtype=np.int64, count=int(L.sum()))
        nt = np.maximum(L - 2, 0)
        base = np.repeat(np.cumsum(L) - L, nt)
        j = np.arange(int(nt.sum())) - np.repeat(np.cumsum(nt) - nt, nt)
        i0, i1, i2 = FA[base], FA[base + 1 + j], FA[base + 2 + j]
        ci = np.repeat(np.arange(len(comps)), ntri)
        # (coordinates as rows: np.cross and strided columns cost more than the products)
        P = verts[i0].T
        D, E = verts[i1].T - P, verts[i2].T - P
        vol = np.bincount(ci, weights=(D[1] * E[2] - D[2] * E[1]) * P[0] + (D[2] * E[0] - D[0] * E[2]) * P[1]
                          + (D[0] * E[1] - D[1] * E[0]) * P[2], minlength=len(comps))
        aD, aE, aP = np.abs(D), np.abs(E), np.abs(P)
        mag = np.bincount(ci, weights=(aD[1] * aE[2] + aD[2] * aE[1]) * aP[0] + (aD[2] * aE[0] + aD[0] * aE[2]) * aP[1]
                          + (aD[0] * aE[1] + aD[1] * aE[0]) * aP[2], minlength=len(comps))
        est = zip(vol.tolist(), mag.tolist())
    out = []
    for c, nt, (vol, mag) in zip(fs, ntri, est):
        if abs(vol) > 4.0 * (nt + 8) * u * mag + 1e-300:
            out.append(vol < 0)
        else:
            out.append(_fan_volume(verts, c) < 0)
    return out


def _fan_volume(verts, fs):
    """The volume (times 6) of the closed faces ``fs``: every face's fan of triangles,
    crossed in one go (np.cross works row by row), summed face by face."""
    i0 = np.array([f[0] for f in fs for _ in range(len(f) - 2)], dtype=np.int64)
    i1 = np.array([v for f in fs for v in f[1:-1]], dtype=np.int64)
    i2 = np.array([v for f in fs for v in f[2:]], dtype=np.int64)
    cr = np.cross(verts[i1] - verts[i0], verts[i2] - verts[i0])
    vol = 0.0
    s = 0
    for f in fs:
        e = s + len(f) - 2
        vol += float((cr[s:e] @ verts[f[0]]).sum())
        s = e
    return vol
