"""The benchmark scene (bench/bench_groups.py) gives the mesh it gave before the speed work.

The group code was optimised without changing any result; this pins the benchmark's mesh
by a hash taken before the optimisation. One change of semantics since, G6a (components
left whole: a house's rooms far from a beam are no longer chopped by its far-reaching
planes), gave 356 faces instead of 368 for the same surface: every owner's area (to 1 mm2)
and every shell (closedness, volume) are what they were, pinned by a second hash taken
before that change. The hash is of the mesh's geometry and topology,
not of its numbering: vertices rounded to 1e-6 mm and listed in sorted order, each face as
(owner, its vertices from the lowest one, in winding order, with its edge sources), faces
sorted, the box faces, the empty facetons, and the shells as sets of those faces with
closedness and volume. (Numbering is an artefact: the closed-form initial polygons of the
kernel start their vertex loops elsewhere than the clipped squares they replaced, which
renumbers vertices and reorders two faces of one owner without moving anything.) No timing
here: timings are in the benchmark only.
"""

import hashlib
import json
import os
import sys

import numpy as np

from FacetonWorkbench.bounding import Group, bound

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
sys.path.insert(0, os.path.join(ROOT, "bench"))

import bench_groups  # noqa: E402

EXPECTED = {
    "faces": 356,  # 368 before G6a
    "sha256": "8742bf47161a87b83aef53dbacd1cd80047f64c0bb3ee376051fb997074d37fc",
    # owners' areas and shells, unchanged since before G6a
    "surface": "6b07a032940c3224aeb5ca5a7869d39f0f84db9a95aaf7507f467fec021aff21",
}


def signature(mesh):
    V = np.round(mesh.vertices, 6) + 0.0  # + 0.0: no negative zeros
    order = sorted(range(len(V)), key=lambda i: tuple(V[i]))
    rank = {old: new for new, old in enumerate(order)}
    keys = []
    for f, owner, src in zip(mesh.faces, mesh.owners, mesh.edge_sources):
        ids = [rank[int(i)] for i in f]
        r = ids.index(min(ids))
        keys.append((owner, tuple(ids[r:] + ids[:r]), tuple(src[r:]) + tuple(src[:r])))
    position = {k: p for p, k in enumerate(sorted(set(keys)))}
    assert len(position) == len(keys), "two identical faces"
    data = {
        "vertices": [[repr(float(x)) for x in V[i]] for i in order],
        "faces": [[o, list(ids), list(src)] for o, ids, src in sorted(keys)],
        "box": sorted(position[keys[fi]] for fi in mesh.box_faces),
        "empty": sorted(mesh.empty),
        "shells": sorted([sorted(position[keys[f]] for f in s.faces), bool(s.closed),
                          None if s.volume is None else round(float(s.volume), -3)]
                         for s in mesh.shells),
    }
    return len(mesh.faces), hashlib.sha256(json.dumps(data).encode()).hexdigest()


def bench_mesh():
    plain, groups = bench_groups.scene()
    return bound(Group("house", tuple(plain) + tuple(groups)))


def test_benchmark_mesh_is_unchanged():
    faces, digest = signature(bench_mesh())
    assert faces == EXPECTED["faces"]
    assert digest == EXPECTED["sha256"]


def surface(mesh):
    area = {k: round(v, 0) for k, v in sorted(mesh.area_by_owner().items())}
    shells = sorted([bool(s.closed), None if s.volume is None else round(float(s.volume), -3)]
                    for s in mesh.shells)
    return hashlib.sha256(json.dumps([area, shells]).encode()).hexdigest()


def test_benchmark_surface_is_unchanged():
    assert surface(bench_mesh()) == EXPECTED["surface"]
