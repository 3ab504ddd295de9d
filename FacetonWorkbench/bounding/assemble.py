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

from collections import deque
from itertools import chain

import numpy as np

from . import polygon as P
from .mesh import Mesh
from .spatial import clusters


def _source(label, names):
    if label >= 0:
        return names[label]
    return "ground" if label == P.GROUND else ""


def assemble(setup, polys, labels) -> Mesh:
    """:func:`assemble_arrays` for polygons given as Python lists."""
    width = max([len(p) for p in polys] + [3])
    V = np.zeros((setup.n, width, 3))
    L = np.zeros((setup.n, width), dtype=np.int64)
    cnt = np.zeros(setup.n, dtype=np.int64)
    for i, (p, l) in enumerate(zip(polys, labels)):
        if len(p) >= 3:
            V[i, :len(p)] = p
            L[i, :len(p)] = l
            cnt[i] = len(p)
    return assemble_arrays(setup, V, cnt, L)


def assemble_arrays(setup, V, cnt, L) -> Mesh:
    """Build the mesh from padded polygons: vertices ``V`` (n, w, 3), counts, edge labels."""
    names = setup.names
    n, width = cnt.shape[0], V.shape[1]
    idx = np.arange(width)[None, :]
    valid = idx < cnt[:, None]
    nxt = np.where(idx + 1 < cnt[:, None], idx + 1, 0)
    Vn = np.take_along_axis(V, nxt[:, :, None], axis=1)
    area = 0.5 * np.abs(np.einsum("kc,kc->k", np.where(valid[:, :, None], np.cross(V, Vn), 0.0)
                                  .sum(axis=1), setup.N))
    perimeter = np.where(valid, np.linalg.norm(Vn - V, axis=2), 0.0).sum(axis=1)
    good = (cnt >= 3) & (area > setup.merge * perimeter)
    empty = [names[i] for i in np.nonzero(~good)[0].tolist()]
    rows = np.nonzero(good)[0]
    rows = rows[np.argsort(setup.rank[rows], kind="stable")]
    if len(rows) == 0:
        return Mesh(np.zeros((0, 3)), [], [], empty=tuple(sorted(empty)))

    # 1-2. fuse vertices
    vmask = valid[rows]
    flat = V[rows][vmask]
    lab = clusters(flat, setup.merge)
    uniq, inverse = np.unique(lab, return_inverse=True)
    verts = flat[uniq]
    ids = np.full((len(rows), width), -1, dtype=np.int64)
    ids[vmask] = inverse
    rc = cnt[rows]
    nid = np.take_along_axis(ids, nxt[rows], axis=1)
    collapsed = ((ids == nid) & vmask).any(axis=1)
    ids_l = ids.tolist()
    labs_l = L[rows].tolist()
    faces, flabels, owners_idx = [], [], []
    for k, i in enumerate(rows.tolist()):
        m = int(rc[k])
        f = ids_l[k][:m]
        labs = labs_l[k][:m]
        if not collapsed[k] and len(set(f)) == m:
            faces.append(f)  # untouched by fusion: width checked above
            flabels.append(labs)
            owners_idx.append(i)
            continue
        # drop collapsed edges (consecutive equal ids), split pinched loops, drop slivers
        out_ids = [f[j] for j in range(m) if f[j] != f[j + 1 - m]]
        out_labs = [labs[j] for j in range(m) if f[j] != f[j + 1 - m]]
        loops = [lp for lp in _split_pinched(out_ids, out_labs)
                 if _wide(verts, lp[0], setup.N[i], setup.merge)]
        if not loops:
            empty.append(names[i])
        for ids_, labs_ in loops:
            faces.append(ids_)
            flabels.append(labs_)
            owners_idx.append(i)

    # 3. T-junctions
    _insert_t_vertices(setup, verts, faces, flabels, owners_idx)

    # 4. orientation
    _orient(verts, faces, flabels)

    box = tuple(fi for fi, labs in enumerate(flabels) if P.BOX in labs)
    sources = [tuple(_source(l, names) for l in labs) for labs in flabels]
    return Mesh(verts, [tuple(f) for f in faces], [names[i] for i in owners_idx],
                box_faces=box, edge_sources=sources, empty=tuple(sorted(empty)))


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


def _t_candidates(setup, verts, faces, flabels, owners_idx):
    """(face, vertex) pairs where the vertex, taken from a face that bounds this face or
    that this face bounds, lies on this face's plane but is not one of its corners."""
    nf = len(faces)
    sizes = np.fromiter((len(f) for f in faces), dtype=np.int64, count=nf)
    starts = np.cumsum(sizes) - sizes
    fv_face = np.repeat(np.arange(nf), sizes)
    fv_vert = np.fromiter(chain.from_iterable(faces), dtype=np.int64, count=int(sizes.sum()))
    fv_lab = np.fromiter(chain.from_iterable(flabels), dtype=np.int64, count=len(fv_vert))
    face_of = np.full(setup.n + 1, -1, dtype=np.int64)
    face_of[np.asarray(owners_idx, dtype=np.int64)] = np.arange(nf)
    other = face_of[np.where(fv_lab >= 0, fv_lab, setup.n)]
    ok = (other >= 0) & (other != fv_face)
    a = np.concatenate([fv_face[ok], other[ok]])
    b = np.concatenate([other[ok], fv_face[ok]])
    pair = np.unique(a * nf + b)
    a, b = pair // nf, pair % nf
    # every vertex of face b is a candidate for face a
    cnt = sizes[b]
    owner = np.repeat(np.arange(len(a)), cnt)
    pos = np.arange(int(cnt.sum())) - np.repeat(np.cumsum(cnt) - cnt, cnt) + np.repeat(starts[b], cnt)
    cf, cv = a[owner], fv_vert[pos]
    o = np.asarray(owners_idx, dtype=np.int64)[cf]
    on = np.abs(np.einsum("ij,ij->i", verts[cv], setup.N[o]) - setup.D[o]) <= setup.merge
    cf, cv = cf[on], cv[on]
    key = np.unique(cf * len(verts) + cv)
    own = fv_face * len(verts) + fv_vert
    key = key[~np.isin(key, own)]
    return key // len(verts), key % len(verts)


def _insert_t_vertices(setup, verts, faces, flabels, owners_idx):
    if not faces:
        return
    cf, cv = _t_candidates(setup, verts, faces, flabels, owners_idx)
    if len(cf) == 0:
        return
    tol = setup.merge
    bounds = np.flatnonzero(np.r_[True, cf[1:] != cf[:-1], True])
    for g in range(len(bounds) - 1):
        fi = int(cf[bounds[g]])
        cand = cv[bounds[g]:bounds[g + 1]]
        f = faces[fi]
        C = verts[cand]
        m = len(f)
        A = verts[f]
        B = verts[f[1:] + f[:1]]
        E = B - A
        L2 = np.einsum("ij,ij->i", E, E)
        # parameter of each candidate on each edge, and its distance from the edge line
        t = np.einsum("kij,ij->ki", C[:, None, :] - A[None, :, :], E) / L2[None, :]
        foot = A[None, :, :] + t[:, :, None] * E[None, :, :]
        dist = np.linalg.norm(C[:, None, :] - foot, axis=2)
        edge_len = np.sqrt(L2)[None, :]
        hit = (dist <= tol) & (t * edge_len > tol) & ((1.0 - t) * edge_len > tol)
        if not hit.any():
            continue
        # a vertex goes into one edge only: the nearest (it can be near two edges at a corner)
        best = np.argmin(np.where(hit, dist, np.inf), axis=1)
        hit &= np.arange(m)[None, :] == best[:, None]
        new_ids, new_labs = [], []
        for k in range(m):
            new_ids.append(f[k])
            new_labs.append(flabels[fi][k])
            rows = np.nonzero(hit[:, k])[0]
            if len(rows):
                for r in rows[np.argsort(t[rows, k])]:
                    new_ids.append(int(cand[r]))
                    new_labs.append(flabels[fi][k])
        faces[fi] = new_ids
        flabels[fi] = new_labs


def _orient(verts, faces, flabels):
    """Consistent winding per component, outward for closed ones (vectorised).

    Each face gets (root, parity): the lowest-numbered face of its component and whether
    its winding must be reversed relative to the root's. Both spread across manifold
    edges by min-label propagation with pointer jumping; a closed component whose
    signed volume comes out negative is reversed as a whole.
    """
    nf = len(faces)
    if nf == 0:
        return
    sizes = np.fromiter((len(f) for f in faces), dtype=np.int64, count=nf)
    he_face = np.repeat(np.arange(nf), sizes)
    a = np.fromiter(chain.from_iterable(faces), dtype=np.int64, count=int(sizes.sum()))
    starts = np.cumsum(sizes) - sizes
    local = np.arange(len(a)) - np.repeat(starts, sizes)
    b = a[np.where(local + 1 < np.repeat(sizes, sizes), np.arange(len(a)) + 1,
                   np.repeat(starts, sizes))]
    nv = int(max(a.max(), b.max())) + 1
    key = np.minimum(a, b) * nv + np.maximum(a, b)
    fwd = a < b
    order = np.argsort(key, kind="stable")
    skey = key[order]
    first = np.r_[True, skey[1:] != skey[:-1]]
    group = np.cumsum(first) - 1
    gsize = np.bincount(group)[group]
    # manifold edges: exactly two half-edges, of two different faces
    two = np.nonzero(first & (gsize == 2))[0]
    f1, f2 = he_face[order[two]], he_face[order[two + 1]]
    ok = f1 != f2
    c = (fwd[order[two]] == fwd[order[two + 1]])[ok].astype(np.int64)  # same way: flip one
    f1, f2 = f1[ok], f2[ok]
    bad_faces = he_face[order[gsize != 2]]
    src = np.concatenate([f1, f2])
    dst = np.concatenate([f2, f1])
    cc = np.concatenate([c, c])
    label = np.arange(nf)
    parity = np.zeros(nf, dtype=np.int64)
    for _ in range(4 * nf + 4):
        val = label * 2 + parity
        cand = val.copy()
        np.minimum.at(cand, dst, label[src] * 2 + (parity[src] ^ cc))
        lab2, par2 = cand // 2, cand % 2
        # pointer jumping: orientation relative to the root of the root
        lab3, par3 = lab2[lab2], par2 ^ par2[lab2]
        if np.array_equal(lab3, label) and np.array_equal(par3, parity):
            break
        label, parity = lab3, par3
    comps, comp = np.unique(label, return_inverse=True)
    closed = np.ones(len(comps), dtype=bool)
    closed[comp[bad_faces]] = False
    # signed volume per component (fan triangles about each face's first vertex)
    tri_face = np.repeat(np.arange(nf), sizes - 2)
    t0 = a[np.repeat(starts, sizes - 2)]
    tri_local = np.arange(int((sizes - 2).sum())) - np.repeat(np.cumsum(sizes - 2) - (sizes - 2), sizes - 2)
    t1 = a[np.repeat(starts, sizes - 2) + tri_local + 1]
    t2 = a[np.repeat(starts, sizes - 2) + tri_local + 2]
    vol = np.einsum("ij,ij->i", verts[t0], np.cross(verts[t1], verts[t2]))
    sign = np.where(parity[tri_face] == 1, -1.0, 1.0)
    per_comp = np.bincount(comp[tri_face], weights=vol * sign, minlength=len(comps))
    flip = (parity == 1) ^ (closed & (per_comp < 0))[comp]
    for fi in np.nonzero(flip)[0].tolist():
        faces[fi] = faces[fi][::-1]
        labs = flabels[fi][::-1]
        # edge k of the reversed face is the old edge m-2-k (labels shift by one)
        flabels[fi] = labs[1:] + labs[:1]
