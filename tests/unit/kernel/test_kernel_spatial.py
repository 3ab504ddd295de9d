"""The grid neighbour searches of spatial.py against brute force.

neighbours(points, radius, query) returns every ordered pair (q, j) within radius for the
queried q; pairs_within(points, radius) every unordered pair, visiting each pair of
neighbouring cells once. Both are checked on clustered, spread and lattice points (points
exactly on cell walls and at exactly the radius), and on points far from the origin.
"""

import numpy as np
import pytest

from FacetonWorkbench.bounding.spatial import neighbours, pairs_within


def _brute(points, radius):
    d = np.linalg.norm(points[:, None, :] - points[None, :, :], axis=2)
    a, b = np.nonzero(np.triu(d <= radius, k=1))
    return {(int(x), int(y)) for x, y in zip(a, b)}


def _unordered(a, b):
    return {(min(int(x), int(y)), max(int(x), int(y))) for x, y in zip(a, b)}


def _scenes():
    r = np.random.default_rng(3)
    yield r.uniform(-5000, 5000, size=(400, 3)), 900.0
    yield np.concatenate([r.normal(c, 300, size=(80, 3)) for c in ((0, 0, 0), (2000, 0, 0), (0, 3000, 500))]), 400.0
    g = np.arange(6) * 1000.0  # a lattice: points on cell walls, neighbours at exactly the radius
    yield np.array([(x, y, z) for x in g for y in g for z in g[:3]]), 1000.0
    yield r.uniform(-50, 50, size=(300, 3)) + 1e7, 20.0


@pytest.mark.parametrize("k", range(4))
def test_pairs_within_is_every_pair_once(k):
    points, radius = list(_scenes())[k]
    expect = _brute(points, radius)
    a, b = pairs_within(points, radius)
    got = _unordered(a, b)
    assert got == expect and len(expect) > 0
    assert not np.any(a == b)


@pytest.mark.parametrize("k", range(4))
def test_neighbours_of_a_query(k):
    points, radius = list(_scenes())[k]
    expect = _brute(points, radius)
    query = np.arange(0, len(points), 3)
    qi, qj = neighbours(points, radius, query)
    assert set(qi.tolist()) <= set(query.tolist())
    want = {p for p in expect if p[0] in set(query.tolist()) or p[1] in set(query.tolist())}
    assert _unordered(qi, qj) == want


def _fusion_points(r, n, radius):
    """n points in clumps of coincident-ish vertices (within, at and beyond ``radius``)."""
    base = r.uniform(-3000, 3000, size=(max(1, n // 3), 3))
    pts = base[r.integers(0, len(base), size=n)]
    return pts + r.choice([0.0, 0.3, 1.0, 1.7], size=(n, 1)) * radius * r.normal(size=(n, 3)) / np.sqrt(3)


@pytest.mark.parametrize("n", [2, 5, 20, 64, 65, 200])
def test_close_pairs_every_pair_by_either_path(n, monkeypatch):
    # up to CLOSE_ALL_PAIRS points every pair is tested, above them the cells are searched;
    # both must give the brute-force pairs, so the clusters (vertex fusion) are the same
    from FacetonWorkbench.bounding import spatial
    r = np.random.default_rng(n)
    radius = 0.01
    for _ in range(20):
        points = _fusion_points(r, n, radius)
        expect = _brute(points, radius)
        got = _unordered(*spatial.close_pairs(points, radius))
        monkeypatch.setattr(spatial, "CLOSE_ALL_PAIRS", 0)  # the cell search, whatever n
        grid = _unordered(*spatial.close_pairs(points, radius))
        labels = spatial.clusters(points, radius)
        monkeypatch.undo()
        assert got == expect == grid
        assert np.array_equal(spatial.clusters(points, radius), labels)
