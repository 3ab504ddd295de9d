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


def half_edges(faces) -> HalfEdges:
    nf = len(faces)
    sizes = np.fromiter((len(f) for f in faces), dtype=np.int64, count=nf)
    starts = np.cumsum(sizes) - sizes
    face = np.repeat(np.arange(nf), sizes)
    a = np.fromiter(chain.from_iterable(faces), dtype=np.int64, count=int(sizes.sum()))
    nxt = np.arange(len(a)) + 1
    nxt[starts + sizes - 1] = starts
    b = a[nxt]
    nv = int(max(a.max(), b.max())) + 1 if len(a) else 1
    key = np.minimum(a, b) * nv + np.maximum(a, b)
    _, group, counts = np.unique(key, return_inverse=True, return_counts=True)
    return HalfEdges(face, a, b, sizes, starts, group, counts[group])


def propagate(n: int, src: np.ndarray, dst: np.ndarray, flip: np.ndarray | None = None):
    """Connected components of a graph on ``n`` nodes given as directed links src -> dst
    (pass both directions), by min-label propagation with pointer jumping.

    With ``flip`` (0/1 per link) each node also gets a parity relative to its root, the
    lowest node of its component: parity[dst] = parity[src] ^ flip along every link
    (where the links disagree, as on a non-orientable surface, one of them wins).
    Returns (root per node, parity per node).
    """
    label = np.arange(n)
    parity = np.zeros(n, dtype=np.int64)
    f = np.zeros(len(src), dtype=np.int64) if flip is None else flip
    for _ in range(4 * n + 4):
        cand = label * 2 + parity
        np.minimum.at(cand, dst, label[src] * 2 + (parity[src] ^ f))
        lab, par = cand // 2, cand % 2
        lab, par = lab[lab], par ^ par[lab]  # jump: the root's root
        if np.array_equal(lab, label) and np.array_equal(par, parity):
            break
        label, parity = lab, par
    return label, parity


def components(he: HalfEdges, nf: int):
    """(component index per face, closed flag per component) from a half-edge table.

    Components are numbered by their lowest face; one is closed when every edge of it is
    shared by exactly two half-edges of two different faces.
    """
    order = np.argsort(he.group, kind="stable")
    g = he.group[order]
    same = g[1:] == g[:-1]
    f1, f2 = he.face[order[:-1]][same], he.face[order[1:]][same]
    root, _ = propagate(nf, np.concatenate([f1, f2]), np.concatenate([f2, f1]))
    roots, comp = np.unique(root, return_inverse=True)
    closed = np.ones(len(roots), dtype=bool)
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
    p0, p1, p2 = v[he.a[first]], v[he.a[first + k + 1]], v[he.a[first + k + 2]]
    vol = np.einsum("ij,ij->i", p0, np.cross(p1, p2)) / 6.0
    if flip is not None:
        vol = np.where(flip[tri_face], -vol, vol)
    return np.bincount(comp[tri_face], weights=vol, minlength=ncomp)
