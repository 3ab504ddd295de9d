"""Connected components of a unit's faces (``_Unit.comp``), as the pair loop keeps them.

A unit's components are computed by union-find in plain Python for small meshes and by the
vectorised search for large ones, and after a pair they are carried over: the faces left
out keep their labels, the kept pieces get theirs (``_rebuild``). Labels only tell the
components apart, so the tests compare partitions. Each would fail if a path grouped the
faces differently from the components of the whole mesh.
"""

import random

import numpy as np

from FacetonWorkbench.bounding import Group, bound
from FacetonWorkbench.bounding import groups as G

from test_group_passive import _tree


def _partition(labels):
    first = {}
    return [first.setdefault(x, len(first)) for x in labels]


def _vectorised(faces):
    """The components of the whole mesh by the numpy path (the reference)."""
    L = [len(f) for f in faces]
    a = np.array([v for f in faces for v in f])
    b = np.array([f[(k + 1) % len(f)] for f in faces for k in range(len(f))])
    key = np.minimum(a, b) * (a.max() + 1) + np.maximum(a, b)
    order = np.argsort(key, kind="stable")
    same = key[order][1:] == key[order][:-1]
    fid = np.repeat(np.arange(len(faces)), L)
    return G._components(len(faces), fid[order][:-1][same], fid[order][1:][same]).tolist()


def test_loop_equals_vectorised_on_bounded_meshes():
    r = random.Random(3)
    checked = 0
    for k in range(60):
        mesh = bound(Group("root", _tree(random.Random(700 + k)).children))
        faces = [list(f) for f in mesh.faces]
        if not faces:
            continue
        r.shuffle(faces)
        assert _partition(G._edge_components(faces)) == _partition(_vectorised(faces))
        checked += 1
    assert checked > 40


def test_two_boxes_sharing_a_corner_are_two_components():
    # unit squares: 0-1-2-3 and 2-4-5-6 meet at vertex 2 only; 3-2-6-7 joins them by edges
    a, b, c = [0, 1, 2, 3], [2, 4, 5, 6], [3, 2, 6, 7]
    assert _partition(G._edge_components([a, b])) == [0, 1]
    assert _partition(G._edge_components([a, b, c])) == [0, 0, 0]


def test_a_cut_through_two_old_corners_asks_for_the_whole_mesh():
    face = [0, 1, 2, 3]
    # pieces of the face cut along its diagonal 0-2: an edge of old vertices that is not an
    # edge of the face could be shared with a face outside; pieces along new vertices can't
    assert G._edge_components([[0, 1, 2], [0, 2, 3]], 4, [face, face]) is None
    assert G._edge_components([[0, 1, 4, 5], [5, 4, 2, 3]], 4, [face, face]) == [0, 0]
    # given the faces outside: only when one of them has both ends of that edge
    assert G._edge_components([[0, 1, 2], [0, 2, 3]], 4, [face, face], [[2, 1, 6]]) == [0, 0]
    assert G._edge_components([[0, 1, 2], [0, 2, 3]], 4, [face, face], [[2, 7, 0]]) is None


def test_components_carried_over_a_pair_equal_the_whole_mesh(monkeypatch):
    monkeypatch.setattr(G, "SMALL_COMPONENTS", -1)  # the reference: always the numpy path
    seen = []
    install = G._Unit.set_mesh

    def set_mesh(self, V, faces, owner, src, boxes=None, Va=None, comp=None):
        install(self, V, faces, owner, src, boxes, Va, None)
        carried = comp() if comp is not None else None
        if carried is not None:
            seen.append(_partition(carried) == _partition(self.comp))

    monkeypatch.setattr(G._Unit, "set_mesh", set_mesh)
    for k in range(80):
        try:
            bound(Group("root", _tree(random.Random(5 * 1000003 + k)).children))
        except ValueError:
            pass
    assert len(seen) > 300 and all(seen)
