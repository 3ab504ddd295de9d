"""Random trees (depth <= 4) of random facetons and presets: no crash, valid meshes."""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from FacetonWorkbench.bounding import Faceton, Group, bound
from FacetonWorkbench.bounding.presets import make_preset
from FacetonWorkbench.bounding.transform import Pose, rotation_axis_angle
from group_checks import check_group_mesh

AXES = [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]


@st.composite
def facetons(draw, prefix):
    n = draw(st.integers(1, 4))
    out = []
    for k in range(n):
        # a grid of 500 mm makes coincidences (shared planes, touching faces) likely
        p = tuple(500.0 * draw(st.integers(-6, 6)) for _ in range(2)) + (500.0 * draw(st.integers(0, 6)),)
        if draw(st.booleans()):
            nrm = draw(st.sampled_from(AXES))
        else:
            nrm = tuple(draw(st.floats(-1, 1, allow_nan=False)) for _ in range(3))
            if sum(c * c for c in nrm) < 1e-3:
                nrm = (0.0, 0.0, 1.0)
        out.append(Faceton(f"{prefix}f{k}", p, nrm))
    return out


@st.composite
def trees(draw, prefix="g", depth=1):
    kids = list(draw(facetons(prefix)))
    if depth < 4:
        for i in range(draw(st.integers(0, 2))):
            kids.append(draw(trees(f"{prefix}{i}.", depth + 1)))
    if draw(st.integers(0, 4)) == 0:
        kind = draw(st.sampled_from(["dual", "triple_beam", "triple_corner", "quad_pillar", "cylinder"]))
        pos = tuple(500.0 * draw(st.integers(-4, 4)) for _ in range(2)) + (500.0 * draw(st.integers(0, 4)),)
        R = rotation_axis_angle((0, 0, 1), 15 * draw(st.integers(0, 23)))
        params = {"scale": 300.0 * draw(st.integers(1, 6))}
        if kind == "cylinder":
            params["segments"] = draw(st.integers(3, 9))
        kids.append(make_preset(kind, f"{prefix}p", Pose(pos, R), **params))
    names = [f.name for f in kids if isinstance(f, Faceton)]
    kernel = draw(st.sampled_from(names))
    return Group(prefix.rstrip(".") or "g", tuple(kids), kernel)


@pytest.mark.filterwarnings("error::RuntimeWarning")  # no NaN or division by zero inside
@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(trees())
def test_random_trees_give_valid_meshes(tree):
    root = Group("root", tree.children)
    m = bound(root, ground=0.0)
    check_group_mesh(m, root.facetons(), points=False)
    names = {f.name for f in root.facetons()}
    assert set(m.owners) | set(m.empty) <= names
    assert not (set(m.owners) & set(m.empty))
    for s in m.edge_sources:
        assert all(x in names or x in ("", "ground") for x in s)
    # the same tree, children permuted, gives the same mesh
    m2 = bound(Group("root", tuple(reversed(tree.children))), ground=0.0)
    assert sorted(m.owners) == sorted(m2.owners)
    assert np.isclose(sum(m.area_by_owner().values()), sum(m2.area_by_owner().values()), rtol=1e-9)
