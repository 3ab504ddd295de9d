"""The bounded result: a conforming polygon mesh whose faces are owned by facetons.

A :class:`Mesh` is what :func:`FacetonWorkbench.bounding.bound` returns and what every
downstream layer (Part shells, solids, IFC, the Coin preview) consumes. It is immutable
in spirit: the arrays are built once by the kernel and the derived diagnostics (edges,
open edges, shells, volumes) are computed on first use and cached.

Conventions
-----------
* ``vertices`` is a float64 array (V, 3) in the scene's units (mm); vertices are shared
  between faces (no two vertices closer than the kernel's tolerance).
* ``faces`` is a list of tuples of vertex indices. Each face is a planar, convex polygon
  lying on its owner's plane; it may carry extra collinear vertices where a neighbouring
  face's corner lies on one of its edges (T-junction vertices, inserted so that the mesh
  is conforming). Faces of one connected shell are wound consistently; a closed shell is
  wound so that its normals point outwards (positive volume).
* ``owners`` holds one faceton name per face.
* ``box_faces`` lists the faces that still reach the scene box: these are the faces the
  user has not bounded yet (the paper's users could not tell why a face was unbounded).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from itertools import chain
from typing import Dict, List, Tuple

import numpy as np


@dataclass(frozen=True)
class Shell:
    """A connected set of faces (connected through shared edges)."""

    faces: Tuple[int, ...]
    closed: bool
    volume: float | None  # mm^3, only for closed shells; positive (outward winding)


@dataclass(eq=False)
class Mesh:
    vertices: np.ndarray
    faces: List[Tuple[int, ...]]
    owners: List[str]
    box_faces: Tuple[int, ...] = ()
    #: per face, per edge (edge k runs from vertex k to k+1): the name of the faceton whose
    #: plane bounds that edge, or "" for the scene box and "ground" for the ground plane.
    edge_sources: List[Tuple[str, ...]] = field(default_factory=list)
    #: facetons that were given but own no face (their plane lies outside the region).
    empty: Tuple[str, ...] = ()

    def __post_init__(self):
        self.vertices = np.asarray(self.vertices, dtype=float).reshape(-1, 3)
        self.faces = [tuple(map(int, f)) for f in self.faces]
        self.owners = [str(o) for o in self.owners]
        if len(self.faces) != len(self.owners):
            raise ValueError(f"mesh: {len(self.faces)} faces but {len(self.owners)} owners")

    @classmethod
    def _trusted(cls, vertices, faces, owners, box_faces=(), edge_sources=(), empty=()):
        """A mesh from parts the kernel built in the right types already: ``vertices`` a
        float64 (V, 3) array, ``faces`` sequences of Python ints (made tuples), ``owners``
        strs as many as the faces, ``edge_sources`` tuples of strs. The public constructor's
        conversions (a ``map(int, ...)`` per face, some 0.3 ms a run over a group tree's
        meshes) are skipped; the fields are the same."""
        self = cls.__new__(cls)
        self.vertices = vertices
        self.faces = list(map(tuple, faces))
        self.owners = owners
        self.box_faces = box_faces
        self.edge_sources = edge_sources
        self.empty = empty
        return self

    # -- derived topology ---------------------------------------------------------------
    @cached_property
    def edges(self) -> Dict[Tuple[int, int], List[int]]:
        """Undirected edge (i < j) -> faces that use it."""
        out: Dict[Tuple[int, int], List[int]] = {}
        for fi, f in enumerate(self.faces):
            n = len(f)
            for k in range(n):
                a, b = f[k], f[(k + 1) % n]
                key = (a, b) if a < b else (b, a)
                out.setdefault(key, []).append(fi)
        return out

    @cached_property
    def open_edges(self) -> np.ndarray:
        """Edges used by exactly one face, as an (E, 2) int array of vertex indices."""
        rows = [e for e, fs in self.edges.items() if len(fs) == 1]
        return np.array(sorted(rows), dtype=np.int64).reshape(-1, 2)

    @cached_property
    def nonmanifold_edges(self) -> np.ndarray:
        """Edges used by more than two faces (e.g. three walls meeting along one line)."""
        rows = [e for e, fs in self.edges.items() if len(fs) > 2]
        return np.array(sorted(rows), dtype=np.int64).reshape(-1, 2)

    @property
    def open_facetons(self) -> List[str]:
        """Facetons owning a face with an open edge, sorted: where the model is not closed."""
        return sorted({self.owners[fi] for e in self.open_edges.tolist()
                       for fi in self.edges[(e[0], e[1])]})

    @property
    def unbounded_facetons(self) -> List[str]:
        """Facetons owning a face that still reaches the scene box, sorted."""
        return sorted({self.owners[fi] for fi in self.box_faces})

    @property
    def is_closed(self) -> bool:
        """True when every edge is used by exactly two faces (and there is a face)."""
        return bool(self.faces) and all(len(fs) == 2 for fs in self.edges.values())

    @cached_property
    def shells(self) -> List[Shell]:
        """Connected components through shared edges, each with closedness and volume.

        Ordered by their lowest face index, faces ascending; ``volume`` is the signed
        volume (positive when wound outwards) of a closed shell, None for an open one.
        """
        nf = len(self.faces)
        if nf == 0:
            return []
        he = half_edges(self.faces)
        comp, closed = components(he, nf)
        vol = signed_volumes(self.vertices, he, comp, len(closed))
        members: List[List[int]] = [[] for _ in closed]
        for fi, c in enumerate(comp.tolist()):
            members[c].append(fi)
        return [Shell(tuple(m), bool(cl), float(v) if cl else None)
                for m, cl, v in zip(members, closed, vol)]

    # -- per-face geometry ----------------------------------------------------------------
    def face_normal(self, fi: int) -> np.ndarray:
        """Unit normal of face ``fi`` following its winding (Newell's method)."""
        pts = self.vertices[list(self.faces[fi])]
        nxt = np.roll(pts, -1, axis=0)
        n = np.cross(pts, nxt).sum(axis=0)
        length = np.linalg.norm(n)
        return n / length if length > 0 else n

    def face_area(self, fi: int) -> float:
        pts = self.vertices[list(self.faces[fi])]
        nxt = np.roll(pts, -1, axis=0)
        return 0.5 * float(np.linalg.norm(np.cross(pts, nxt).sum(axis=0)))

    def faces_of(self, name: str) -> List[int]:
        return [i for i, o in enumerate(self.owners) if o == name]

    def area_by_owner(self) -> Dict[str, float]:
        out: Dict[str, float] = {}
        for fi, o in enumerate(self.owners):
            out[o] = out.get(o, 0.0) + self.face_area(fi)
        return out

    def triangles(self) -> np.ndarray:
        """Fan triangulation (T, 3) of all faces, for previews (Coin, PNG, OBJ)."""
        tris = [(f[0], f[k], f[k + 1]) for f in self.faces for k in range(1, len(f) - 1)]
        return np.array(tris, dtype=np.int64).reshape(-1, 3)

    def summary(self) -> dict:
        shells = self.shells
        return {
            "faces": len(self.faces),
            "vertices": int(len(self.vertices)),
            "open_edges": int(len(self.open_edges)),
            "box_faces": len(self.box_faces),
            "open_facetons": self.open_facetons,
            "unbounded_facetons": self.unbounded_facetons,
            "shells": [{"closed": s.closed, "faces": len(s.faces), "volume": s.volume}
                       for s in shells],
        }


# -- array helpers, shared with the kernel and its assembly ---------------------------------
def cross(a, b):
    """``np.cross`` of arrays of 3-vectors (last axis): the same products and differences,
    in fewer numpy calls."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)


def norms(d):
    """``np.linalg.norm(d, axis=-1)`` of arrays of 3-vectors: the same squares added in the
    same order (first to last), written out, as numpy's reduction over so short an axis is
    several times slower."""
    x, y, z = d[..., 0], d[..., 1], d[..., 2]
    return np.sqrt(x * x + y * y + z * z)


def take_rows(a, cols):
    """``a[np.arange(len(a))[:, None], cols]`` (entries ``cols[i]`` of each row i of ``a``,
    shape (n, w, ...)) by one ``take`` from the flattened rows: the same entries, several
    times quicker than that fancy indexing."""
    n, w = a.shape[:2]
    at = (np.arange(n)[:, None] * w + cols).ravel()
    return a.reshape((n * w,) + a.shape[2:]).take(at, 0).reshape(cols.shape + a.shape[2:])


def sum_axis1(x):
    """``x.sum(axis=1)`` of an (n, w, ...) array: numpy adds the w entries of each sum one
    after the other either way (the same bits), but over a (w, n, ...) copy each step adds
    whole contiguous rows, several times quicker than reducing the strided middle axis."""
    return np.swapaxes(x, 0, 1).copy().sum(axis=0)


# -- vectorised topology, shared with the kernel's assembly ---------------------------------
@dataclass(frozen=True)
class HalfEdges:
    """Every edge k of every face, as arrays: ``face``, ``a`` -> ``b`` (vertex ids), with
    ``group`` numbering the undirected edges and ``size`` the half-edges sharing each."""

    face: np.ndarray
    a: np.ndarray
    b: np.ndarray
    sizes: np.ndarray   # vertices per face
    starts: np.ndarray  # index of each face's first half-edge
    group: np.ndarray   # undirected edge id per half-edge
    size: np.ndarray    # half-edges on that undirected edge, per half-edge
    order: np.ndarray   # the half-edges sorted by group (stable)


def half_edges(faces, flat=None) -> HalfEdges:
    """The half-edge table of ``faces``; ``flat``: (vertices per face, all the faces'
    vertex ids one face after the other) as arrays, when the caller has them."""
    nf = len(faces)
    if flat is None:
        sizes = np.fromiter(map(len, faces), dtype=np.int64, count=nf)
        a = np.fromiter(chain.from_iterable(faces), dtype=np.int64, count=int(sizes.sum()))
    else:
        sizes, a = flat
    starts = np.cumsum(sizes) - sizes
    face = np.repeat(np.arange(nf), sizes)
    nxt = np.arange(len(a)) + 1
    nxt[starts + sizes - 1] = starts
    b = a[nxt]
    nv = int(max(a.max(), b.max())) + 1 if len(a) else 1
    key = np.minimum(a, b) * nv + np.maximum(a, b)
    # np.unique(key, return_inverse=True, return_counts=True), keeping its sort (stable,
    # so that it is also the stable sort by group, which the callers need)
    order = np.argsort(key, kind="stable")
    sk = key[order]
    first = np.empty(len(sk), dtype=bool)
    first[:1] = True
    np.not_equal(sk[1:], sk[:-1], out=first[1:])
    sorted_group = np.cumsum(first) - 1
    group = np.empty(len(sk), dtype=np.int64)
    group[order] = sorted_group
    return HalfEdges(face, a, b, sizes, starts, group, np.bincount(sorted_group).take(group),
                     order)


class MinAt:
    """``np.minimum.at(out, index, values)`` for one ``index`` used again and again (the
    rounds of a label propagation): the index is sorted once, and each call takes the
    minimum of each target's values by ``np.minimum.reduceat`` over the sorted values,
    several times quicker than numpy's unbuffered ``ufunc.at``. A minimum is exact, so
    the result is the same whatever the order."""

    def __init__(self, index: np.ndarray):
        self.order = np.argsort(index, kind="stable")
        s = index[self.order]
        self.starts = np.flatnonzero(np.concatenate(([True], s[1:] != s[:-1]))) if len(s) else s
        self.targets = s[self.starts]

    def __call__(self, out: np.ndarray, values: np.ndarray) -> None:
        if len(self.order):
            t = self.targets
            out[t] = np.minimum(out[t], np.minimum.reduceat(values[self.order], self.starts))


def propagate(n: int, src: np.ndarray, dst: np.ndarray, flip: np.ndarray | None = None):
    """Connected components of a graph on ``n`` nodes given as directed links src -> dst
    (pass both directions), by min-label propagation with pointer jumping.

    With ``flip`` (0/1 per link) each node also gets a parity relative to its root, the
    lowest node of its component: parity[dst] = parity[src] ^ flip along every link
    (where the links disagree, as on a non-orientable surface, one of them wins).
    Returns (root per node, parity per node).
    """
    # one int per node, label * 2 + parity: a link offers code[src] ^ flip (the parity is
    # the low bit), and the smallest code wins, as the smallest (label, parity) pair would
    code = np.arange(n) * 2
    f = 0 if flip is None else flip
    min_at = MinAt(dst)
    for _ in range(4 * n + 4):
        cand = code.copy()
        min_at(cand, code.take(src) ^ f)
        new = cand.take(cand >> 1) ^ (cand & 1)  # jump: the root's root, parities combined
        if np.array_equal(new, code):
            break
        code = new
    return code >> 1, code & 1


def components(he: HalfEdges, nf: int):
    """(component index per face, closed flag per component) from a half-edge table.

    Components are numbered by their lowest face; one is closed when every edge of it is
    shared by exactly two half-edges of two different faces.
    """
    order = he.order
    g = he.group[order]
    same = g[1:] == g[:-1]
    f1, f2 = he.face[order[:-1]][same], he.face[order[1:]][same]
    root, _ = propagate(nf, np.concatenate([f1, f2]), np.concatenate([f2, f1]))
    # a component's root is its lowest face, its own root: np.unique(root,
    # return_inverse=True) is the roots in order, and each face's position among them
    is_root = root == np.arange(nf)
    comp = (np.cumsum(is_root) - 1).take(root)
    closed = np.ones(int(np.count_nonzero(is_root)), dtype=bool)
    closed[comp[he.face[he.size != 2]]] = False
    closed[comp[f1[f1 == f2]]] = False  # an edge used twice by one face
    return comp, closed


def signed_volumes(vertices: np.ndarray, he: HalfEdges, comp: np.ndarray, ncomp: int,
                   flip: np.ndarray | None = None) -> np.ndarray:
    """Signed volume per component (fan triangles about each face's first vertex);
    ``flip`` (bool per face) reverses the faces so marked."""
    sizes = he.sizes
    ntri = np.maximum(sizes - 2, 0)
    tri_face = np.repeat(np.arange(len(sizes)), ntri)
    first = np.repeat(he.starts, ntri)
    k = np.arange(int(ntri.sum())) - np.repeat(np.cumsum(ntri) - ntri, ntri)
    v = np.asarray(vertices, dtype=float)
    a = he.a
    p0, p1, p2 = v.take(a[first], 0), v.take(a[first + k + 1], 0), v.take(a[first + k + 2], 0)
    vol = np.einsum("ij,ij->i", p0, cross(p1, p2)) / 6.0
    if flip is not None:
        vol = np.where(flip[tri_face], -vol, vol)
    return np.bincount(comp[tri_face], weights=vol, minlength=ncomp)
