"""The small-scene loop by distance bands (``ListState.run_bands``: far pairs dropped before
each band is sorted) cuts exactly as the loop over every pair in order; the leaf batch's
helpers (``Setup.take``, ``assemble_sets``) give what a Setup and an assembly of each set
alone give."""

import random

import pytest

from FacetonWorkbench.bounding import Faceton
from FacetonWorkbench.bounding import kernel as K
from FacetonWorkbench.bounding.assemble import assemble, assemble_sets
from scenes import room_block, tangent_polytope


def _random(rng, n, prefix="f"):
    out = []
    for i in range(n):
        if rng.random() < 0.5:
            normal = [0.0, 0.0, 0.0]
            normal[rng.randrange(3)] = rng.choice((-1.0, 1.0))
        else:
            normal = [rng.gauss(0, 1) for _ in range(3)]
        point = [round(rng.gauss(0, 1500), rng.choice((-2, 0, 3))) for _ in range(3)]
        out.append(Faceton(f"{prefix}{i}", tuple(point), tuple(normal)))
    return out


def _loops(setup):
    """(polygons, labels, stats) of the loop over every pair in order, and of run_bands."""
    out = []
    for banded in (False, True):
        state = K.ListState(setup, *K.initial_polygons(setup))
        st = {"screened": 0, "candidates": 0, "cuts": 0}
        if banded:
            state.run_bands(*K._pairs(setup), st)
        else:
            state.run(*K._all_pairs(setup), st)
        out.append((state.polys, state.labels, st))
    return out


def _scenes():
    yield room_block(3, 2, 2)
    yield room_block(4, 4, 1)[:90]
    for n in (10, 30, 100, 160):
        yield tangent_polytope(n)[0]
    rng = random.Random(3)
    for _ in range(40):
        yield _random(rng, rng.randrange(2, 120))


@pytest.mark.parametrize("k", range(46))
def test_bands_cut_as_the_loop_over_all_pairs(k):
    fs = list(_scenes())[k]
    (pa, la, sa), (pb, lb, sb) = _loops(K.Setup(fs, 0.0, None))
    assert pa == pb and la == lb
    # the dropped pairs count as screened; no pair the loop tries is dropped
    assert (sa["screened"], sa["candidates"], sa["cuts"]) == \
        (sb["screened"], sb["candidates"], sb["cuts"])


def test_take_equals_a_setup_of_those_facetons():
    rng = random.Random(5)
    for _ in range(100):
        fs = _random(rng, rng.randrange(1, 40))
        whole = K.Setup(fs, 0.0, None)
        rows = rng.sample(range(len(fs)), rng.randint(1, len(fs)))
        got = whole.take(rows)
        want = K.Setup([fs[i] for i in rows], 0.0, None, region=whole)
        assert got.names == want.names and got.n == want.n
        for name in ("P", "N", "D", "box_lo", "box_hi", "rank"):
            a, b = getattr(got, name), getattr(want, name)
            assert a.dtype == b.dtype and a.tobytes() == b.tobytes(), name
        assert (got.eps, got.merge, got.quantum) == (want.eps, want.merge, want.quantum)


@pytest.mark.parametrize("seed", range(8))
def test_assemble_sets_equals_each_set_assembled_alone(seed):
    rng = random.Random(seed)
    sets = [_random(rng, rng.randrange(1, 9), f"s{k}.") for k in range(rng.randrange(2, 7))]
    sets.append([Faceton("r." + f.name, f.point, f.normal) for f in room_block(1, 1, 1)])
    allf = [f for x in sets for f in x]
    setup = K.Setup(allf, 0.0, None)
    state = K.ListState(setup, *K.initial_polygons(setup))
    o = 0
    for x in sets:  # each set bounded by itself, in the common region
        sub = setup.subset(o, o + len(x))
        inner = K.ListState(sub, *K.initial_polygons(sub))
        inner.run_bands(*K._pairs(sub), {"screened": 0, "candidates": 0, "cuts": 0})
        for k in range(len(x)):
            state.polys[o + k] = inner.polys[k]
            state.labels[o + k] = [lab + o if lab >= 0 else lab for lab in inner.labels[k]]
        o += len(x)
    meshes = assemble_sets(setup, [len(x) for x in sets], state.polys, state.labels)
    o = 0
    for x, m in zip(sets, meshes):
        sub = setup.subset(o, o + len(x))
        labels = [[lab - o if lab >= 0 else lab for lab in labs]
                  for labs in state.labels[o:o + len(x)]]
        want = assemble(sub, state.polys[o:o + len(x)], labels)
        assert m.vertices.tobytes() == want.vertices.tobytes()
        assert m.faces == want.faces and m.owners == want.owners
        assert m.edge_sources == want.edge_sources
        assert m.box_faces == want.box_faces and m.empty == want.empty
        o += len(x)


@pytest.mark.parametrize("k", range(46))
def test_parallel_apart_is_the_loops_decision(k):
    """``parallel_apart`` (the pairs the leaf batch drops before the loop) marks exactly the
    pairs the loop finds parallel (no line) and distinct (``_coplanar``'s first test)."""
    setup = K.Setup(list(_scenes())[k], 0.0, None)
    ii, jj = K.triu_pairs(setup.n)
    got = K.parallel_apart(setup, ii, jj).tolist()
    nrm, off = [tuple(v) for v in setup.N.tolist()], setup.D.tolist()
    for (i, j), g in zip(zip(ii.tolist(), jj.tolist()), got):
        for a, b in ((i, j), (j, i)):
            dot = sum(x * y for x, y in zip(nrm[a], nrm[b]))
            d = off[b] if dot > 0 else -off[b]
            assert g == (K._line_direction(nrm[a], nrm[b]) is None
                         and abs(off[a] - d) > setup.eps)
