"""Checks every bounded mesh must pass (shared by the kernel, group and fuzz tests)."""

from __future__ import annotations

import numpy as np


def check_mesh(mesh, facetons, ground=0.0, closed=None, tol_rel=1e-6):
    """Assert the kernel's invariants; return the tolerance used.

    * every vertex of a face lies on its owner's plane;
    * every face contains its owner's point (for points above the ground);
    * faces are convex (weakly: collinear T-junction vertices allowed) and wound
      consistently with their normal;
    * no two vertices coincide; every face has at least three distinct vertices;
    * with ``closed=True``, every edge is used by exactly two faces, each direction once.
    """
    by_name = {f.name: f for f in facetons}
    V = mesh.vertices
    assert V.ndim == 2 and V.shape[1] == 3
    assert np.isfinite(V).all()
    pts = np.array([f.point for f in facetons]).reshape(-1, 3)
    span = float(np.linalg.norm(pts.max(0) - pts.min(0))) if len(pts) else 1.0
    scale = 3 * max(span, 1.0) + 2000.0 * (span == 0)
    tol = tol_rel * scale * 10
    assert len(mesh.faces) == len(mesh.owners)
    for fi, (face, owner) in enumerate(zip(mesh.faces, mesh.owners)):
        f = by_name[owner]
        n = np.array(f.normal)
        d = float(np.dot(n, f.point))
        assert len(set(face)) == len(face) >= 3, f"face {fi} ({owner}) degenerate: {face}"
        P = V[list(face)]
        off = np.abs(P @ n - d)
        assert off.max() <= tol, f"face {fi} ({owner}): vertex {off.max():.3g} off its plane"
        # convexity and winding about the face's own normal
        fn = mesh.face_normal(fi)
        E = np.roll(P, -1, axis=0) - P
        lens = np.linalg.norm(E, axis=1)
        if mesh.face_area(fi) > 100 * tol * lens.sum():  # a sliver's normal is ill-defined
            assert abs(abs(float(fn @ n)) - 1) < 1e-6, f"face {fi} ({owner}) not parallel to its plane"
        fn = n if float(fn @ n) >= 0 else -n
        turns = np.cross(E, np.roll(E, -1, axis=0)) @ fn
        assert (turns >= -tol * (lens + np.roll(lens, -1))).all(), f"face {fi} ({owner}) not convex"
        if f.point[2] > ground + tol:
            # point inside (or on the boundary of) the convex face
            q = np.array(f.point)
            side = np.cross(E, q - P) @ fn
            if not (side >= -tol * lens).all():
                # outside an edge's line: still fine when the point is in the polygon or on
                # its boundary next to a tiny edge whose direction vertex fusion bent (its
                # line, extended far, misses the point although the polygon holds it)
                assert _inside_or_on(P, q, fn, tol), f"face {fi} ({owner}) does not contain its point"
    if len(V) > 1:
        diff = V[:, None, :] - V[None, :, :] if len(V) < 3000 else None
        if diff is not None:
            dist = np.linalg.norm(diff, axis=2) + np.eye(len(V)) * 1e300
            assert dist.min() > 1e-9 * scale, "two vertices coincide"
    if closed is not None:
        directed = {}
        for face in mesh.faces:
            for k in range(len(face)):
                e = (face[k], face[(k + 1) % len(face)])
                directed[e] = directed.get(e, 0) + 1
        two = all(len(fs) == 2 for fs in mesh.edges.values())
        if closed:
            assert two, f"open edges: {len(mesh.open_edges)}, non-manifold: {len(mesh.nonmanifold_edges)}"
            assert all(c == 1 for c in directed.values()), "inconsistent winding"
            assert all(s.closed and s.volume > 0 for s in mesh.shells)
        else:
            assert not two
    return tol


def _inside_or_on(P, q, normal, tol):
    """Point ``q`` inside the planar polygon ``P`` (ray casting) or within ``tol`` of it."""
    a = np.cross(normal, [1.0, 0, 0] if abs(normal[0]) < 0.9 else [0, 1.0, 0])
    a /= np.linalg.norm(a)
    b = np.cross(normal, a)
    uv = np.stack([(P - q) @ a, (P - q) @ b], axis=1)
    nxt = np.roll(uv, -1, axis=0)
    E = nxt - uv
    L2 = np.maximum((E ** 2).sum(axis=1), 1e-300)
    t = np.clip(-(uv * E).sum(axis=1) / L2, 0, 1)
    if np.linalg.norm(uv + t[:, None] * E, axis=1).min() <= tol:
        return True
    crosses = (uv[:, 1] > 0) != (nxt[:, 1] > 0)
    x = uv[:, 0] - uv[:, 1] * E[:, 0] / np.where(E[:, 1] == 0, 1e-300, E[:, 1])
    return bool(np.count_nonzero(crosses & (x > 0)) % 2)


def mesh_signature(mesh):
    """Everything that must be identical between runs: vertices, faces, owners."""
    return (mesh.vertices.tobytes(), tuple(mesh.faces), tuple(mesh.owners),
            tuple(mesh.box_faces))
