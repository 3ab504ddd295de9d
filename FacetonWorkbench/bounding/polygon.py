"""Convex polygons in 3D: the scalar operations of the kernel's sequential loop.

A polygon is a list of vertices (3-tuples of floats), wound counter-clockwise about its
faceton's normal, with one label per edge (edge k runs from vertex k to vertex k+1). A
label says what bounds the edge: a faceton index (>= 0), :data:`BOX` or :data:`GROUND`.

These functions work on plain Python floats: the polygons are small (3 to ~12 vertices)
and per-call numpy overhead would dominate. The batched, vectorised counterparts that
screen whole blocks of pairs live in :mod:`.kernel`.
"""

from __future__ import annotations

import math

BOX = -1
GROUND = -2


def signed(poly, nx, ny, nz, d, side=1.0):
    # (vertices unpacked, not indexed: twice as fast in CPython; 1.0 * x is x, bit for bit)
    if side == 1.0:
        return [x * nx + y * ny + z * nz - d for x, y, z in poly]
    return [side * (x * nx + y * ny + z * nz - d) for x, y, z in poly]


def chord(poly, s, ux, uy, uz, eps):
    """Interval (t0, t1) of the polygon's intersection with the plane whose signed vertex
    distances are ``s``, measured along ``u``; None when they do not meet.

    The polygon is closed: a vertex within ``eps`` of the plane belongs to the chord, so a
    polygon that only touches the line along an edge has that edge as its chord.
    """
    if min(s) > eps or max(s) < -eps:
        return None  # wholly on one side (the common miss, decided without the loop)
    t0 = math.inf
    t1 = -math.inf
    m = len(poly)
    for k in range(m):
        a = poly[k]
        sa = s[k]
        if -eps <= sa <= eps:
            t = a[0] * ux + a[1] * uy + a[2] * uz
            if t < t0:
                t0 = t
            if t > t1:
                t1 = t
            continue
        sb = s[k + 1 - m]
        if (sa > eps and sb < -eps) or (sa < -eps and sb > eps):
            b = poly[k + 1 - m]
            w = sa / (sa - sb)
            t = ((a[0] + (b[0] - a[0]) * w) * ux + (a[1] + (b[1] - a[1]) * w) * uy
                 + (a[2] + (b[2] - a[2]) * w) * uz)
            if t < t0:
                t0 = t
            if t > t1:
                t1 = t
    if t0 > t1:
        return None
    return t0, t1


def section(poly, labels, s, new_label, ux, uy, uz, eps, merge):
    """:func:`chord` and, in the common case, :func:`clip`, in one walk round the polygon,
    for the kernel's loop, which clips a polygon right after finding its chord.

    Returns None where :func:`chord` does, else ``(t0, t1, cut)``: ``cut`` is
    ``clip(poly, labels, s, new_label, eps, merge)``, or None where the caller has to
    call :func:`clip`: a polygon of :data:`LONG` or more vertices (clipped by slicing),
    or a clip that may fuse vertices. The chord's crossing points are the clip's new
    vertices, computed once: the same products in the same order, so the same bits.

    The clip is decided here when two edges are crossed and no vertex lies on the plane:
    one run of vertices is dropped between the two crossing points, and the clip's new
    neighbours are each crossing point with the kept end of its edge, at least that
    end's distance ``s`` from the plane apart (``s``: signed distances to a plane with a
    unit normal), and the two crossing points, at least the chord's length (along the
    unit ``u``) apart. When all of these exceed ``2 * merge`` (a margin of ``merge``, far
    above the rounding of the points), :func:`clip` fuses nothing (:func:`_fuse_new`)
    and returns the vertices and labels of the walk as they are.
    """
    if min(s) > eps or max(s) < -eps:
        return None  # wholly on one side (the common miss, decided without the loop)
    m = len(poly)
    if m >= LONG:
        c = chord(poly, s, ux, uy, uz, eps)
        return None if c is None else (c[0], c[1], None)
    t0 = math.inf
    t1 = -math.inf
    out = []
    lab = []
    crossed = 0
    near = math.inf  # the least s of the kept ends of the crossed edges
    for k in range(m):
        a = poly[k]
        sa = s[k]
        sb = s[k + 1 - m]
        # (_clip_loop's tests regrouped by the side of the vertex)
        if sa > eps:
            out.append(a)
            lab.append(labels[k])
            if sb >= -eps:
                continue
            xlab = new_label
            if sa < near:
                near = sa
        elif sa >= -eps:  # on the plane: kept, and a point of the chord
            near = -math.inf  # (not the case decided here)
            out.append(a)
            lab.append(labels[k] if sb >= -eps else new_label)
            t = a[0] * ux + a[1] * uy + a[2] * uz
            if t < t0:
                t0 = t
            if t > t1:
                t1 = t
            continue
        else:  # dropped
            if sb <= eps:
                continue
            xlab = labels[k]
            if sb < near:
                near = sb
        # the edge crosses the plane: its crossing point is kept, and is on the chord
        crossed += 1
        b = poly[k + 1 - m]
        w = sa / (sa - sb)
        x = (a[0] + (b[0] - a[0]) * w, a[1] + (b[1] - a[1]) * w, a[2] + (b[2] - a[2]) * w)
        t = x[0] * ux + x[1] * uy + x[2] * uz
        if t < t0:
            t0 = t
        if t > t1:
            t1 = t
        out.append(x)
        lab.append(xlab)
    if t0 > t1:
        return None
    if crossed == 2 and min(near, t1 - t0) > 2.0 * merge:
        return t0, t1, (out, lab)
    return t0, t1, None


def clip(poly, labels, s, new_label, eps, merge):
    """Keep the part where ``s >= -eps`` (Sutherland-Hodgman); the new edge gets ``new_label``.

    Consecutive vertices closer than ``merge`` are fused. Returns (poly, labels); a result
    with fewer than three vertices means the polygon vanished.

    The polygons the kernel keeps have no two consecutive vertices closer than ``merge``,
    so only the places where the clip made new neighbours (around a crossing point, or
    across dropped vertices) are checked; :func:`dedupe` runs only when one of them is
    too close. That keeps a clip of a long polygon (a tower's roof) at one pass, and a
    long polygon losing one run of vertices is clipped by slicing (:func:`_clip_run`).
    """
    if len(poly) >= LONG:
        res = _clip_run(poly, labels, s, new_label, eps, merge)
        if res is not None:
            return res
    return _clip_loop(poly, labels, s, new_label, eps, merge)


def _clip_loop(poly, labels, s, new_label, eps, merge):
    """:func:`clip`, vertex by vertex (every case)."""
    m = len(poly)
    out = []
    lab = []
    new = []  # k: out[k] and its successor became neighbours here
    for k in range(m):
        a = poly[k]
        sa = s[k]
        sb = s[k + 1 - m]
        if sa >= -eps:
            out.append(a)
            if sb >= -eps or sa > eps:
                lab.append(labels[k])
            else:
                lab.append(new_label)
        else:
            new.append(len(out) - 1)  # a dropped vertex: its neighbours meet
        if (sa > eps and sb < -eps) or (sa < -eps and sb > eps):
            b = poly[k + 1 - m]
            w = sa / (sa - sb)
            new.append(len(out) - 1)
            new.append(len(out))
            out.append((a[0] + (b[0] - a[0]) * w, a[1] + (b[1] - a[1]) * w,
                        a[2] + (b[2] - a[2]) * w))
            lab.append(new_label if sa > eps else labels[k])
    n = len(out)
    if n < 2:
        return out, lab
    return _fuse_new(out, lab, new, merge)


def _fuse_new(out, lab, new, merge):
    """(out, lab), through :func:`dedupe` when a vertex ``out[k]``, k in ``new`` (modulo
    the length), and its successor, neighbours the clip made, are closer than ``merge``.
    (``new`` repeats entries, one per dropped vertex: each is tested once.)"""
    n = len(out)
    m2 = merge * merge
    for k in set(new):
        a = out[k % n]
        b = out[(k + 1) % n]
        dx = a[0] - b[0]
        dy = a[1] - b[1]
        dz = a[2] - b[2]
        if dx * dx + dy * dy + dz * dz <= m2:
            return dedupe(out, lab, merge)
    return out, lab


#: polygons with at least this many vertices are clipped by slicing (below)
LONG = 12


def _crossing(a, b, sa, sb):
    w = sa / (sa - sb)
    return (a[0] + (b[0] - a[0]) * w, a[1] + (b[1] - a[1]) * w, a[2] + (b[2] - a[2]) * w)


def _clip_run(poly, labels, s, new_label, eps, merge):
    """:func:`clip` of a long polygon in the common case, by slicing: the vertices to drop
    (``s < -eps``) are one cyclic run whose two neighbours are beyond ``eps`` on the kept
    side. Gives exactly the vertices, labels and order of the vertex loop; None when the
    case is not that one (the loop decides)."""
    m = len(poly)
    neg = [k for k in range(m) if s[k] < -eps]
    cnt = len(neg)
    if not cnt or cnt == m:
        return None
    if neg[-1] - neg[0] == cnt - 1:  # one run a..b inside the list
        a, b = neg[0], neg[-1]
        wrap = False
    else:  # the run wraps round the end: b + 1 .. a - 1 is kept
        k = 0
        while neg[k + 1] == neg[k] + 1:
            k += 1
        b, a = neg[k], neg[k + 1]
        if m - a + b + 1 != cnt:
            return None  # not one run
        wrap = True
    before, after = (a - 1) % m, (b + 1) % m
    if not (s[before] > eps and s[after] > eps):
        return None
    x1 = _crossing(poly[before], poly[a], s[before], s[a])
    x2 = _crossing(poly[b], poly[after], s[b], s[after])
    if wrap or a == 0:
        stop = a if wrap else m
        out = [x2] + poly[b + 1:stop] + [x1]
        lab = [labels[b]] + labels[b + 1:stop] + [new_label]
        i = len(out) - 1
    elif b == m - 1:
        out = poly[:a] + [x1, x2]
        lab = labels[:a] + [new_label, labels[b]]
        i = a
    else:
        out = poly[:a] + [x1, x2] + poly[b + 1:]
        lab = labels[:a] + [new_label, labels[b]] + labels[b + 1:]
        i = a
    # the new neighbours: (before, x1), (x1, x2), (x2, after), with x1 at out[i]
    return _fuse_new(out, lab, (i - 1, i, i + 1), merge)


def dedupe(poly, labels, merge):
    """Fuse consecutive vertices closer than ``merge``; the zero-length edge's label goes."""
    m2 = merge * merge
    k = 0
    while len(poly) > 1 and k < len(poly):
        a = poly[k]
        j = (k + 1) % len(poly)
        b = poly[j]
        dx = a[0] - b[0]
        dy = a[1] - b[1]
        dz = a[2] - b[2]
        if dx * dx + dy * dy + dz * dz <= m2:
            labels[k] = labels[j]
            del poly[j]
            del labels[j]
            if j < k:
                k -= 1
        else:
            k += 1
    return poly, labels


def area(poly, nx, ny, nz):
    """Area of a planar polygon with normal n (Newell)."""
    sx = sy = sz = 0.0
    m = len(poly)
    for k in range(m):
        a = poly[k]
        b = poly[k + 1 - m]
        sx += a[1] * b[2] - a[2] * b[1]
        sy += a[2] * b[0] - a[0] * b[2]
        sz += a[0] * b[1] - a[1] * b[0]
    return 0.5 * (sx * nx + sy * ny + sz * nz)


def radius(poly, p):
    """Largest distance from ``p`` to a vertex: the polygon lies in the ball of this radius."""
    best = 0.0
    px, py, pz = p
    for x, y, z in poly:
        dx = x - px
        dy = y - py
        dz = z - pz
        r = dx * dx + dy * dy + dz * dz
        if r > best:
            best = r
    return math.sqrt(best)


def overlap_area(a, b, n, eps, merge):
    """Area of the intersection of two coplanar convex polygons (both wound about ``n``)."""
    nx, ny, nz = n
    poly = list(a)
    lab = [0] * len(poly)
    m = len(b)
    for k in range(m):
        p = b[k]
        q = b[k + 1 - m]
        # inward normal of edge p->q for a polygon wound counter-clockwise about n: n x (q - p)
        ex, ey, ez = q[0] - p[0], q[1] - p[1], q[2] - p[2]
        wx, wy, wz = ny * ez - nz * ey, nz * ex - nx * ez, nx * ey - ny * ex
        ln = math.sqrt(wx * wx + wy * wy + wz * wz)
        if ln == 0.0:
            continue
        wx, wy, wz = wx / ln, wy / ln, wz / ln
        s = signed(poly, wx, wy, wz, wx * p[0] + wy * p[1] + wz * p[2])
        poly, lab = clip(poly, lab, s, 0, eps, merge)
        if len(poly) < 3:
            return 0.0
    return area(poly, nx, ny, nz)
