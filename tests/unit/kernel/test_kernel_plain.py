"""Plain bounding: closedness, order independence, degenerate input, errors, scene files."""

import json
import math
import os
import random

import pytest

from FacetonWorkbench.bounding import Faceton, bound
from FacetonWorkbench.bounding.scene import SceneError, load_scene, save_scene
from invariants import check_mesh, mesh_signature
from scenes import box, room_block, tangent_polytope

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
EXAMPLES = os.path.join(ROOT, "examples")


def load(name):
    sc = load_scene(os.path.join(EXAMPLES, name))
    return sc.facetons, sc.ground


# -- closedness -------------------------------------------------------------------------
@pytest.mark.parametrize("name,volume", [("box_house.json", 6000 * 4000 * 2500 + 6000 * 4000 * 2000 / 2),
                                         ("l_house.json", (10000 * 4000 + 4000 * 6000) * 3000)])
def test_example_houses_close(name, volume):
    facetons, ground = load(name)
    mesh = bound(facetons, ground)
    check_mesh(mesh, facetons, ground, closed=True)
    assert len(mesh.shells) == 1
    assert mesh.shells[0].volume == pytest.approx(volume, rel=1e-9)
    assert len(mesh.faces) == len(facetons)
    assert mesh.box_faces == ()


def test_block_of_rooms_closes_room_by_room():
    facetons = room_block(3, 2, 2)
    mesh = bound(facetons)
    check_mesh(mesh, facetons, closed=True)
    assert len(mesh.shells) == 12
    for s in mesh.shells:
        assert s.volume == pytest.approx(4000 * 5000 * 3000, rel=1e-9)


def u_house():
    """A U-shaped (doubly concave) house: 8 walls, 3 roof and 3 floor facetons, coplanar."""
    F = Faceton
    walls = [F("s", (6000, 0, 1500), (0, -1, 0)), F("e", (12000, 5000, 1500), (1, 0, 0)),
             F("n_e", (10000, 10000, 1500), (0, 1, 0)), F("in_e", (8000, 7000, 1500), (-1, 0, 0)),
             F("in_s", (6000, 4000, 1500), (0, 1, 0)), F("in_w", (4000, 7000, 1500), (1, 0, 0)),
             F("n_w", (2000, 10000, 1500), (0, 1, 0)), F("w", (0, 5000, 1500), (-1, 0, 0))]
    roofs = [F("r_w", (2000, 6000, 3000), (0, 0, 1)), F("r_m", (6000, 2000, 3000), (0, 0, 1)),
             F("r_e", (10000, 6000, 3000), (0, 0, 1))]
    floors = [F("f_w", (2000, 6000, 0), (0, 0, -1)), F("f_m", (6000, 2000, 0), (0, 0, -1)),
              F("f_e", (10000, 6000, 0), (0, 0, -1))]
    return walls + roofs + floors


def test_u_shaped_house_closes():
    facetons = u_house()
    mesh = bound(facetons)
    check_mesh(mesh, facetons, closed=True)
    area = 12000 * 4000 + 2 * 4000 * 6000
    assert mesh.shells[0].volume == pytest.approx(area * 3000, rel=1e-9)


def test_t_junction_vertices_make_the_mesh_conforming():
    # two coplanar roof facetons over one long box: the walls' top edges are split where
    # the roof faces meet, so the shell closes with T-junction vertices inserted
    F = Faceton
    fs = [F("s", (4000, 0, 1500), (0, -1, 0)), F("n", (4000, 3000, 1500), (0, 1, 0)),
          F("e", (8000, 1500, 1500), (1, 0, 0)), F("w", (0, 1500, 1500), (-1, 0, 0)),
          F("r1", (2000, 1500, 3000), (0, 0, 1)), F("r2", (6000, 1500, 3000), (0, 0, 1)),
          F("f", (4000, 1500, 0), (0, 0, -1))]
    mesh = bound(fs)
    check_mesh(mesh, fs, closed=True)
    s_face = mesh.faces[mesh.faces_of("s")[0]]
    assert len(s_face) == 5  # the roof split adds a vertex on the south wall's top edge
    assert mesh.shells[0].volume == pytest.approx(8000 * 3000 * 3000, rel=1e-9)


# -- order independence ------------------------------------------------------------------
def grid_scene():
    """A regular lattice: axis-aligned facetons on a grid, full of equal distances."""
    out = []
    k = 0
    for i in range(3):
        for j in range(3):
            for axis in range(3):
                n = [0.0, 0.0, 0.0]
                n[axis] = 1.0 if (i + j) % 2 else -1.0
                out.append(Faceton(f"g{k}", (i * 1000.0, j * 1000.0, 500.0 + 500.0 * axis), tuple(n)))
                k += 1
    return out


SCENES = {
    "polytope": lambda: tangent_polytope(40, seed=3)[0],
    "rooms": lambda: room_block(2, 2, 1, gap=0.0),  # touching rooms: shared wall planes
    "grid": grid_scene,
    "l_house": lambda: load("l_house.json")[0],
    "u_house": u_house,
}


@pytest.mark.parametrize("scene", sorted(SCENES))
def test_permutations_give_the_identical_mesh(scene):
    facetons = SCENES[scene]()
    ref = mesh_signature(bound(facetons))
    rng = random.Random(7)
    for _ in range(6):
        perm = facetons[:]
        rng.shuffle(perm)
        assert mesh_signature(bound(perm)) == ref


def test_renaming_changes_only_owner_names():
    facetons = grid_scene()
    renamed = [Faceton(f"zz{99 - i}", f.point, f.normal) for i, f in enumerate(facetons)]
    a, b = bound(facetons), bound(renamed)
    assert a.vertices.tobytes() == b.vertices.tobytes() and a.faces == b.faces
    mapping = {f.name: g.name for f, g in zip(facetons, renamed)}
    assert [mapping[o] for o in a.owners] == b.owners


def test_distance_order_decides_concave_corner():
    # paper figure 8: same planes, different points -> different results
    F = Faceton
    near = [F("A", (0, 1000, 1000), (-1, 0, 0)), F("B", (1000, 0, 1000), (0, -1, 0)),
            F("C", (3000, 1000, 1000), (1, 0, 0))]
    far = [F("A", (0, 9000, 1000), (-1, 0, 0)), F("B", (1000, 0, 1000), (0, -1, 0)),
           F("C", (3000, 1000, 1000), (1, 0, 0))]
    assert mesh_signature(bound(near)) != mesh_signature(bound(far))


# -- degenerate but legal input -----------------------------------------------------------
def test_parallel_and_coplanar_and_coincident():
    F = Faceton
    fs = [F("a", (0, 0, 1000), (1, 0, 0)), F("b", (500, 0, 1000), (1, 0, 0)),        # parallel
          F("c", (0, 300, 1000), (1, 0, 0)), F("d", (0, 300, 1000), (-1, 0, 0)),    # coplanar, coincident, opposite
          F("e", (0, 300, 1000), (0, 1, 0))]                                         # coincident point, other plane
    mesh = bound(fs)
    check_mesh(mesh, fs)
    assert set(mesh.owners) == {f.name for f in fs}


def test_single_and_two_facetons():
    one = [Faceton("solo", (0, 0, 1000), (0, 1, 0))]
    m = bound(one)
    check_mesh(m, one)
    assert len(m.faces) == 1 and m.box_faces == (0,)
    # default margin without scale: 1 m around the point, clipped by the ground
    xs = m.vertices[:, 0]
    assert xs.max() - xs.min() == pytest.approx(2000.0)
    two = [Faceton("w", (0, 0, 1000), (0, 1, 0)), Faceton("v", (500, 500, 1000), (1, 0, 0))]
    m2 = bound(two)
    check_mesh(m2, two)
    assert len(m2.open_edges) > 0 and len(m2.box_faces) == 2


def test_floor_on_ground_and_faceton_below_ground():
    F = Faceton
    fs = box("b", (0, 0, 0), (3000, 3000, 3000))
    m = bound(fs)
    check_mesh(m, fs, closed=True)  # the floor lies on the ground plane and keeps its face
    below = fs + [F("cellar", (1500, 1500, -500), (0, 0, 1))]
    m2 = bound(below)
    check_mesh(m2, below)
    assert "cellar" in m2.empty and "cellar" not in m2.owners
    slanted = [F("ramp", (0, 0, -200), (0, 0.6, 0.8))] + fs
    m3 = bound(slanted)
    check_mesh(m3, slanted)
    z = m3.vertices[[v for fi in m3.faces_of("ramp") for v in m3.faces[fi]], 2]
    assert z.min() >= -1e-6  # the part above ground


@pytest.mark.parametrize("scale", [1e-3, 1.0, 1e3])
def test_huge_and_tiny_scenes_behave_alike(scale):
    # the example house scaled to 1 cm, 10 m and 10 km: same topology, volume scales by s^3
    facetons, _ = load("box_house.json")
    ref = bound(facetons)
    scaled = [Faceton(f.name, tuple(c * scale for c in f.point), f.normal) for f in facetons]
    m = bound(scaled)
    check_mesh(m, scaled, closed=True)
    assert m.faces == ref.faces and m.owners == ref.owners
    assert m.shells[0].volume == pytest.approx(ref.shells[0].volume * scale ** 3, rel=1e-9)


def test_city_scale_coordinates():
    # a house 1e7 mm (10 km) from the origin
    facetons, _ = load("l_house.json")
    moved = [Faceton(f.name, (f.point[0] + 1e7, f.point[1] - 1e7, f.point[2]), f.normal) for f in facetons]
    m = bound(moved)
    check_mesh(m, moved, closed=True)
    assert m.shells[0].volume == pytest.approx((10000 * 4000 + 4000 * 6000) * 3000, rel=1e-6)


# -- errors ------------------------------------------------------------------------------
@pytest.mark.parametrize("kwargs,message", [
    (dict(name="w1", point=(0, 0, 0), normal=(0, 0, 0)), "'w1': normal is zero"),
    (dict(name="w2", point=(0, 0, 0), normal=(math.nan, 0, 1)), "'w2': normal is not finite"),
    (dict(name="w3", point=(0, math.inf, 0), normal=(0, 0, 1)), "'w3': point is not finite"),
    (dict(name="w4", point=(0, 0), normal=(0, 0, 1)), "'w4': point must be three numbers"),
    (dict(name="", point=(0, 0, 0), normal=(0, 0, 1)), "name must be a non-empty string"),
])
def test_bad_facetons_are_named(kwargs, message):
    with pytest.raises(ValueError, match=message):
        Faceton(**kwargs)


def test_duplicate_names_rejected():
    with pytest.raises(ValueError, match="'a': duplicate name"):
        bound([Faceton("a", (0, 0, 0), (1, 0, 0)), Faceton("a", (1, 0, 0), (0, 1, 0))])


def test_empty_input_gives_empty_mesh():
    m = bound([])
    assert m.faces == [] and m.vertices.shape == (0, 3)


# -- scene files -------------------------------------------------------------------------
def write(tmp_path, data, name="s.json"):
    p = tmp_path / name
    p.write_text(json.dumps(data) if not isinstance(data, str) else data)
    return str(p)


GOOD = {"format": "faceton-scene", "version": 1, "units": "mm", "ground": 0,
        "facetons": [{"name": "A", "point": [0, 1500, 1250], "normal": [1, 0, 0]}]}


@pytest.mark.parametrize("mutate,message", [
    (lambda d: d.update(format="x"), "s.json: format: must be 'faceton-scene'"),
    (lambda d: d.update(version=2), "s.json: version: unsupported version 2"),
    (lambda d: d.update(units="ft"), "s.json: units: must be one of"),
    (lambda d: d.update(ground="low"), "s.json: ground: must be a number"),
    (lambda d: d["facetons"][0].update(normal=[0, 0, 0]), r"s.json: facetons\[0\].normal: is zero"),
    (lambda d: d["facetons"][0].update(point=[0, 1]), r"s.json: facetons\[0\].point: must be a list of three numbers"),
    (lambda d: d["facetons"][0].pop("name"), r"s.json: facetons\[0\].name: is missing"),
    (lambda d: d["facetons"][0].update(colour="red"), r"s.json: facetons\[0\].colour: unknown field"),
    (lambda d: d["facetons"].append(dict(d["facetons"][0])), r"s.json: facetons\[1\].name: duplicate name 'A'"),
    (lambda d: d.update(extra=1), "s.json: extra: unknown field"),
])
def test_scene_errors_name_the_field(tmp_path, mutate, message):
    data = json.loads(json.dumps(GOOD))
    mutate(data)
    with pytest.raises(SceneError, match=message):
        load_scene(write(tmp_path, data))


def test_scene_invalid_json_and_missing_file(tmp_path):
    with pytest.raises(SceneError, match="s.json: line 1 column"):
        load_scene(write(tmp_path, "{nope"))
    with pytest.raises(SceneError, match="no such file"):
        load_scene(str(tmp_path / "absent.json"))


def test_scene_round_trip_and_units(tmp_path):
    data = json.loads(json.dumps(GOOD))
    data["units"] = "m"
    data["facetons"][0]["point"] = [1, 2, 3]
    sc = load_scene(write(tmp_path, data))
    assert sc.facetons[0].point == (1000.0, 2000.0, 3000.0)
    out = str(tmp_path / "out.json")
    save_scene(sc, out)
    again = load_scene(out)
    assert again.facetons == sc.facetons and again.units == "mm"
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".tmp")] == []


def test_t_junction_by_a_second_faceton_behind_the_crossing_wall():
    # paper 5.1: a plane stops at its first intersection; a T-junction is made by placing
    # another faceton on the other side of the intersection
    F = Faceton
    a = F("A", (-3000, 0, 1500), (0, -1, 0))
    b = F("B", (0, 2000, 1500), (1, 0, 0))
    alone = bound([a, b])
    xs = alone.vertices[list(alone.faces[alone.faces_of("A")[0]]), 0]
    assert xs.max() == pytest.approx(0.0, abs=1e-6)  # A stops at B
    a2 = F("A2", (3000, 0, 1500), (0, -1, 0))
    tee = bound([a, a2, b])
    check_mesh(tee, [a, a2, b])
    x_a = tee.vertices[list(tee.faces[tee.faces_of("A")[0]]), 0]
    x_a2 = tee.vertices[list(tee.faces[tee.faces_of("A2")[0]]), 0]
    y_b = tee.vertices[list(tee.faces[tee.faces_of("B")[0]]), 1]
    assert x_a.max() == pytest.approx(0.0, abs=1e-6) and x_a2.min() == pytest.approx(0.0, abs=1e-6)
    assert y_b.min() == pytest.approx(0.0, abs=1e-6)  # B keeps its point's side of the wall
    # the three faces meet along one line: a non-manifold edge, reported as such
    assert len(tee.nonmanifold_edges) == 1


def test_open_boundary_and_box_faces_are_reported():
    # two walls meeting at a corner and nothing else: every face reaches the scene box,
    # every edge but the corner is open, and the corner edge names both facetons
    F = Faceton
    fs = [F("south", (2000, 0, 1500), (0, -1, 0)), F("west", (0, 2000, 1500), (-1, 0, 0))]
    m = bound(fs)
    assert sorted(m.box_faces) == [0, 1]
    assert len(m.open_edges) == 6  # each face: 4 edges, one shared
    assert m.unbounded_facetons == m.open_facetons == ["south", "west"]
    closed = bound(box("b", (0, 0, 0), (3000, 3000, 3000)))
    assert closed.unbounded_facetons == closed.open_facetons == []
    for fi, o in enumerate(m.owners):
        other = "west" if o == "south" else "south"
        assert other in m.edge_sources[fi] and "ground" in m.edge_sources[fi] and "" in m.edge_sources[fi]


def test_points_a_nanometre_apart_have_no_scene_size():
    # found by fuzzing: a scene spanning 4e-9 mm used to get a 4e-9 mm scene box
    fs = [Faceton("a", (0, -1000, 0), (1, 0, 0)), Faceton("b", (0, -1000, 3.7e-9), (1, 0, 0))]
    m = bound(fs)
    check_mesh(m, fs)
    assert m.vertices[:, 1].ptp() == pytest.approx(2000.0)  # the 1 m default margin
