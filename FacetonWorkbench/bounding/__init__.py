"""The bounding kernel: facetons in, a conforming polygon mesh out. Pure numpy.

This package imports neither FreeCAD nor Qt, so it runs (and is tested) in any Python
with numpy. Public names::

    from FacetonWorkbench.bounding import Faceton, bound, Mesh
    mesh = bound([Faceton("A", (0, 1500, 1250), (1, 0, 0)), ...], ground=0.0)
    mesh = bound(Group("scene", [..., Group("beam", [...], kernel="beam.0")]))

See :mod:`.kernel` for the exact semantics of section 5.1 of the paper.
"""

from .faceton import Faceton
from .mesh import Mesh, Shell
from .kernel import bound_plain
from .groups import Group, bound_group


def bound(items, ground: float = 0.0, margin: float | None = None, stats: dict | None = None) -> Mesh:
    """Bound facetons against each other and the ground; return the conforming mesh.

    ``items``: an iterable of :class:`Faceton`. ``ground``: height of the ground plane
    (mm). ``margin``: how far the scene box reaches beyond the faceton points (default:
    the diagonal of their bounding box). ``stats``: optional dict filled with counters of
    the run (pairs screened, candidates, cuts). Raises ValueError naming the faceton for
    bad input.

    ``items`` may also be a :class:`Group` (a tree of facetons and groups, section 5.2):
    it is bounded by :func:`.groups.bound_group` and gives the same kind of mesh.
    """
    if isinstance(items, Group):
        return bound_group(items, ground=ground, margin=margin, stats=stats)
    return bound_plain(list(items), ground=ground, margin=margin, stats=stats)


__all__ = ["Faceton", "Group", "Mesh", "Shell", "bound"]
