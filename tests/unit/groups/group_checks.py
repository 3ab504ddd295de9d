"""Shared checks and scenes for the group tests (numpy only)."""

from __future__ import annotations

import numpy as np

from FacetonWorkbench.bounding import Faceton


def house(lo, hi, name="h", frac=(0.2, 0.3)):
    """Six facetons on the faces of a box, points off the face centres (at ``frac`` of the
    way along the two other axes) so that features placed near the middle of a room do
    not sit on a wall's point. Outward normals; ``<name>x-`` ... ``<name>z+``."""
    lo = np.asarray(lo, float)
    hi = np.asarray(hi, float)
    out = []
    for axis in range(3):
        others = [a for a in range(3) if a != axis]
        for sign, val in ((-1, lo[axis]), (1, hi[axis])):
            p = np.empty(3)
            p[axis] = val
            for a, f in zip(others, frac):
                p[a] = lo[a] + f * (hi[a] - lo[a])
            n = np.zeros(3)
            n[axis] = sign
            out.append(Faceton(f"{name}{'xyz'[axis]}{'-+'[sign > 0]}", tuple(p), tuple(n)))
    return out


def _in_face(mesh, fi, q, n, tol):
    P = mesh.vertices[list(mesh.faces[fi])]
    fn = mesh.face_normal(fi)
    fn = n if float(fn @ n) >= 0 else -n
    E = np.roll(P, -1, axis=0) - P
    lens = np.linalg.norm(E, axis=1)
    side = np.cross(E, q - P) @ fn
    return bool((side >= -tol * np.maximum(lens, 1.0)).all())


def check_group_mesh(mesh, facetons, ground=0.0, closed=None, points=True, scale=None):
    """The kernel's invariants, as they read for group trees:

    * every face is owned by a faceton of the tree and has >= 3 distinct vertices, all on
      its owner's plane; faces are convex (collinear T-junction vertices allowed);
    * every faceton whose point is above the ground and that owns faces has its point in
      one of its faces (``points=True``; a group may split a faceton into convex pieces);
    * no two vertices coincide;
    * ``closed=True``: every edge is used by exactly two faces, once in each direction, and
      every shell is closed with positive volume.
    """
    by_name = {f.name: f for f in facetons}
    V = mesh.vertices
    assert np.isfinite(V).all()
    if scale is None:
        pts = np.array([f.point for f in facetons]).reshape(-1, 3)
        scale = 3 * max(float(np.linalg.norm(pts.max(0) - pts.min(0))), 1000.0)
    tol = 1e-5 * scale
    assert len(mesh.faces) == len(mesh.owners)
    for fi, (face, owner) in enumerate(zip(mesh.faces, mesh.owners)):
        assert owner in by_name, f"face {fi}: owner {owner!r} is not a faceton of the tree"
        f = by_name[owner]
        n = np.array(f.normal)
        assert len(set(face)) == len(face) >= 3, f"face {fi} ({owner}) degenerate: {face}"
        P = V[list(face)]
        off = np.abs(P @ n - np.dot(n, f.point))
        assert off.max() <= tol, f"face {fi} ({owner}): vertex {off.max():.3g} off its plane"
        E = np.roll(P, -1, axis=0) - P
        lens = np.linalg.norm(E, axis=1)
        fn = mesh.face_normal(fi)
        fn = n if float(fn @ n) >= 0 else -n
        turns = np.cross(E, np.roll(E, -1, axis=0)) @ fn
        assert (turns >= -tol * (lens + np.roll(lens, -1))).all(), f"face {fi} ({owner}) not convex"
        assert len(mesh.edge_sources[fi]) == len(face)
    if points:
        for name, f in by_name.items():
            faces = mesh.faces_of(name)
            if not faces or f.point[2] <= ground + tol:
                continue
            q, n = np.array(f.point), np.array(f.normal)
            assert any(_in_face(mesh, fi, q, n, tol) for fi in faces), \
                f"{name}: its point {f.point} is in none of its faces"
    if 1 < len(V) < 4000:
        d = np.linalg.norm(V[:, None, :] - V[None, :, :], axis=2) + np.eye(len(V)) * 1e300
        assert d.min() > 1e-9 * scale, "two vertices coincide"
    if closed:
        directed = {}
        for face in mesh.faces:
            for k in range(len(face)):
                e = (face[k], face[(k + 1) % len(face)])
                directed[e] = directed.get(e, 0) + 1
        assert all(len(fs) == 2 for fs in mesh.edges.values()), \
            f"open edges: {len(mesh.open_edges)}, non-manifold: {len(mesh.nonmanifold_edges)}"
        assert all(c == 1 for c in directed.values()), "inconsistent winding"
        assert all(s.closed and s.volume > 0 for s in mesh.shells)
    elif closed is False:
        assert not mesh.is_closed


def top_view(mesh, digits=0):
    """Vertical faces seen from above: sorted (owner, (x0, y0), (x1, y1)), rounded; the
    segment runs from the smaller to the larger end point."""
    out = []
    for fi, o in enumerate(mesh.owners):
        P = mesh.vertices[list(mesh.faces[fi])]
        xy = np.round(P[:, :2], digits)
        d = xy - xy[0]
        # end points: extreme along the segment's direction
        u = d[np.argmax(np.linalg.norm(d, axis=1))]
        t = d @ u
        a, b = tuple(xy[np.argmin(t)].tolist()), tuple(xy[np.argmax(t)].tolist())
        out.append((o,) + tuple(sorted([a, b])))
    return sorted(out)


def signature(mesh):
    return (mesh.vertices.tobytes(), tuple(mesh.faces), tuple(mesh.owners), tuple(mesh.box_faces),
            tuple(mesh.edge_sources), tuple(mesh.empty))
