"""From bounded polygons to a conforming, consistently oriented :class:`Mesh`.

Steps
-----
1. Faces in canonical order (by the owners' geometric rank), so that the output does not
   depend on input order.
2. Vertices closer than the merge tolerance are fused (grid clustering); a cluster is
   represented by its lowest-ranked member. Edges that collapse are dropped, and a face
   left with fewer than three distinct vertices vanishes.
3. T-junctions: a vertex lying inside an edge of another face is inserted into that edge.
   A T-vertex of face A can only come from a face that A bounds or that bounds A (the
   two polygons met along their common line), so the candidates are the vertices of
   those faces lying on A's plane.
4. Orientation: faces start wound counter-clockwise about their faceton's normal; the
   winding is made consistent across every edge shared by exactly two faces (breadth
   first from each component's first face), and a closed component is turned so that its
   volume is positive (normals outwards). Edges shared by more than two faces do not
   propagate orientation (they are non-manifold).
"""

from __future__ import annotations

from itertools import accumulate, chain, compress

import numpy as np

from . import polygon as P
from .mesh import (Mesh, components, cross, half_edges, norms, propagate, signed_volumes,
                   sum_axis1, take_rows)
from .spatial import clusters


def _source(label, names):
    if label >= 0:
        return names[label]
    return "ground" if label == P.GROUND else ""


def assemble(setup, polys, labels) -> Mesh:
    """:func:`assemble_arrays` for polygons given as Python lists."""
    return assemble_arrays(setup, *_padded(setup.n, polys, labels))


def assemble_arrays(setup, V, cnt, L) -> Mesh:
    """Build the mesh from padded polygons: vertices ``V`` (n, w, 3), counts, edge labels."""
    return _assemble(setup, V, cnt, L)[0]


class _Sets:
    """Several disjoint sets of facetons seen as one scene for :func:`_assemble`: set k is
    the next ``sizes[k]`` facetons of the scene's names and planes; ``rank`` orders the
    facetons set by set, and by the given geometric rank within a set."""

    def __init__(self, names, N, D, rank, sizes, merge):
        self.nsets = len(sizes)
        self.offsets = np.cumsum([0] + list(sizes[:-1])).astype(np.int64)
        self.n = int(sum(sizes))
        self.names, self.N, self.D, self.merge = names, N, D, merge
        self.set_of = np.repeat(np.arange(self.nsets), sizes)
        self.rank = self.set_of * self.n + rank


def assemble_many(setups, polys, labels) -> list:
    """One mesh per set, for many disjoint sets at once (the leaves of a group tree).

    ``setups[k]`` describes set k (its own faceton indices, which its ``labels`` use);
    all sets must share the region and tolerances. The sets are assembled in one
    vectorised pass, with vertex fusion, T-junctions and orientation kept inside each
    set, so mesh k is exactly ``assemble(setups[k], polys[k], labels[k])``: the point is
    to pay numpy's fixed per-call costs once instead of once per set.
    """
    if not setups:
        return []
    merges = {s.merge for s in setups}
    if len(merges) != 1:
        raise ValueError("assemble_many: the sets must share one region and tolerance")
    sizes = [s.n for s in setups]
    sets = _Sets([nm for s in setups for nm in s.names],
                 np.concatenate([s.N for s in setups]).reshape(-1, 3),
                 np.concatenate([s.D for s in setups]),
                 np.concatenate([s.rank for s in setups]), sizes, merges.pop())
    allp = [p for ps in polys for p in ps]
    alll = [[lab + o if lab >= 0 else lab for lab in labs]
            for ls, o in zip(labels, sets.offsets.tolist()) for labs in ls]
    return _assemble(sets, *_padded(sets.n, allp, alll), sets=sets)


def assemble_sets(setup, sizes, polys, labels) -> list:
    """:func:`assemble_many` for sets of consecutive facetons of one Setup (set k: the next
    ``sizes[k]`` facetons), with the polygons and labels of the whole Setup (labels are
    its faceton indices, as the kernel's loop leaves them): mesh k is exactly
    ``assemble`` of set k alone (``setup.subset``, its labels made its own indices)."""
    if not len(sizes):
        return []
    sets = _Sets(setup.names, setup.N, setup.D, setup.rank, sizes, setup.merge)
    return _assemble(sets, *_padded(setup.n, polys, labels), sets=sets)


def _padded(n, polys, labels):
    """Polygon lists as padded arrays (V, cnt, L); a polygon under three vertices is empty.
    All rows are scattered at once (a row at a time costs a numpy call each)."""
    sizes = [len(p) for p in polys]
    width = max(sizes + [3])
    V = np.zeros((n, width, 3))
    L = np.zeros((n, width), dtype=np.int64)
    cnt = np.array(sizes, dtype=np.int64).reshape(n)
    if min(sizes, default=3) < 3:
        cnt[cnt < 3] = 0
        keep = [i for i in range(n) if sizes[i] >= 3]
        polys, labels = [polys[i] for i in keep], [labels[i] for i in keep]
    total = int(cnt.sum())
    if total:
        valid = np.arange(width) < cnt[:, None]  # the slots in row order
        # (the floats one by one: fromiter is quicker than converting a list of tuples)
        V[valid] = np.fromiter(chain.from_iterable(chain.from_iterable(polys)), dtype=float,
                               count=3 * total).reshape(total, 3)
        L[valid] = np.fromiter(chain.from_iterable(labels), dtype=np.int64, count=total)
    return V, cnt, L


def _assemble(setup, V, cnt, L, sets: _Sets | None = None) -> list:
    """The steps of the module docstring; returns one Mesh, or one per set of ``sets``."""
    n, width = cnt.shape[0], V.shape[1]
    nsets = 1 if sets is None else sets.nsets
    set_of = np.zeros(n, dtype=np.int64) if sets is None else sets.set_of
    idx = np.arange(width)[None, :]
    valid = idx < cnt[:, None]
    nxt = np.where(idx + 1 < cnt[:, None], idx + 1, 0)
    Vn = take_rows(V, nxt)
    newell = sum_axis1(np.where(valid[:, :, None], cross(V, Vn), 0.0))  # twice the vector area
    area = 0.5 * np.abs(np.einsum("kc,kc->k", newell, setup.N))
    perimeter = np.where(valid, norms(Vn - V), 0.0).sum(axis=1)
    good = (cnt >= 3) & (area > setup.merge * perimeter)
    empty = np.nonzero(~good)[0].tolist()
    rows = np.nonzero(good)[0]
    rows = rows[np.argsort(setup.rank[rows], kind="stable")]
    if len(rows) == 0:
        return _split(setup, sets, set_of, np.zeros((0, 3)), np.zeros(0, np.int64), [], [], [],
                      empty)

    # 1-2. fuse vertices (never across sets)
    vmask = valid[rows]
    flat = V.take(rows, 0)[vmask]
    flat_set = np.repeat(set_of[rows], cnt[rows])
    lab = clusters(flat, setup.merge, None if nsets == 1 else flat_set)
    # a cluster is labelled with its smallest member, which is labelled with itself: the
    # members labelled with themselves in order, and each point's position among them, are
    # np.unique(lab, return_inverse=True) (without its sort)
    roots = lab == np.arange(len(lab))
    uniq = np.flatnonzero(roots)
    inverse = (np.cumsum(roots) - 1)[lab]
    verts = flat.take(uniq, 0)
    ids = np.full((len(rows), width), -1, dtype=np.int64)
    ids[vmask] = inverse
    rc = cnt[rows]
    Lr = L.take(rows, 0)
    # a face is touched by fusion when two of its corners fused (a collapsed edge or a
    # pinched loop): its sorted ids repeat (the -1 padding aside)
    srt = np.sort(ids, axis=1)
    touched = ((srt[:, 1:] == srt[:, :-1]) & (srt[:, 1:] >= 0)).any(axis=1)
    rows_l, rc_l = rows.tolist(), rc.tolist()
    faces = [f[:m] for f, m in zip(ids.tolist(), rc_l)]
    flabels = [labs[:m] for labs, m in zip(Lr.tolist(), rc_l)]
    owners_idx = list(rows_l)
    # the faces' corners as flat arrays (see _corners), while the faces are the rows
    corners = (rc, inverse, Lr[vmask])
    at = 0  # a touched row's face in the lists: its row, shifted by the loops before it
    for k in np.flatnonzero(touched).tolist():
        i, f, labs, m = rows_l[k], faces[at + k], flabels[at + k], rc_l[k]
        # drop collapsed edges (consecutive equal ids), split pinched loops, drop slivers
        out_ids = [f[j] for j in range(m) if f[j] != f[j + 1 - m]]
        out_labs = [labs[j] for j in range(m) if f[j] != f[j + 1 - m]]
        loops = [lp for lp in _split_pinched(out_ids, out_labs)
                 if _wide(verts, lp[0], setup.N[i], setup.merge)]
        if not loops:
            empty.append(i)
        faces[at + k:at + k + 1] = [ids_ for ids_, _ in loops]
        flabels[at + k:at + k + 1] = [labs_ for _, labs_ in loops]
        owners_idx[at + k:at + k + 1] = [i] * len(loops)
        at += len(loops) - 1
        corners = None

    # 3. T-junctions
    if _insert_t_vertices(setup, verts, faces, flabels, owners_idx, corners):
        corners = None

    # 4. orientation
    _orient(verts, faces, flabels, corners)
    return _split(setup, sets, set_of, verts, flat_set[uniq], faces, flabels, owners_idx, empty)


def _split(setup, sets, set_of, verts, vert_set, faces, flabels, owners_idx, empty) -> list:
    """Meshes from the assembled arrays: one, or one per set (faces and vertices of a set
    are contiguous, sets being in order), with names, box faces and edge sources."""
    names = setup.names
    # edge label -> source name; labels are faceton indices, and BOX (-1) and GROUND (-2)
    # index the two entries appended at the end
    table = list(names) + [_source(P.GROUND, names), _source(P.BOX, names)]
    assert table[P.BOX] == "" and table[P.GROUND] == "ground"
    # every face's edge sources (and box flag, and owner name) in one pass, then cut per face
    ends = list(accumulate(map(len, flabels)))
    cuts = list(zip([0] + ends, ends))
    flat = list(map(table.__getitem__, chain.from_iterable(flabels)))
    sources = [tuple(flat[a:b]) for a, b in cuts]
    is_box = [P.BOX in labs for labs in flabels]
    owners = list(map(names.__getitem__, owners_idx))
    if sets is None:
        parts = [(0, len(faces), 0, len(verts), empty)]
    else:
        face_set = set_of.take(np.asarray(owners_idx, dtype=np.int64))
        nsets = sets.nsets
        fstart = np.searchsorted(face_set, np.arange(nsets + 1)).tolist()
        vstart = np.searchsorted(vert_set, np.arange(nsets + 1))
        vs = vstart.tolist()
        empties = [[] for _ in range(nsets)]
        for i in empty:
            empties[set_of[i]].append(i)
        parts = [(fstart[k], fstart[k + 1], vs[k], vs[k + 1], empties[k]) for k in range(nsets)]
        # vertex ids relative to the first vertex of their set: all at once, then cut
        sizes = np.fromiter(map(len, faces), dtype=np.int64, count=len(faces))
        ids = np.fromiter(chain.from_iterable(faces), dtype=np.int64, count=int(sizes.sum()))
        ids = (ids - np.repeat(vstart.take(face_set), sizes)).tolist()
        faces = [ids[a:b] for a, b in cuts]
    out = []
    for f0, f1, v0, v1, emp in parts:
        # (the parts are of the right types already: Python ints, strs, a float64 array;
        # Mesh._trusted skips the public constructor's conversions, and makes faces tuples)
        out.append(Mesh._trusted(verts[v0:v1], faces[f0:f1], owners[f0:f1],
                                 box_faces=tuple(compress(range(f1 - f0), is_box[f0:f1])),
                                 edge_sources=sources[f0:f1],
                                 empty=tuple(sorted(map(names.__getitem__, emp)))))
    return out


def _split_pinched(ids, labs):
    """Split a vertex loop at repeated vertices (a sliver pinched by vertex fusion)."""
    seen = {}
    for k, v in enumerate(ids):
        if v in seen:
            a = seen[v]
            inner = (ids[a:k], labs[a:k])
            outer = (ids[:a] + ids[k:], labs[:a] + labs[k:])
            return _split_pinched(*inner) + _split_pinched(*outer)
        seen[v] = k
    return [(ids, labs)] if len(ids) >= 3 else []


def _wide(verts, ids, normal, merge):
    """True unless the loop is thinner than the merge tolerance (area <= merge * perimeter)."""
    pts = verts[ids]
    nxt = np.roll(pts, -1, axis=0)
    area = 0.5 * abs(float(np.cross(pts, nxt).sum(axis=0) @ normal))
    perimeter = float(np.linalg.norm(nxt - pts, axis=1).sum())
    return area > merge * perimeter


def _corners(faces, flabels):
    """The corners of all faces as flat arrays, face after face: (vertices per face, vertex
    ids, edge labels)."""
    sizes = np.fromiter(map(len, faces), dtype=np.int64, count=len(faces))
    total = int(sizes.sum())
    return (sizes, np.fromiter(chain.from_iterable(faces), dtype=np.int64, count=total),
            np.fromiter(chain.from_iterable(flabels), dtype=np.int64, count=total))


def _t_candidates(setup, verts, corners, owners_idx):
    """(face, vertex) pairs where the vertex, taken from a face that bounds this face or
    that this face bounds, lies on this face's plane but is not one of its corners."""
    sizes, fv_vert, fv_lab = corners
    nf = len(sizes)
    starts = np.cumsum(sizes) - sizes
    fv_face = np.repeat(np.arange(nf), sizes)
    face_of = np.full(setup.n + 1, -1, dtype=np.int64)
    face_of[np.asarray(owners_idx, dtype=np.int64)] = np.arange(nf)
    other = face_of[np.where(fv_lab >= 0, fv_lab, setup.n)]
    ok = (other >= 0) & (other != fv_face)
    a = np.concatenate([fv_face[ok], other[ok]])
    b = np.concatenate([other[ok], fv_face[ok]])
    pair = _unique(a * nf + b)
    a, b = pair // nf, pair % nf
    # every vertex of face b is a candidate for face a
    cnt = sizes[b]
    owner = np.repeat(np.arange(len(a)), cnt)
    pos = np.arange(int(cnt.sum())) + np.repeat(starts[b] - (np.cumsum(cnt) - cnt), cnt)
    cf, cv = a[owner], fv_vert[pos]
    # not one of the face's own corners (np.isin, by a binary search in the sorted corners):
    # tested first, as faces that bound each other share most of their corners
    key = cf * len(verts) + cv
    own = np.sort(fv_face * len(verts) + fv_vert)
    at = np.minimum(np.searchsorted(own, key), len(own) - 1)
    other_corner = own[at] != key
    key, cv = key[other_corner], cv[other_corner]
    o = np.asarray(owners_idx, dtype=np.int64)[cf[other_corner]]
    on = np.abs(np.einsum("ij,ij->i", verts.take(cv, 0), setup.N.take(o, 0)) - setup.D.take(o)) \
        <= setup.merge
    key = _unique(key[on])
    return key // len(verts), key % len(verts)


def _unique(x):
    """``np.unique(x)`` for an int array, in fewer steps."""
    x = np.sort(x)
    return x[np.concatenate(([True], x[1:] != x[:-1]))] if len(x) else x


def _insert_t_vertices(setup, verts, faces, flabels, owners_idx, corners=None) -> bool:
    """Put every T-candidate (:func:`_t_candidates`) into the edge of its face that it lies
    inside of: within ``merge`` of the edge's line, more than ``merge`` from both ends; a
    vertex near two edges (at a corner) goes into the nearest. Vectorised over all
    (candidate, edge) pairs at once; only the faces that gain a vertex are rebuilt.
    ``corners``: the faces' :func:`_corners` when the caller has them. Returns True when
    a face gained a vertex."""
    if not faces:
        return False
    if corners is None:
        corners = _corners(faces, flabels)
    cf, cv = _t_candidates(setup, verts, corners, owners_idx)
    if len(cf) == 0:
        return False
    tol = setup.merge
    sizes, fv = corners[:2]
    starts = np.cumsum(sizes) - sizes
    nxt = np.arange(1, len(fv) + 1)
    nxt[starts + sizes - 1] = starts
    # every (candidate, edge of its face) pair; edges by their global slot in fv
    m = sizes[cf]
    cand = np.repeat(np.arange(len(cf)), m)
    slot = np.arange(int(m.sum())) - np.repeat(np.cumsum(m) - m, m) + np.repeat(starts[cf], m)
    A = verts.take(fv[slot], 0)
    E = verts.take(fv[nxt[slot]], 0) - A
    L2 = np.einsum("ij,ij->i", E, E)
    C = verts.take(cv[cand], 0)
    t = np.einsum("ij,ij->i", C - A, E) / L2
    dist = norms(C - (A + t[:, None] * E))
    edge_len = np.sqrt(L2)
    hit = (dist <= tol) & (t * edge_len > tol) & ((1.0 - t) * edge_len > tol)
    if not hit.any():
        return False
    h = np.flatnonzero(hit)
    # a vertex goes into one edge only: the nearest, the first on ties (pairs are in edge order)
    o = np.lexsort((h, dist[h], cand[h]))
    h = h[o]
    h = h[np.r_[True, cand[h][1:] != cand[h][:-1]]]
    # per edge, its new vertices in order along it (ties: candidate order)
    h = h[np.lexsort((cand[h], t[h], slot[h]))]
    hs, hv = slot[h].tolist(), cv[cand[h]].tolist()
    hf = cf[cand[h]].tolist()
    k = 0
    while k < len(h):
        fi = hf[k]
        f, labs = faces[fi], flabels[fi]
        s0 = int(starts[fi])
        add = {}
        while k < len(h) and hf[k] == fi:
            add.setdefault(hs[k] - s0, []).append(hv[k])
            k += 1
        new_ids, new_labs = [], []
        for e in range(len(f)):
            new_ids.append(f[e])
            new_labs.append(labs[e])
            for v in add.get(e, ()):
                new_ids.append(v)
                new_labs.append(labs[e])
        faces[fi] = new_ids
        flabels[fi] = new_labs
    return True


def _orient(verts, faces, flabels, corners=None):
    """Consistent winding per component, outward for closed ones (vectorised).

    Each face gets a parity relative to the lowest-numbered face of its component: whether
    its winding must be reversed to agree across every manifold edge (two half-edges of
    two faces; a pair running the edge the same way needs one of them reversed). A closed
    component whose signed volume then comes out negative is reversed as a whole.
    ``corners``: the faces' :func:`_corners` when the caller has them.
    """
    nf = len(faces)
    if nf == 0:
        return
    he = half_edges(faces, None if corners is None else corners[:2])
    order = he.order
    g = he.group[order]
    pair = (g[1:] == g[:-1]) & (he.size[order[:-1]] == 2)
    h1, h2 = order[:-1][pair], order[1:][pair]
    f1, f2 = he.face[h1], he.face[h2]
    ok = f1 != f2
    h1, h2, f1, f2 = h1[ok], h2[ok], f1[ok], f2[ok]
    same_way = ((he.a[h1] < he.b[h1]) == (he.a[h2] < he.b[h2])).astype(np.int64)
    if same_way.any():
        _, parity = propagate(nf, np.concatenate([f1, f2]), np.concatenate([f2, f1]),
                              np.concatenate([same_way, same_way]))
    else:  # already consistent (facetons facing outwards): nothing to propagate
        parity = np.zeros(nf, dtype=np.int64)
    comp, closed = components(he, nf)
    flipped = parity == 1
    vol = signed_volumes(verts, he, comp, len(closed), flipped)
    flip = flipped ^ (closed & (vol < 0))[comp]
    for fi in np.nonzero(flip)[0].tolist():
        faces[fi] = faces[fi][::-1]
        labs = flabels[fi][::-1]
        # edge k of the reversed face is the old edge m-2-k (labels shift by one)
        flabels[fi] = labs[1:] + labs[:1]
