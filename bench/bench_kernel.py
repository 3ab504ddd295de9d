#!/usr/bin/python3
"""Benchmark of the bounding kernel, with baselines side by side.

(a) convex tangent-plane polytopes, N = 10 ... 1000: the kernel against scipy's Qhull
    (HalfspaceIntersection + ConvexHull, the convex special case done in C), and against
    a naive port of section 5.1 (every pair in order, exact test and cut in Python, and
    the same mesh assembly);
(b) a generated block of rooms (walls, floors, roofs), same N, against the naive port;
(c) a city block of 10,000 facetons in a child process: time and peak memory;
(d) where the time goes: each stage of ``bound`` timed alone, and the loop's cost per cut.

"same mesh": the naive port's mesh equals the kernel's (yes: bit for bit; yes~: the same
faces and owners, vertices within 1e-7 of the scene size, from the vectorised clipping).

Run: /usr/bin/python3 bench/bench_kernel.py [--quick]
"""

import os
import resource
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path[:0] = [ROOT, os.path.join(ROOT, "tests", "unit")]

import numpy as np  # noqa: E402

from FacetonWorkbench.bounding import bound  # noqa: E402
from FacetonWorkbench.bounding import kernel  # noqa: E402
from FacetonWorkbench.bounding.assemble import assemble, assemble_arrays  # noqa: E402
from scenes import room_block, tangent_polytope  # noqa: E402


def best_of(fn, repeat):
    best = float("inf")
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return best


def naive(facetons):
    """Section 5.1 ported directly: sort all pairs, test and cut each one in order, then
    the same mesh assembly as the kernel's (so that the ratio compares the pair loops)."""
    setup = kernel.Setup(kernel.validate(facetons), 0.0, None)
    state = kernel.State(setup, *kernel.initial_polygons(setup))
    ii, jj, _ = kernel._all_pairs(setup)
    for i, j in zip(ii.tolist(), jj.tolist()):
        state.process(i, j)
    return assemble_arrays(setup, state.V, state.cnt, state.L)


def stages(facetons, repeat=20):
    """Best time of each stage of ``bound`` (times in s), run as kernel.bound_setup does."""
    fs = kernel.validate(facetons)
    out = {"setup": best_of(lambda: kernel.Setup(fs, 0.0, None), repeat)}
    setup = kernel.Setup(fs, 0.0, None)
    small = setup.n <= kernel.ALL_PAIRS_MAX
    init = kernel.initial_polygons if small else kernel.initial_arrays
    out["initial"] = best_of(lambda: init(setup), repeat)
    first = init(setup)
    result = {}

    def loop():
        st = {"screened": 0, "candidates": 0, "cuts": 0, "bands": 0, "rounds": 0}
        if small:
            state = kernel.ListState(setup, *first)
            state.run(*kernel._all_pairs(setup), st)
        else:
            state = kernel.State(setup, arrays=first)
            kernel._banded(state, st)
        result.update(state=state, cuts=st["cuts"])
    out["loop"] = best_of(loop, repeat)
    state = result["state"]
    if small:
        out["assembly"] = best_of(lambda: assemble(setup, state.polys, state.labels), repeat)
    else:
        out["assembly"] = best_of(lambda: assemble_arrays(setup, state.V, state.cnt, state.L),
                                  repeat)
    out["cuts"] = result["cuts"]
    return out


def qhull(facetons, centre):
    from scipy.spatial import ConvexHull, HalfspaceIntersection
    H = np.array([[*f.normal, -np.dot(f.normal, f.point)] for f in facetons])
    hs = HalfspaceIntersection(H, centre)
    return ConvexHull(hs.intersections)


def rooms(n):
    count = max(1, round(n / 6))
    nx = max(1, int(round(count ** (1 / 3) * 1.5)))
    floors = max(1, int(round(count ** (1 / 3) / 1.5)))
    ny = max(1, -(-count // (nx * floors)))
    return room_block(nx, ny, floors)


def city_child():
    facetons = room_block(20, 21, 4)  # 1680 rooms, 10080 facetons
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    t = time.perf_counter()
    st = {}
    mesh = bound(facetons, stats=st)
    dt = time.perf_counter() - t
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    closed = sum(1 for s in mesh.shells if s.closed)
    print(f"{len(facetons)} {dt * 1e3:.0f} {peak / 1024:.0f} {(peak - before) / 1024:.0f} "
          f"{closed} {len(mesh.shells)} {st['cuts']} {st['screened']}")


def same(a, b):
    """The naive port's mesh against the kernel's: the same faces and owners, vertices
    within the merge tolerance (bit for bit below the vectorised sizes)."""
    if list(a.faces) != list(b.faces) or list(a.owners) != list(b.owners):
        return "NO"
    if a.vertices.tobytes() == b.vertices.tobytes():
        return "yes"
    span = float(np.linalg.norm(b.vertices.max(axis=0) - b.vertices.min(axis=0)))
    return "yes~" if np.abs(a.vertices - b.vertices).max() <= 1e-7 * span else "NO"


def main():
    quick = "--quick" in sys.argv
    sizes = [10, 30, 100, 300] if quick else [10, 30, 100, 300, 1000]
    bound(tangent_polytope(20)[0])  # warm up imports and caches
    print("(a) convex tangent-plane polytopes")
    print(f"{'N':>6} {'kernel ms':>10} {'qhull ms':>9} {'kernel/qhull':>12} {'naive ms':>9} {'naive/kernel':>12}"
          f" {'same mesh':>9}")
    for n in sizes:
        fs, centre = tangent_polytope(n, seed=1)
        rep = 20 if n <= 100 else 5
        tk = best_of(lambda: bound(fs), rep)
        tq = best_of(lambda: qhull(fs, centre), rep)
        tn = best_of(lambda: naive(fs), 1 if n >= 300 else 3) if n <= 1000 else float("nan")
        print(f"{n:>6} {tk * 1e3:>10.2f} {tq * 1e3:>9.2f} {tk / tq:>11.1f}x {tn * 1e3:>9.1f} {tn / tk:>11.1f}x"
              f" {same(naive(fs), bound(fs)):>9}")
    print("(b) block of rooms (walls, floors, roofs; 6 facetons a room)")
    print(f"{'N':>6} {'kernel ms':>10} {'naive ms':>9} {'naive/kernel':>12} {'closed shells':>14} {'same mesh':>9}")
    for n in sizes:
        fs = rooms(n)
        rep = 20 if n <= 100 else 5
        tk = best_of(lambda: bound(fs), rep)
        tn = best_of(lambda: naive(fs), 1 if n >= 300 else 3)
        mesh = bound(fs)
        closed = sum(1 for s in mesh.shells if s.closed)
        print(f"{len(fs):>6} {tk * 1e3:>10.2f} {tn * 1e3:>9.1f} {tn / tk:>11.1f}x {closed:>7}/{len(mesh.shells)}"
              f" {same(naive(fs), mesh):>9}")
    if not quick:
        print("(c) city block, separate process")
        out = subprocess.run([sys.executable, __file__, "--city-child"], capture_output=True,
                             text=True, check=True).stdout.split()
        n, ms, peak, grown, closed, shells, cuts, screened = out
        print(f"  N={n}: {float(ms) / 1e3:.2f} s, peak RSS {peak} MiB ({grown} MiB for bounding), "
              f"{closed}/{shells} closed shells, {cuts} cuts, {screened} pairs screened "
              f"(all pairs would be {int(n) * (int(n) - 1) // 2})")

    print("(d) where the time goes (polytopes; best of 20 per stage)")
    print(f"{'N':>6} {'setup':>7} {'initial':>8} {'pairs+loop':>11} {'assembly':>9} {'cuts':>5} "
          f"{'loop us/cut':>11}")
    for n in (10, 30, 300):
        fs, _ = tangent_polytope(n, seed=1)
        st = stages(fs)
        print(f"{n:>6} " + " ".join(f"{st[k] * 1e3:>{w}.2f}" for k, w in
                                      (("setup", 7), ("initial", 8), ("loop", 11), ("assembly", 9)))
              + f" {st['cuts']:>5} {st['loop'] / st['cuts'] * 1e6:>11.1f}")


if __name__ == "__main__":
    if "--city-child" in sys.argv:
        city_child()
    else:
        main()
