"""G5a: coplanar contact between the faces of two units (a pillar flush against a wall).

A feature placed flush against a wall, into a corner, or with a face lying on a wall or
ceiling of the other unit gives one closed shell: the coincident overlap of the two
coplanar faces is the contact and is gone from both (the wall has a notch where the
pillar stands, the pillar has no back face), nothing of either unit is left outside the
room, and the volume is the room's minus the feature's. Before G5a both faces were kept
and the meshes were open or non-manifold (the pillar went up through the roof when its
back face lay on the wall away from the wall's point).

The room is 4 x 5 x 3 m of six plain facetons (points at the face centres); every case
is run with the room's facetons before and after the feature in the tree.
"""

from collections import Counter

import numpy as np
import pytest

from FacetonWorkbench.bounding import Faceton, Group, bound
from FacetonWorkbench.bounding import groups as G
from FacetonWorkbench.bounding.presets import cylinder, dual, quad_pillar, triple_beam
from FacetonWorkbench.bounding.transform import Pose

from group_checks import check_group_mesh, signature
from scenes import box

SX, SY, SZ = 4000.0, 5000.0, 3000.0
ROOM_VOLUME = SX * SY * SZ
PILLAR_VOLUME = 300.0 * 300.0 * SZ


ROOM = box("r", (0, 0, 0), (SX, SY, SZ))


def pillar(x, y, angle=0.0, name="p", size=(300, 300, SZ)):
    return quad_pillar(name, Pose.at((x, y, 0.0), angle=angle), scale=size)


def tree(feature, first, room=ROOM):
    kids = (feature,) + tuple(room) if first else tuple(room) + (feature,)
    return Group("house", kids)


def bounded(t, stats=None):
    m = bound(t) if stats is None else G.bound_group(t, stats=stats)
    return m


def assert_one_closed_shell(mesh, t, volume, lo=(0, 0, 0), hi=(SX, SY, SZ), rel=1e-9):
    # the contact wins over "the loose unit keeps the piece holding each point" (G6):
    # a wall whose point lies in the contact has no face there, so points are not checked
    check_group_mesh(mesh, t.facetons(), closed=True, points=False)
    assert len(mesh.shells) == 1 and mesh.shells[0].closed
    assert mesh.shells[0].volume == pytest.approx(volume, rel=rel)
    V = mesh.vertices
    tol = 1e-6
    assert (V >= np.asarray(lo) - tol).all() and (V <= np.asarray(hi) + tol).all(), \
        "a vertex lies outside the room"


def owners(mesh):
    return dict(sorted(Counter(mesh.owners).items()))


def faces_of(mesh, name):
    return [mesh.vertices[list(mesh.faces[fi])] for fi in mesh.faces_of(name)]


# the pillar against the south wall y = 0: the wall keeps two faces, left and right of
# the pillar; floor and roof three convex faces round the footprint; the pillar three
# sides, no back face p.0
SOUTH = {"p.1": 1, "p.2": 1, "p.3": 1, "rx+": 1, "rx-": 1, "ry+": 1, "ry-": 2, "rz+": 3, "rz-": 3}


@pytest.mark.parametrize("first", [False, True])
@pytest.mark.parametrize("x", [1000.0, 2000.0, 2150.0, 3000.0])
def test_pillar_flush_against_a_wall(x, first):
    """x = 2000 puts the pillar right over the wall faceton's point (G6 would keep that
    strip of the wall); x = 1000 used to send the pillar up through the roof."""
    t = tree(pillar(x, 150.0), first)
    m = bounded(t)
    assert_one_closed_shell(m, t, ROOM_VOLUME - PILLAR_VOLUME)
    assert owners(m) == SOUTH
    assert "p.0" in m.empty
    # the wall's faces end at the pillar: the notch x0 .. x1 is open in the wall
    x0, x1 = x - 150.0, x + 150.0
    for P in faces_of(m, "ry-"):
        assert P[:, 0].max() <= x0 + 1e-6 or P[:, 0].min() >= x1 - 1e-6
    assert {(round(P[:, 0].min()), round(P[:, 0].max())) for P in faces_of(m, "ry-")} == \
        {(0, round(x0)), (round(x1), 4000)}
    # the pillar ends at the roof and the floor
    for name in ("p.1", "p.2", "p.3"):
        (P,) = faces_of(m, name)
        assert P[:, 2].min() == pytest.approx(0.0, abs=1e-6)
        assert P[:, 2].max() == pytest.approx(SZ, abs=1e-6)


@pytest.mark.parametrize("first", [False, True])
@pytest.mark.parametrize("corner,gone", [((150, 150), ("p.0", "p.3")), ((3850, 150), ("p.0", "p.1")),
                                         ((150, 4850), ("p.2", "p.3")), ((3850, 4850), ("p.1", "p.2"))])
def test_pillar_in_each_corner(corner, gone, first):
    t = tree(pillar(*corner), first)
    m = bounded(t)
    assert_one_closed_shell(m, t, ROOM_VOLUME - PILLAR_VOLUME)
    kept = sorted({"p.0", "p.1", "p.2", "p.3"} - set(gone))
    assert owners(m) == dict(sorted({kept[0]: 1, kept[1]: 1, "rx+": 1, "rx-": 1, "ry+": 1, "ry-": 1,
                                     "rz+": 2, "rz-": 2}.items()))
    assert set(gone) <= set(m.empty)


@pytest.mark.parametrize("first", [False, True])
@pytest.mark.parametrize("x,y,wall", [(3850.0, 2500.0, "rx+"), (150.0, 2500.0, "rx-")])
def test_pillar_turned_against_an_east_or_west_wall(x, y, wall, first):
    """The pillar turned 90 degrees: its kernel face p.0 (local -y) faces +x. Against the
    east wall p.0 is the contact face; against the west wall p.2 is. y = 2500 is over the
    wall's point."""
    t = tree(pillar(x, y, angle=90.0), first)
    m = bounded(t)
    assert_one_closed_shell(m, t, ROOM_VOLUME - PILLAR_VOLUME)
    contact = "p.0" if wall == "rx+" else "p.2"
    assert contact in m.empty
    o = owners(m)
    assert o[wall] == 2 and o["rz+"] == 3 and o["rz-"] == 3
    assert sum(v for k, v in o.items() if k.startswith("p.")) == 3
    for P in faces_of(m, wall):
        assert P[:, 1].max() <= y - 150 + 1e-6 or P[:, 1].min() >= y + 150 - 1e-6


@pytest.mark.parametrize("first", [False, True])
def test_triple_beam_flush_against_a_wall_under_the_ceiling(first):
    """A three-sided beam along x hanging from the ceiling with its side .1 on the south
    wall: the wall loses the strip behind the beam, the beam its side .1."""
    beam = triple_beam("b", Pose.at((2000.0, 150.0, SZ - 300.0)), scale=(4000.0, 300.0, 300.0))
    t = tree(beam, first)
    m = bounded(t)
    assert_one_closed_shell(m, t, ROOM_VOLUME - 4000.0 * 300.0 * 300.0)
    assert owners(m) == {"b.0": 1, "b.2": 1, "rx+": 2, "rx-": 2, "ry+": 1, "ry-": 1, "rz+": 1, "rz-": 1}
    (P,) = faces_of(m, "ry-")
    assert P[:, 2].max() == pytest.approx(SZ - 300.0)


@pytest.mark.parametrize("first", [False, True])
def test_box_on_the_floor_against_a_wall(first):
    """A closed custom group (a cabinet, six facetons) on the floor against the south wall:
    two contacts, the back on the wall and the bottom on the floor."""
    cab = Group("c", tuple(box("c", (1000, 0, 0), (1600, 500, 900))), "cy+")
    t = tree(cab, first)
    m = bounded(t)
    assert_one_closed_shell(m, t, ROOM_VOLUME - 600.0 * 500.0 * 900.0)
    assert owners(m) == {"cx+": 1, "cx-": 1, "cy+": 1, "cz+": 1, "rx+": 1, "rx-": 1, "ry+": 1,
                         "ry-": 3, "rz+": 1, "rz-": 3}
    assert {"cy-", "cz-"} <= set(m.empty)


@pytest.mark.parametrize("first", [False, True])
def test_short_pillar_with_a_top_against_a_wall(first):
    """Partial overlap: a pillar with a top at half the room's height covers only the lower
    half of the wall strip; the wall keeps the strip above it."""
    p = quad_pillar("k", Pose.at((1000.0, 150.0, 0.0)), scale=(300, 300, 1500))
    k = Group("k", p.children + (Faceton("k.top", (1000.0, 150.0, 1500.0), (0, 0, 1)),), "k.0")
    t = tree(k, first)
    m = bounded(t)
    assert_one_closed_shell(m, t, ROOM_VOLUME - 300.0 * 300.0 * 1500.0)
    assert "k.0" in m.empty
    assert owners(m) == {"k.1": 1, "k.2": 1, "k.3": 1, "k.top": 1, "rx+": 1, "rx-": 1, "ry+": 1,
                         "ry-": 3, "rz+": 1, "rz-": 3}
    # the wall: everything but the pillar's back, 300 x 1500 (faces in the x-z plane)
    walls = faces_of(m, "ry-")
    area = sum(0.5 * abs(float(np.dot(P[:, 0], np.roll(P[:, 2], -1)) - np.dot(P[:, 2], np.roll(P[:, 0], -1))))
               for P in walls)
    assert area == pytest.approx(SX * SZ - 300.0 * 1500.0, rel=1e-9)
    assert any(P[:, 0].min() <= 850.0 + 1e-6 and P[:, 0].max() >= 1150.0 - 1e-6 and
               P[:, 2].min() == pytest.approx(1500.0) for P in walls)  # the strip above the pillar


@pytest.mark.parametrize("first", [False, True])
def test_pillar_partly_beyond_the_wall_it_touches(first):
    """Partial overlap: the pillar is flush against the south wall and sticks out through
    the east wall; only the part inside the room is cut out."""
    t = tree(pillar(3900.0, 150.0), first)
    m = bounded(t)
    assert_one_closed_shell(m, t, ROOM_VOLUME - 250.0 * 300.0 * SZ)
    assert owners(m) == {"p.2": 1, "p.3": 1, "rx+": 1, "rx-": 1, "ry+": 1, "ry-": 1, "rz+": 2, "rz-": 2}


def test_pillar_wider_than_the_room_gives_a_valid_mesh():
    """Documented limit: a pillar wider than the room, flush against a wall, keeps only its
    kernel's region (G6), which is its contact face: the contact takes it and the wall's
    face, and the room is open there. The mesh is valid, just not closed."""
    t = tree(pillar(2000.0, 150.0, size=(5000, 300, SZ)), False)
    m = bounded(t)
    check_group_mesh(m, t.facetons(), points=False)
    assert {"ry-", "p.0"} <= set(m.empty)


def test_cylinder_with_a_facet_on_a_wall():
    """A round pillar of 11 facets whose middle facet lies on the south wall."""
    c = cylinder("c", Pose.at((2000.0, 500.0, 0.0), angle=-90.0), radius=500.0, segments=11,
                 scale=(1000.0, 1000.0, SZ))
    for first in (False, True):
        t = tree(c, first)
        m = bounded(t)
        check_group_mesh(m, t.facetons(), closed=True, points=False)
        assert len(m.shells) == 1 and "c.5" in m.empty


@pytest.mark.parametrize("angle", [30.0, 137.5])
def test_turned_scene(angle):
    """The room with a pillar along a wall and one in a corner, all turned about z: the
    coplanar test does not need planes equal bit for bit."""
    rot = Pose.at((0.0, 0.0, 0.0), angle=angle)
    room = [Faceton(f.name, tuple(rot.point(f.point)), tuple(rot.direction(f.normal))) for f in ROOM]
    ps = [pillar(1000.0, 150.0).transformed(rot, about=(0, 0, 0)),
          pillar(3850.0, 4850.0, name="q").transformed(rot, about=(0, 0, 0))]
    t = Group("house", tuple(room) + tuple(ps))
    m = bounded(t)
    check_group_mesh(m, t.facetons(), closed=True, points=False)
    assert len(m.shells) == 1
    assert m.shells[0].volume == pytest.approx(ROOM_VOLUME - 2 * PILLAR_VOLUME, rel=1e-9)
    assert {"p.0", "q.1", "q.2"} <= set(m.empty)


def test_room_group_and_nested_contact():
    """The room as a group (both units are groups), and the room with its pillar as a group
    beside another room: the contact is found at any level."""
    t = Group("house", (Group("R", tuple(ROOM), "rz-"), pillar(1000.0, 150.0)))
    m = bounded(t)
    assert_one_closed_shell(m, t, ROOM_VOLUME - PILLAR_VOLUME)
    other = Group("S", tuple(box("s", (6000, 0, 0), (9000, 4000, 3000))), "sz-")
    t = Group("house", (Group("R", tuple(ROOM) + (pillar(1000.0, 150.0),), "rz-"), other))
    m = bounded(t)
    check_group_mesh(m, t.facetons(), closed=True, points=False)
    assert sorted(round(s.volume) for s in m.shells) == sorted([round(ROOM_VOLUME - PILLAR_VOLUME),
                                                                 round(3000.0 * 4000 * 3000)])


@pytest.mark.parametrize("first", [False, True])
@pytest.mark.parametrize("y0", [0.0, 2000.0])
def test_rooms_back_to_back(y0, first):
    """Units on opposite sides of the contact (two room groups sharing a wall, wholly or in
    part): the contact is taken from both, the rooms open into one."""
    other = Group("S", tuple(box("s", (SX, y0, 0), (2 * SX, y0 + SY, SZ))), "sz-")
    t = Group("house", (other, Group("R", tuple(ROOM), "rz-")) if first
              else (Group("R", tuple(ROOM), "rz-"), other))
    m = bounded(t)
    check_group_mesh(m, t.facetons(), closed=True, points=False)
    assert len(m.shells) == 1
    assert m.shells[0].volume == pytest.approx(2 * ROOM_VOLUME, rel=1e-9)
    if y0 == 0.0:
        assert {"rx+", "sx-"} <= set(m.empty)


def test_contacts_counted_and_pillar_inside_unchanged():
    st = {}
    G.bound_group(tree(pillar(1000.0, 150.0), False), stats=st)
    assert st.get("contacts", 0) >= 1
    st = {}
    m = G.bound_group(tree(pillar(1000.0, 1500.0), False), stats=st)
    assert st.get("contacts", 0) == 0
    check_group_mesh(m, tree(pillar(1000.0, 1500.0), False).facetons(), closed=True)


def test_contact_passive_on_and_off_agree(monkeypatch):
    t = Group("house", tuple(ROOM) + (pillar(1000.0, 150.0), pillar(150.0, 4850.0, name="q"),
                                      pillar(2000.0, 2500.0, name="m")))
    a = bound(t)
    monkeypatch.setattr(G, "PASSIVE", False)
    b = bound(t)
    assert signature(a) == signature(b)


def beam_along_south_wall(name="b"):
    """A two-sided beam under the ceiling along the south wall, 250 x 250, solid y < 250,
    z > 2750 (its faces alone reach behind the wall)."""
    return dual(name, Pose.at((SX / 2, 250.0, SZ - 250.0), (0, 0, 1), 180), scale=250)


@pytest.mark.parametrize("first", [False, True])
def test_pillar_and_beam_group_against_a_wall(first):
    """A group of a pillar flush against the south wall and a beam along that wall under
    the ceiling, through the pillar: the beam's bottom passes behind the wall at the top of
    the pillar's back, and the group must not flood out there (G5a (c), inner unit)."""
    g = Group("g", (pillar(1200.0, 150.0), beam_along_south_wall()), "p.0")
    t = tree(g, first)
    m = bounded(t)
    beam = 4000.0 * 250.0 * 250.0
    assert_one_closed_shell(m, t, ROOM_VOLUME - PILLAR_VOLUME - beam + 300.0 * 250.0 * 250.0)
    assert "p.0" in m.empty


@pytest.mark.parametrize("nx,ny", [(2, 1), (1, 2)])
def test_rooms_of_a_block_each_with_a_flush_group(nx, ny):
    """The benchmark's groups (a pillar and a beam along the north wall) with the pillars
    moved flush against the south walls, in a block of rooms bounded as one loose unit.
    The roles are taken from the meshes as they came to the group: trimmed by the first
    group, the rooms' mesh is open, and a beam's faces alone span the scene box."""
    plain = []
    groups = []
    for i in range(nx):
        for j in range(ny):
            x0, y0 = i * (SX + 1000.0), j * (SY + 1000.0)
            plain += box(f"r{i}{j}", (x0, y0, 0), (x0 + SX, y0 + SY, SZ))
            k = len(groups)
            p = pillar(x0 + 1200.0, y0 + 150.0, name=f"g{k}.p")
            b = dual(f"g{k}.b", Pose.at((x0 + SX / 2, y0 + SY - 250.0, SZ - 250.0)), scale=250)
            groups.append(Group(f"g{k}", (p, b), p.kernel))
    t = Group("house", tuple(plain) + tuple(groups))
    m = bounded(t)
    check_group_mesh(m, t.facetons(), closed=True, points=False)
    vol = ROOM_VOLUME - PILLAR_VOLUME - 4000.0 * 250.0 * 250.0
    assert len(m.shells) == 2
    assert [s.volume for s in m.shells] == pytest.approx([vol, vol], rel=1e-9)


@pytest.mark.parametrize("off", [1e-9, 1e-6, 1e-4, 1e-3])
def test_pillar_within_the_merge_tolerance_of_the_wall(off):
    """Planes apart by more than the kernel's eps but within merge: the wall is not cut by
    the pillar's sides (they do not reach its plane within eps), so the faces in contact
    are split along the partner's edges; the pillar's sides share the cut vertices."""
    t = tree(pillar(1000.0, 150.0 + off), False)
    m = bounded(t)
    # (the slab of 300 x 3000 x off between pillar and wall is within the volume's tolerance)
    assert_one_closed_shell(m, t, ROOM_VOLUME - PILLAR_VOLUME, rel=1e-7)
    assert owners(m) == SOUTH


@pytest.mark.parametrize("first", [False, True])
@pytest.mark.parametrize("lo,hi,wall_faces", [
    ((1000, 0, 2500), (1600, 500, 3000), 3),   # a box under the ceiling against the south wall
    ((1000, 0, 1000), (1600, 500, 2000), 4),   # a shelf on the south wall, clear of floor and ceiling
    ((0, 2000, 2500), (800, 2600, 3000), 3),   # under the ceiling against the west wall
])
def test_box_flush_on_wall_and_ceiling(lo, hi, wall_faces, first):
    """A closed box group lying on a wall (and the ceiling): the wall gets a hole or a
    notch of the box's back, the ceiling one of its top; the box has neither."""
    cab = Group("c", tuple(box("c", lo, hi)), "cz-")
    t = tree(cab, first)
    m = bounded(t)
    size = np.subtract(hi, lo)
    assert_one_closed_shell(m, t, ROOM_VOLUME - float(np.prod(size)))
    wall = "ry-" if lo[1] == 0 else "rx-"
    back = "cy-" if lo[1] == 0 else "cx-"
    assert owners(m)[wall] == wall_faces
    assert back in m.empty
    if hi[2] == SZ:
        assert "cz+" in m.empty


@pytest.mark.parametrize("first", [False, True])
@pytest.mark.parametrize("lo2,hi2", [((1600, 0, 0), (2200, 500, 900)),      # side by side on the wall
                                     ((1000, 0, 900), (1600, 500, 1800))])  # stacked
def test_two_cabinets_touching_each_other_and_the_wall(lo2, hi2, first):
    """Two closed box groups touching each other (units on opposite sides of that contact)
    and the wall and floor: their touching faces go too, one closed shell."""
    c = Group("c", tuple(box("c", (1000, 0, 0), (1600, 500, 900))), "cz-")
    d = Group("d", tuple(box("d", lo2, hi2)), "dz-")
    t = Group("house", ((c, d) if first else (d, c)) + tuple(ROOM))
    m = bounded(t)
    assert_one_closed_shell(m, t, ROOM_VOLUME - 2 * 600.0 * 500.0 * 900.0)
    touching = ("cx+", "dx-") if lo2[0] == 1600 else ("cz+", "dz-")
    assert set(touching) <= set(m.empty)


def test_two_pillars_touching_each_other_is_a_known_limit():
    """Documented limit: two open features (presets alone are open tubes) touching each
    other in a room. Their touching faces go in their own pair, before each is trimmed by
    the room, and then neither encloses the floor under their union on its own: the mesh is
    valid but not closed. (Before G5a it was not closed either.)"""
    t = Group("house", tuple(ROOM) + (pillar(1000.0, 1500.0), pillar(1300.0, 1500.0, name="q")))
    m = bounded(t)
    check_group_mesh(m, t.facetons(), points=False)
    assert not m.is_closed
