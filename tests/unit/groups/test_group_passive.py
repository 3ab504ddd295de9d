"""Passive faces (groups.PASSIVE, G6a) change no result.

In a pair of units, the touched components of the side with more faces whose box holds no
kernel point of the other unit are *passive*: they are left out of the splitting and the
flood, and kept as they are, which is what splitting and flooding them gives (G6a: a
component that keeps every piece and that the other unit never reaches is left whole) as
long as the other unit never arrives at one of their intersections. When it does, the pair
is done again in full. Both outcomes occur below (the benchmark uses the shortcut in every
pair; random trees also fall back), and every mesh must equal, bit for bit, the mesh of
the plain way of splitting and flooding every face (``PASSIVE = False``).
"""

import os
import random
import sys

from FacetonWorkbench.bounding import Faceton, Group, bound
from FacetonWorkbench.bounding import groups as G
from FacetonWorkbench.bounding.presets import make_preset
from FacetonWorkbench.bounding.transform import Pose, rotation_axis_angle

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
sys.path.insert(0, os.path.join(ROOT, "bench"))

import bench_groups  # noqa: E402

AXES = [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]


def _facetons(r, prefix):
    out = []
    for k in range(r.randint(1, 4)):
        p = tuple(500.0 * r.randint(-6, 6) for _ in range(2)) + (500.0 * r.randint(0, 6),)
        nrm = r.choice(AXES) if r.random() < 0.5 else tuple(r.uniform(-1, 1) for _ in range(3))
        if sum(c * c for c in nrm) < 1e-3:
            nrm = (0.0, 0.0, 1.0)
        out.append(Faceton(f"{prefix}f{k}", p, nrm))
    return out


def _tree(r, prefix="g", depth=1):
    kids = _facetons(r, prefix)
    if depth < 4:
        for i in range(r.randint(0, 2)):
            kids.append(_tree(r, f"{prefix}{i}.", depth + 1))
    if r.randint(0, 4) == 0:
        kind = r.choice(["dual", "triple_beam", "triple_corner", "quad_pillar", "cylinder"])
        pos = tuple(500.0 * r.randint(-4, 4) for _ in range(2)) + (500.0 * r.randint(0, 4),)
        params = {"scale": 300.0 * r.randint(1, 6)}
        if kind == "cylinder":
            params["segments"] = r.randint(3, 9)
        kids.append(make_preset(kind, f"{prefix}p", Pose(pos, rotation_axis_angle((0, 0, 1), 15 * r.randint(0, 23))),
                                **params))
    return Group(prefix.rstrip(".") or "g", tuple(kids), r.choice([f.name for f in kids if isinstance(f, Faceton)]))


def _same(a, b):
    assert a.vertices.tobytes() == b.vertices.tobytes()
    assert list(a.faces) == list(b.faces)
    assert list(a.owners) == list(b.owners)
    assert list(a.edge_sources) == list(b.edge_sources)
    assert tuple(a.box_faces) == tuple(b.box_faces)
    assert tuple(a.empty) == tuple(b.empty)


def _both(tree, monkeypatch):
    stats = {}
    fast = bound(tree, stats=stats)
    with monkeypatch.context() as m:
        m.setattr(G, "PASSIVE", False)
        full_stats = {}
        full = bound(tree, stats=full_stats)
    assert "passive_faces" not in full_stats and "passive_retries" not in full_stats
    _same(fast, full)
    return stats


def test_benchmark_passive_equals_full(monkeypatch):
    plain, groups = bench_groups.scene()
    stats = _both(Group("house", tuple(plain) + tuple(groups)), monkeypatch)
    assert stats["passive_faces"] > 0
    assert stats["late_cuts_left_out"] > 0  # the pairs went on without the far cuts


def test_random_trees_passive_equals_full(monkeypatch):
    used = retried = 0
    for k in range(80):
        tree = _tree(random.Random(7000 + k))
        stats = _both(Group("root", tree.children), monkeypatch)
        used += stats.get("passive_faces", 0) > 0
        retried += stats.get("passive_retries", 0) > 0
    assert used > 0 and retried > 0  # both outcomes were exercised


def test_a_seam_keeps_the_late_cuts_in_the_pair():
    # two faces of one faceton sharing an edge (a seam): a late cut along it could be a
    # barrier, so the shortcut keeps the late cuts of those faces in the pair
    class Unit:
        faces = [[0, 1, 2, 3], [3, 2, 4, 5], [6, 7, 8]]
        owner = [0, 0, 1]
    assert G._seam_faces(Unit, {0})
    assert G._seam_faces(Unit, {1})
    assert not G._seam_faces(Unit, {2})
    Unit.owner = [0, 1, 2]
    assert not G._seam_faces(Unit, {0, 1, 2})


def test_a_given_up_shortcut_leaves_no_trace(monkeypatch):
    """Trees where the shortcut is tried, given up and the pair done again in full: the
    try must leave nothing behind in the units (it once left the inward normals of its
    pieces cached under vertex ids that the second try gives to other vertices)."""
    for seed in (200315, 200345, 100303, 100631):
        tree = _tree(random.Random(seed))
        stats = _both(Group("root", tree.children), monkeypatch)
        assert stats.get("passive_retries", 0) > 0
