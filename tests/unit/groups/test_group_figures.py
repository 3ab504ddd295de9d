"""Group-structure cases after the paper's figures 10, 11 and 12 (section 5.2).

All walls are vertical, so the meshes are drawn from above (``top_view``): each face is a
segment (owner, end, end). Every scene uses ``margin=1000`` so the scene box is known:
faces not bounded by another face end 1000 mm beyond the outermost points. Every face
spans the full height (ground 0 to the box top, 2000); this is checked once per case.
"""


import pytest

from FacetonWorkbench.bounding import Faceton, Group, bound
from group_checks import check_group_mesh, top_view

Z = 1000.0


def wall(name, xy, nxy):
    return Faceton(name, (xy[0], xy[1], Z), (nxy[0], nxy[1], 0.0))


def run(tree, points=True):
    stats = {}
    m = bound(tree, margin=1000, stats=stats)
    check_group_mesh(m, tree.facetons(), points=points)
    for f in m.faces:
        zs = sorted(set(round(z) for z in m.vertices[list(f), 2]))
        assert zs[0] == 0 and zs[-1] == 2000
    return top_view(m), stats


# -- figure 10: same facetons, different trees, different meshes ----------------------------
A = wall("A", (0, 0), (0, -1))        # y = 0
B = wall("B", (3000, 2000), (1, 0))   # x = 3000
C = wall("C", (1000, 500), (1, 0))    # x = 1000 (parallel to B)


def test_figure10_plain():
    """A-C is the closest pair: A is cut at C and keeps x < 1000; A no longer reaches B,
    so B is never cut (5.1)."""
    view, _ = run(Group("r", (A, B, C)))
    assert view == [("A", (-1000, 0), (1000, 0)),
                    ("B", (3000, -1000), (3000, 3000)),
                    ("C", (1000, 0), (1000, 3000))]


def test_figure10_group_AB():
    """{A, B} with kernel A is bounded first (a corner at (3000, 0)); then C crosses A at
    (1000, 0). A's kernel region stops there (C's region reaches it too: closed), so the
    rest of the group beyond the crossing, B included, is dropped."""
    view, stats = run(Group("r", (Group("G", (A, B), "A"), C)))
    assert view == [("A", (-1000, 0), (1000, 0)),
                    ("C", (1000, 0), (1000, 3000))]
    assert stats["closed_fronts"] == 2 and stats.get("open_fronts", 0) == 0


def test_figure10_group_BC():
    """{B, C} (kernel B) has two separate faces: C's component is seeded at C (G6). A is
    cut at C (closed); A's front at B is open (A never flooded the piece touching it), so
    B stays whole: the same mesh as plain, from another tree."""
    view, _ = run(Group("r", (Group("G", (B, C), "B"), A)))
    assert view == [("A", (-1000, 0), (1000, 0)),
                    ("B", (3000, -1000), (3000, 3000)),
                    ("C", (1000, 0), (1000, 3000))]


def test_figure10_nesting_a_single_child_changes_nothing():
    flat, _ = run(Group("r", (Group("G", (A, B), "A"), C)))
    nested, _ = run(Group("r", (Group("H", (Group("G", (A, B), "A"),), "A"), C)))
    assert nested == flat


def test_figure10_the_kernel_decides_which_side_stays():
    """The same tree with kernel B: the propagation starts on B, so the group keeps B and
    A's part between C and B, and A's own point is left outside."""
    view, _ = run(Group("r", (Group("G", (A, B), "B"), C)), points=False)
    assert view == [("A", (1000, 0), (3000, 0)),
                    ("B", (3000, 0), (3000, 3000)),
                    ("C", (1000, 0), (1000, 3000))]


# -- figure 11: propagation from the kernels ------------------------------------------------
def test_figure11_both_fronts_close():
    """Two corners {a1, a2} and {b1, b2} cross twice; each kernel's region reaches both
    crossings, so both are closed and the result is the rectangle (11b, c)."""
    a1, a2 = wall("a1", (1000, 0), (0, -1)), wall("a2", (0, 1000), (-1, 0))
    b1, b2 = wall("b1", (2000, 1500), (1, 0)), wall("b2", (1000, 3000), (0, 1))
    view, stats = run(Group("r", (Group("G1", (a1, a2), "a1"), Group("G2", (b1, b2), "b1"))))
    assert view == [("a1", (0, 0), (2000, 0)), ("a2", (0, 0), (0, 3000)),
                    ("b1", (2000, 0), (2000, 3000)), ("b2", (0, 3000), (2000, 3000))]
    assert stats["closed_fronts"] == 4 and stats.get("open_fronts", 0) == 0


def test_figure11_open_intersection_is_passed():
    """Wall a (kernel at x = 0) against a U {b1, b3, b2} hanging below it, kernel b1 above
    a. a's region [-1000, 1000] reaches both crossings; the U's region (b1 above a) reaches
    only the left one. Left: closed, both stop. Right: open for a, which goes on to the box
    (11d, e); the U's front at the left crossing is closed, so b3 and b2 are dropped."""
    a = wall("a", (0, 0), (0, -1))
    b1, b3, b2 = wall("b1", (-1000, 1000), (-1, 0)), wall("b3", (0, -1000), (0, -1)), \
        wall("b2", (1000, 1000), (1, 0))
    view, stats = run(Group("r", (Group("W", (a,), "a"), Group("U", (b1, b3, b2), "b1"))))
    assert view == [("a", (-1000, 0), (2000, 0)), ("b1", (-1000, 0), (-1000, 2000))]
    assert stats["open_fronts"] == 1


@pytest.mark.parametrize("kx, expected", [
    # a's kernel far from the left crossing: the U's front (1000 from its kernel) goes
    # first, crosses the right crossing and floods b3 and b1's lower part; when a's front
    # at the left crossing comes, the U has arrived: closed.
    (-2000, [("a", (-3000, 0), (0, 0)), ("b1", (0, -1000), (0, 0)),
             ("b2", (2000, -1000), (2000, 2000)), ("b3", (0, -1000), (2000, -1000))]),
    # a's kernel near it (500): a's front goes first, floods [0, 2000] and arrives at the
    # right crossing, which then closes the U's front there.
    (-500, [("a", (-1500, 0), (2000, 0)), ("b2", (2000, 0), (2000, 2000))]),
])
def test_figure11_fronts_ordered_by_geodesic_distance(kx, expected):
    a = wall("a", (kx, 0), (0, -1))
    b1, b3, b2 = wall("b1", (0, 1000), (-1, 0)), wall("b3", (1000, -1000), (0, -1)), \
        wall("b2", (2000, 1000), (1, 0))
    view, stats = run(Group("r", (Group("W", (a,), "a"), Group("U", (b1, b3, b2), "b2"))),
                      points=False)
    assert view == expected
    assert stats["open_fronts"] == 1 and stats["closed_fronts"] == 2


# -- figure 12: meshes that intersect many times ---------------------------------------------
def test_figure12_many_intersections():
    """A zigzag {z1..z4} (kernel z1) crossing a wall a (kernel at x = 0) four times, at
    x = -1500, -500, 500, 1500.

    What the algorithm gives, and why: the zigzag's region from its kernel (z1 and z2 above
    the wall) reaches the crossings at -1500 and -500; the wall's region [-500, 500] reaches
    -500 and 500. -500 is closed for both. -1500 is open for the zigzag, which goes on down
    z1 to the box. 500 and then 1500 are open for the wall (the zigzag never got there: its
    flood stopped at -500), so the wall runs on to the box and the zigzag's right half, z3
    and z4, is dropped. The plain kernel on the same facetons gives the 'M' a user expects
    (figure 12, right); the group result is the paper's 'counterintuitive' centre picture.
    """
    z1, z2 = wall("z1", (-1250, 500), (2, -1)), wall("z2", (-750, 500), (-2, -1))
    z3, z4 = wall("z3", (750, 500), (2, -1)), wall("z4", (1250, 500), (-2, -1))
    a = wall("a", (0, 0), (0, -1))
    view, stats = run(Group("r", (Group("Z", (z1, z2, z3, z4), "z1"), Group("W", (a,), "a"))),
                      points=False)
    assert view == [("a", (-500, 0), (2250, 0)),
                    ("z1", (-2000, -1000), (-1000, 1000)),
                    ("z2", (-1000, 1000), (-500, 0))]
    assert stats["open_fronts"] == 3 and stats["closed_fronts"] == 2
    plain, _ = run(Group("r", (z1, z2, z3, z4, a)))
    assert plain == [("a", (-500, 0), (500, 0)),
                     ("z1", (-2000, -1000), (-1000, 1000)),
                     ("z2", (-1000, 1000), (-500, 0)),
                     ("z3", (500, 0), (1000, 1000)),
                     ("z4", (1000, 1000), (2000, -1000))]
