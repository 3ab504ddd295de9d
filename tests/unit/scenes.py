"""Scene generators shared by the tests and the benchmarks (numpy only)."""

from __future__ import annotations

import numpy as np

from FacetonWorkbench.bounding import Faceton


def sphere_directions(n: int, seed: int = 0, jitter: float = 0.25) -> np.ndarray:
    """``n`` well-spread unit vectors: a Fibonacci sphere, rotated and jittered at random."""
    rng = np.random.default_rng(seed)
    k = np.arange(n) + 0.5
    z = 1 - 2 * k / n
    phi = np.pi * (1 + 5 ** 0.5) * k
    r = np.sqrt(1 - z * z)
    d = np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=1)
    d += rng.normal(scale=jitter * np.sqrt(4 / n), size=d.shape)
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    return d @ q.T


def tangent_polytope(n: int, radius: float = 5000.0, centre=(0.0, 0.0, 0.0), seed: int = 0):
    """Facetons on the tangent planes of a sphere, with points at the tangent points.

    The sphere floats above the ground (centre z defaults to 2 radii) so the ground does not cut.
    """
    c = np.array(centre, dtype=float)
    if centre == (0.0, 0.0, 0.0):
        c = np.array([0.0, 0.0, 2.0 * radius])
    d = sphere_directions(n, seed)
    pts = c + radius * d
    return [Faceton(f"T{i}", tuple(p), tuple(v)) for i, (p, v) in enumerate(zip(pts, d))], c


def box(name: str, lo, hi):
    """Six facetons at the centres of the faces of an axis-aligned box (outward normals)."""
    lo = np.asarray(lo, float)
    hi = np.asarray(hi, float)
    c = (lo + hi) / 2
    out = []
    for axis in range(3):
        for sign, val in ((-1, lo[axis]), (1, hi[axis])):
            p = c.copy()
            p[axis] = val
            n = np.zeros(3)
            n[axis] = sign
            out.append(Faceton(f"{name}{'xyz'[axis]}{'-+'[sign > 0]}", tuple(p), tuple(n)))
    return out


def room_block(nx: int, ny: int, floors: int, size=(4000.0, 5000.0, 3000.0), gap=1000.0):
    """A block of separate rooms (each a closed box of 6 facetons) on a grid, stacked.

    Rooms are separated by ``gap`` so each closes by itself: walls, floors and roofs.
    """
    out = []
    sx, sy, sz = size
    for i in range(nx):
        for j in range(ny):
            for k in range(floors):
                lo = (i * (sx + gap), j * (sy + gap), k * (sz + gap))
                hi = (lo[0] + sx, lo[1] + sy, lo[2] + sz)
                out.extend(box(f"r{i}_{j}_{k}", lo, hi))
    return out
