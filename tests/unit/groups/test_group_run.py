"""The run-time side of bound_group: it pauses Python's cyclic garbage collector while it
works (a speed measure, see ``groups._no_cyclic_gc``) and must leave it as it found it, also
when bounding fails; its stats name the stages of the group work (no timings are checked)."""

import gc

import pytest

from FacetonWorkbench.bounding import Faceton, Group, bound
from FacetonWorkbench.bounding import groups as G
from group_checks import house


def tree():
    beam = Group("B", (Faceton("B0", (2000, 2500, 2000), (0, 0, -1)),
                       Faceton("B1", (2000, 2000, 2300), (0, -1, 0))), "B0")
    return Group("root", (*house((0, 0, 0), (4000, 5000, 3000)), beam))


@pytest.mark.parametrize("enabled", [True, False])
def test_collector_state_is_restored(enabled):
    was = gc.isenabled()
    try:
        gc.enable() if enabled else gc.disable()
        mesh = bound(tree())
        assert len(mesh.faces) > 0
        assert gc.isenabled() is enabled
    finally:
        gc.enable() if was else gc.disable()


def test_collector_is_restored_when_bounding_fails(monkeypatch):
    def boom(ctx, g):
        assert not gc.isenabled()  # paused while the tree is bounded
        raise RuntimeError("boom")

    monkeypatch.setattr(G, "_bound_node", boom)
    was = gc.isenabled()
    gc.enable()
    try:
        with pytest.raises(RuntimeError):
            bound(tree())
        assert gc.isenabled()
    finally:
        gc.enable() if was else gc.disable()


def test_stats_name_the_stages():
    stats = {}
    bound(tree(), stats=stats)
    for key in ("stage_find_cuts", "stage_split", "stage_graph", "stage_flood", "stage_rebuild",
                "stage_assembly", "leaf_seconds", "group_seconds", "seconds"):
        assert key in stats and stats[key] >= 0.0, key
    assert stats["intersecting_pairs"] >= 1 and stats["intersections"] >= 1
