"""End-to-end recompute of a faceton model (kernel + B-rep), against the obvious OCC approach.

For N facetons tangent to a sphere (a convex polytope; every faceton owns one face) this
measures, under FreeCAD (Debian's /usr/bin/python3 importing FreeCAD, as bin/faceton does):

* ``recompute``: ``doc.recompute()`` after moving one faceton of an N-faceton FacetonModel,
  split into the kernel (bounding), the shapes (Mesh -> Part shell) and FreeCAD's own
  overhead (the faceton's execute, property writes, the dependency graph);
* ``shapes api``: the same shell built through Part's Python API (Part.Edge/Wire/Face/Shell),
  the path the BREP writer replaces;
* ``generalFuse``: the naive approach of the paper's figure 7b done with OCC: one square plane
  patch per faceton, large enough to cross the whole polytope, ``Shape.generalFuse`` of all
  patches, the piece of each patch that holds its faceton point kept, and a shell sewn
  from them.

Run: ``/usr/bin/python3 bench/bench_recompute.py [--repeat R] [--sizes 10,50,200]``.
Prints a table and the ratios; asserts nothing (timing is not a test).
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))

from FacetonWorkbench.cli import import_freecad  # noqa: E402

FreeCAD = import_freecad()
import Part  # noqa: E402

from FacetonWorkbench import make, shapes  # noqa: E402
from FacetonWorkbench.bounding import Faceton, bound  # noqa: E402

R = 5000.0  # sphere radius, mm


def sphere_facetons(n: int):
    """n facetons tangent to a sphere (Fibonacci lattice), with the ground far below."""
    out = []
    golden = math.pi * (3.0 - math.sqrt(5.0))
    for i in range(n):
        z = 1.0 - 2.0 * (i + 0.5) / n
        r = math.sqrt(max(0.0, 1.0 - z * z))
        a = golden * i
        nrm = (r * math.cos(a), r * math.sin(a), z)
        out.append(Faceton(f"F{i}", tuple(R * c for c in nrm), nrm))
    return out


def best(fn, repeat):
    times = []
    result = None
    for _ in range(repeat):
        t = time.perf_counter()
        result = fn()
        times.append(1000 * (time.perf_counter() - t))
    return min(times), statistics.median(times), result


def bench_recompute(facetons, repeat):
    doc = FreeCAD.newDocument("bench")
    try:
        model = make.make_model(doc=doc, ground=-10 * R)
        objs = [make.make_faceton(f.point, f.normal, parent=model, label=f.name) for f in facetons]
        doc.recompute()
        assert model.Closed, "benchmark polytope did not close"
        moved = objs[0]
        base = FreeCAD.Placement(moved.Placement)
        kernel, shape, total = [], [], []
        for k in range(repeat):
            eps = 1.0 if k % 2 == 0 else 0.0  # move the faceton 1 mm out and back
            moved.Placement = FreeCAD.Placement(base.Base + base.Rotation.multVec(
                FreeCAD.Vector(0, 0, eps)), base.Rotation)
            t = time.perf_counter()
            doc.recompute()
            total.append(1000 * (time.perf_counter() - t))
            kernel.append(model.Proxy.timings_ms["kernel"])
            shape.append(model.Proxy.timings_ms["shapes"])
        moved.Placement = base
        doc.recompute()
        i = min(range(repeat), key=lambda j: total[j])
        return {"total": total[i], "kernel": kernel[i], "shapes": shape[i],
                "faces": len(model.Shape.Faces), "volume": model.Volume}
    finally:
        FreeCAD.closeDocument(doc.Name)


def general_fuse(facetons):
    """The naive OCC approach: fuse big plane patches, keep the pieces holding the points."""
    size = 4.0 * R
    patches = []
    for f in facetons:
        n = FreeCAD.Vector(*f.normal)
        p = FreeCAD.Vector(*f.point)
        plane = Part.Plane(p, n)
        patches.append(plane.toShape(-size, size, -size, size))
    fused, _ = patches[0].generalFuse(patches[1:])
    keep = []
    for f in facetons:
        v = Part.Vertex(FreeCAD.Vector(*f.point))
        n = FreeCAD.Vector(*f.normal)
        for face in fused.Faces:
            if abs(face.Surface.Axis.dot(n)) > 1 - 1e-9 and face.distToShape(v)[0] < 1e-6:
                keep.append(face)
                break
    shell = Part.Shell(keep)
    shell.sewShape()
    return shell


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sizes", default="10,50,200")
    ap.add_argument("--fuse-sizes", default="10,40,50")
    ap.add_argument("--repeat", type=int, default=7)
    args = ap.parse_args()
    sizes = [int(s) for s in args.sizes.split(",")]
    fuse_sizes = [int(s) for s in args.fuse_sizes.split(",")]

    print(f"FreeCAD {'.'.join(FreeCAD.Version()[:3])}; convex polytopes, N facetons tangent "
          f"to a {R / 1000:.0f} m sphere; best of {args.repeat} runs, ms\n")
    print(f"{'N':>5} {'faces':>6} {'recompute':>10} {'kernel':>8} {'shapes':>8} {'FreeCAD':>8}"
          f"   {'kernel%':>7} {'shapes%':>7} {'other%':>7}   {'shapes api':>10} {'brep/api':>8}")
    ours = {}
    for n in sorted(set(sizes) | set(fuse_sizes)):
        fs = sphere_facetons(n)
        r = bench_recompute(fs, args.repeat)
        mesh = bound(fs, ground=-10 * R)
        api, _, _ = best(lambda: shapes.mesh_to_shape(mesh, "api"), max(3, args.repeat // 2))
        ours[n] = r
        other = max(r["total"] - r["kernel"] - r["shapes"], 0.0)
        if n in sizes:
            print(f"{n:>5} {r['faces']:>6} {r['total']:>10.2f} {r['kernel']:>8.2f} "
                  f"{r['shapes']:>8.2f} {other:>8.2f}   {100 * r['kernel'] / r['total']:>6.0f}% "
                  f"{100 * r['shapes'] / r['total']:>6.0f}% {100 * other / r['total']:>6.0f}%   "
                  f"{api:>10.2f} {api / max(r['shapes'], 1e-9):>7.1f}x")

    print(f"\n{'N':>5} {'generalFuse':>12} {'recompute':>10} {'speed-up':>9}   {'volume check':>12}")
    for n in fuse_sizes:
        fs = sphere_facetons(n)
        t, _, shell = best(lambda: general_fuse(fs), 1 if n > 20 else 3)
        vol = Part.Solid(shell).Volume if shell.isClosed() else float("nan")
        ratio = t / ours[n]["total"]
        rel = abs(abs(vol) - ours[n]["volume"]) / ours[n]["volume"]
        print(f"{n:>5} {t:>12.1f} {ours[n]['total']:>10.2f} {ratio:>8.0f}x   "
              f"{'same' if rel < 1e-9 else f'differs {rel:.1e}':>12}")


if __name__ == "__main__":
    main()
