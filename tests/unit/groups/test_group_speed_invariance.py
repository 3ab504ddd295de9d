"""The benchmark scene (bench/bench_groups.py) gives the mesh it gave before the speed work.

The group code was optimised without changing any result; this pins the benchmark's mesh
by a hash taken before the optimisation. The hash is of the mesh's geometry and topology,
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
    "faces": 368,
    "sha256": "74e1a849af63585499830b8485325d119b4a3734dc36e43a452c4372ce7f4484",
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
