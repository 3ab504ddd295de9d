"""Uniform-grid neighbour search in numpy (no scipy in the kernel).

The kernel needs two kinds of proximity query and neither justifies a dependency beyond
numpy: the faceton pairs within a distance band (pair generation), and the clusters of
vertices closer than the merge tolerance (mesh assembly). Both are answered by hashing
points into cubic cells of the query radius and comparing each point with the 27 cells
around it; everything is vectorised, memory is linear in the number of candidate pairs.
"""

from __future__ import annotations

import numpy as np

from .mesh import MinAt

_OFFSETS = np.array([(i, j, k) for i in (-1, 0, 1) for j in (-1, 0, 1) for k in (-1, 0, 1)],
                    dtype=np.int64)


#: the 13 neighbour cells "after" a cell (lexicographically): with the cell itself they
#: meet every pair of neighbouring cells once
_HALF = _OFFSETS[[tuple(o) > (0, 0, 0) for o in _OFFSETS.tolist()]]


def _cells(points: np.ndarray, size: float, origin: np.ndarray) -> np.ndarray:
    return np.floor((points - origin) / size).astype(np.int64)


def _keys(cells: np.ndarray) -> np.ndarray:
    # spatial hash of the cell (wrapping int64 arithmetic: numpy's integer array operations
    # wrap without a warning, so no np.errstate is needed); a collision only adds candidate
    # pairs, which the exact distance test removes, so any grid resolution works
    return (cells[:, 0] * np.int64(73856093)) ^ (cells[:, 1] * np.int64(19349663)) \
        ^ (cells[:, 2] * np.int64(83492791))


def _expand(lo: np.ndarray, hi: np.ndarray):
    """For ranges [lo, hi): (owner index of each element, element positions)."""
    counts = hi - lo
    total = int(counts.sum())
    if total == 0:
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    owner = np.repeat(np.arange(len(lo)), counts)
    starts = np.cumsum(counts) - counts
    pos = np.arange(total) - np.repeat(starts, counts) + np.repeat(lo, counts)
    return owner, pos


def _lowest(points: np.ndarray) -> np.ndarray:
    """``points.min(axis=0)``: the same minima (exact), reduced along the long axis of a
    transposed copy, several times quicker than across the short axis of (n, 3)."""
    return points.T.copy().min(axis=1)


def _grid(points: np.ndarray, size: float):
    """Cells of ``size`` (from the lowest point), and the points sorted by cell key:
    (cells, order, sorted keys)."""
    cells = _cells(points, size, _lowest(points))
    keys = _keys(cells)
    order = np.argsort(keys, kind="stable")
    return cells, order, keys[order]


def _within(points: np.ndarray, a: np.ndarray, b: np.ndarray, radius: float):
    """The candidate pairs (a, b) that are really within ``radius`` (and not a point
    with itself)."""
    d = points.take(a, 0) - points.take(b, 0)
    keep = (np.einsum("ij,ij->i", d, d) <= radius * radius) & (a != b)
    return a[keep], b[keep]


def neighbours(points: np.ndarray, radius: float, query: np.ndarray | None = None):
    """All (q, j) with |points[q] - points[j]| <= radius, q in ``query`` (default all), q != j.

    Returns two int64 arrays (q, j); each unordered pair appears twice when both ends are
    queried (callers de-duplicate as they need). ``radius`` must be > 0.
    """
    n = len(points)
    if n == 0:
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    cells, order, skeys = _grid(points, radius)
    q = np.arange(n) if query is None else np.asarray(query, dtype=np.int64)
    # all 27 neighbour cells of every query point in one vectorised lookup
    k = _keys((cells.take(q, 0)[:, None, :] + _OFFSETS[None, :, :]).reshape(-1, 3))
    lo = np.searchsorted(skeys, k, "left")
    hi = np.searchsorted(skeys, k, "right")
    owner, pos = _expand(lo, hi)
    if len(owner) == 0:
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    return _within(points, q[owner // len(_OFFSETS)], order[pos], radius)


def pairs_within(points: np.ndarray, radius: float):
    """All unordered pairs (a, b), a != b, with |points[a] - points[b]| <= radius, as two
    int64 arrays (in no particular orientation; a pair may appear twice when two cells'
    hashes collide, so callers de-duplicate). Half the work of :func:`neighbours` for
    all points: each pair of neighbouring cells is visited once."""
    n = len(points)
    if n < 2:
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    cells, order, skeys = _grid(points, radius)
    # pairs inside one cell (one run of equal keys): each point with those after it
    run_end = np.searchsorted(skeys, skeys, "right")
    own, pos = _expand(np.arange(1, n + 1), run_end)
    first = [order[own]]
    second = [order[pos]]
    # pairs with the 13 cells after each point's cell
    k = _keys((cells.take(order, 0)[:, None, :] + _HALF[None, :, :]).reshape(-1, 3))
    lo = np.searchsorted(skeys, k, "left")
    hi = np.searchsorted(skeys, k, "right")
    own, pos = _expand(lo, hi)
    first.append(order[own // len(_HALF)])
    second.append(order[pos])
    return _within(points, np.concatenate(first), np.concatenate(second), radius)


#: up to this many points, close_pairs tests every pair (at most 2,016)
CLOSE_ALL_PAIRS = 64
_TRIU: dict = {}


def triu_pairs(n: int):
    """Every pair (a, b), a < b, of n items, as ``np.triu_indices(n, k=1)`` (kept for n up
    to 256: small sizes recur). The arrays are shared: do not write to them."""
    t = _TRIU.get(n)
    if t is None:
        t = np.triu_indices(n, k=1)
        if n <= 256:
            _TRIU[n] = t
    return t


def close_pairs(points: np.ndarray, radius: float):
    """All (a, b), a != b, with |points[a] - points[b]| <= radius, for a tiny radius.

    Made for vertex fusion, where the radius is far below the spacing of the points:
    points are hashed into cells 1024 radii wide; pairs within a cell are those of each
    run of equal keys in cell order, and only the few points within ``radius`` of a
    cell wall are looked up in the neighbouring cells.
    """
    n = len(points)
    if n <= CLOSE_ALL_PAIRS:  # few points: every pair, cheaper than hashing them into cells
        a, b = triu_pairs(n)
        return _within(points, a, b, radius)
    size = 1024.0 * radius
    # the coordinates as rows (3, n): the same elementwise arithmetic, with the long axis
    # inner, several times quicker for the per-coordinate steps (cells.T: _keys reads
    # contiguous rows)
    pts = points.T.copy()
    # half a cell below the lowest point, so that no point lies on a cell wall merely by
    # being the lowest (the wall look-up below is the expensive part for small inputs)
    origin = pts.min(axis=1) - 0.5 * size
    rel = (pts - origin[:, None]) / size
    cells = np.floor(rel).astype(np.int64)
    keys = _keys(cells.T)
    # (any sort: the pairs come out in another order or orientation, the same pairs)
    order = np.argsort(keys)
    skeys = keys[order]
    starts = np.flatnonzero(np.concatenate(([True], skeys[1:] != skeys[:-1])))
    run = np.diff(np.append(starts, n))
    if int(run.max()) > 64:  # crowded cells: the general search is cheaper
        return neighbours(points, radius)
    # pairs inside a cell: each point (in cell order) with those after it in its run
    own, pos = _expand(np.arange(1, n + 1), np.repeat(starts + run, run))
    out_a, out_b = [order[own]], [order[pos]]
    frac = rel - cells
    near = (frac < 1.0 / 1024.0) | (frac > 1.0 - 1.0 / 1024.0)
    wall = near[0] | near[1] | near[2]
    if wall.any():
        qa, qb = neighbours(points, radius, np.flatnonzero(wall))
        out_a.append(qa)
        out_b.append(qb)
    return _within(points, np.concatenate(out_a), np.concatenate(out_b), radius)


def clusters(points: np.ndarray, radius: float, group: np.ndarray | None = None) -> np.ndarray:
    """Label each point with the smallest index of its cluster (single linkage at ``radius``);
    with ``group`` (an int per point), only points of one group are linked."""
    n = len(points)
    label = np.arange(n)
    if n < 2:
        return label
    a, b = close_pairs(points, radius)
    if group is not None:
        same = group[a] == group[b]
        a, b = a[same], b[same]
    if len(a) == 0:
        return label
    # min-label propagation; chains are short (coincident intersection points), so this
    # converges in a couple of rounds
    min_at = MinAt(np.concatenate([a, b]))
    while True:
        m = np.minimum(label[a], label[b])
        new = label.copy()
        min_at(new, np.concatenate([m, m]))
        new = new[new]
        if np.array_equal(new, label):
            return label
        label = new
