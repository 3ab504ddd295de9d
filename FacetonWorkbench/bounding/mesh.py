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
from typing import Dict, List, Sequence, Tuple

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
        self.faces = [tuple(int(i) for i in f) for f in self.faces]
        self.owners = [str(o) for o in self.owners]
        if len(self.faces) != len(self.owners):
            raise ValueError(f"mesh: {len(self.faces)} faces but {len(self.owners)} owners")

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
    def is_closed(self) -> bool:
        """True when every edge is used by exactly two faces (and there is a face)."""
        return bool(self.faces) and all(len(fs) == 2 for fs in self.edges.values())

    @cached_property
    def shells(self) -> List[Shell]:
        """Connected components through shared edges, each with closedness and volume."""
        parent = list(range(len(self.faces)))

        def find(i):
            while parent[i] != i:
                parent[i] = parent[parent[i]]
                i = parent[i]
            return i

        for fs in self.edges.values():
            r = find(fs[0])
            for other in fs[1:]:
                q = find(other)
                if q != r:
                    parent[q] = r
        groups: Dict[int, List[int]] = {}
        for fi in range(len(self.faces)):
            groups.setdefault(find(fi), []).append(fi)
        out = []
        for members in sorted(groups.values()):
            closed = all(len(self.edges[e]) == 2 for e in self._edges_of(members))
            vol = self._volume(members) if closed else None
            out.append(Shell(tuple(members), closed, vol))
        return out

    def _edges_of(self, members: Sequence[int]):
        for fi in members:
            f = self.faces[fi]
            n = len(f)
            for k in range(n):
                a, b = f[k], f[(k + 1) % n]
                yield (a, b) if a < b else (b, a)

    def _volume(self, members: Sequence[int]) -> float:
        v = self.vertices
        total = 0.0
        for fi in members:
            f = self.faces[fi]
            p0 = v[f[0]]
            for k in range(1, len(f) - 1):
                total += float(np.dot(p0, np.cross(v[f[k]], v[f[k + 1]])))
        return total / 6.0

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
            "shells": [{"closed": s.closed, "faces": len(s.faces), "volume": s.volume}
                       for s in shells],
        }
