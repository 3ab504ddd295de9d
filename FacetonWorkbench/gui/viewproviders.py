"""View providers after the paper's figures.

* :class:`ViewProviderFaceton`: a faceton is its disk (the object's Shape), coloured by
  what it is -- the active one **yellow**, placed ones **gray**, members of a custom group
  **red**, with the group's **kernel** gray and ringed (the paper's figure 6a) -- plus a short
  arrow along its normal, so that the side a faceton keeps is visible.
* :class:`ViewProviderFacetonGroup` (models and groups): the bounded faces shaded (the
  object's Shape, a Part shell) with two overlays that tell the user *why* a face is not
  bounded yet: open edges as thick red lines, and faces that still reach the scene box
  hatched in orange. The overlays are built from the kernel's mesh, which the proxy keeps
  after each recompute. During a device drag the shell is hidden and the
  :class:`~.preview.MeshPreview` shown in its place.

View providers hold no state worth saving: ``dumps`` returns None (FreeCAD >= 0.21) and so
does ``__getstate__`` (0.20); everything is rebuilt in ``attach``.
"""

from __future__ import annotations

import math

from pivy import coin

from ..objects.common import is_faceton, is_group, is_model, parent_of, release_members, role
from .common import icon

YELLOW = (1.0, 0.83, 0.10)
GRAY = (0.42, 0.43, 0.47)
RED = (0.86, 0.16, 0.14)
KERNEL_RING = (0.35, 0.0, 0.0)
SHELL = (0.93, 0.90, 0.84)
OPEN_EDGE = (0.95, 0.05, 0.05)
BOX_FACE = (1.0, 0.55, 0.05)



def line_style(rgb, width):
    """Colour and draw style nodes for lines ``width`` pixels wide, in that order."""
    colour = coin.SoBaseColor()
    colour.rgb = rgb
    style = coin.SoDrawStyle()
    style.lineWidth = width
    return colour, style


def attach(obj):
    """Give ``obj`` the view provider of its role (idempotent); returns the proxy or None."""
    vobj = getattr(obj, "ViewObject", None)
    if vobj is None:
        return None
    proxy = getattr(vobj, "Proxy", None)
    if is_faceton(obj):
        if not isinstance(proxy, ViewProviderFaceton):
            proxy = ViewProviderFaceton(vobj)
    elif is_group(obj):
        if not isinstance(proxy, ViewProviderFacetonGroup):
            proxy = ViewProviderFacetonGroup(vobj)
    else:
        return None
    return proxy


def is_custom_group(obj) -> bool:
    """A group the user made (red members, kernel handle), not a predefined one."""
    return role(obj) == "FacetonGroup" and not getattr(obj, "Preset", "")


def faceton_look(obj):
    """``(colour, is_kernel)`` of a faceton object, following the paper."""
    if getattr(obj, "State", "") == "Active":
        return YELLOW, False
    parent = parent_of(obj)
    if parent is not None and is_custom_group(parent):
        kernel = getattr(parent, "Kernel", None)
        if kernel is not None and kernel.Name == obj.Name:
            return GRAY, True
        return RED, False
    return GRAY, False


class _Base:
    """Shared plumbing: no saved state, icon, and no drag-and-drop surprises."""

    icon_name = "Faceton_Faceton"

    def __init__(self, vobj):
        vobj.Proxy = self

    def getIcon(self):
        return icon(self.icon_name)

    def dumps(self):
        return None

    def loads(self, state):
        return None

    def __getstate__(self):
        return None

    def __setstate__(self, state):
        return None


class ViewProviderFaceton(_Base):
    """A disk, coloured by role, with its normal arrow and (for kernels) a ring."""

    def __init__(self, vobj):
        super().__init__(vobj)
        if "Disk" not in vobj.getEnumerationsOfProperty("DisplayMode"):
            vobj.DisplayMode = vobj.listDisplayModes()
        vobj.DisplayMode = "Disk"

    def attach(self, vobj):
        self.ViewObject = vobj
        self.Object = vobj.Object
        # The disk is drawn by Coin a hair in front of the faceton's plane (along its
        # normal, i.e. out of the building), so it stays visible on the shaded face it
        # bounds instead of z-fighting with it; Part's own face of the disk lies under it.
        self.extra = coin.SoSeparator()
        self.extra.setName("FacetonDisk")
        # members of groups are drawn at their *document* placement: reset what the parent
        # chain applied and place the disk ourselves (groups do not nest their members'
        # scene graphs, so a faceton's own transform is only its local placement)
        self.placement = coin.SoTransform()
        # the transform's two fields, looked up once: place() runs every frame of a drag,
        # and pivy's field lookup by attribute costs ~60 us each time
        self._translation = self.placement.translation
        self._rotation = self.placement.rotation
        hints = coin.SoShapeHints()
        hints.vertexOrdering = coin.SoShapeHints.UNKNOWN_ORDERING
        self.material = coin.SoMaterial()
        self.lift = coin.SoTranslation()
        self.disk_coords = coin.SoCoordinate3()
        self.disk = coin.SoFaceSet()
        self.colour = coin.SoBaseColor()
        style = coin.SoDrawStyle()
        style.lineWidth = 3
        self.coords = coin.SoCoordinate3()
        self.arrow = coin.SoLineSet()
        self.ring_switch = coin.SoSwitch()
        ring_sep = coin.SoSeparator()
        self.ring_coords = coin.SoCoordinate3()
        self.ring = coin.SoLineSet()
        for n in (*line_style(KERNEL_RING, 5), self.ring_coords, self.ring):
            ring_sep.addChild(n)
        self.ring_switch.addChild(ring_sep)
        for n in (coin.SoResetTransform(), self.placement, hints, self.lift, self.material,
                  self.disk_coords, self.disk, self.colour, style, self.coords, self.arrow,
                  self.ring_switch):
            self.extra.addChild(n)
        vobj.addDisplayMode(self.extra, "Disk")
        self.refresh()

    def getDisplayModes(self, vobj):
        return ["Disk"]

    def getDefaultDisplayMode(self):
        return "Disk"

    def setDisplayMode(self, mode):
        return mode

    def updateData(self, obj, prop):
        if prop == "Placement":
            self.place()             # the hot path while dragging: only the transform
        elif prop in ("State", "Radius", "Shape"):
            self.refresh()

    def place(self):
        """Put the disk at the faceton's document placement."""
        obj = getattr(self, "Object", None)
        if obj is None or not hasattr(self, "_translation"):
            return
        pl = obj.getGlobalPlacement()
        b = pl.Base
        self._translation.setValue(b.x, b.y, b.z)
        x, y, z, w = pl.Rotation.Q
        self._rotation.setValue(x, y, z, w)

    def onChanged(self, vobj, prop):
        pass

    def refresh(self):
        """Re-colour from the object's state and parent (also called by the group's VP)."""
        obj = getattr(self, "Object", None)
        vobj = getattr(self, "ViewObject", None)
        if obj is None or vobj is None or not hasattr(self, "coords"):
            return
        colour, kernel = faceton_look(obj)
        if tuple(vobj.ShapeColor[:3]) != colour:
            vobj.ShapeColor = colour
        line = tuple(0.5 * c for c in colour)
        if tuple(vobj.LineColor[:3]) != line:
            vobj.LineColor = line
        r = float(getattr(obj, "Radius", 500.0)) or 500.0
        self.place()
        self.material.diffuseColor = colour
        self.material.emissiveColor = tuple(0.25 * c for c in colour)
        lum = 0.3 * colour[0] + 0.59 * colour[1] + 0.11 * colour[2]
        self.colour.rgb = line if lum > 0.6 else (0.95, 0.95, 0.95)   # the normal arrow
        self.ring_switch.whichChild = 0 if kernel else -1
        if getattr(self, "_built_radius", None) == r:
            return
        self._built_radius = r
        self.lift.translation = (0.0, 0.0, max(2.0, 0.01 * r))
        n = 48
        circle = [[r * math.cos(2 * math.pi * k / n), r * math.sin(2 * math.pi * k / n), 0.0]
                  for k in range(n)]
        self.disk_coords.point.setValues(0, n, circle)
        self.disk.numVertices.setValues(0, 1, [n])
        self.coords.point.setValues(0, 2, [[0, 0, 0], [0, 0, 0.6 * r]])
        self.arrow.numVertices.setValues(0, 1, [2])
        ring = [[1.08 * r * math.cos(2 * math.pi * k / n), 1.08 * r * math.sin(2 * math.pi * k / n),
                 0.0] for k in range(n + 1)]
        self.ring_coords.point.setValues(0, n + 1, ring)
        self.ring.numVertices.setValues(0, 1, [n + 1])

    def getIcon(self):
        obj = getattr(self, "Object", None)
        if obj is not None and getattr(obj, "State", "") == "Active":
            return icon("Faceton_ActiveFaceton")
        return icon("Faceton_Faceton")


class ViewProviderFacetonGroup(_Base):
    """Shaded shell plus the "why is it not closed" overlays; groups claim their members."""

    def __init__(self, vobj):
        super().__init__(vobj)
        vobj.ShapeColor = SHELL
        vobj.LineColor = (0.25, 0.22, 0.2)
        mat = vobj.ShapeMaterial           # a light, slightly self-lit shell: disks read on it
        mat.EmissiveColor = tuple(0.3 * c for c in SHELL)
        vobj.ShapeMaterial = mat
        if not is_model(vobj.Object):
            # a group's shell is part of the model's: the model shows it, the group only
            # its members (red disks) -- no second, coincident shell
            if "Members" not in vobj.getEnumerationsOfProperty("DisplayMode"):
                vobj.DisplayMode = vobj.listDisplayModes()
            vobj.DisplayMode = "Members"

    def getDisplayModes(self, vobj):
        return [] if is_model(vobj.Object) else ["Members"]

    def getDefaultDisplayMode(self):
        obj = getattr(self, "Object", None)
        return "Flat Lines" if obj is None or is_model(obj) else "Members"

    def setDisplayMode(self, mode):
        return mode

    def getIcon(self):
        obj = getattr(self, "Object", None)
        if obj is not None and is_model(obj):
            return icon("Faceton_NewModel")
        return icon("Faceton_Group")

    def attach(self, vobj):
        self.ViewObject = vobj
        self.Object = vobj.Object
        self.overlay = coin.SoSeparator()
        self.overlay.setName("FacetonDiagnostics")
        # open edges: thick red lines drawn over the shell
        edges = coin.SoSeparator()
        self.edge_coords = coin.SoCoordinate3()
        self.edge_lines = coin.SoIndexedLineSet()
        for n in (*line_style(OPEN_EDGE, 5), self.edge_coords, self.edge_lines):
            edges.addChild(n)
        # faces reaching the scene box: translucent orange, pulled slightly towards the viewer
        boxes = coin.SoSeparator()
        bmat = coin.SoMaterial()
        bmat.diffuseColor = BOX_FACE
        bmat.emissiveColor = tuple(0.4 * c for c in BOX_FACE)
        bmat.transparency = 0.45
        offset = coin.SoPolygonOffset()
        offset.factor = -1.0
        offset.units = -1.0
        hints = coin.SoShapeHints()
        hints.vertexOrdering = coin.SoShapeHints.UNKNOWN_ORDERING
        hints.faceType = coin.SoShapeHints.CONVEX
        self.box_coords = coin.SoCoordinate3()
        self.box_faces = coin.SoIndexedFaceSet()
        for n in (bmat, offset, hints, self.box_coords, self.box_faces):
            boxes.addChild(n)
        self.overlay.addChild(boxes)
        self.overlay.addChild(edges)
        self.overlay_switch = coin.SoSwitch()
        self.overlay_switch.addChild(self.overlay)
        self.overlay_switch.whichChild = 0 if is_model(vobj.Object) else -1
        vobj.RootNode.addChild(self.overlay_switch)
        self.members_node = coin.SoSeparator()
        vobj.addDisplayMode(self.members_node, "Members")
        self._saved_mode = None
        self.refresh()
        self.refresh_members()
        if getattr(getattr(self.Object, "Proxy", None), "mesh", None) is None:
            # a reopened file: the proxy holds no mesh until the next recompute; bound the
            # tree once the document has finished loading (not inside the restore)
            from PySide import QtCore
            QtCore.QTimer.singleShot(0, self._refresh_restored)

    def _refresh_restored(self):
        try:
            if self.Object.Document is None:
                return
        except ReferenceError:
            return
        self.refresh(fresh=True)
        self.refresh_members()

    def refresh_members(self):
        """Re-colour and re-place the members (membership, kernel or placement changed),
        through nested groups."""
        for m in getattr(self.Object, "Group", []):
            vp = getattr(getattr(m, "ViewObject", None), "Proxy", None)
            if isinstance(vp, ViewProviderFaceton):
                vp.refresh()
            elif isinstance(vp, ViewProviderFacetonGroup) and hasattr(vp, "Object"):
                vp.refresh_members()

    def claimChildren(self):
        obj = getattr(self, "Object", None)
        return list(getattr(obj, "Group", [])) if obj is not None else []

    def updateData(self, obj, prop):
        if prop == "Shape":
            self.refresh()
        elif prop in ("Group", "Kernel", "Placement"):
            self.refresh_members()

    def onChanged(self, vobj, prop):
        pass

    def doubleClicked(self, vobj):
        """A predefined group opens its parameters panel; others do the default."""
        obj = vobj.Object
        if not getattr(obj, "Preset", ""):
            return False
        import FreeCADGui
        from .taskpanels import PresetTaskPanel
        if FreeCADGui.Control.activeDialog():
            return False
        FreeCADGui.Control.showDialog(PresetTaskPanel(obj))
        return True

    def onDelete(self, vobj, subelements):
        """Deleting a group keeps its members: they move up to the group's parent, where
        they are now (in the same undo step as the deletion)."""
        obj = vobj.Object
        if is_model(obj) or subelements:
            return True
        for m in release_members(obj):
            vp = getattr(getattr(m, "ViewObject", None), "Proxy", None)
            if hasattr(vp, "refresh"):
                vp.refresh()
        return True

    def local_mesh(self, fresh: bool = False):
        """The proxy's last mesh (or, with ``fresh``, the tree bounded now) in this object's
        own frame, or None."""
        obj = self.Object
        mesh = getattr(getattr(obj, "Proxy", None), "mesh", None)
        if mesh is None and fresh:
            from ..objects.group import mesh_of
            try:
                mesh = mesh_of(obj)
            except Exception:        # a model that does not bound (bad input): no overlay
                mesh = None
        if mesh is None:
            return None
        import numpy as np
        pl = obj.getGlobalPlacement()
        if pl.isIdentity():
            return mesh.vertices, mesh
        m = pl.inverse().toMatrix()
        a = np.array([[m.A11, m.A12, m.A13, m.A14], [m.A21, m.A22, m.A23, m.A24],
                      [m.A31, m.A32, m.A33, m.A34]])
        return mesh.vertices @ a[:, :3].T + a[:, 3], mesh

    def refresh(self, fresh: bool = False):
        """Rebuild the open-edge and box-face overlays from the proxy's mesh."""
        if not hasattr(self, "edge_coords"):
            return
        got = self.local_mesh(fresh)
        if got is None:
            self.edge_lines.coordIndex.setNum(0)
            self.box_faces.coordIndex.setNum(0)
            return
        verts, mesh = got
        pts = verts.tolist()
        self.edge_coords.point.setNum(0)
        self.box_coords.point.setNum(0)
        if pts:
            self.edge_coords.point.setValues(0, len(pts), pts)
            self.box_coords.point.setValues(0, len(pts), pts)
        idx = []
        for a, b in mesh.open_edges.tolist():
            idx.extend((a, b, -1))
        self.edge_lines.coordIndex.setNum(0)
        if idx:
            self.edge_lines.coordIndex.setValues(0, len(idx), idx)
        fidx = []
        for fi in mesh.box_faces:
            fidx.extend(mesh.faces[fi])
            fidx.append(-1)
        self.box_faces.coordIndex.setNum(0)
        if fidx:
            self.box_faces.coordIndex.setValues(0, len(fidx), fidx)

    # --- used by the drag preview ---------------------------------------------------------
    def hide_shell(self):
        """Hide the Part shell and the overlays (transient; not saved, not undoable)."""
        sw = self.ViewObject.SwitchNode
        if self._saved_mode is None:
            self._saved_mode = sw.whichChild.getValue()
        sw.whichChild = -1
        self.overlay_switch.whichChild = -1

    def show_shell(self):
        if self._saved_mode is not None:
            self.ViewObject.SwitchNode.whichChild = self._saved_mode
            self._saved_mode = None
        self.overlay_switch.whichChild = 0 if is_model(self.Object) else -1
