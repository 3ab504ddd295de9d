"""The vectorised screen of coplanar pairs (kernel._bisector_crossed) never drops a pair
that the exact coplanar test (State._coplanar) would split.

Big scenes have many coplanar candidates (the floors and walls of rows of rooms); the
screen settles most of them at once with the exact test's own first steps (coincident
points, neither polygon crossing the perpendicular bisector). Here every coplanar pair of
random polygons is checked both ways: where the screen says False, the exact test must
return False and change nothing; and both answers must occur.
"""

import copy
import random

import numpy as np

from FacetonWorkbench.bounding import Faceton
from FacetonWorkbench.bounding import kernel as K
from FacetonWorkbench.bounding import polygon as P


def _scene(seed):
    r = random.Random(seed)
    fs, polys = [], []
    for i in range(60):
        axis = r.randrange(3)
        normal = [0.0, 0.0, 0.0]
        normal[axis] = r.choice((-1.0, 1.0))
        p = [500.0 * r.randint(-6, 6) for _ in range(3)]
        p[axis] = 1000.0 * r.randint(0, 1)  # few planes: many coplanar pairs
        fs.append(Faceton(f"f{i}", tuple(p), tuple(normal)))
        # a square round the point in its plane, wound about the normal
        u = [0.0, 0.0, 0.0]
        v = [0.0, 0.0, 0.0]
        u[(axis + 1) % 3] = 1.0
        v[(axis + 2) % 3] = 1.0
        if normal[axis] < 0:
            u, v = v, u
        # a rectangle holding the point, reaching unevenly far on each side
        lo_u, hi_u, lo_v, hi_v = (-r.uniform(50, 2500), r.uniform(50, 2500),
                                  -r.uniform(50, 2500), r.uniform(50, 2500))
        corners = [(lo_u, lo_v), (hi_u, lo_v), (hi_u, hi_v), (lo_u, hi_v)]
        polys.append([tuple(p[k] + a * u[k] + b * v[k] for k in range(3)) for a, b in corners])
    return fs, polys


def test_screen_only_drops_pairs_the_exact_test_leaves_alone():
    answers = set()
    splits = 0
    for seed in range(6):
        fs, polys = _scene(seed)
        setup = K.Setup(K.validate(fs), 0.0, None)
        state = K.State(setup, polys, [[P.BOX] * 4 for _ in polys])
        ii, jj = np.triu_indices(setup.n, k=1)
        par = np.linalg.norm(np.cross(setup.N[ii], setup.N[jj]), axis=1) < K.PARALLEL
        same = np.einsum("ij,ij->i", setup.N[ii], setup.N[jj]) > 0
        cop = par & (np.abs(setup.D[ii] - np.where(same, setup.D[jj], -setup.D[jj])) <= setup.eps)
        a, b = K._canonical(setup, ii[cop], jj[cop])
        crossed = K._bisector_crossed(state, a, b)
        answers.update(crossed.tolist())
        for i, j, c in zip(a.tolist(), b.tolist(), crossed.tolist()):
            if c:
                splits += copy.deepcopy(state)._coplanar(i, j)
                continue
            trial = copy.deepcopy(state)
            assert trial._coplanar(i, j) is False, (seed, fs[i], fs[j])
            assert np.array_equal(trial.V, state.V) and np.array_equal(trial.cnt, state.cnt)
    assert answers == {True, False}
    assert splits > 0  # pairs that pass are really split, some of them
