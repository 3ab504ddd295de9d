"""Initial polygons: each plane clipped to the region (scene box and ground).

The kernel computes them in closed form (plane against the region's twelve edges). The
oracle here is the direct construction: a square far larger than the box, lying in the
plane, clipped by the region's six planes one after the other (Sutherland-Hodgman, in
pure Python). Both must give the same polygon, up to where its vertex loop starts, with
the same edge labels (box or ground) and the same winding.
"""

import math
import random

import numpy as np
import pytest

from FacetonWorkbench.bounding import Faceton
from FacetonWorkbench.bounding import kernel as K
from FacetonWorkbench.bounding import polygon as P


def oracle(setup, i):
    n = setup.N[i]
    e1, e2 = K._basis(setup.N[i:i + 1])
    e1, e2 = e1[0], e2[0]
    c = setup.P[i]
    h = 4 * setup.scale
    poly = [tuple(c + h * a * e1 + h * b * e2) for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
    labs = [P.BOX] * 4
    lo, hi = setup.box_lo, setup.box_hi
    planes = [((1, 0, 0), lo[0], P.BOX), ((-1, 0, 0), -hi[0], P.BOX),
              ((0, 1, 0), lo[1], P.BOX), ((0, -1, 0), -hi[1], P.BOX),
              ((0, 0, -1), -hi[2], P.BOX)]
    if setup.ground >= lo[2]:
        planes.append(((0, 0, 1), setup.ground, P.GROUND))
    else:
        planes.append(((0, 0, 1), lo[2], P.BOX))
    for (nx, ny, nz), d, label in planes:
        s = P.signed(poly, nx, ny, nz, d)
        poly, labs = P.clip(poly, labs, s, label, setup.eps, setup.merge)
        if len(poly) < 3:
            return [], []
    assert P.area(poly, *n) > 0  # wound counter-clockwise about the normal
    return poly, labs


def same_loop(a, la, b, lb, tol):
    if len(a) != len(b):
        return False
    if not a:
        return True
    for r in range(len(a)):
        if all(math.dist(a[(k + r) % len(a)], b[k]) <= tol for k in range(len(b))) \
                and [la[(k + r) % len(a)] for k in range(len(a))] == list(lb):
            return True
    return False


def check(facetons, ground=0.0, margin=None):
    setup = K.Setup(K.validate(facetons), ground, margin)
    polys, labels = K.initial_polygons(setup)
    for i, f in enumerate(facetons):
        want, want_labs = oracle(setup, i)
        assert same_loop(polys[i], labels[i], want, want_labs, 1e-6 * setup.scale), \
            (f, polys[i], labels[i], want, want_labs)
    return polys, labels


def random_facetons(rng, n):
    out = []
    for k in range(n):
        if rng.random() < 0.3:
            normal = [0.0, 0.0, 0.0]
            normal[rng.randrange(3)] = rng.choice((-1.0, 1.0))
        else:
            normal = [rng.gauss(0, 1) for _ in range(3)]
        out.append(Faceton(f"f{k}", tuple(rng.gauss(0, 1000) for _ in range(3)), tuple(normal)))
    return out


@pytest.mark.parametrize("seed", range(40))
def test_random_planes_match_the_clipped_square(seed):
    rng = random.Random(seed)
    check(random_facetons(rng, rng.randrange(1, 9)), ground=rng.choice((0.0, -3000.0, 400.0)))


# box [-10, 110] x [-10, 110] x [0, 120] (points (0, 0, 10), (100, 100, 110), margin 10);
# every point below lies inside the points' bounding box, so the box stays the same
BASE = [Faceton("a", (0, 0, 10), (0, 0, 1)), Faceton("b", (100, 100, 110), (0, 0, 1))]
DEGENERATE = [
    Faceton("corner", (10, 10, 40), (1, 1, -1)),           # through the corner (-10, -10, 0)
    Faceton("edge", (50, 50, 50), (1, -1, 0)),             # contains two vertical box edges
    Faceton("floor", (5, 5, 10), (0, 0, 1)),               # on the ground when it is at 10
    Faceton("floor_down", (5, 5, 10), (0, 0, -1)),
    Faceton("tilted", (50, 50, 60), (0, 2.4e-7, 1)),       # nearly horizontal
    Faceton("slanted", (100, 100, 100), (1, 1, 1)),        # a hexagon-like cut of the box
]


@pytest.mark.parametrize("ground", [0.0, -10.0, 10.0, 60.0])
def test_degenerate_planes_match_the_clipped_square(ground):
    polys, labels = check(BASE + DEGENERATE, ground=ground, margin=10.0)
    names = [f.name for f in BASE + DEGENERATE]
    if ground == 10.0:
        for name in ("floor", "floor_down"):  # a floor on the ground keeps its box edges
            k = names.index(name)
            assert len(polys[k]) == 4 and set(labels[k]) == {P.BOX}, (name, labels[k])
    if ground >= 0.0:
        assert P.GROUND in labels[names.index("edge")]
    corner = polys[names.index("corner")]
    assert sum(math.dist(v, (-10, -10, 0)) < 1e-9 for v in corner) == (1 if ground <= 0 else 0)


def test_ground_above_the_box_leaves_nothing():
    polys, _ = check(BASE, ground=500.0, margin=10.0)
    assert polys == [[], []]


def test_nearly_parallel_normals_do_not_overflow():
    with np.errstate(over="raise", divide="raise", invalid="raise"):
        check([Faceton("x", (0, 0, 0), (1, 0, 0)),
               Faceton("y", (0, 0, 0), (0, 1, 2.8e-306))])
