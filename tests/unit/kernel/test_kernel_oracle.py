"""The convex oracle: facetons on the tangent planes of a sphere give exactly the polytope.

Scene box: the kernel's default margin is the diagonal of the points' bounding box. The
tangent points of a sphere of radius R span about 2R on each axis, so the box reaches
about R + 2*sqrt(3)*R = 4.46 R from the centre; the circumscribed polytope of N >= 10
well-spread tangent planes has its vertices within about 1.7 R of the centre, so it fits
and no face may reach the box (asserted below).
"""

import numpy as np
import pytest
from scipy.spatial import ConvexHull, HalfspaceIntersection

from FacetonWorkbench.bounding import bound
from invariants import check_mesh
from scenes import tangent_polytope


def qhull_polytope(facetons, centre):
    H = np.array([[*f.normal, -np.dot(f.normal, f.point)] for f in facetons])
    hs = HalfspaceIntersection(H, np.asarray(centre, float))
    pts = hs.intersections
    hull = ConvexHull(pts)
    return pts[np.unique(hull.simplices)], hull.volume


def face_area_from_points(points, normal):
    n = np.asarray(normal)
    a = np.cross(n, [1, 0, 0] if abs(n[0]) < 0.9 else [0, 1, 0])
    a /= np.linalg.norm(a)
    b = np.cross(n, a)
    uv = np.stack([points @ a, points @ b], axis=1)
    if len(uv) < 3:
        return 0.0
    return ConvexHull(uv).volume  # 2D "volume" is the area


CASES = [(n, seed) for n in (10, 13, 20, 50, 100, 200, 500) for seed in (0, 1)]


@pytest.mark.parametrize("n,seed", CASES)
def test_tangent_polytope_matches_qhull(n, seed):
    facetons, centre = tangent_polytope(n, seed=seed)
    mesh = bound(facetons)
    check_mesh(mesh, facetons, closed=True)
    verts, volume = qhull_polytope(facetons, centre)
    scale = 5000.0
    assert len(mesh.box_faces) == 0, "the polytope must fit inside the scene box"
    assert len(mesh.shells) == 1
    assert mesh.shells[0].volume == pytest.approx(volume, rel=1e-9)
    # same vertices: each kernel vertex is a Qhull vertex and vice versa
    d = np.linalg.norm(mesh.vertices[:, None, :] - verts[None, :, :], axis=2)
    assert d.min(axis=1).max() < 1e-6 * scale
    assert d.min(axis=0).max() < 1e-6 * scale
    assert len(mesh.vertices) <= len(verts)
    # same faces: every faceton owns one face, of Qhull's area
    areas = mesh.area_by_owner()
    for f in facetons:
        on = np.abs(verts @ np.array(f.normal) - np.dot(f.normal, f.point)) < 1e-7 * scale
        expected = face_area_from_points(verts[on], f.normal)
        if expected == 0.0:
            assert f.name not in areas
            continue
        assert len(mesh.faces_of(f.name)) == 1
        assert areas[f.name] == pytest.approx(expected, rel=1e-7)
    assert len(mesh.faces) == sum(1 for f in facetons if f.name in areas)


def test_oracle_off_centre_and_scaled():
    # the same polytope far from the origin, at architectural scale, still matches
    facetons, centre = tangent_polytope(60, radius=800.0, centre=(2.5e5, -1.2e5, 3000.0), seed=4)
    mesh = bound(facetons)
    _, volume = qhull_polytope(facetons, centre)
    assert mesh.is_closed
    assert mesh.shells[0].volume == pytest.approx(volume, rel=1e-8)
