"""The clip of a long polygon by slicing (polygon._clip_run) against the vertex loop.

A polygon of LONG or more vertices that loses one run of vertices, with both neighbours of
the run clearly on the kept side, is clipped by slicing; every other case goes to the
vertex loop. Both must give the same vertices (bit for bit), labels and order, including
where the run wraps round the end of the list, starts at vertex 0 or ends at the last one,
and when a crossing point falls within the merge tolerance of a vertex (fused).
"""

import math
import random

from FacetonWorkbench.bounding import polygon as P

EPS, MERGE = 1e-6, 1e-4


def _polygon(r, m):
    """A convex polygon of m vertices in a tilted plane, wound by angle, jittered radii."""
    c = math.cos(r.uniform(0, 1)), math.sin(r.uniform(0, 1))
    angles = sorted(r.uniform(0, 2 * math.pi) for _ in range(m))
    pts = []
    for a in angles:
        x, y = 1000 * math.cos(a), 1000 * math.sin(a)
        pts.append((x, y * c[0], y * c[1] + 50.0))
    return pts


def _cases(seed, n):
    r = random.Random(seed)
    for _ in range(n):
        m = r.randint(P.LONG, 80)
        poly = _polygon(r, m)
        labs = [r.randint(-2, 40) for _ in range(m)]
        kind = r.random()
        if kind < 0.6:  # a random plane cutting off a cap
            a = r.uniform(0, 2 * math.pi)
            n = (math.cos(a), math.sin(a) * 0.6, math.sin(a) * 0.8)
            d = r.uniform(-900, 900)
        elif kind < 0.8:  # a plane through a vertex (exactly on it: the loop's case)
            v = poly[r.randrange(m)]
            a = r.uniform(0, 2 * math.pi)
            n = (math.cos(a), math.sin(a), 0.0)
            d = v[0] * n[0] + v[1] * n[1] + v[2] * n[2]
        else:  # a plane a hair off a vertex: the crossing fuses with it
            v = poly[r.randrange(m)]
            a = r.uniform(0, 2 * math.pi)
            n = (math.cos(a), math.sin(a), 0.0)
            d = v[0] * n[0] + v[1] * n[1] + v[2] * n[2] + r.choice((-1, 1)) * r.uniform(2, 50) * EPS
        yield poly, labs, P.signed(poly, *n, d)


def test_slicing_gives_what_the_loop_gives():
    sliced = 0
    for poly, labs, s in _cases(1, 3000):
        if min(s) >= -EPS:
            continue  # nothing to clip (the kernel does not call clip then)
        fast = P._clip_run(list(poly), list(labs), s, 99, EPS, MERGE)
        loop = P._clip_loop(list(poly), list(labs), s, 99, EPS, MERGE)
        if fast is not None:
            sliced += 1
            assert fast == loop
        assert P.clip(list(poly), list(labs), s, 99, EPS, MERGE) == loop
    assert sliced > 1000  # the slicing path was really taken


def test_slicing_covers_wrapped_and_end_runs():
    """Runs that wrap round the end, start at 0 or end at the last vertex."""
    m = 20
    poly = [(math.cos(2 * math.pi * k / m), math.sin(2 * math.pi * k / m), 0.0) for k in range(m)]
    labs = list(range(m))
    seen = set()
    for k in range(m):
        a = 2 * math.pi * (k + 0.3) / m  # the cut's normal points at vertex k (and a bit on)
        n = (-math.cos(a), -math.sin(a), 0.0)
        s = P.signed(poly, *n, -0.8)  # drops the vertices near direction a
        fast = P._clip_run(list(poly), list(labs), s, 99, EPS, MERGE)
        assert fast is not None
        assert fast == P._clip_loop(list(poly), list(labs), s, 99, EPS, MERGE)
        neg = [i for i in range(m) if s[i] < -EPS]
        seen.add("wrap" if (0 in neg and m - 1 in neg) else
                 "start" if 0 in neg else "end" if m - 1 in neg else "middle")
    assert seen == {"wrap", "start", "end", "middle"}


def test_short_polygons_use_the_loop():
    poly = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (1.0, 1.0, 0.0), (0.0, 1.0, 0.0)]
    s = P.signed(poly, -1.0, 0.0, 0.0, -0.5)
    out, lab = P.clip(poly, [1, 2, 3, 4], s, 9, EPS, MERGE)
    assert out == [(0.0, 0.0, 0.0), (0.5, 0.0, 0.0), (0.5, 1.0, 0.0), (0.0, 1.0, 0.0)]
    assert lab == [1, 9, 3, 4]


def _short_cases(seed, n):
    """Short polygons (the kernel's list loop clips them with polygon.section) against
    planes that cut a cap, pass through a vertex, or pass a few eps or about a merge
    tolerance off one (the crossing point is then fused with it, or only just not)."""
    r = random.Random(seed)
    for _ in range(n):
        m = r.randint(3, P.LONG - 1)
        poly = _polygon(r, m)
        labs = [r.randint(-2, 40) for _ in range(m)]
        a = r.uniform(0, 2 * math.pi)
        n = (math.cos(a), math.sin(a) * 0.6, math.sin(a) * 0.8)
        v = poly[r.randrange(m)]
        on = v[0] * n[0] + v[1] * n[1] + v[2] * n[2]
        kind = r.random()
        if kind < 0.4:
            d = r.uniform(-900, 900)
        elif kind < 0.55:
            d = on
        elif kind < 0.75:
            d = on + r.choice((-1, 1)) * r.uniform(2, 50) * EPS
        else:
            d = on + r.choice((-1, 1)) * r.uniform(0.5, 4) * MERGE
        b = r.uniform(0, 2 * math.pi)
        u = (-math.sin(a) * math.cos(b), math.cos(a) * math.cos(b) * 0.6, math.sin(b))
        ln = math.sqrt(u[0] ** 2 + u[1] ** 2 + u[2] ** 2)
        yield poly, labs, P.signed(poly, *n, d), tuple(c / ln for c in u)


def test_section_gives_chord_and_clip():
    """polygon.section is polygon.chord and, where it decides the clip, polygon.clip, bit
    for bit; it leaves the clips that fuse vertices (and some that do not) to clip."""
    decided = left = fused = 0
    for poly, labs, s, u in _short_cases(2, 4000):
        got = P.section(list(poly), list(labs), s, 99, *u, EPS, MERGE)
        chord = P.chord(poly, s, *u, EPS)
        if chord is None:
            assert got is None
            continue
        assert got[:2] == chord
        if min(s) >= -EPS:
            continue  # nothing to clip (the kernel does not clip then)
        clipped = P.clip(list(poly), list(labs), s, 99, EPS, MERGE)
        if got[2] is not None:
            decided += 1
            assert got[2] == clipped
        else:
            left += 1
            kept = [v for v, x in zip(poly, s) if x >= -EPS]
            crossings = sum((a > EPS and b < -EPS) or (a < -EPS and b > EPS)
                            for a, b in zip(s, s[1:] + s[:1]))
            fused += len(clipped[0]) < len(kept) + crossings
    assert decided > 1000 and left > 500 and fused > 200
