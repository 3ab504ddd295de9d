"""Predefined groups (section 4.1), alone and placed into a box house (figures 5 and 2e)."""

import math

import numpy as np
import pytest

from FacetonWorkbench.bounding import Group, bound
from FacetonWorkbench.bounding.presets import (cylinder, dual, make_preset, quad_pillar,
                                               triple_beam, triple_corner)
from FacetonWorkbench.bounding.transform import Pose, rotation_axis_angle
from group_checks import check_group_mesh, house

LO, HI = (0, 0, 0), (6000, 4000, 3000)
VOLUME = 6000 * 4000 * 3000.0


def in_house(feature, walls=None):
    walls = house(LO, HI) if walls is None else walls
    tree = Group("scene", tuple(walls) + (feature,))
    m = bound(tree)
    return tree, m


# -- each preset alone ------------------------------------------------------------------------
@pytest.mark.parametrize("kind, n", [("dual", 2), ("triple_beam", 3), ("triple_corner", 3),
                                     ("quad_pillar", 4), ("cylinder", 12)])
def test_preset_alone(kind, n):
    g = make_preset(kind, "F", Pose.at((100, 200, 300), (1, 2, 3), 40))
    assert [f.name for f in g.children] == [f"F.{k}" for k in range(n)]
    assert g.kernel in {f.name for f in g.children} and g.preset["kind"] == kind
    m = bound(Group("scene", (g,)))
    check_group_mesh(m, g.facetons())
    # alone, every faceton keeps a face: the group is bounded by the plain kernel (G2)
    assert sorted(set(m.owners)) == sorted(f.name for f in g.children)
    assert not m.is_closed  # a feature alone is open: the room closes it


def test_preset_geometry_follows_the_pose():
    pose = Pose.at((1000, 2000, 500), (0, 0, 1), 90)
    g = quad_pillar("P", pose, scale=(400, 200, 3000))
    # local x -> scene y: the +x face (P.1) faces +y, 200 mm from the axis
    p1 = g.find("P.1")
    assert np.allclose(p1.normal, (0, 1, 0)) and np.allclose(p1.point, (1000, 2200, 2000))
    c = cylinder("C", Pose.at((0, 0, 0)), radius=250, segments=8, scale=1000)
    for f in c.children:
        n = np.array(f.normal)
        assert abs(n[2]) < 1e-12 and math.isclose(float(np.dot(n, f.point)), 250.0)


@pytest.mark.parametrize("kwargs, message", [
    ({"scale": 0}, "scale"), ({"scale": [1, 2]}, "scale"), ({"radius": -1}, "radius"),
    ({"segments": 2}, "segments"), ({"segments": 3.5}, "segments"), ({"sweep": 400}, "sweep"),
    ({"colour": 1}, "unknown parameter"),
])
def test_bad_parameters(kwargs, message):
    with pytest.raises(ValueError, match=message):
        make_preset("cylinder", "C", **kwargs)


def test_unknown_kind_and_bad_pose():
    with pytest.raises(ValueError, match="unknown kind"):
        make_preset("hexagon", "X")
    with pytest.raises(ValueError, match="segments"):
        make_preset("dual", "X", segments=4)  # not a parameter of a dual
    with pytest.raises(ValueError, match="orthonormal"):
        Pose((0, 0, 0), np.diag([1.0, 1.0, -1.0]))


# -- placed into a house: the features of figure 5 -------------------------------------------
def test_quad_pillar_between_floor_and_roof_closes():
    p = quad_pillar("P", Pose.at((3000, 2000, 0)), scale=(400, 400, 3000))
    tree, m = in_house(p)
    check_group_mesh(m, tree.facetons(), closed=True)
    assert math.isclose(m.shells[0].volume, VOLUME - 400 * 400 * 3000.0, rel_tol=1e-9)
    # floor and roof have a square hole where the pillar stands; the pillar ends at both
    for k in range(4):
        z = m.vertices[list({v for fi in m.faces_of(f"P.{k}") for v in m.faces[fi]}), 2]
        assert z.min() == pytest.approx(0) and z.max() == pytest.approx(3000)


def test_round_pillar_closes():
    c = cylinder("C", Pose.at((3000, 2000, 0)), radius=300, segments=12, scale=3000)
    tree, m = in_house(c)
    check_group_mesh(m, tree.facetons(), closed=True)
    prism = 12 * 300 ** 2 * math.tan(math.pi / 12) * 3000  # circumscribed 12-gon prism
    assert math.isclose(m.shells[0].volume, VOLUME - prism, rel_tol=1e-9)


def test_dual_beam_along_wall_and_ceiling_closes():
    """Two-sided beam (figure 5b) under the ceiling along the wall y = 4000, running from
    end wall to end wall: the room loses a 300 x 300 prism."""
    b = dual("B", Pose.at((3000, 3700, 2700)), scale=300)
    tree, m = in_house(b)
    check_group_mesh(m, tree.facetons(), closed=True)
    assert math.isclose(m.shells[0].volume, VOLUME - 300 * 300 * 6000.0, rel_tol=1e-9)


def test_triple_beam_across_the_ceiling_closes():
    t = triple_beam("T", Pose.at((3000, 2000, 2600)), scale=(6000, 300, 400))
    tree, m = in_house(t)
    check_group_mesh(m, tree.facetons(), closed=True)
    assert math.isclose(m.shells[0].volume, VOLUME - 300 * 400 * 6000.0, rel_tol=1e-9)


def test_triple_corner_table_closes():
    """A corner table (figure 5d): the corner group turned over into the room corner at the
    origin, top at 800 mm, 600 mm deep along both walls."""
    R = [[0, -1, 0], [-1, 0, 0], [0, 0, -1]]  # local x -> -y, y -> -x, z -> -z
    k = triple_corner("K", Pose((600, 600, 800), R), scale=600)
    assert np.allclose(k.kernel_faceton().normal, (0, 0, 1))
    tree, m = in_house(k)
    check_group_mesh(m, tree.facetons(), closed=True)
    assert math.isclose(m.shells[0].volume, VOLUME - 600 * 600 * 800.0, rel_tol=1e-9)


def test_curved_roof_closes():
    """Figure 2e: a house of four walls and a floor, and a half cylinder (8 facetons, sweep
    180 degrees) along x on top of the walls. The roof's end facets cut the side walls just
    above their top; the gable walls are cut by every roof facet."""
    walls = [f for f in house(LO, HI) if f.name != "hz+"]
    R = rotation_axis_angle((0, 1, 0), -90)  # local z (axis) -> -x, local x -> +z (up)
    roof = cylinder("R", Pose((6000, 2000, 3000), R), radius=2000, segments=8, sweep=180,
                    scale=6000)
    tree, m = in_house(roof, walls)
    check_group_mesh(m, tree.facetons(), closed=True)
    assert set(m.owners) >= {f"R.{k}" for k in range(8)}
    # the roof reaches no higher than the cylinder's circumscribed polygon
    assert m.vertices[:, 2].max() <= 3000 + 2000 / math.cos(math.pi / 16) + 1e-6
    # volume: box below 3000 plus the part of the half 8-gon prism above the walls
    assert m.shells[0].volume > VOLUME + 0.5 * math.pi * 2000 ** 2 * 6000 * 0.9


def test_every_feature_together_in_one_house():
    feats = (quad_pillar("P", Pose.at((4500, 1500, 0)), scale=(400, 400, 3000)),
             cylinder("C", Pose.at((2500, 2000, 0)), radius=300, segments=10, scale=3000),
             dual("B", Pose.at((3000, 3700, 2700)), scale=300),
             triple_corner("K", Pose((600, 600, 800), [[0, -1, 0], [-1, 0, 0], [0, 0, -1]]),
                           scale=600))
    tree = Group("scene", tuple(house(LO, HI)) + feats)
    m = bound(tree)
    check_group_mesh(m, tree.facetons(), closed=True)
    removed = 400 * 400 * 3000 + 10 * 300 ** 2 * math.tan(math.pi / 10) * 3000 \
        + 300 * 300 * 6000 + 600 * 600 * 800
    assert math.isclose(m.shells[0].volume, VOLUME - removed, rel_tol=1e-9)


def test_moving_a_preset_moves_its_feature():
    p = quad_pillar("P", Pose.at((3000, 2000, 0)), scale=(400, 400, 3000))
    moved = p.moved((500, -300, 0))
    tree, m = in_house(moved)
    check_group_mesh(m, tree.facetons(), closed=True)
    xs = m.vertices[[v for fi in m.faces_of("P.1") for v in m.faces[fi]], 0]
    assert np.allclose(xs, 3700)
