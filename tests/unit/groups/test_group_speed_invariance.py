"""The benchmark scene (bench/bench_groups.py) gives the mesh it gave before the speed work.

The group code was optimised without changing any result; this pins the benchmark's mesh
(vertices rounded to 1e-6 mm, faces, owners, edge sources, shells and their volumes) by a
hash taken before the optimisation. No timing here: timings are in the benchmark only.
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
    "sha256": "7a11e173e5dfdc2672e95d38028b7a4cdc8b177f6ad3fcda129d79059c8e3d84",
}


def signature(mesh):
    V = np.round(mesh.vertices, 6) + 0.0  # + 0.0: no negative zeros
    data = {
        "vertices": [[repr(float(x)) for x in v] for v in V.tolist()],
        "faces": [list(map(int, f)) for f in mesh.faces],
        "owners": list(mesh.owners),
        "sources": [list(s) for s in mesh.edge_sources],
        "box": list(map(int, mesh.box_faces)),
        "empty": list(mesh.empty),
        "shells": [[sorted(int(f) for f in s.faces), bool(s.closed),
                    None if s.volume is None else round(float(s.volume), -3)] for s in mesh.shells],
    }
    return len(mesh.faces), hashlib.sha256(json.dumps(data).encode()).hexdigest()


def bench_mesh():
    plain, groups = bench_groups.scene()
    return bound(Group("house", tuple(plain) + tuple(groups)))


def test_benchmark_mesh_is_unchanged():
    faces, digest = signature(bench_mesh())
    assert faces == EXPECTED["faces"]
    assert digest == EXPECTED["sha256"]
