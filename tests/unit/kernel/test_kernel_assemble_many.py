"""assemble_many: many disjoint sets assembled in one pass give exactly the per-set meshes.

Sets that touch (rooms side by side, sets sharing vertices at the same places) must not be
fused together: vertex fusion, T-junctions and orientation stay inside each set.
"""

import random

import numpy as np
import pytest

from FacetonWorkbench.bounding import Faceton
from FacetonWorkbench.bounding import kernel as K
from FacetonWorkbench.bounding.assemble import assemble, assemble_many
from scenes import room_block, tangent_polytope


def bounded(setup):
    """The kernel's loop on one set; its polygons and labels."""
    state = K.ListState(setup, *K.initial_polygons(setup))
    state.run(*K._all_pairs(setup), {"screened": 0, "candidates": 0, "cuts": 0})
    return state.polys, state.labels


def same_mesh(a, b):
    assert np.array_equal(a.vertices, b.vertices)
    assert a.faces == b.faces and a.owners == b.owners
    assert a.edge_sources == b.edge_sources
    assert a.box_faces == b.box_faces and a.empty == b.empty
    assert [(s.faces, s.closed, s.volume) for s in a.shells] == \
        [(s.faces, s.closed, s.volume) for s in b.shells]


def check(sets, ground=0.0):
    everything = [f for x in sets for f in x]
    region = K.Setup(everything, ground, None)
    setups = [K.Setup(x, ground, None, region=region) for x in sets]
    results = [bounded(s) for s in setups]
    many = assemble_many(setups, [r[0] for r in results], [r[1] for r in results])
    assert len(many) == len(sets)
    for s, (polys, labels), m in zip(setups, results, many):
        same_mesh(m, assemble(s, polys, labels))
    return many


def renamed(facetons, prefix):
    return [Faceton(prefix + f.name, f.point, f.normal) for f in facetons]


def test_rooms_side_by_side_stay_separate():
    block = room_block(3, 1, 1)  # three rooms in a row: walls at the same places
    rooms = [block[k:k + 6] for k in range(0, len(block), 6)]
    many = check(rooms)
    assert all(m.is_closed and len(m.shells) == 1 for m in many)
    # neighbouring rooms have vertices at the same places, yet each mesh has its own
    assert all(len(m.vertices) == 8 for m in many)


def test_polytopes_and_rooms_mixed():
    sets = [renamed(tangent_polytope(n)[0], f"p{n}.") for n in (6, 12, 30)]
    sets += [renamed(room_block(1, 1, 1), "r.")]
    many = check(sets)
    assert [len(m.faces) for m in many] == [6, 12, 30, 6]


def test_sets_with_nothing_to_assemble():
    below = [Faceton("low", (0, 0, -500), (0, 0, 1))]   # horizontal, below the ground
    lone = [Faceton("lone", (0, 0, 100), (1, 0, 0))]
    many = check([below, lone, renamed(room_block(1, 1, 1), "r.")])
    assert many[0].faces == [] and many[0].empty == ("low",)
    assert len(many[1].faces) == 1 and many[1].box_faces == (0,)
    assert many[2].is_closed


@pytest.mark.parametrize("seed", range(12))
def test_random_sets(seed):
    rng = random.Random(seed)
    sets = []
    for k in range(rng.randrange(2, 6)):
        fs = []
        for i in range(rng.randrange(1, 9)):
            if rng.random() < 0.4:
                normal = [0.0, 0.0, 0.0]
                normal[rng.randrange(3)] = rng.choice((-1.0, 1.0))
            else:
                normal = [rng.gauss(0, 1) for _ in range(3)]
            point = [round(rng.gauss(0, 800), rng.choice((-2, 3))) for _ in range(3)]
            fs.append(Faceton(f"s{k}.f{i}", tuple(point), tuple(normal)))
        sets.append(fs)
    check(sets, ground=rng.choice((0.0, -300.0)))


def test_sets_must_share_the_tolerances():
    a = [Faceton("a", (0, 0, 100), (1, 0, 0))]
    b = [Faceton("b", (0, 0, 100), (1, 0, 0)), Faceton("c", (0, 50_000, 100), (0, 1, 0))]
    setups = [K.Setup(a, 0.0, None), K.Setup(b, 0.0, None)]
    with pytest.raises(ValueError, match="share one region"):
        assemble_many(setups, [bounded(s)[0] for s in setups], [bounded(s)[1] for s in setups])


def with_near_copies(polys, labels, merge, rng):
    """The polygons with a copy of some corners right after them, closer than ``merge``
    (fusion collapses the edge in between, or pinches the loop when the copy comes later)."""
    out_p, out_l = [], []
    for poly, labs in zip(polys, labels):
        poly, labs = list(poly), list(labs)
        if len(poly) >= 3 and rng.random() < 0.6:
            k = rng.randrange(len(poly))
            at = k + 1 if rng.random() < 0.7 else (k + 2) % len(poly) + 1
            copy = tuple(c + 0.3 * merge * rng.uniform(-1, 1) for c in poly[k])
            poly.insert(at, copy)
            labs.insert(at, labs[at - 1])
        out_p.append(poly)
        out_l.append(labs)
    return out_p, out_l


def test_near_copies_of_corners_are_fused_away():
    # a copy right after its corner, labelled as the edge it splits: the edge between the
    # two collapses and the mesh is the one without the copies
    rooms = [renamed(room_block(1, 1, 1), f"r{k}.") for k in range(3)]
    region = K.Setup([f for x in rooms for f in x], 0.0, None)
    setups = [K.Setup(x, 0.0, None, region=region) for x in rooms]
    for s in setups:
        polys, labels = bounded(s)
        copied = [p[:1] + [p[0]] + p[1:] for p in polys]
        copied_labels = [lb[:1] + lb[:1] + lb[1:] for lb in labels]
        same_mesh(assemble(s, copied, copied_labels), assemble(s, polys, labels))


@pytest.mark.parametrize("seed", range(6))
def test_sets_touched_by_fusion(seed):
    # faces with collapsed edges and pinched loops in several sets at once: each mesh is
    # still the one of its own set
    rng = random.Random(seed)
    sets = [renamed(room_block(1, 1, 1), "r."), renamed(tangent_polytope(12)[0], "p."),
            renamed(room_block(2, 1, 1), "b.")]
    region = K.Setup([f for x in sets for f in x], 0.0, None)
    setups = [K.Setup(x, 0.0, None, region=region) for x in sets]
    results = [with_near_copies(*bounded(s), region.merge, rng) for s in setups]
    many = assemble_many(setups, [r[0] for r in results], [r[1] for r in results])
    for s, (polys, labels), m in zip(setups, results, many):
        same_mesh(m, assemble(s, polys, labels))
