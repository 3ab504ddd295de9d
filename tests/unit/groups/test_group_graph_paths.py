"""The piece graph's two constructions (_Graph._build_loops, _build_arrays) agree exactly.

A unit's graph is built with plain loops up to ``_GRAPH_LOOPS_MAX`` pieces and with array
operations above (G5, G6, G8): both must give the same adjacency (neighbour, barrier,
midpoint, in the same order), the same contacts per piece, the same centroids (the flood's
steps are measured from them), bit for bit, and so the same components. Every graph made while
bounding random trees and the benchmark scene is built both ways and compared.
"""

import os
import random
import sys

import numpy as np

from FacetonWorkbench.bounding import Group, bound
from FacetonWorkbench.bounding import groups as G

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
sys.path.insert(0, os.path.join(ROOT, "bench"))

import bench_groups  # noqa: E402
from test_group_passive import _tree  # noqa: E402  (random trees with presets, depth <= 4)

def _built(ctx, pc, how):
    gr = object.__new__(G._Graph)
    gr.adj = [[] for _ in pc.pieces]
    gr._comp = None
    how(gr, ctx, pc)
    return gr


def _bits(x):
    """Floats as their bits, recursively (so that 0.0 and -0.0 tell apart)."""
    if isinstance(x, float):
        return np.float64(x).tobytes()
    if isinstance(x, (list, tuple)):
        return (type(x).__name__,) + tuple(_bits(y) for y in x)
    return x


def _compare(monkeypatch, trees):
    """Bound the trees, building every graph both ways; the graphs' sizes and how many had
    barriers and contacts."""
    sizes, rich = [], 0
    init = G._Graph.__init__

    def both(self, ctx, pc):
        init(self, ctx, pc)
        a = _built(ctx, pc, G._Graph._build_loops)
        b = _built(ctx, pc, G._Graph._build_arrays)
        assert _bits(a.adj) == _bits(b.adj)
        # the midpoint is one list per pair (_contact_graph finds the entry across by it)
        for p, row in enumerate(a.adj):
            for e in row:
                assert sum(f[2] is e[2] for f in a.adj[e[0]] if f[0] == p) == 1
        assert _bits(a.touch) == _bits(b.touch)
        assert _bits(a.cent) == _bits(b.cent)
        assert a.comp == b.comp
        # the components are labelled as _components labels them (smallest piece)
        p = np.array([q for q, row in enumerate(a.adj) for _ in row], dtype=np.int64)
        q = np.array([e[0] for row in a.adj for e in row], dtype=np.int64)
        assert a.comp == G._components(len(a.adj), p, q).tolist()
        sizes.append(len(pc.pieces))
        nonlocal rich
        rich += any(e[1] for row in a.adj for e in row) and any(a.touch)

    monkeypatch.setattr(G._Graph, "__init__", both)
    for t in trees:
        try:
            bound(t)
        except ValueError:
            pass
    return sizes, rich


def test_random_trees_small_and_large(monkeypatch):
    trees = [Group("root", _tree(random.Random(4000 + k)).children) for k in range(40)]
    sizes, rich = _compare(monkeypatch, trees)
    assert len(sizes) > 50 and rich > 20
    assert max(sizes) > G._GRAPH_LOOPS_MAX  # both paths are in use in bounding


def test_bench_scene_without_passive_faces(monkeypatch):
    """Every face worked on: the house's units reach hundreds of pieces."""
    monkeypatch.setattr(G, "PASSIVE", False)
    plain, groups = bench_groups.scene()
    sizes, rich = _compare(monkeypatch, [Group("house", tuple(plain) + tuple(groups))])
    assert max(sizes) > 2 * G._GRAPH_LOOPS_MAX and rich > 5


def test_einsum_sums_three_products_as_the_loops_do():
    """The loops test a vertex against a plane as (x0 n0 + x2 n2) + x1 n1: the order in which
    _build_arrays' einsum('ij,ij->i') sums three products (unlike the plain left-to-right
    sum, which differs in the last bit for about a third of the rows)."""
    rng = np.random.default_rng(1)
    for m in (1, 3, 8, 33, 1000):
        x = rng.normal(size=(m, 3)) * 1000.0
        n = rng.normal(size=(m, 3))
        got = np.einsum("ij,ij->i", x, n).tolist()
        assert got == [a[0] * b[0] + a[2] * b[2] + a[1] * b[1] for a, b in zip(x.tolist(), n.tolist())]
