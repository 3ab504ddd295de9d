"""Hypothesis fuzzing of the plain kernel with degenerate input.

Scenes are drawn from a small lattice of points and normals so that coincident points,
parallel and coplanar planes, floors on the ground and points below it come up often.
The kernel must never crash, must always return a mesh that passes the invariants, and
must not depend on input order. Invalid facetons must raise the documented ValueError.
"""

import math

from hypothesis import HealthCheck, given, settings, strategies as st

from FacetonWorkbench.bounding import Faceton, bound
from invariants import check_mesh, mesh_signature

coord = st.sampled_from([-1000.0, 0.0, 500.0, 1000.0, 1500.0, 3000.0]) | \
    st.floats(-5000, 5000, allow_nan=False, allow_infinity=False)
axis_normals = st.sampled_from([(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1),
                                (0, 0, -1), (1, 1, 0), (0, 1, 1), (1, 1, 1), (1, -1, 0)])
free_normals = st.tuples(*[st.floats(-1, 1, allow_nan=False)] * 3).filter(
    lambda v: math.sqrt(sum(c * c for c in v)) > 1e-3)
normal = axis_normals | free_normals
point = st.tuples(coord, coord, coord)
SETTINGS = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@st.composite
def scenes(draw, max_size=14):
    n = draw(st.integers(1, max_size))
    pts = draw(st.lists(point, min_size=1, max_size=4))  # few distinct points -> coincidences
    out = []
    for i in range(n):
        p = draw(st.sampled_from(pts) | point)
        out.append(Faceton(f"f{i}", p, draw(normal)))
    return out


@SETTINGS
@given(scenes(), st.sampled_from([0.0, 0.0, 500.0, -2000.0]))
def test_never_crashes_and_always_valid(facetons, ground):
    mesh = bound(facetons, ground=ground)
    check_mesh(mesh, facetons, ground)
    assert set(mesh.owners) | set(mesh.empty) <= {f.name for f in facetons}
    assert len(mesh.owners) == len(set(mesh.owners))  # plain bounding: one face a faceton


@settings(max_examples=60, deadline=None)
@given(scenes(max_size=10), st.randoms(use_true_random=False))
def test_order_independent_under_fuzz(facetons, rnd):
    ref = mesh_signature(bound(facetons))
    perm = facetons[:]
    rnd.shuffle(perm)
    assert mesh_signature(bound(perm)) == ref


@settings(max_examples=100, deadline=None)
@given(st.text(min_size=1, max_size=5), st.tuples(*[st.floats(allow_nan=True, allow_infinity=True)] * 3),
       st.tuples(*[st.floats(allow_nan=True, allow_infinity=True)] * 3))
def test_bad_values_raise_named_errors(name, p, n):
    try:
        f = Faceton(name, p, n)
    except ValueError as e:
        assert repr(name) in str(e)
        return
    assert all(math.isfinite(c) for c in f.point + f.normal)
    assert abs(sum(c * c for c in f.normal) - 1) < 1e-9
