"""A PNG preview of a bounded mesh, rendered without any GUI (numpy + zlib only).

FreeCADCmd has no 3D view to take a screenshot of, so the headless main job renders the mesh
itself: an orthographic view from above a corner of the building, flat-shaded faces with a
z-buffer (roofs terracotta, walls warm white, unbounded faces pink), face outlines, open
edges in red, the faceton points as small discs, and the building's shadow on a ground grid
with 1 m squares. Rendered at twice the size and averaged down for smooth edges.
Pure numpy: this module imports neither FreeCAD nor Qt.
"""

from __future__ import annotations

import struct
import zlib
from typing import Iterable, Optional, Sequence, Tuple

import numpy as np

ROOF = np.array([176.0, 86.0, 62.0])
WALL = np.array([236.0, 229.0, 214.0])
UNDER = np.array([150.0, 150.0, 150.0])
UNBOUNDED = np.array([236.0, 168.0, 168.0])
OUTLINE = np.array([64.0, 58.0, 52.0])
OPEN = np.array([214.0, 30.0, 30.0])
FACETON = np.array([232.0, 180.0, 20.0])
GROUND = np.array([226.0, 228.0, 222.0])
GRID = np.array([206.0, 209.0, 201.0])
SHADOW = np.array([178.0, 182.0, 176.0])
SKY_TOP = np.array([196.0, 213.0, 230.0])
SKY_LOW = np.array([246.0, 247.0, 248.0])


def write_png(path: str, rgb: np.ndarray) -> None:
    """Write an (H, W, 3) uint8 array as an 8-bit RGB PNG."""
    h, w, _ = rgb.shape
    raw = np.zeros((h, 1 + 3 * w), dtype=np.uint8)
    raw[:, 1:] = rgb.reshape(h, 3 * w)

    def chunk(tag: bytes, data: bytes) -> bytes:
        return (struct.pack(">I", len(data)) + tag + data
                + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF))

    png = (b"\x89PNG\r\n\x1a\n"
           + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
           + chunk(b"IDAT", zlib.compress(raw.tobytes(), 6))
           + chunk(b"IEND", b""))
    with open(path, "wb") as fh:
        fh.write(png)


class _Camera:
    def __init__(self, points: np.ndarray, width: int, height: int, azimuth: float,
                 elevation: float, fill: float = 0.84):
        az, el = np.radians(azimuth), np.radians(elevation)
        self.eye = np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])
        forward = -self.eye
        right = np.cross(forward, [0.0, 0.0, 1.0])
        self.right = right / np.linalg.norm(right)
        self.up = np.cross(self.right, forward)
        xs, ys = points @ self.right, points @ self.up
        span = max((xs.max() - xs.min()) / width, (ys.max() - ys.min()) / height, 1e-9)
        self.scale = fill / span
        self.cx, self.cy = (xs.max() + xs.min()) / 2, (ys.max() + ys.min()) / 2
        self.w, self.h = width, height

    def project(self, p: np.ndarray) -> np.ndarray:
        """(N, 3) world -> (N, 3) pixel x, pixel y (down), depth (larger = nearer)."""
        x = (p @ self.right - self.cx) * self.scale + self.w / 2
        y = self.h / 2 - (p @ self.up - self.cy) * self.scale
        return np.stack([x, y, p @ self.eye], axis=1)


def _raster(img, zbuf, tri: np.ndarray, color: np.ndarray, depth_test: bool = True):
    """Fill one screen-space triangle (3, 3) into ``img`` with z-buffering."""
    h, w = zbuf.shape
    x0, x1 = int(max(np.floor(tri[:, 0].min()), 0)), int(min(np.ceil(tri[:, 0].max()), w - 1))
    y0, y1 = int(max(np.floor(tri[:, 1].min()), 0)), int(min(np.ceil(tri[:, 1].max()), h - 1))
    if x1 < x0 or y1 < y0:
        return
    (ax, ay, az), (bx, by, bz), (cx, cy, cz) = tri
    den = (by - cy) * (ax - cx) + (cx - bx) * (ay - cy)
    if abs(den) < 1e-12:
        return
    px, py = np.meshgrid(np.arange(x0, x1 + 1) + 0.5, np.arange(y0, y1 + 1) + 0.5)
    l1 = ((by - cy) * (px - cx) + (cx - bx) * (py - cy)) / den
    l2 = ((cy - ay) * (px - cx) + (ax - cx) * (py - cy)) / den
    l3 = 1.0 - l1 - l2
    inside = (l1 >= -1e-9) & (l2 >= -1e-9) & (l3 >= -1e-9)
    if not inside.any():
        return
    if depth_test:
        z = l1 * az + l2 * bz + l3 * cz
        sub_z = zbuf[y0:y1 + 1, x0:x1 + 1]
        mask = inside & (z > sub_z)
        sub_z[mask] = z[mask]
    else:
        mask = inside
    img[y0:y1 + 1, x0:x1 + 1][mask] = color


def _stroke(img, zbuf, a: np.ndarray, b: np.ndarray, color, radius: float, ztol: float):
    """A line from a to b (screen space with depth), hidden where the z-buffer is nearer
    (``zbuf`` None: drawn everywhere)."""
    h, w = img.shape[:2]
    n = int(max(np.hypot(*(b[:2] - a[:2])) * 2, 2))
    t = np.linspace(0.0, 1.0, n)[:, None]
    pts = a * (1 - t) + b * t
    r = int(np.ceil(radius))
    offs = [(dx, dy) for dx in range(-r, r + 1) for dy in range(-r, r + 1)
            if dx * dx + dy * dy <= radius * radius]
    for dx, dy in offs:
        x = np.floor(pts[:, 0]).astype(int) + dx
        y = np.floor(pts[:, 1]).astype(int) + dy
        ok = (x >= 0) & (x < w) & (y >= 0) & (y < h)
        x, y, z = x[ok], y[ok], pts[ok, 2]
        if zbuf is None:
            img[y, x] = color
            continue
        vis = z >= zbuf[y, x] - ztol
        img[y[vis], x[vis]] = color


def render(mesh, path: Optional[str] = None, size: Tuple[int, int] = (1200, 800),
           ground: float = 0.0, points: Optional[Iterable[Sequence[float]]] = None,
           azimuth: float = -58.0, elevation: float = 30.0, supersample: int = 2) -> np.ndarray:
    """Render ``mesh`` (a bounding Mesh); write a PNG to ``path`` if given; return the RGB."""
    width, height = size
    ss = supersample
    W, H = width * ss, height * ss
    verts = np.asarray(mesh.vertices, dtype=float)
    pts = np.array(list(points) if points is not None else [], dtype=float).reshape(-1, 3)
    geom = np.vstack([verts, pts]) if len(pts) else verts
    if not len(geom):
        geom = np.zeros((1, 3))
    light = np.array([-0.35, -0.55, 0.76])
    light /= np.linalg.norm(light)
    # the shadow: vertices projected onto the ground along the light (the ground covers it)
    t = (verts[:, 2] - ground) / light[2]
    shadow = verts - t[:, None] * light
    lo, hi = geom.min(axis=0), geom.max(axis=0)
    pad = max(float((hi - lo)[:2].max()) * 0.15, 1000.0)
    if len(shadow):
        lo = np.minimum(lo, shadow.min(axis=0))
        hi = np.maximum(hi, shadow.max(axis=0))
    g0 = np.array([lo[0] - pad, lo[1] - pad])
    g1 = np.array([hi[0] + pad, hi[1] + pad])
    ground_quad = np.array([[g0[0], g0[1], ground], [g1[0], g0[1], ground],
                            [g1[0], g1[1], ground], [g0[0], g1[1], ground]])
    cam = _Camera(np.vstack([geom, ground_quad]), W, H, azimuth, elevation)

    # sky
    grad = np.linspace(0.0, 1.0, H, dtype=np.float32)[:, None, None]
    img = np.empty((H, W, 3), dtype=np.float32)
    img[:] = (SKY_TOP * (1 - grad) + SKY_LOW * grad).astype(np.float32)
    zbuf = np.full((H, W), -np.inf, dtype=np.float32)

    # ground with a 1 m grid (grid lines drawn as thin strokes on the ground)
    gq = cam.project(ground_quad)
    for tri in (gq[[0, 1, 2]], gq[[0, 2, 3]]):
        _raster(img, zbuf, tri, GROUND, depth_test=False)
    step = 1000.0
    for x in np.arange(np.ceil(g0[0] / step) * step, g1[0], step):
        s = cam.project(np.array([[x, g0[1], ground], [x, g1[1], ground]]))
        _stroke(img, None, s[0], s[1], GRID, 0.6 * ss, 0.0)
    for y in np.arange(np.ceil(g0[1] / step) * step, g1[1], step):
        s = cam.project(np.array([[g0[0], y, ground], [g1[0], y, ground]]))
        _stroke(img, None, s[0], s[1], GRID, 0.6 * ss, 0.0)

    tris = mesh.triangles()
    face_of_tri = np.repeat(np.arange(len(mesh.faces)), [max(len(f) - 2, 0) for f in mesh.faces])

    # shadow: triangles projected onto the ground along the light
    if len(tris):
        sv = cam.project(shadow)
        mask = np.zeros((H, W, 1), dtype=np.float32)  # union of the shadow triangles
        for tri in tris:
            _raster(mask, zbuf, sv[tri], 1.0, depth_test=False)
        under = mask[..., 0] > 0
        img[under] = SHADOW

    # faces
    box = set(mesh.box_faces)
    sv = cam.project(verts) if len(verts) else np.zeros((0, 3))
    colors = []
    for fi in range(len(mesh.faces)):
        n = mesh.face_normal(fi)
        if n @ cam.eye < 0:  # two-sided: light the side we see
            n = -n
        base = UNBOUNDED if fi in box else ROOF if n[2] > 0.35 else UNDER if n[2] < -0.35 else WALL
        shade = 0.62 + 0.38 * max(float(n @ light), 0.0) + 0.08 * float(n @ cam.eye)
        colors.append(np.clip(base * shade, 0, 255))
    for tri, fi in zip(tris, face_of_tri):
        _raster(img, zbuf, sv[tri], colors[fi])

    # outlines, open edges, faceton points
    depth_span = float(np.ptp(sv[:, 2])) if len(sv) else 1.0
    ztol = 2e-3 * max(depth_span, 1.0)
    open_set = {tuple(e) for e in np.asarray(mesh.open_edges).tolist()}
    for (a, b) in mesh.edges:
        if (a, b) in open_set:
            continue
        _stroke(img, zbuf, sv[a], sv[b], OUTLINE, 0.75 * ss, ztol)
    for (a, b) in open_set:
        _stroke(img, zbuf, sv[a], sv[b], OPEN, 1.6 * ss, ztol)
    if len(pts):
        pp = cam.project(pts)
        r = 3.2 * ss
        for p in pp:
            _stroke(img, zbuf, p, p + np.array([0.01, 0, 0]), OUTLINE, r + ss, ztol * 4)
            _stroke(img, zbuf, p, p + np.array([0.01, 0, 0]), FACETON, r, ztol * 4)

    out = img.reshape(height, ss, width, ss, 3).mean(axis=(1, 3))
    rgb = np.clip(out + 0.5, 0, 255).astype(np.uint8)
    if path:
        write_png(path, rgb)
    return rgb
