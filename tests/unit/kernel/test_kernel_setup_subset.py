"""``Setup.subset`` gives, from a larger Setup's rows, the Setup a subset would get alone in
that region (used for the leaves of a group tree, bounded in one batch)."""

import random

import numpy as np

from FacetonWorkbench.bounding import Faceton
from FacetonWorkbench.bounding.kernel import Setup


def _facetons(r, n):
    out = []
    for k in range(n):
        p = tuple(r.choice([0.0, 250.0, r.uniform(-5e3, 5e3)]) for _ in range(3))
        nrm = tuple(r.choice([0.0, 1.0, -1.0, r.uniform(-1, 1)]) for _ in range(3))
        if sum(c * c for c in nrm) < 1e-3:
            nrm = (0.0, 0.0, 1.0)
        out.append(Faceton(f"f{r.randrange(10**6)}_{k}", p, nrm))
    return out


def test_subset_equals_a_setup_of_the_subset():
    r = random.Random(11)
    for _ in range(200):
        fs = _facetons(r, r.randint(1, 30))
        region = Setup(fs, 0.0, None)
        whole = Setup(fs, 0.0, None, region=region)
        lo = r.randrange(len(fs))
        hi = r.randint(lo + 1, len(fs))
        got, want = whole.subset(lo, hi), Setup(fs[lo:hi], 0.0, None, region=region)
        assert got.names == want.names and got.n == want.n and got.ground == want.ground
        for name in ("P", "N", "D", "box_lo", "box_hi", "rank"):
            a, b = getattr(got, name), getattr(want, name)
            assert a.dtype == b.dtype and a.tobytes() == b.tobytes(), name
        assert (got.scale, got.eps, got.merge, got.quantum) == (want.scale, want.eps, want.merge, want.quantum)


def test_subset_rank_orders_by_geometry_not_by_position():
    a = Faceton("a", (10.0, 0, 0), (1, 0, 0))
    b = Faceton("b", (0.0, 0, 0), (1, 0, 0))
    c = Faceton("c", (5.0, 0, 0), (1, 0, 0))
    s = Setup([a, b, c], 0.0, None)
    assert s.subset(0, 2).rank.tolist() == [1, 0]
    assert s.subset(0, 3).rank.tolist() == [2, 0, 1]
    assert np.array_equal(s.subset(1, 3).rank, [0, 1])
