"""Bounding plain facetons: section 5.1 of the paper, made precise.

Semantics (the paper leaves these open; each is a decision of this implementation)
--------------------------------------------------------------------------------------
1. **Region.** Every plane is clipped to the *region*: the scene box intersected with the
   ground half-space ``z >= ground``. The scene box is the bounding box of the faceton
   points grown on every side by ``margin`` (default: the diagonal of the points' bounding
   box, so a convex polytope circumscribing a sphere through the points fits whenever its
   vertices are within 3.4 sphere radii of the centre; 1000 mm when the points span less
   than a micrometre: such a scene has no size of its own).
   A faceton whose plane *is* the ground plane keeps the whole bottom of the region (the
   side test is closed), so a floor faceton on the ground works.
2. **Below ground.** A faceton whose point is below the ground is bounded like any other:
   its face is the part of its plane inside the region, and its point still decides which
   side it keeps. A horizontal faceton below the ground has no face; it is listed in
   ``Mesh.empty``.
3. **Order.** Pairs are processed by the distance between their points, closest first.
   Distances are compared after rounding to the kernel tolerance, and ties are broken by
   geometry: the facetons' lexicographic rank by (point, normal). Names break ties only
   between facetons with identical point and normal, whose results are identical anyway.
   Permuting or renaming the input never changes the mesh.
4. **Cut.** For a pair (A, B) with non-parallel planes and common line L: the chord of a
   polygon is its intersection with L (polygons are closed, so an edge lying on L is a
   chord). If the two chords overlap over a positive length, A is clipped to the side of
   B's plane that holds p_A, and B to the side of A's plane that holds p_B. A point lying
   on the other plane (within tolerance) has no side: that polygon is left as it is.
5. **Parallel and coplanar.** Parallel, distinct planes never interact. Coplanar facetons
   whose current polygons overlap with positive area are split at the perpendicular
   bisector of their points, each keeping its own side (faces stay convex, each has one
   owner, and two roof facetons of an L-shaped house close it). Coplanar facetons with
   coincident points (duplicates) do not interact.
6. **Tolerances** scale with the scene: ``eps = 1e-9 * S`` for side tests and ``merge =
   1e-7 * S`` for fusing vertices and for "positive length", where S is the diagonal of
   the scene box; huge (1e7 mm) and tiny (1 mm) scenes behave alike.

Speed
-----
A pair can only cut if its polygons reach each other: ``|p_A - p_B| <= r_A + r_B`` with
r the largest distance from a faceton's point to its polygon's vertices, and each plane
must pass within r of the other's point. Polygons only shrink, so once a test fails it
fails for good, and the result is the same as processing every pair in order.

* The initial polygons come in closed form for all planes at once (each plane against
  the region's twelve edges), not by clipping: see :func:`initial_arrays`.
* Small scenes (up to ``ALL_PAIRS_MAX`` facetons) run every pair through those reach
  tests in plain Python (:class:`ListState`): below a few hundred pairs numpy's per-call
  overhead costs more than the arithmetic it would vectorise. The pairs are sorted and
  looped over in distance bands; before each band after the first, the pairs beyond reach
  of the polygons as they stand are dropped in one vectorised test.
* Larger scenes generate pairs lazily in distance bands (each twice as long as the one
  before), only for facetons whose polygon still reaches that far (no all-pairs array:
  10,000 facetons fit in about 200 MiB). The grid search for a band looks no farther than
  two polygons can reach (the largest radii plus ``merge``), and the first band, where
  every faceton is queried, visits each pair of neighbouring cells once
  (:func:`.spatial.pairs_within`). A band's pairs are screened in chunks by vectorised
  tests on padded arrays (:class:`State`): reach, then the exact chord test; coplanar
  candidates go through the first steps of the exact coplanar test on arrays
  (:func:`_bisector_crossed`), so only those whose polygons cross the bisector are split
  one by one.
  The pairs that pass are processed in *rounds*: a pair is ready when neither of its
  facetons occurs in an earlier pending pair, so the ready pairs of a round touch
  pairwise distinct polygons and are tested and cut together by one vectorised clip.
"""

from __future__ import annotations

import math
from itertools import accumulate, chain
from typing import List, Sequence

import numpy as np

from . import polygon as P
from .assemble import assemble, assemble_arrays
from .faceton import Faceton
from .mesh import Mesh, cross, norms, sum_axis1, take_rows
from .spatial import neighbours, pairs_within, triu_pairs

#: below this many facetons all pairs are generated at once (cheaper than bands)
ALL_PAIRS_MAX = 160
DEFAULT_MARGIN = 1000.0  # mm, used when the points span nothing
MIN_SPAN = 1e-3  # mm: points closer together than a micrometre have no scene size


class Setup:
    """Per-scene arrays and tolerances shared by the steps of one bounding run."""

    def __init__(self, facetons: Sequence[Faceton], ground: float, margin: float | None,
                 region: "Setup | None" = None):
        """``region``: take the scene box and tolerances of another Setup (a subset of a
        larger scene, e.g. one group of a tree, is bounded in the whole scene's region)."""
        self.facetons = list(facetons)
        n = len(self.facetons)
        self.n = n
        self.names = [f.name for f in self.facetons]
        # (the floats one by one: fromiter is quicker than converting a list of tuples)
        self.P = np.fromiter(chain.from_iterable(f.point for f in self.facetons), dtype=float,
                             count=3 * n).reshape(n, 3)
        self.N = np.fromiter(chain.from_iterable(f.normal for f in self.facetons), dtype=float,
                             count=3 * n).reshape(n, 3)
        self.D = np.einsum("ij,ij->i", self.P, self.N)
        self.ground = float(ground)
        if region is not None:
            self.box_lo, self.box_hi = region.box_lo.copy(), region.box_hi.copy()
            self.scale, self.eps, self.merge = region.scale, region.eps, region.merge
            self.quantum = region.quantum
            self.rank = self._geometric_rank()
            return
        lo = self.P.min(axis=0)
        hi = self.P.max(axis=0)
        diag = float(np.linalg.norm(hi - lo))
        if margin is None:
            margin = diag if diag >= MIN_SPAN else DEFAULT_MARGIN
        margin = float(margin)
        if not margin > 0 or not math.isfinite(margin):
            raise ValueError(f"bound: margin must be a positive length, got {margin!r}")
        self.box_lo = lo - margin
        self.box_hi = hi + margin
        self.scale = float(np.linalg.norm(self.box_hi - self.box_lo))
        self.eps = 1e-9 * self.scale
        self.merge = 1e-7 * self.scale
        self.quantum = self.eps  # distances are compared in units of this
        self.rank = self._geometric_rank()

    def subset(self, lo: int, hi: int) -> "Setup":
        """The Setup of facetons ``lo`` to ``hi - 1`` of this one (see :meth:`take`)."""
        return self.take(list(range(lo, hi)))

    def take(self, rows: Sequence[int]) -> "Setup":
        """The Setup of facetons ``rows`` of this one, in this one's region: what
        ``Setup([facetons[i] for i in rows], ground, None, region=self)`` gives, from this
        one's rows. Its geometric rank is the order of this one's rank among them: the same
        keys, and names are unique, so the subset's own sort orders them alike."""
        s = Setup.__new__(Setup)
        s.facetons = [self.facetons[i] for i in rows]
        s.names = [self.names[i] for i in rows]
        s.n = len(rows)
        idx = np.asarray(rows, dtype=np.int64)
        # (take: the same rows as fancy indexing, quicker on small arrays)
        s.P, s.N, s.D = self.P.take(idx, 0), self.N.take(idx, 0), self.D.take(idx)
        s.ground = self.ground
        s.box_lo, s.box_hi = self.box_lo.copy(), self.box_hi.copy()
        s.scale, s.eps, s.merge, s.quantum = self.scale, self.eps, self.merge, self.quantum
        s.rank = np.empty(s.n, dtype=np.int64)
        s.rank[np.argsort(self.rank.take(idx), kind="stable")] = np.arange(s.n)
        return s

    def _geometric_rank(self) -> np.ndarray:
        # each name's rank among the names: Python's stable sort by the same comparisons as
        # a stable np.argsort of them as objects, without the object array
        name_rank = np.empty(self.n, dtype=np.int64)
        name_rank[sorted(range(self.n), key=self.names.__getitem__)] = np.arange(self.n)
        order = np.lexsort((name_rank, self.N[:, 2], self.N[:, 1], self.N[:, 0],
                            self.P[:, 2], self.P[:, 1], self.P[:, 0]))
        rank = np.empty(self.n, dtype=np.int64)
        rank[order] = np.arange(self.n)
        return rank


def validate(facetons) -> List[Faceton]:
    out = []
    seen = set()
    for i, f in enumerate(facetons):
        if not isinstance(f, Faceton):
            raise ValueError(f"bound: item {i} is not a Faceton: {f!r}")
        if f.name in seen:
            raise ValueError(f"faceton {f.name!r}: duplicate name")
        seen.add(f.name)
        out.append(f)
    return out


# -- initial polygons -----------------------------------------------------------------------
def _basis(normals: np.ndarray):
    """Orthonormal (e1, e2) per normal with e1 x e2 = n."""
    helper = np.where(np.abs(normals[:, [0]]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    e1 = cross(normals, helper)
    e1 /= norms(e1)[:, None]
    return e1, cross(normals, e1)


def _clip_all(V, cnt, lab, n, d, new_label, eps, s=None):
    """Vectorised Sutherland-Hodgman: clip every padded polygon to ``n . x >= d``.

    ``n``, ``d`` and ``new_label`` are one plane for all rows or one per row; ``s`` may
    pass the signed vertex distances when the caller has them already.
    """
    k, cap = cnt.shape[0], V.shape[1]
    idx = np.arange(cap)[None, :]
    valid = idx < cnt[:, None]
    nxt = np.where(idx + 1 < cnt[:, None], idx + 1, 0)
    if np.ndim(new_label) == 1:
        new_label = np.asarray(new_label)[:, None]
    if s is None:
        s = np.einsum("kvc,kc->kv", V, n) - np.asarray(d)[:, None] if np.ndim(n) == 2 \
            else V @ n - d
    s = np.where(valid, s, 0.0)
    sb = np.take_along_axis(s, nxt, axis=1)
    inside = valid & (s >= -eps)
    crossing = valid & (((s > eps) & (sb < -eps)) | ((s < -eps) & (sb > eps)))
    # output slots: vertex k (if inside), then the crossing point on edge k (if any)
    c_in = inside.view(np.int8)
    c_x = crossing.view(np.int8)
    step = c_in + c_x
    before = np.cumsum(step, axis=1, dtype=np.int64) - step
    new_cnt = before[:, -1] + step[:, -1]
    width = max(int(new_cnt.max(initial=0)), 1)
    out = np.zeros((k, width, 3))
    labs = np.zeros((k, width), dtype=np.int64)
    ri, ci = np.nonzero(inside)
    pv = before[ri, ci]
    out[ri, pv] = V[ri, ci]
    lab_v = np.where((sb >= -eps) | (s > eps), lab, new_label)
    labs[ri, pv] = lab_v[ri, ci]
    rx, cx = np.nonzero(crossing)
    if len(rx):
        px = before[rx, cx] + c_in[rx, cx]
        sa, sbb = s[rx, cx], sb[rx, cx]
        w = (sa / (sa - sbb))[:, None]
        A = V[rx, cx]
        out[rx, px] = A + (V[rx, nxt[rx, cx]] - A) * w
        lab_x = np.where(s > eps, new_label, lab)
        labs[rx, px] = lab_x[rx, cx]
    return out, new_cnt, labs


def _region_edges(setup: Setup):
    """The region's twelve edges: start corners (12, 3), axis (12,), length (12,), and the
    bitmask of the two region faces each edge lies on.

    Faces, in label priority order: 0, 1 = x min, max; 2, 3 = y min, max; 4 = top;
    5 = bottom (the ground when it is above the box bottom). Returns None when the region
    is empty (ground at or above the box top).
    """
    lo, hi = setup.box_lo, setup.box_hi
    zb = max(float(lo[2]), setup.ground)
    if zb >= hi[2]:
        return None
    span = (float(hi[0] - lo[0]), float(hi[1] - lo[1]), float(hi[2] - zb))
    xs, ys, zs = (lo[0], hi[0]), (lo[1], hi[1]), (zb, hi[2])
    c0, axis, mask = [], [], []
    for a in range(2):
        for b in range(2):
            c0 += [(xs[0], ys[a], zs[b]), (xs[a], ys[0], zs[b]), (xs[a], ys[b], zs[0])]
            axis += [0, 1, 2]
            mask += [(1 << (2 + a)) | (1 << (5 - b)), (1 << a) | (1 << (5 - b)),
                     (1 << a) | (1 << (2 + b))]
    axis = np.array(axis)
    return (np.array(c0, dtype=float), axis, np.array(span)[axis], np.array(mask),
            np.array([xs[0], xs[1], ys[0], ys[1], zs[1], zs[0]], dtype=float))


def initial_arrays(setup: Setup):
    """Each plane clipped to the region (scene box and ground), as padded arrays
    (V (n, w, 3), cnt (n,), labels (n, w)); a plane missing the region has ``cnt`` 0.

    Closed form, vectorised over all planes: the polygon's corners are where the plane
    crosses the region's twelve edges, wound counter-clockwise about the normal by their
    angle around the centroid; an edge is labelled with the region face both its ends lie
    on (lowest face number first: a floor lying on the ground keeps box labels, its sides).
    Corners closer than the merge tolerance (a plane through a box corner hits three edges
    there) are fused.
    """
    n = setup.n
    region = _region_edges(setup)
    if region is None or n == 0:
        return np.zeros((n, 3, 3)), np.zeros(n, dtype=np.int64), np.zeros((n, 3), np.int64)
    c0, axis, length, emask, faces = region
    N = setup.N
    # the plane meets edge c0 + t * length * e_axis at t = num / along, with along = n . edge
    # vector; the hit test is written without dividing (normals may be nearly parallel)
    na = N[:, axis]
    sign = np.where(na < 0, -1.0, 1.0)
    along = np.abs(na) * length[None, :]
    num = (setup.D[:, None] - N @ c0.T) * sign
    slack = setup.eps * np.abs(na)                              # eps of length along the edge
    hit = (along > 0) & (num >= -slack) & (num <= along + slack)
    t = np.minimum(np.maximum(np.where(hit, num, 0.0) / np.where(hit, along, 1.0), 0.0), 1.0)
    pts = np.repeat(c0[None, :, :], n, axis=0)
    pts.reshape(n, 36)[:, np.arange(12) * 3 + axis] += t * length[None, :]
    cnt = hit.sum(axis=1)
    # wind by angle about the centroid, in the (e1, e2) basis of each plane (e1 x e2 = n)
    # (the mask cast to float once: several times quicker than a cast inside the multiply)
    e1, e2 = _basis(N)
    cen = sum_axis1(pts * hit.astype(float)[:, :, None]) / np.maximum(cnt, 1)[:, None]
    rel = pts - cen[:, None, :]
    ang = np.where(hit, np.arctan2(np.einsum("kvc,kc->kv", rel, e2),
                                   np.einsum("kvc,kc->kv", rel, e1)), np.inf)
    order = np.argsort(ang, axis=1, kind="stable")
    width = max(int(cnt.max()), 3)
    order = order[:, :width]
    V = take_rows(pts, order)
    # faces each corner lies on: its edge's two, and an end face when it is at a corner
    # (face f lies across coordinate f // 2; distinct bits, so their sum is their union)
    near = np.abs(V[:, :, [0, 0, 1, 1, 2, 2]] - faces) <= setup.merge
    on = (near * (1 << np.arange(6))).sum(axis=2) | emask[order]
    lab = _face_labels(on, cnt, setup)
    # fuse corners closer than the merge tolerance, per row (rare: planes through corners)
    idx = np.arange(width)[None, :]
    valid = idx < cnt[:, None]
    nxt = np.where(idx + 1 < cnt[:, None], idx + 1, 0)
    gap = norms(take_rows(V, nxt) - V)
    for i in np.nonzero(((gap <= setup.merge) & valid).any(axis=1))[0].tolist():
        m = int(cnt[i])
        keep = [0]          # the first corner of each run of fused corners
        groups = [0] * m    # the run each corner belongs to
        for k in range(1, m):
            if np.linalg.norm(V[i, k] - V[i, keep[-1]]) > setup.merge:
                keep.append(k)
            groups[k] = len(keep) - 1
        while len(keep) > 1 and np.linalg.norm(V[i, keep[-1]] - V[i, keep[0]]) <= setup.merge:
            last = len(keep) - 1  # the loop closes: the last run joins the first
            groups = [0 if g == last else g for g in groups]
            keep.pop()
        # a fused corner lies on every face its members lie on
        merged = np.zeros(len(keep), dtype=np.int64)
        np.bitwise_or.at(merged, groups, on[i, :m])
        cnt[i] = len(keep) if len(keep) >= 3 else 0
        if cnt[i]:
            V[i, :len(keep)] = V[i, keep]
            on_i = np.zeros(width, dtype=np.int64)
            on_i[:len(keep)] = merged
            lab[i] = _face_labels(on_i[None, :], cnt[i:i + 1], setup)[0]
    cnt[cnt < 3] = 0
    return V, cnt.astype(np.int64), lab


def _face_labels(on, cnt, setup: Setup):
    """Edge labels from corner face masks: the lowest-numbered face both ends lie on."""
    width = on.shape[1]
    idx = np.arange(width)[None, :]
    nxt = np.where(idx + 1 < cnt[:, None], idx + 1, 0)
    common = on & take_rows(on, nxt)
    lowest = common & -common                                   # lowest set bit
    ground_face = setup.ground >= setup.box_lo[2]
    return np.where((lowest == 32) & ground_face, P.GROUND, P.BOX).astype(np.int64)


def initial_polygons(setup: Setup):
    """:func:`initial_arrays` as Python polygon lists (vertex tuples, edge labels)."""
    return _polygon_lists(*initial_arrays(setup))


def _polygon_lists(V, cnt, lab):
    """Padded polygons as Python polygon lists (vertex tuples, edge labels)."""
    # all the corners at once, as tuples (zip of the coordinate columns: no list per corner
    # as V.tolist() makes), then cut per polygon
    valid = np.arange(V.shape[1])[None, :] < cnt[:, None]
    corners = list(zip(*V[valid].T.tolist()))
    labs = lab[valid].tolist()
    ends = list(accumulate(cnt.tolist()))
    cuts = list(zip([0] + ends, ends))
    return [corners[a:b] for a, b in cuts], [labs[a:b] for a, b in cuts]


# -- the loop -------------------------------------------------------------------------------
class State:
    """The polygons being cut, as padded arrays: vertices ``V`` (n, cap, 3), vertex counts
    ``cnt``, edge labels ``L`` (n, cap) and reach radii ``r`` (largest distance from the
    faceton's point to its polygon). Batched steps work on the arrays directly; the scalar
    path (:meth:`process`) converts one row to Python lists and back.
    """

    def __init__(self, setup: Setup, polys=None, labels=None, arrays=None):
        """From Python polygon lists, or (faster) from :func:`initial_arrays`' output."""
        self.s = setup
        n = setup.n
        self.pts = [tuple(p) for p in setup.P.tolist()]
        self.nrm = [tuple(v) for v in setup.N.tolist()]
        self.off = setup.D.tolist()
        if arrays is not None:
            V, cnt, L = arrays
            cap = V.shape[1] + 4
            self.V = np.zeros((n, cap, 3))
            self.L = np.zeros((n, cap), dtype=np.int64)
            self.V[:, : V.shape[1]] = V
            self.L[:, : V.shape[1]] = L
            self.cnt = cnt.astype(np.int64).copy()
            dv = V - setup.P[:, None, :]
            d2 = np.where(np.arange(V.shape[1])[None, :] < cnt[:, None],
                          np.einsum("kvc,kvc->kv", dv, dv), 0.0)
            self.r = np.sqrt(d2.max(axis=1)) if V.shape[1] else np.zeros(n)
            return
        cap = max(8, max((len(p) for p in polys), default=0) + 4)
        self.V = np.zeros((n, cap, 3))
        self.L = np.zeros((n, cap), dtype=np.int64)
        self.cnt = np.zeros(n, dtype=np.int64)
        self.r = np.zeros(n)
        for i in range(n):
            self._store(i, polys[i], labels[i])

    # -- rows <-> lists
    def poly(self, i):
        m = int(self.cnt[i])
        return [tuple(v) for v in self.V[i, :m].tolist()], self.L[i, :m].tolist()

    @property
    def polys(self):
        return [self.poly(i)[0] for i in range(self.s.n)]

    @property
    def labels(self):
        return [self.poly(i)[1] for i in range(self.s.n)]

    def _grow(self, width):
        if width > self.V.shape[1]:
            cap = max(width, 2 * self.V.shape[1])
            V = np.zeros((self.s.n, cap, 3))
            L = np.zeros((self.s.n, cap), dtype=np.int64)
            V[:, : self.V.shape[1]] = self.V
            L[:, : self.L.shape[1]] = self.L
            self.V, self.L = V, L

    def _store(self, i, poly, labs):
        m = len(poly)
        if m < 3:
            self.cnt[i] = 0
            self.r[i] = 0.0
            return
        self._grow(m)
        self.V[i, :m] = poly
        self.L[i, :m] = labs
        self.cnt[i] = m
        self.r[i] = P.radius(poly, self.pts[i])

    # -- scalar path: exact test and cut for one pair; True when a polygon changed
    def process(self, i, j) -> bool:
        if not self.cnt[i] or not self.cnt[j]:
            return False
        s = self.s
        ni, nj = self.nrm[i], self.nrm[j]
        u = _line_direction(ni, nj)
        if u is None:
            return self._coplanar(i, j)
        ux, uy, uz = u
        pi, li = self.poly(i)
        si = P.signed(pi, nj[0], nj[1], nj[2], self.off[j])
        ci = P.chord(pi, si, ux, uy, uz, s.eps)
        if ci is None:
            return False
        pj, lj = self.poly(j)
        sj = P.signed(pj, ni[0], ni[1], ni[2], self.off[i])
        cj = P.chord(pj, sj, ux, uy, uz, s.eps)
        if cj is None or min(ci[1], cj[1]) - max(ci[0], cj[0]) <= s.merge:
            return False
        a = self._cut(i, pi, li, si, j)
        b = self._cut(j, pj, lj, sj, i)
        return a or b

    def _cut(self, i, poly, labs, s_i, j) -> bool:
        """Clip polygon i by plane j, keeping the side of i's point."""
        p = self.pts[i]
        nj = self.nrm[j]
        side = p[0] * nj[0] + p[1] * nj[1] + p[2] * nj[2] - self.off[j]
        if abs(side) <= self.s.eps:
            return False
        if side < 0:
            s_i = [-x for x in s_i]
        if min(s_i) >= -self.s.eps:
            return False  # already on its side
        poly, labs = P.clip(poly, labs, s_i, j, self.s.eps, self.s.merge)
        self._store(i, poly, labs)
        return True

    def _coplanar(self, i, j) -> bool:
        s = self.s
        ni, nj = self.nrm[i], self.nrm[j]
        dot = ni[0] * nj[0] + ni[1] * nj[1] + ni[2] * nj[2]
        dj = self.off[j] if dot > 0 else -self.off[j]
        if abs(self.off[i] - dj) > s.eps:
            return False  # parallel, distinct
        pi, pj = self.pts[i], self.pts[j]
        wx, wy, wz = pj[0] - pi[0], pj[1] - pi[1], pj[2] - pi[2]
        # in-plane direction from p_i to p_j
        k = wx * ni[0] + wy * ni[1] + wz * ni[2]
        wx, wy, wz = wx - k * ni[0], wy - k * ni[1], wz - k * ni[2]
        ln = math.sqrt(wx * wx + wy * wy + wz * wz)
        if ln <= s.merge:
            return False  # coincident points: duplicates do not interact
        wx, wy, wz = wx / ln, wy / ln, wz / ln
        mid = 0.5 * ((pi[0] + pj[0]) * wx + (pi[1] + pj[1]) * wy + (pi[2] + pj[2]) * wz)
        poly_i, labs_i = self.poly(i)
        poly_j, labs_j = self.poly(j)
        side_i = P.signed(poly_i, wx, wy, wz, mid, -1.0)
        side_j = P.signed(poly_j, wx, wy, wz, mid, 1.0)
        # neither polygon crosses the bisector: they cannot overlap, nothing to split
        if min(side_i) >= -s.eps and min(side_j) >= -s.eps:
            return False
        other = poly_j if dot > 0 else poly_j[::-1]
        if P.overlap_area(poly_i, other, ni, s.eps, s.merge) <= s.merge ** 2:
            return False  # the polygons must share positive area
        changed = False
        for a, partner, poly, labs, side in ((i, j, poly_i, labs_i, side_i),
                                             (j, i, poly_j, labs_j, side_j)):
            if min(side) < -s.eps:
                self._store(a, *P.clip(poly, labs, side, partner, s.eps, s.merge))
                changed = True
        return changed

    # -- batched path: pairs with pairwise distinct facetons, processed at once
    def process_batch(self, a, b) -> int:
        """Exact test and cut for pairs (a[k], b[k]) that share no faceton. Returns cuts."""
        s = self.s
        live = (self.cnt[a] > 0) & (self.cnt[b] > 0)
        Na, Nb = s.N[a], s.N[b]
        u = np.cross(Na, Nb)
        ln = np.linalg.norm(u, axis=1)
        par = live & (ln < PARALLEL)
        cuts = 0
        for k in np.nonzero(par)[0].tolist():  # coplanar candidates: scalar
            cuts += self.process(int(a[k]), int(b[k]))
        ex = np.nonzero(live & ~par)[0]
        if len(ex) == 0:
            return cuts
        a, b, Na, Nb = a[ex], b[ex], Na[ex], Nb[ex]
        u = u[ex] / ln[ex, None]
        K = len(a)
        # both polygons of every pair in one pass: rows a against planes b, rows b against a
        rows = np.concatenate([a, b])
        by = np.concatenate([b, a])
        n_by = np.concatenate([Nb, Na])
        d_by = s.D[by]
        cnt = self.cnt[rows]
        cap = int(cnt.max())
        V = self.V[rows, :cap]
        valid = np.arange(cap)[None, :] < cnt[:, None]
        sd = np.einsum("kvc,kc->kv", V, n_by) - d_by[:, None]
        t = np.einsum("kvc,kc->kv", V, np.concatenate([u, u]))
        lo, hi = _interval(sd, t, cnt, valid, s.eps)
        fire = (np.minimum(hi[:K], hi[K:]) - np.maximum(lo[:K], lo[K:])) > s.merge
        if not fire.any():
            return cuts
        side = np.einsum("ij,ij->i", s.P[rows], n_by) - d_by
        sgn = np.where(side > s.eps, 1.0, np.where(side < -s.eps, -1.0, 0.0))
        sd *= sgn[:, None]
        worst = np.where(valid, sd, np.inf).min(axis=1)
        need = np.concatenate([fire, fire]) & (sgn != 0) & (worst < -s.eps)
        if need.any():
            k = np.nonzero(need)[0]
            self._clip_rows(rows[k], V[k], cnt[k], sd[k], by[k])
        return cuts + int(fire.sum())

    def _clip_rows(self, rows, V, cnt, sd, new_label):
        """Clip polygons ``rows`` (their vertices ``V``, counts ``cnt``) to ``sd >= 0``."""
        s = self.s
        V, cnt, L = _clip_all(V, cnt, self.L[rows, :V.shape[1]], None, None, new_label,
                              s.eps, s=sd)
        # fuse consecutive vertices closer than the merge tolerance: rare, done per row
        width = V.shape[1]
        idx = np.arange(width)[None, :]
        nxt = np.where(idx + 1 < cnt[:, None], idx + 1, 0)
        gap = np.linalg.norm(np.take_along_axis(V, nxt[:, :, None], axis=1) - V, axis=2)
        close = ((gap <= s.merge) & (idx < cnt[:, None])).any(axis=1)
        self._grow(width)
        self.V[rows, :width] = V
        self.L[rows, :width] = L
        self.cnt[rows] = np.where(cnt >= 3, cnt, 0)
        for k in np.nonzero(close)[0].tolist():
            i = int(rows[k])
            m = int(cnt[k])
            poly, labs = P.dedupe([tuple(v) for v in V[k, :m].tolist()], L[k, :m].tolist(),
                                  s.merge)
            self._store(i, poly, labs)
        ok = np.nonzero(~close)[0]
        if len(ok):
            rr = rows[ok]
            c = cnt[ok]
            dv = V[ok] - s.P[rr][:, None, :]
            dist = np.einsum("kvc,kvc->kv", dv, dv)
            dist = np.where(np.arange(width)[None, :] < c[:, None], dist, 0.0)
            self.r[rr] = np.where(c >= 3, np.sqrt(dist.max(axis=1)), 0.0)


class ListState(State):
    """The same loop on plain Python lists, for small scenes: below a few hundred pairs,
    numpy's per-call overhead costs more than the arithmetic it would vectorise."""

    def __init__(self, setup: Setup, polys, labels, radii=None):
        """``radii``: the polygons' reach radii (:func:`polygon.radius`) when the caller
        has them (:meth:`initial`)."""
        self.s = setup
        self.pts = list(map(tuple, setup.P.tolist()))
        self.nrm = list(map(tuple, setup.N.tolist()))
        self.off = setup.D.tolist()
        # (the loop replaces a polygon's lists, never changes them: no need to copy them)
        self._polys = list(polys)
        self._labels = list(labels)
        self.cnt = [len(p) for p in self._polys]
        self.r = radii if radii is not None else \
            [P.radius(p, self.pts[i]) if p else 0.0 for i, p in enumerate(self._polys)]
        self._stale = [0] * setup.n  # clips since the radius of a long polygon was measured

    @classmethod
    def initial(cls, setup: Setup) -> "ListState":
        """The state of the initial polygons (:func:`initial_polygons`), their radii taken
        on the padded arrays at once: the same products and sums as :func:`polygon.radius`,
        element by element (so the same bits; the largest and its square root are exact
        choices and correctly rounded), without a Python loop per polygon."""
        V, cnt, lab = initial_arrays(setup)
        d = V - setup.P[:, None, :]
        d2 = d[:, :, 0] * d[:, :, 0] + d[:, :, 1] * d[:, :, 1] + d[:, :, 2] * d[:, :, 2]
        d2[np.arange(V.shape[1])[None, :] >= cnt[:, None]] = 0.0  # (padding; empty: r = 0)
        return cls(setup, *_polygon_lists(V, cnt, lab), np.sqrt(d2.max(axis=1)).tolist())

    def poly(self, i):
        return self._polys[i], self._labels[i]

    @property
    def polys(self):
        return self._polys

    @property
    def labels(self):
        return self._labels

    def _store(self, i, poly, labs):
        if len(poly) < 3:
            poly, labs = [], []
        self._polys[i], self._labels[i] = poly, labs
        self.cnt[i] = len(poly)
        if len(poly) >= P.LONG and self._stale[i] < STALE_CLIPS:
            # a clip keeps the polygon inside the old one, so the old radius still bounds
            # it: only the pruning is looser (no result changes), and a long polygon (a
            # tower's roof) is not walked again after each of its many clips
            self._stale[i] += 1
            return
        self._stale[i] = 0
        self.r[i] = P.radius(poly, self.pts[i]) if poly else 0.0

    def _pair(self, i, j, side_i, side_j) -> bool:
        """:meth:`State.process` for a pair that passed :meth:`run`'s reach tests (so both
        polygons are there), on the lists: the same steps and arithmetic in fewer calls,
        with the sides of the points (``side_i``: p_i's signed distance to plane j) that
        those tests computed."""
        ni, nj = self.nrm[i], self.nrm[j]
        u = _line_direction(ni, nj)
        if u is None:
            return self._coplanar(i, j)
        ux, uy, uz = u
        eps = self.s.eps
        pi, pj = self._polys[i], self._polys[j]
        # the signed vertex distances (polygon.signed), negated up front where the point
        # lies on the negative side (as State._cut does before clipping): the chord is the
        # same bits either way (its tests are symmetric, sa / (sa - sb) is unchanged)
        nx, ny, nz = nj
        d = self.off[j]
        si = [-(x * nx + y * ny + z * nz - d) for x, y, z in pi] if side_i < 0 else \
            [x * nx + y * ny + z * nz - d for x, y, z in pi]
        # (each chord comes with the clip's vertex pass: most pairs that get this far cut)
        ci = P.section(pi, self._labels[i], si, j, ux, uy, uz, eps, self.s.merge)
        if ci is None:
            return False
        nx, ny, nz = ni
        d = self.off[i]
        sj = [-(x * nx + y * ny + z * nz - d) for x, y, z in pj] if side_j < 0 else \
            [x * nx + y * ny + z * nz - d for x, y, z in pj]
        cj = P.section(pj, self._labels[j], sj, i, ux, uy, uz, eps, self.s.merge)
        if cj is None or min(ci[1], cj[1]) - max(ci[0], cj[0]) <= self.s.merge:
            return False
        a = self._clip(i, pi, si, side_i, j, ci[2])
        b = self._clip(j, pj, sj, side_j, i, cj[2])
        return a or b

    def _clip(self, i, poly, s_i, side, j, cut) -> bool:
        """:meth:`State._cut` with the side of p_i given and ``s_i`` already signed by it;
        ``cut``: :func:`polygon.section`'s clip of it (None: clip it here)."""
        eps = self.s.eps
        if abs(side) <= eps or min(s_i) >= -eps:
            return False  # no side, or already on its side
        if cut is None:
            cut = P.clip(poly, self._labels[i], s_i, j, eps, self.s.merge)
        self._store(i, *cut)
        return True

    def run(self, ii, jj, dist, stats):
        """Every pair in order, with the reach tests of :func:`_screen` done in Python."""
        r, pts, nrm, off = self.r, self.pts, self.nrm, self.off
        merge = self.s.merge
        cuts = cand = 0
        ii, jj = _canonical(self.s, ii, jj)
        for i, j, d in zip(ii.tolist(), jj.tolist(), dist.tolist()):
            ri, rj = r[i], r[j]
            if d > ri + rj + merge or not ri or not rj:
                continue
            p, n = pts[i], nrm[j]
            side_i = p[0] * n[0] + p[1] * n[1] + p[2] * n[2] - off[j]
            if abs(side_i) > ri + merge:
                continue
            p, n = pts[j], nrm[i]
            side_j = p[0] * n[0] + p[1] * n[1] + p[2] * n[2] - off[i]
            if abs(side_j) > rj + merge:
                continue
            cand += 1
            cuts += self._pair(i, j, side_i, side_j)
        stats["screened"] += len(ii)
        stats["candidates"] += cand
        stats["cuts"] += cuts

    def run_bands(self, ii, jj, dist, dq, stats):
        """:meth:`run` on pairs in any order (``dq``: their distances in quanta), band by
        band of distance, each band twice as long as the one before. Before a band is
        ordered, the pairs that the first reach test rejects with the radii as they stand
        are dropped: radii only shrink (up to rounding, covered by a ``merge`` of slack), so
        the loop would reject them too. The far pairs of a scene whose polygons have closed
        in (the rooms of a house) are then neither sorted nor looped over."""
        s = self.s
        if len(ii) <= ONE_BAND:
            o = _order(s, ii, jj, dq)
            self.run(ii[o], jj[o], dist[o], stats)
            return
        lim = 2.0 * s.merge
        pts_diag = float(np.linalg.norm(s.P.max(axis=0) - s.P.min(axis=0)))
        hi_q = max(1, int(math.ceil(pts_diag / max(1.0, s.n ** (1.0 / 3.0)) / s.quantum)))
        while True:
            band = dq <= hi_q
            o = np.nonzero(band)[0]
            o = o[_order(s, ii[o], jj[o], dq[o])]
            self.run(ii[o], jj[o], dist[o], stats)
            if len(o) == len(ii):
                return
            far = ~band
            ii, jj, dist, dq = ii[far], jj[far], dist[far], dq[far]
            r = np.array(self.r)
            ri, rj = r[ii], r[jj]
            keep = (dist <= ri + rj + lim) & (ri > 0) & (rj > 0)
            stats["screened"] += len(ii) - int(np.count_nonzero(keep))
            ii, jj, dist, dq = ii[keep], jj[keep], dist[keep], dq[keep]
            if not len(ii):
                return
            hi_q *= 2


ONE_BAND = 128  # up to this many pairs, ListState.run_bands takes them in one band
PARALLEL = 1e-12  # |n_a x n_b| below this: the planes are parallel


def parallel_apart(setup: Setup, ii, jj):
    """True for the pairs whose planes are parallel and distinct, which never interact
    (:meth:`State._coplanar` returns False at once): :func:`_line_direction`'s and that
    test's arithmetic, element by element on the normals' columns (so the same bits and
    decisions, whichever faceton comes first). A caller that drops these pairs before the
    loop (the leaves of a tree) saves them a pass each through it."""
    N = setup.N.T.copy()  # (3, n): a column per coordinate, contiguous
    a = [N[k].take(ii) for k in range(3)]
    b = [N[k].take(jj) for k in range(3)]
    ux = a[1] * b[2] - a[2] * b[1]
    uy = a[2] * b[0] - a[0] * b[2]
    uz = a[0] * b[1] - a[1] * b[0]
    parallel = np.sqrt(ux * ux + uy * uy + uz * uz) < PARALLEL
    dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
    dj = setup.D.take(jj)
    return parallel & (np.abs(setup.D.take(ii) - np.where(dot > 0, dj, -dj)) > setup.eps)


def _line_direction(ni, nj):
    """The unit direction n_i x n_j / |n_i x n_j| of two planes' line (normals as tuples),
    or None when the planes are parallel (|n_i x n_j| < PARALLEL)."""
    ux = ni[1] * nj[2] - ni[2] * nj[1]
    uy = ni[2] * nj[0] - ni[0] * nj[2]
    uz = ni[0] * nj[1] - ni[1] * nj[0]
    ln = math.sqrt(ux * ux + uy * uy + uz * uz)
    if ln < PARALLEL:
        return None
    return ux / ln, uy / ln, uz / ln


STALE_CLIPS = 8  # a long polygon's reach radius is measured again after this many clips


def _screen(state: State, ii: np.ndarray, jj: np.ndarray, dist: np.ndarray) -> np.ndarray:
    """Vectorised screening of pairs against the current polygons.

    Returns a boolean per pair: False means the pair certainly does not cut now (and so
    never will: polygons only shrink); True means it may, to be settled exactly.
    """
    s = state.s
    r = state.r
    ok = (dist <= r[ii] + r[jj] + s.merge) & (state.cnt[ii] > 0) & (state.cnt[jj] > 0)
    if not ok.any():
        return ok
    idx = np.nonzero(ok)[0]
    a, b = ii[idx], jj[idx]
    Na, Nb = s.N[a], s.N[b]
    # plane of b within reach of polygon a, and vice versa
    pa, pb = s.P[a], s.P[b]
    close = (np.abs(np.einsum("ij,ij->i", pa, Nb) - s.D[b]) <= r[a] + s.merge) & \
            (np.abs(np.einsum("ij,ij->i", pb, Na) - s.D[a]) <= r[b] + s.merge)
    u = np.cross(Na, Nb)
    ln = np.linalg.norm(u, axis=1)
    parallel = ln < PARALLEL
    # parallel pairs can only interact when coplanar (settled by the scalar path)
    exact = close & ~parallel
    same_side = np.einsum("ij,ij->i", Na, Nb) > 0
    coplanar = np.abs(s.D[a] - np.where(same_side, s.D[b], -s.D[b])) <= s.eps
    res = close & parallel & coplanar
    if res.any():
        c = np.nonzero(res)[0]
        res[c] = _bisector_crossed(state, a[c], b[c])
    if exact.any():
        e = np.nonzero(exact)[0]
        ue = u[e] / ln[e, None]
        K = len(e)
        lo, hi = _chords(state, np.concatenate([a[e], b[e]]), np.concatenate([Nb[e], Na[e]]),
                         np.concatenate([s.D[b[e]], s.D[a[e]]]), np.concatenate([ue, ue]))
        res[e] = (np.minimum(hi[:K], hi[K:]) - np.maximum(lo[:K], lo[K:])) > s.merge
    ok[idx] = res
    return ok


def _bisector_crossed(state: State, a, b):
    """For coplanar pairs: False where :meth:`State._coplanar` certainly returns False
    without cutting (coincident points, or neither polygon crossing the perpendicular
    bisector of the points), True where it has to decide. The same arithmetic as there,
    operation by operation on arrays (so the same bits): most coplanar candidates of a big
    scene (the floors of a row of rooms) stop here instead of going one by one."""
    s = state.s
    P_, N_ = s.P, s.N
    ni = [N_[a, k] for k in range(3)]
    pi = [P_[a, k] for k in range(3)]
    pj = [P_[b, k] for k in range(3)]
    w = [pj[k] - pi[k] for k in range(3)]
    kk = w[0] * ni[0] + w[1] * ni[1] + w[2] * ni[2]
    w = [w[k] - kk * ni[k] for k in range(3)]
    ln = np.sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2])
    apart = ln > s.merge
    with np.errstate(divide="ignore", invalid="ignore"):
        w = [w[k] / ln for k in range(3)]
    mid = 0.5 * ((pi[0] + pj[0]) * w[0] + (pi[1] + pj[1]) * w[1] + (pi[2] + pj[2]) * w[2])
    crossed = np.zeros(len(a), dtype=bool)
    for rows, sign in ((a, -1.0), (b, 1.0)):
        cnt = state.cnt[rows]
        cap = max(int(cnt.max()), 1)
        V = state.V[rows, :cap]
        t = sign * (V[:, :, 0] * w[0][:, None] + V[:, :, 1] * w[1][:, None]
                    + V[:, :, 2] * w[2][:, None] - mid[:, None])
        t = np.where(np.arange(cap)[None, :] < cnt[:, None], t, np.inf)
        crossed |= t.min(axis=1) < -s.eps
    return apart & crossed


def _chords(state: State, rows, n, d, u):
    """Vectorised :func:`polygon.chord` for polygons ``rows`` against planes (n, d)."""
    cnt = state.cnt[rows]
    cap = max(int(cnt.max()), 1)
    V = state.V[rows, :cap]
    valid = np.arange(cap)[None, :] < cnt[:, None]
    sd = np.einsum("kvc,kc->kv", V, n) - d[:, None]
    t = np.einsum("kvc,kc->kv", V, u)
    return _interval(sd, t, cnt, valid, state.s.eps)


def _interval(s, t, cnt, valid, eps):
    """Chord intervals (lo, hi) along u from signed distances ``s`` and abscissae ``t``."""
    cap = s.shape[1]
    idx = np.arange(cap)[None, :]
    nxt = np.where(idx + 1 < cnt[:, None], idx + 1, 0)
    sb = np.take_along_axis(s, nxt, axis=1)
    tb = np.take_along_axis(t, nxt, axis=1)
    on = valid & (np.abs(s) <= eps)
    cross = valid & (((s > eps) & (sb < -eps)) | ((s < -eps) & (sb > eps)))
    with np.errstate(divide="ignore", invalid="ignore"):
        tx = t + (tb - t) * np.where(cross, s / (s - sb), 0.0)
    inf = np.inf
    lo = np.minimum(np.where(on, t, inf).min(axis=1), np.where(cross, tx, inf).min(axis=1))
    hi = np.maximum(np.where(on, t, -inf).max(axis=1), np.where(cross, tx, -inf).max(axis=1))
    return lo, hi


def _canonical(setup: Setup, ii, jj):
    """Each pair with its geometrically lower faceton first: a pair is then computed in the
    same floating-point order whatever the input order (the coplanar split, for one,
    projects onto the first faceton's plane)."""
    swap = setup.rank[ii] > setup.rank[jj]
    return np.where(swap, jj, ii), np.where(swap, ii, jj)


def _order(setup: Setup, ii, jj, dq):
    """The processing order of pairs: by distance in quanta, then by the facetons' ranks."""
    ri, rj = setup.rank[ii], setup.rank[jj]
    gmin, gmax = np.minimum(ri, rj), np.maximum(ri, rj)
    n = max(setup.n, 1)
    if len(dq) > 64 and int(dq.max()) < (1 << 62) // (n * n):
        # (dq, gmin, gmax) as one int64 key in the same order: one sort, not three passes
        return np.argsort((dq * n + gmin) * n + gmax, kind="stable")
    return np.lexsort((gmax, gmin, dq))


SCALAR_BELOW = 12  # fewer independent pairs than this: the scalar path is faster


def _run_pairs(state: State, ii, jj, dist, stats):
    """Process the given pairs (already in order) in screened chunks.

    Each chunk is screened against the polygons as they stand; the pairs that pass are
    processed in *rounds*: a pair is ready when neither of its facetons occurs in an
    earlier pending pair, so the ready pairs of a round touch pairwise distinct polygons
    and are tested and cut together, exactly as the sequential loop would.
    """
    ii, jj = _canonical(state.s, ii, jj)
    total = len(ii)
    start = 0
    chunk = 32 if state.s.n <= ALL_PAIRS_MAX else 512
    while start < total:
        stop = min(total, start + chunk)
        passed = _screen(state, ii[start:stop], jj[start:stop], dist[start:stop])
        cand = np.nonzero(passed)[0] + start
        stats["screened"] += stop - start
        stats["candidates"] += len(cand)
        a, b = ii[cand], jj[cand]
        while len(a):
            if len(a) < SCALAR_BELOW:
                for i, j in zip(a.tolist(), b.tolist()):
                    stats["cuts"] += state.process(i, j)
                break
            ready = _ready(a, b, state.s.n)
            k = int(ready.sum())
            if k < SCALAR_BELOW:
                # few independent pairs: run the scalar loop up to the next batchable spot
                first = np.nonzero(ready)[0]
                upto = int(first[min(len(first) - 1, SCALAR_BELOW - 1)]) + 1
                for i, j in zip(a[:upto].tolist(), b[:upto].tolist()):
                    stats["cuts"] += state.process(i, j)
                a, b = a[upto:], b[upto:]
                continue
            stats["rounds"] += 1
            stats["cuts"] += state.process_batch(a[ready], b[ready])
            a, b = a[~ready], b[~ready]
        start = stop
        # grow chunks while few pairs survive screening
        if len(cand) * 4 < stop - start + chunk:
            chunk = min(16384, chunk * 2)


def _ready(a, b, n):
    """Pairs whose facetons occur in no earlier pair of the list."""
    m = len(a)
    first = np.full(n, m, dtype=np.int64)
    pos = np.arange(m)
    np.minimum.at(first, a, pos)
    np.minimum.at(first, b, pos)
    return (first[a] == pos) & (first[b] == pos)


def _pairs(setup: Setup):
    """Every pair (ii, jj), ii < jj, with its distance and the distance in quanta."""
    ii, jj = triu_pairs(setup.n)
    diff = setup.P.take(ii, 0) - setup.P.take(jj, 0)  # (take: the same rows, quicker)
    dist = np.sqrt(np.einsum("ij,ij->i", diff, diff))
    return ii, jj, dist, np.rint(dist / setup.quantum).astype(np.int64)


def _all_pairs(setup: Setup):
    """Every pair in processing order, with its distance."""
    ii, jj, dist, dq = _pairs(setup)
    o = _order(setup, ii, jj, dq)
    return ii[o], jj[o], dist[o]


def _banded(state: State, stats):
    """Generate pairs band by band, only where a polygon can still reach that far."""
    s = state.s
    pts_diag = float(np.linalg.norm(s.P.max(axis=0) - s.P.min(axis=0)))
    if pts_diag == 0:
        return
    q = s.quantum
    width = pts_diag / max(1.0, s.n ** (1.0 / 3.0))
    lo_q = -1  # exclusive lower bound of the band, in quanta
    while True:
        live = state.cnt > 0
        if not live.any():
            return
        rmax = float(state.r[live].max())
        if lo_q * q > 2 * rmax + s.merge:
            return
        hi_q = int(math.ceil(width / q))
        big = np.nonzero(live & (state.r > 0.5 * lo_q * q - s.merge))[0]
        if len(big):
            # no pair reaches beyond r_i + r_j + merge: search no farther (with a quantum
            # of slack for rounding), however wide the band
            reach = float(state.r[big].max()) + rmax + s.merge + q
            radius = min(hi_q * q + q, reach)
            if len(big) == s.n:  # every faceton queried (the first band): each pair once
                qi, qj = pairs_within(s.P, radius)
            else:
                qi, qj = neighbours(s.P, radius, big)
                isbig = np.zeros(s.n, bool)
                isbig[big] = True
                keep = live[qj] & (~isbig[qj] | (qi < qj))
                qi, qj = qi[keep], qj[keep]
            diff = s.P[qi] - s.P[qj]
            dist = np.sqrt(np.einsum("ij,ij->i", diff, diff))
            dq = np.rint(dist / q).astype(np.int64)
            keep = (dq > lo_q) & (dq <= hi_q) & (dist <= state.r[qi] + state.r[qj] + s.merge)
            qi, qj, dist, dq = qi[keep], qj[keep], dist[keep], dq[keep]
            a, b = np.minimum(qi, qj), np.maximum(qi, qj)
            # the spatial hash may report a pair twice; keep one
            _, first = np.unique(a * s.n + b, return_index=True)
            a, b, dist, dq = a[first], b[first], dist[first], dq[first]
            o = _order(s, a, b, dq)
            stats["bands"] += 1
            _run_pairs(state, a[o], b[o], dist[o], stats)
        lo_q = hi_q
        width *= 2.0


def bound_plain(facetons: Sequence[Faceton], ground: float = 0.0, margin: float | None = None,
                stats: dict | None = None) -> Mesh:
    """Bound plain facetons (section 5.1). See the module docstring for the semantics."""
    facetons = validate(facetons)
    if not facetons:
        return Mesh(np.zeros((0, 3)), [], [])
    ground = float(ground)
    if not math.isfinite(ground):
        raise ValueError(f"bound: ground must be finite, got {ground!r}")
    setup = Setup(facetons, ground, margin)
    return bound_setup(setup, stats)


def bound_setup(setup: Setup, stats: dict | None = None) -> Mesh:
    """Run the pair loop and the mesh assembly for a prepared :class:`Setup`.

    The hook for callers that choose the region and tolerances themselves (group
    bounding uses the whole tree's scene box for every subgroup).
    """
    st = {"screened": 0, "candidates": 0, "cuts": 0, "bands": 0, "rounds": 0}
    if setup.n <= ALL_PAIRS_MAX:
        state = ListState.initial(setup)
        state.run_bands(*_pairs(setup), st)
    else:
        state = State(setup, arrays=initial_arrays(setup))
        _banded(state, st)
    if stats is not None:
        stats.update(st)
    if isinstance(state, ListState):
        return assemble(setup, state.polys, state.labels)
    return assemble_arrays(setup, state.V, state.cnt, state.L)
