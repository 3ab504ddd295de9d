"""Scene files with groups and presets: validation, trees, the example scenes."""

import copy
import glob
import math
import os

import pytest

from FacetonWorkbench.bounding import bound
from FacetonWorkbench.bounding.scene import SceneError, load_scene, save_scene, scene_from_dict
from group_checks import check_group_mesh

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
EXAMPLES = os.path.join(ROOT, "examples")

BASE = {"format": "faceton-scene", "version": 1, "units": "mm", "ground": 0,
        "facetons": [{"name": "A", "point": [0, 0, 1000], "normal": [1, 0, 0]},
                     {"name": "B", "point": [1000, 0, 1000], "normal": [0, 1, 0]},
                     {"name": "C", "point": [0, 1000, 1000], "normal": [0, 0, 1]}]}


def scene(**extra):
    d = copy.deepcopy(BASE)
    d.update(extra)
    return scene_from_dict(d, "t.json")


def test_groups_nest_and_build_a_tree():
    sc = scene(presets=[{"kind": "dual", "name": "D", "pose": {"position": [0, 0, 0]},
                         "parameters": {"scale": 200}}],
               groups=[{"name": "G", "kernel": "A", "members": ["A", "H"]},
                       {"name": "H", "kernel": "D.0", "members": ["B", "D"]}])
    t = sc.tree()
    assert t.kernel is None and [c.name for c in t.children] == ["C", "G"]
    g = t.find("G")
    assert [c.name for c in g.children] == ["A", "H"] and g.kernel == "A"
    h = t.find("H")
    assert [c.name for c in h.children] == ["B", "D"] and h.kernel == "D.0"
    assert [f.name for f in t.find("D").children] == ["D.0", "D.1"]


@pytest.mark.parametrize("extra, message", [
    ({"groups": [{"name": "G", "kernel": "A", "members": ["A", "Q"]}]},
     "groups[0].members[1]: unknown member 'Q'"),
    ({"groups": [{"name": "G", "kernel": "A", "members": ["A", "H"]},
                 {"name": "H", "kernel": "B", "members": ["B", "G"]}]},
     "cycle: G -> H -> G"),
    ({"groups": [{"name": "G", "kernel": "A", "members": ["G", "A"]}]},
     "cannot contain itself"),
    ({"groups": [{"name": "G", "kernel": "C", "members": ["A", "B"]}]},
     "groups[0].kernel: group 'G': kernel 'C' is not in the group"),
    ({"groups": [{"name": "G", "kernel": "A", "members": ["A"]},
                  {"name": "H", "kernel": "A", "members": ["A"]}]},
     "groups[1].members[0]: 'A' is already a member of group 'G'"),
    ({"groups": [{"name": "A", "kernel": "A", "members": ["A"]}]},
     "groups[0].name: name 'A' is already used by facetons[0]"),
    ({"groups": [{"name": "G", "kernel": "A"}]}, "groups[0].members: is missing"),
    ({"groups": [{"name": "G", "kernel": "A", "members": []}]}, "groups[0].members: must be a non-empty list"),
    ({"groups": [{"name": "G", "kernel": "A", "members": ["A"], "colour": 1}]},
     "groups[0].colour: unknown field"),
    ({"groups": [{"name": "G", "kernel": 3, "members": ["A"]}]}, "groups[0].kernel: must be a faceton name"),
    ({"groups": "G"}, "groups: must be a list"),
    ({"presets": [{"kind": "dual", "name": "D", "parameters": {"scale": -1}}]},
     "presets[0].parameters: preset 'D': scale must be positive"),
    ({"presets": [{"kind": "cylinder", "name": "D", "parameters": {"segments": 1}}]},
     "presets[0].parameters: preset 'D': segments must be an integer"),
    ({"presets": [{"kind": "dual", "name": "D", "parameters": {"segments": 4}}]},
     "unknown parameter 'segments' for dual"),
    ({"presets": [{"kind": "pentagon", "name": "D"}]}, "presets[0].kind: unknown kind 'pentagon'"),
    ({"presets": [{"kind": "dual", "name": "D", "pose": {"position": [0, 0]}}]},
     "presets[0].pose.position: must be a list of 3 numbers"),
    ({"presets": [{"kind": "dual", "name": "D",
                   "pose": {"position": [0, 0, 0], "rotation": {"axis": [0, 0, 0], "angle": 9}}}]},
     "presets[0].pose.rotation: rotation axis is zero"),
    ({"presets": [{"kind": "dual", "name": "D"}, {"kind": "dual", "name": "D"}]},
     "presets[1].name: name 'D' is already used by presets[0]"),
    ({"presets": [{"kind": "dual", "name": "A."}], "facetons": BASE["facetons"] +
      [{"name": "A..0", "point": [0, 0, 0], "normal": [0, 0, 1]}]},
     "name 'A..0' is already used by facetons[3]"),
    ({"presets": [{"kind": "dual", "name": "D"}],
      "groups": [{"name": "G", "kernel": "D.0", "members": ["D.0"]}]},
     "unknown member 'D.0' (a preset's facetons belong to their preset)"),
])
def test_bad_groups_and_presets_are_named(extra, message):
    with pytest.raises(SceneError) as e:
        scene(**extra)
    assert str(e.value).startswith("t.json: ")
    assert message in str(e.value)


def test_units_scale_preset_lengths():
    d = copy.deepcopy(BASE)
    d["units"] = "m"
    for f in d["facetons"]:
        f["point"] = [c / 1000 for c in f["point"]]
    d["presets"] = [{"kind": "quad_pillar", "name": "P", "pose": {"position": [1, 2, 0]},
                     "parameters": {"scale": [0.4, 0.4, 3]}}]
    t = scene_from_dict(d, "m.json").tree()
    assert t.find("P.1").point == pytest.approx((1200.0, 2000.0, 1500.0))


def test_save_and_load_keep_groups_and_presets(tmp_path):
    sc = load_scene(os.path.join(EXAMPLES, "figure2_house.json"))
    path = str(tmp_path / "again.json")
    save_scene(sc, path)
    again = load_scene(path)
    assert again.groups == sc.groups and again.presets == sc.presets
    a, b = bound(sc.tree()), bound(again.tree())
    assert a.owners == b.owners and (a.vertices == b.vertices).all()


# -- the example scenes ---------------------------------------------------------------------
VOLUME = 6000 * 4000 * 3000.0
EXPECTED = {  # closed volume of each example (mm^3)
    "figure5_beam.json": VOLUME - 300 * 300 * 6000,
    "figure5_triple_beam.json": VOLUME - 300 * 400 * 6000,
    "figure5_corner.json": VOLUME - 600 * 600 * 800,
    "figure5_pillar.json": VOLUME - 400 * 400 * 3000,
    "figure5_round_pillar.json": VOLUME - 16 * 300 ** 2 * math.tan(math.pi / 16) * 3000,
    "figure6_custom_group.json": VOLUME + 600 * 600 * 1200,
    # figure 2e: the box below the walls' top plus the roof's half 8-gon prism above it,
    # less the slivers the two end facets leave below z = 3000 (checked against closedness)
    "figure2_house.json": None,
}


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_example_scenes_bound_closed(name):
    sc = load_scene(os.path.join(EXAMPLES, name))
    tree = sc.tree()
    m = bound(tree, ground=sc.ground)
    check_group_mesh(m, tree.facetons(), closed=True)
    assert len(m.shells) == 1
    if EXPECTED[name] is not None:
        assert math.isclose(m.shells[0].volume, EXPECTED[name], rel_tol=1e-9)
    else:
        r = 2000.0
        half_prism = 8 * r * r * math.tan(math.pi / 16) * 6000  # 8 of the 16-gon's triangles
        assert VOLUME < m.shells[0].volume < VOLUME + half_prism


def test_every_figure_example_bounds_closed():
    """Every figure scene in examples/ (these and the FreeCAD layer's) loads and closes."""
    found = {os.path.basename(p) for p in glob.glob(os.path.join(EXAMPLES, "figure*.json"))}
    assert found >= set(EXPECTED)
    for name in sorted(found):
        sc = load_scene(os.path.join(EXAMPLES, name))
        tree = sc.tree()
        m = bound(tree, ground=sc.ground)
        check_group_mesh(m, tree.facetons(), closed=True)


def test_moving_and_turning_the_custom_group_keeps_it_closed():
    from FacetonWorkbench.bounding.transform import Pose, rotation_axis_angle
    sc = load_scene(os.path.join(EXAMPLES, "figure6_custom_group.json"))
    tree = sc.tree()
    chimney = tree.find("chimney")
    moved = chimney.transformed(Pose((-1500, -800, 0), rotation_axis_angle((0, 0, 1), 30)))
    kids = tuple(moved if c.name == "chimney" else c for c in tree.children)
    from FacetonWorkbench.bounding import Group
    t2 = Group(tree.name, kids)
    m = bound(t2)
    check_group_mesh(m, t2.facetons(), closed=True)
    assert math.isclose(m.shells[0].volume, VOLUME + 600 * 600 * 1200, rel_tol=1e-9)
    # deleting the group deletes its members and leaves the plain house
    plain = bound(tree.without("chimney"))
    assert math.isclose(plain.shells[0].volume, VOLUME, rel_tol=1e-12)
