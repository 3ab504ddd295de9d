"""The drag preview: the kernel's mesh drawn straight into Coin, no B-rep.

While a device drags a faceton, building Part shells every frame is far too slow
(``Part.makeShell`` alone costs ~0.6 ms a face). Instead every frame runs the kernel and
uploads its mesh into one ``SoCoordinate3`` + ``SoIndexedFaceSet`` (the faces are convex
polygons, so Coin triangulates them itself) + an ``SoIndexedLineSet`` for open edges; the
shells are rebuilt once, when the gesture ends. The node lives in the active view's scene
graph in document coordinates.

While a preview exists, the objects alive when it was made (FreeCAD's own, well over 100,000
in a GUI session) are frozen out of Python's cyclic garbage collector (``gc.freeze``): a
full collection walks them all, ~27 ms, and fell on about one frame in a hundred, a
dropped frame each time. The gesture's own garbage is still collected as usual; the frozen
objects return to the collector when the last preview is removed.
"""

from __future__ import annotations

import gc
import time

import numpy as np
from pivy import coin

from .viewproviders import BOX_FACE, OPEN_EDGE, line_style

PREVIEW_FACE = (0.80, 0.86, 0.95)
PREVIEW_EDGE = (0.15, 0.25, 0.45)


def model_mesh(model):
    """The kernel's mesh of ``model``'s tree, in document coordinates -- the same function
    the model's ``execute`` uses, so the preview is what the shells become."""
    from ..objects import group
    return group.bound_tree(group.tree_of(model), model.Proxy.ground(model), model.Proxy.margin(model))


_freezers = 0        # previews alive that froze the heap (the first one froze it)
_we_froze = False


def _freeze():
    global _freezers, _we_froze
    if _freezers == 0:
        # someone else's freeze is left alone (and not undone by our unfreeze)
        _we_froze = gc.get_freeze_count() == 0
        if _we_froze:
            gc.freeze()
    _freezers += 1


def _unfreeze():
    global _freezers, _we_froze
    if _freezers == 0:
        return
    _freezers -= 1
    if _freezers == 0 and _we_froze:
        _we_froze = False
        gc.unfreeze()


class MeshPreview:
    """A Coin mesh for the drag preview. ``show(mesh)`` uploads; ``remove()`` detaches."""

    def __init__(self, view=None):
        import FreeCADGui
        self.view = view or FreeCADGui.ActiveDocument.ActiveView
        self.root = coin.SoSeparator()
        self.root.setName("FacetonDragPreview")
        mat = coin.SoMaterial()
        mat.diffuseColor = PREVIEW_FACE
        mat.transparency = 0.15
        hints = coin.SoShapeHints()
        hints.vertexOrdering = coin.SoShapeHints.UNKNOWN_ORDERING
        hints.faceType = coin.SoShapeHints.CONVEX
        self.coords = coin.SoCoordinate3()
        self.faces = coin.SoIndexedFaceSet()
        self.box_sep = coin.SoSeparator()
        bmat = coin.SoMaterial()
        bmat.diffuseColor = BOX_FACE
        bmat.transparency = 0.4
        off = coin.SoPolygonOffset()
        off.factor = -1.0
        self.box_faces = coin.SoIndexedFaceSet()
        for n in (bmat, off, self.box_faces):
            self.box_sep.addChild(n)
        lines = coin.SoSeparator()
        self.edges = coin.SoIndexedLineSet()
        self.open_edges = coin.SoIndexedLineSet()
        for n in (*line_style(PREVIEW_EDGE, 1), self.edges,
                  *line_style(OPEN_EDGE, 5), self.open_edges):
            lines.addChild(n)
        for n in (hints, self.coords, mat, self.faces, self.box_sep, lines):
            self.root.addChild(n)
        self.view.getSceneGraph().addChild(self.root)
        self.attached = True
        # the fields show() writes every frame, looked up once (a pivy field lookup by
        # attribute costs ~60 us)
        self._point = self.coords.point
        self._index_fields = (self.faces.coordIndex, self.box_faces.coordIndex,
                              self.edges.coordIndex, self.open_edges.coordIndex)
        _freeze()
        self.last_upload_ms = 0.0

    def show(self, mesh) -> float:
        """Upload ``mesh`` (a ``bounding.Mesh`` in document coordinates); returns the
        upload time in ms (Python -> Coin fields, not the redraw)."""
        t0 = time.perf_counter()
        v = np.asarray(mesh.vertices, dtype=float)
        n = len(v)
        self._point.setNum(n)
        if n:
            self._point.setValues(0, n, v.tolist())
        face_idx, edge_idx = [], []
        box = set(mesh.box_faces)
        box_idx = []
        for fi, f in enumerate(mesh.faces):
            target = box_idx if fi in box else face_idx
            target.extend(f)
            target.append(-1)
        for (a, b) in mesh.edges:
            edge_idx.extend((a, b, -1))
        open_idx = np.column_stack([mesh.open_edges,
                                    np.full(len(mesh.open_edges), -1)]).ravel().tolist() \
            if len(mesh.open_edges) else []
        for field, idx in zip(self._index_fields, (face_idx, box_idx, edge_idx, open_idx)):
            field.setNum(len(idx))
            if idx:
                field.setValues(0, len(idx), idx)
        self.last_upload_ms = (time.perf_counter() - t0) * 1000.0
        return self.last_upload_ms

    def remove(self):
        if self.attached:
            try:
                self.view.getSceneGraph().removeChild(self.root)
            except Exception:   # the view was closed meanwhile
                pass
            self.attached = False
            _unfreeze()
