"""The Group type, trees of plain facetons, rigid motion and deletion, the convex oracle."""

import math

import numpy as np
import pytest
from scipy.spatial import ConvexHull, HalfspaceIntersection

from FacetonWorkbench.bounding import Faceton, Group, bound
from FacetonWorkbench.bounding.kernel import bound_plain
from FacetonWorkbench.bounding.transform import Pose, rotation_axis_angle
from group_checks import check_group_mesh, house, signature
from scenes import box, room_block, tangent_polytope

F = Faceton


# -- construction and validation ---------------------------------------------------------------
def test_group_validates_names_kernel_and_children():
    a, b = F("a", (0, 0, 1), (1, 0, 0)), F("b", (1, 0, 1), (0, 1, 0))
    with pytest.raises(ValueError, match="used twice"):
        Group("g", (a, Group("h", (a,), "a")))
    with pytest.raises(ValueError, match="used twice"):
        Group("g", (a, Group("a", (b,), "b")))
    with pytest.raises(ValueError, match="kernel 'c' is not in the group"):
        Group("g", (a, b), "c")
    with pytest.raises(ValueError, match="kernel 'h' is a group"):
        Group("g", (a, Group("h", (b,), "b")), "h")
    with pytest.raises(ValueError, match="child 1 is not a Faceton or Group"):
        Group("g", (a, "b"))
    with pytest.raises(ValueError, match="non-empty string"):
        Group("", (a,))
    # a kernel may sit deeper in the subtree
    g = Group("g", (a, Group("h", (b,), "b")), "b")
    assert g.kernel_faceton() is b and g.depth() == 2 and not g.is_leaf


def test_nested_group_without_kernel_is_refused_by_bound():
    a, b = F("a", (0, 0, 1), (1, 0, 0)), F("b", (1, 0, 1), (0, 1, 0))
    with pytest.raises(ValueError, match="group 'h': has no kernel"):
        bound(Group("root", (a, Group("h", (b,)))))
    with pytest.raises(ValueError, match="expected a Group"):
        from FacetonWorkbench.bounding.groups import bound_group
        bound_group([a, b])


# -- a tree of plain facetons gives exactly the plain result ------------------------------------
SCENES = {
    "box": box("b", (0, 0, 0), (4000, 3000, 2500)),
    "rooms": room_block(2, 2, 2),
    "polytope": tangent_polytope(30, seed=3)[0],
    "house": house((0, 0, 0), (6000, 4000, 3000)),
}


@pytest.mark.parametrize("name", sorted(SCENES))
def test_tree_of_plain_facetons_is_plain(name):
    fs = SCENES[name]
    plain = bound_plain(fs)
    assert signature(bound(Group("root", tuple(fs)))) == signature(plain)
    # one group holding everything, under the root: the same again
    assert signature(bound(Group("root", (Group("all", tuple(fs), fs[-1].name),)))) == signature(plain)
    assert signature(bound(Group("root", tuple(fs)), margin=777.0)) == signature(bound_plain(fs, margin=777.0))


def test_empty_tree():
    m = bound(Group("root", ()))
    assert m.faces == [] and len(m.vertices) == 0


def test_permuting_children_changes_nothing():
    fs = house((0, 0, 0), (6000, 4000, 3000))
    from FacetonWorkbench.bounding.presets import quad_pillar
    p = quad_pillar("P", Pose.at((3000, 2000, 0)), scale=(400, 400, 3000))
    q = quad_pillar("Q", Pose.at((4500, 1000, 0)), scale=(300, 300, 3000))
    a = bound(Group("root", tuple(fs) + (p, q)))
    b = bound(Group("root", (q,) + tuple(reversed(fs)) + (p,)))
    assert signature(a) == signature(b)


# -- the convex oracle ----------------------------------------------------------------------
def qhull(fs, centre):
    A = np.array([f.normal for f in fs])
    b = np.array([f.offset for f in fs])
    hs = HalfspaceIntersection(np.hstack([A, -b[:, None]]), centre)
    hull = ConvexHull(hs.intersections)
    # facets of the polytope: the halfspaces with a positive-area face
    on = np.abs(hs.intersections @ A.T - b) <= 1e-6 * 5000
    faces = {fs[i].name for i in range(len(fs)) if on[:, i].sum() >= 3}
    return hull.volume, faces


@pytest.mark.parametrize("n, seed", [(8, 0), (16, 1), (30, 2), (60, 3)])
def test_convex_oracle_with_groups(n, seed):
    fs, centre = tangent_polytope(n, seed=seed)
    vol, faces = qhull(fs, centre)
    half = n // 2
    trees = [Group("root", (Group("poly", tuple(fs), fs[0].name),)),
             # two groups, each half of the facetons: their meshes are segmented against each
             # other and the propagation from each kernel closes every intersection
             Group("root", (Group("A", tuple(fs[:half]), fs[0].name),
                            Group("B", tuple(fs[half:]), fs[half].name)))]
    for tree in trees:
        m = bound(tree)
        check_group_mesh(m, fs, closed=True)
        assert len(m.shells) == 1
        assert math.isclose(m.shells[0].volume, vol, rel_tol=1e-9)
        assert set(m.owners) == faces


# -- rigid motion and deletion --------------------------------------------------------------
def test_group_moves_and_rotates_about_its_kernel():
    from FacetonWorkbench.bounding.presets import dual
    g = Group("G", (F("a", (0, 0, 1000), (0, 0, 1)), F("b", (500, 0, 1500), (1, 0, 0)),
                    Group("h", (F("c", (0, 700, 1200), (0, 1, 0)),), "c")), "b")
    R = rotation_axis_angle((1, 2, 3), 37)
    moved = g.transformed(Pose((10, 20, 30), R))
    pk = np.array(g.kernel_faceton().point)
    for f0, f1 in zip(g.facetons(), moved.facetons()):
        assert f0.name == f1.name
        assert np.allclose(f1.point, pk + R @ (np.array(f0.point) - pk) + (10, 20, 30))
        assert np.allclose(f1.normal, R @ np.array(f0.normal))
    # the kernel turns in place and only translates
    assert np.allclose(moved.kernel_faceton().point, pk + (10, 20, 30))
    b = box("k", (0, 0, 5000), (1000, 2000, 8000))  # high enough to stay above the ground
    block = Group("K", tuple(b), "kz+")
    T = Pose((10, 20, 30), R)
    turned = block.transformed(T)
    # a closed block is bounded the same wherever it stands (nothing reaches the scene box)
    m0, m1 = bound(Group("r", (block,))), bound(Group("r", (turned,)))
    check_group_mesh(m1, turned.facetons(), closed=True)
    M = T.about(block.kernel_faceton().point)

    def faces(m, motion=None):
        out = {}
        for fi, o in enumerate(m.owners):
            pts = m.vertices[list(m.faces[fi])]
            if motion is not None:
                pts = np.array([motion.point(v) for v in pts])
            out[o] = sorted(tuple(np.round(v, 6)) for v in pts)
        return out

    assert faces(m0, M) == faces(m1)
    b = dual("D", Pose.at((0, 0, 0)))
    assert b.moved((1, 2, 3)).preset == b.preset  # preset data travels with the group


def test_deleting_a_group_deletes_its_members():
    fs = house((0, 0, 0), (6000, 4000, 3000))
    from FacetonWorkbench.bounding.presets import quad_pillar
    p = quad_pillar("P", Pose.at((3000, 2000, 0)), scale=(400, 400, 3000))
    tree = Group("root", tuple(fs) + (Group("G", (p, F("x", (100, 100, 100), (1, 1, 1))), "P.0"),))
    smaller = tree.without("G")
    assert {f.name for f in smaller.facetons()} == {f.name for f in fs}
    assert signature(bound(smaller)) == signature(bound_plain(fs))
    # deleting a member keeps the group; deleting its kernel is refused
    assert "x" not in {f.name for f in tree.without("x").facetons()}
    with pytest.raises(ValueError, match="would delete its kernel"):
        tree.without("P.0")
    with pytest.raises(ValueError, match="would delete its kernel"):
        tree.without("P")  # the preset holds G's kernel
    with pytest.raises(KeyError):
        tree.without("nope")
    grown = smaller.with_child(p)
    assert signature(bound(grown)) == signature(bound(Group("root", tuple(fs) + (p,))))


def test_batched_leaves_equal_leaves_one_by_one():
    """The leaves of a tree are bounded in one kernel run; each mesh must be the one the
    kernel gives for that leaf alone (in the tree's region)."""
    from FacetonWorkbench.bounding import groups as G
    sets = [box(f"b{k}", (k * 700, 0, 0), (k * 700 + 1500, 1000 + 300 * k, 2000)) for k in range(4)]
    sets.append(tangent_polytope(12, radius=800, centre=(500.0, 400.0, 1500.0), seed=5)[0])
    root = Group("root", tuple(Group(f"g{k}", tuple(s), s[0].name) for k, s in enumerate(sets)))
    ctx = G._Context(root, 0.0, None)
    batch = G._plain_batch(ctx, sets)
    for s, m in zip(sets, batch):
        assert signature(m) == signature(G._plain_in_region(ctx, s))
