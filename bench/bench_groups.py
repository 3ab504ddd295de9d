#!/usr/bin/python3
"""Benchmark of group-tree bounding (section 5.2), with the plain kernel side by side.

Scene: a house of 16 rooms (room_block 4 x 4, 96 facetons) and a tetrahedral pavilion
in the garden (4 facetons) = 100 plain facetons, plus 20 custom
groups of 6 facetons each: a quad pillar (4) and a two-sided beam (2), nested as presets
in a custom group, one per room (four rooms get a second one). Total 220 facetons.

Printed: the time of ``bound(tree)``, the share spent in group work (segmentation,
propagation, assembly) and in the leaves (plain kernel on each leaf group and on the loose
facetons), the group work by stage (wall clock, one run), the counters (fronts, pieces
decided as passive, pairs flooded again in full, far cuts left out of the pairs), and the baseline: the same 220 facetons bounded plain, ungrouped. The ratio is
group tree / plain. Target: <= 50 ms for the tree on this machine.

Run: /usr/bin/python3 bench/bench_groups.py [--repeat N]
"""

import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path[:0] = [ROOT, os.path.join(ROOT, "tests", "unit")]

from FacetonWorkbench.bounding import Faceton, Group, bound  # noqa: E402
from FacetonWorkbench.bounding.presets import dual, quad_pillar  # noqa: E402
from FacetonWorkbench.bounding.transform import Pose  # noqa: E402
from scenes import room_block  # noqa: E402

SX, SY, SZ, GAP = 4000.0, 5000.0, 3000.0, 1000.0


def pavilion():
    """A closed tetrahedron of 4 facetons standing in the garden, west of the rooms."""
    V = np.array([(-8000, 2000, 0), (-4000, 2000, 0), (-6000, 5500, 0), (-6000, 3200, 3000)], float)
    centre = V.mean(axis=0)
    out = []
    for k, (a, b, c) in enumerate([(0, 1, 2), (0, 1, 3), (1, 2, 3), (2, 0, 3)]):
        n = np.cross(V[b] - V[a], V[c] - V[a])
        p = (V[a] + V[b] + V[c]) / 3
        if np.dot(n, p - centre) < 0:
            n = -n
        out.append(Faceton(f"pavilion{k}", tuple(p), tuple(n)))
    return out


def scene():
    plain = room_block(4, 4, 1, size=(SX, SY, SZ), gap=GAP)
    plain += pavilion()
    groups = []
    k = 0
    for i in range(4):
        for j in range(4):
            for extra in range(2 if (i + j) % 4 == 0 and k < 20 else 1):
                if k >= 20:
                    break
                x0, y0 = i * (SX + GAP), j * (SY + GAP)
                px = x0 + 1200 + 1500 * extra
                pillar = quad_pillar(f"g{k}.pillar", Pose.at((px, y0 + 1500, 0)),
                                     scale=(300, 300, SZ))
                if extra:  # along the south wall: turned half round
                    pose = Pose.at((x0 + SX / 2, y0 + 250, SZ - 250), (0, 0, 1), 180)
                else:      # along the north wall
                    pose = Pose.at((x0 + SX / 2, y0 + SY - 250, SZ - 250))
                beam = dual(f"g{k}.beam", pose, scale=250)
                groups.append(Group(f"g{k}", (pillar, beam), pillar.kernel))
                k += 1
    return plain, groups


def best_of(fn, repeat):
    best = float("inf")
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t)
    return best, out


def main():
    repeat = 15
    if "--repeat" in sys.argv:
        repeat = int(sys.argv[sys.argv.index("--repeat") + 1])
    plain, groups = scene()
    tree = Group("house", tuple(plain) + tuple(groups))
    all_facetons = tree.facetons()
    assert len(plain) == 100 and len(groups) == 20 and len(all_facetons) == 220
    bound(tree)  # warm up
    t_tree, mesh = best_of(lambda: bound(tree), repeat)
    stats = {}
    bound(tree, stats=stats)
    t_plain, plain_mesh = best_of(lambda: bound(all_facetons), repeat)
    closed = sum(1 for s in mesh.shells if s.closed)
    print(f"scene: {len(plain)} plain facetons + {len(groups)} groups x 6 = {len(all_facetons)} facetons")
    print(f"{'':24}{'time (ms)':>12}{'faces':>8}{'closed shells':>15}")
    print(f"{'group tree':24}{t_tree * 1e3:12.1f}{len(mesh.faces):8d}{closed:>8d} / {len(mesh.shells)}")
    print(f"{'plain (ungrouped)':24}{t_plain * 1e3:12.1f}{len(plain_mesh.faces):8d}"
          f"{sum(1 for s in plain_mesh.shells if s.closed):>8d} / {len(plain_mesh.shells)}")
    total = stats["seconds"]
    print(f"ratio tree / plain: {t_tree / t_plain:.2f}")
    print(f"share of the tree run: group work {stats['group_seconds'] / total:.0%}, "
          f"leaves (plain kernel) {stats['leaf_seconds'] / total:.0%}, "
          f"rest {(total - stats['group_seconds'] - stats['leaf_seconds']) / total:.0%}")
    # where the group work goes (wall clock, the same run as the shares above)
    names = [("find_cuts", "finding the intersections"), ("split", "splitting (pieces, ends, breaks)"),
             ("graph", "piece graph"), ("flood", "seeds and propagation"),
             ("rebuild", "rebuilding unit meshes"), ("assembly", "assembling group meshes")]
    print("group work by stage: " + ", ".join(
        f"{label} {stats.get('stage_' + key, 0.0) * 1e3:.1f} ms" for key, label in names)
        + f"; leaves {stats['leaf_seconds'] * 1e3:.1f} ms")
    print(f"groups bounded {int(stats['groups'])}, unit pairs {int(stats['unit_pairs'])}, "
          f"intersecting {int(stats['intersecting_pairs'])}, intersections {int(stats['intersections'])}, "
          f"fronts closed {int(stats.get('closed_fronts', 0))} / open {int(stats.get('open_fronts', 0))}, "
          f"passive faces {int(stats.get('passive_faces', 0))} (pairs flooded again "
          f"{int(stats.get('passive_retries', 0))}, far cuts left out of pairs "
          f"{int(stats.get('late_cuts_left_out', 0))})")
    print(f"target <= 50 ms: {'met' if t_tree <= 0.050 else 'NOT met'}")
    # the interactive case: one room and one feature (the figure scenes in examples/)
    from FacetonWorkbench.bounding.scene import load_scene
    print(f"\n{'example (one feature)':32}{'tree (ms)':>10}{'plain (ms)':>12}{'ratio':>7}")
    for name in sorted(os.listdir(os.path.join(ROOT, "examples"))):
        if not (name.startswith("figure") and name.endswith(".json")):
            continue
        sc = load_scene(os.path.join(ROOT, "examples", name))
        t = sc.tree()
        tt, _ = best_of(lambda: bound(t, ground=sc.ground), repeat)
        tp, _ = best_of(lambda: bound(t.facetons(), ground=sc.ground), repeat)
        print(f"{name:32}{tt * 1e3:10.1f}{tp * 1e3:12.1f}{tt / tp:7.2f}")


if __name__ == "__main__":
    main()
