"""GUI tests of the Faceton Workbench, run inside the real FreeCAD GUI by run_gui_tests.py.

Nothing is mocked: commands are run with ``FreeCADGui.runCommand``, file dialogs are the
real (Qt) dialogs answered from a timer, devices are real sources (a replayed session file,
a serial port that does not exist), screenshots come from the 3D view.
"""

import gc
import json
import os
import tempfile
import time
import unittest

import FreeCAD
import FreeCADGui
from PySide import QtCore, QtGui

SHOTS = os.environ.get("FACETON_GUI_SHOTS") or tempfile.mkdtemp(prefix="faceton-shots-")
os.makedirs(SHOTS, exist_ok=True)

BOX = [
    ("west", (0, 1500, 1250), (-1, 0, 0)),
    ("east", (4000, 1500, 1250), (1, 0, 0)),
    ("south", (2000, 0, 1250), (0, -1, 0)),
    ("north", (2000, 3000, 1250), (0, 1, 0)),
    ("floor", (2000, 1500, 0), (0, 0, -1)),
]
ROOF = ("roof", (2000, 1500, 2500), (0, 0, 1))
BOX_VOLUME = 4000.0 * 3000.0 * 2500.0


def process(seconds=0.05):
    """Run the event loop for ``seconds`` (at least once, however late this thread runs)."""
    end = time.monotonic() + seconds
    while True:
        QtGui.QApplication.processEvents()
        if time.monotonic() >= end:
            return
        time.sleep(0.005)


def process_until(cond, timeout=10.0):
    """Run the event loop until ``cond()`` is truthy (returns its value) or ``timeout`` s
    pass (returns it too): a bound for a slow machine, never a timing check."""
    deadline = time.monotonic() + timeout
    while True:
        QtGui.QApplication.processEvents()
        v = cond()
        if v or time.monotonic() > deadline:
            return v
        time.sleep(0.005)


def shot(name, w=1000, h=700, iso=True, direction=None):
    """Save the active 3D view to SHOTS/name.png and return the path. ``direction``: the
    view direction (camera -> scene), default isometric."""
    view = FreeCADGui.ActiveDocument.ActiveView
    FreeCADGui.Selection.clearSelection()        # no selection highlight in the pictures
    if direction is not None:
        view.setViewDirection(direction)
    elif iso:
        view.viewIsometric()
    view.fitAll()
    process(0.1)
    path = os.path.join(SHOTS, name + ".png")
    view.saveImage(path, w, h, "White")
    return path


def answer_file_dialog(path, timeout=10.0):
    """Fill in and accept the next modal file dialog, as a user would: type the path, press
    OK, and again if the dialog was still loading its folder and did not take it."""
    deadline = time.monotonic() + timeout
    state = {"answered": False}

    def poll():
        dlg = QtGui.QApplication.activeModalWidget()
        if isinstance(dlg, QtGui.QFileDialog):
            edit = dlg.findChild(QtGui.QLineEdit, "fileNameEdit")   # the "File name:" box
            edit.setText(path)
            dlg.accept()
            state["answered"] = True
        elif state["answered"]:
            return                      # gone: done
        if time.monotonic() < deadline:
            QtCore.QTimer.singleShot(100, poll)

    QtCore.QTimer.singleShot(50, poll)


def write_session(path, records):
    with open(path, "w") as f:
        f.write(json.dumps({"faceton_session": 1, "source": "gui-test", "created": "now"}) + "\n")
        for r in records:
            f.write(json.dumps(r) + "\n")


def roof_and_grab_session():
    """Rise from the origin to the roof's place and press 'place' (button 1); then carry the
    next disk to the east wall, hold button 0 (grab) and push the wall out by 1 m, release."""
    q = [1.0, 0.0, 0.0, 0.0]
    recs, t = [], 0.0
    for i in range(31):
        s = i / 30
        recs.append({"t": round(t, 4), "p": [2000 * s, 1500 * s, 2500 * s], "q": q})
        t += 0.01
    for i in range(10):             # a user holds still to press a button
        recs.append({"t": round(t, 4), "p": [2000, 1500, 2500], "q": q})
        t += 0.01
    recs += [{"t": round(t, 4), "button": 1, "pressed": True},
             {"t": round(t + 0.01, 4), "button": 1, "pressed": False}]
    t += 0.02
    for i in range(1, 21):          # disk to (3900, 1500, 1250)
        s = i / 20
        recs.append({"t": round(t, 4), "p": [2000 + 1900 * s, 1500, 2500 - 1250 * s], "q": q})
        t += 0.01
    for i in range(10):
        recs.append({"t": round(t, 4), "p": [3900, 1500, 1250], "q": q})
        t += 0.01
    recs.append({"t": round(t, 4), "button": 0, "pressed": True})
    t += 0.01
    for i in range(1, 21):          # the wall follows: +1000 mm in x
        recs.append({"t": round(t, 4), "p": [3900 + 50 * i, 1500, 1250], "q": q})
        t += 0.01
    for i in range(50):             # held there for half a second: the GUI's timer gets a
        recs.append({"t": round(t, 4), "p": [4900, 1500, 1250], "q": q})   # tick in the
        t += 0.01                   # drag (and previews it) even on a slow machine
    recs.append({"t": round(t, 4), "button": 0, "pressed": False})
    recs.append({"t": round(t + 0.01, 4), "p": [4900, 1500, 1250], "q": q})
    return recs


class GuiCase(unittest.TestCase):
    doc = None

    def setUp(self):
        FreeCADGui.activateWorkbench("FacetonWorkbench")
        self.doc = FreeCAD.newDocument("GuiTest")
        FreeCADGui.ActiveDocument.ActiveView.setAnimationEnabled(False)
        self.tmp = tempfile.mkdtemp(prefix="faceton-gui-")
        process()

    def tearDown(self):
        from FacetonWorkbench.gui.device import controller
        controller().disconnect_device()
        if FreeCADGui.Control.activeDialog():
            FreeCADGui.Control.closeDialog()
        FreeCAD.closeDocument(self.doc.Name)
        process()

    def box(self, roof=False):
        from FacetonWorkbench import make
        model = make.make_model(doc=self.doc)
        spec = BOX + ([ROOF] if roof else [])
        f = {n: make.make_faceton(p, nn, parent=model, label=n) for n, p, nn in spec}
        self.doc.recompute()
        return model, f

    def select(self, *objs):
        FreeCADGui.Selection.clearSelection()
        for o in objs:
            FreeCADGui.Selection.addSelection(o)
        process(0.02)

    def run_command(self, name):
        self.assertIn(name, FreeCADGui.listCommands())
        FreeCADGui.runCommand(name)
        process(0.05)

    def gray(self):
        from FacetonWorkbench.gui.viewproviders import GRAY
        return tuple(round(c, 2) for c in GRAY)

    def colour(self, obj):
        return tuple(round(c, 2) for c in obj.ViewObject.ShapeColor[:3])


class TestWorkbench(GuiCase):
    def test_activates_with_toolbars_menu_and_icons(self):
        from FacetonWorkbench.gui import commands
        wb = FreeCADGui.activeWorkbench()
        self.assertEqual(wb.name(), "FacetonWorkbench")
        self.assertTrue(os.path.isfile(wb.Icon))
        mw = FreeCADGui.getMainWindow()
        titles = {tb.windowTitle() for tb in mw.findChildren(QtGui.QToolBar) if tb.isVisible()}
        for t in ("Faceton model", "Faceton groups", "Faceton results", "Faceton device"):
            self.assertIn(t, titles)
        menus = [a.text() for a in mw.menuBar().actions()]
        self.assertIn("&Facetons", menus)
        listed = FreeCADGui.listCommands()
        for name in commands.names():
            self.assertTrue(name.startswith("Faceton_"))
            self.assertIn(name, listed)
            pix = commands.ALL[commands.names().index(name)]().GetResources()["Pixmap"]
            self.assertTrue(os.path.isfile(pix), pix)
            img = QtGui.QImage(pix)           # the SVG renders (Qt's svg plugin)
            self.assertFalse(img.isNull(), pix)
            self.assertEqual(img.width(), 64)
        label = mw.findChild(QtGui.QLabel, "FacetonDeviceStatus")
        self.assertIsNotNone(label)
        self.assertIn("Device", label.text())
        self.box(roof=True)
        shot("gui_workbench_box")
        mw.resize(1400, 900)
        process(0.2)
        mw.grab().save(os.path.join(SHOTS, "gui_window.png"))


class TestModelCommands(GuiCase):
    def test_new_model_then_add_faceton_in_front_of_the_view(self):
        from FacetonWorkbench.objects.common import is_faceton, is_model
        self.run_command("Faceton_NewModel")
        console = [w for w in FreeCADGui.getMainWindow().findChildren(QtGui.QPlainTextEdit)
                   if w.objectName() == "Python console"]
        self.assertTrue(console and "FacetonWorkbench.make.make_model(" in
                        console[0].toPlainText(), "the command echoes its script (macros)")
        models = [o for o in self.doc.Objects if is_model(o)]
        self.assertEqual(len(models), 1)
        self.assertIn(models[0], FreeCADGui.Selection.getSelection())
        view = FreeCADGui.ActiveDocument.ActiveView
        view.viewFront()
        process()
        self.run_command("Faceton_AddFaceton")
        fs = [o for o in models[0].Group if is_faceton(o)]
        self.assertEqual(len(fs), 1)
        n = fs[0].Placement.Rotation.multVec(FreeCAD.Vector(0, 0, 1))
        d = FreeCAD.Vector(view.getViewDirection())
        self.assertAlmostEqual(n.dot(d), -1.0, places=6, msg="the new faceton faces the viewer")
        self.assertEqual(self.colour(fs[0]), self.gray())
        self.assertEqual(len(self.doc.UndoNames), 2, self.doc.UndoNames)

    def test_open_box_shows_open_edges_and_box_faces_then_closes(self):
        model, f = self.box(roof=False)
        vp = model.ViewObject.Proxy
        mesh = model.Proxy.mesh
        self.assertGreater(len(mesh.open_edges), 0)
        self.assertEqual(vp.edge_lines.coordIndex.getNum(), 3 * len(mesh.open_edges))
        self.assertGreater(vp.box_faces.coordIndex.getNum(), 0)
        for o in f.values():
            self.assertEqual(self.colour(o), self.gray(), o.Label)
        shot("gui_open_box")
        from FacetonWorkbench import make
        make.make_faceton(ROOF[1], ROOF[2], parent=model, label="roof")
        self.doc.recompute()
        process()
        self.assertTrue(model.Closed)
        self.assertEqual(vp.edge_lines.coordIndex.getNum(), 0, "a closed box has no open edge")
        self.assertEqual(vp.box_faces.coordIndex.getNum(), 0)
        shot("gui_closed_box")

    def test_group_set_kernel_ungroup(self):
        from FacetonWorkbench.gui.viewproviders import GRAY, RED
        red, gray = tuple(round(c, 2) for c in RED), tuple(round(c, 2) for c in GRAY)
        model, f = self.box(roof=True)
        self.select(f["west"], f["south"], f["north"])
        self.run_command("Faceton_Group")
        grp = [o for o in model.Group if o.Name.startswith("Group")][0]
        self.assertIs(grp.Kernel, f["west"])
        self.assertEqual(self.colour(f["west"]), gray)
        self.assertEqual(self.colour(f["south"]), red)
        self.assertEqual(f["west"].ViewObject.Proxy.ring_switch.whichChild.getValue(), 0)
        self.assertEqual(f["south"].ViewObject.Proxy.ring_switch.whichChild.getValue(), -1)
        self.assertEqual(self.colour(f["east"]), gray, "not a member")
        shot("gui_group", direction=(0.8, 1.0, -0.7))   # from the south-west: kernel and members
        self.select(f["south"])
        self.run_command("Faceton_SetKernel")
        self.assertIs(grp.Kernel, f["south"])
        self.assertEqual(self.colour(f["south"]), gray)
        self.assertEqual(self.colour(f["west"]), red)
        self.assertTrue(model.Closed, "grouping keeps the model closed")
        # deleting a group (Std_Delete, the Delete key) keeps its members in place
        self.select(f["east"], f["roof"])
        self.run_command("Faceton_Group")
        grp2 = [o for o in model.Group if o.Name.startswith("Group") and o is not grp][0]
        name2 = grp2.Name
        self.select(grp2)
        FreeCADGui.runCommand("Std_Delete")
        process()
        self.assertIsNone(self.doc.getObject(name2))
        self.assertIn(f["east"], model.Group)
        self.assertTrue(f["east"].getGlobalPlacement().Base.isEqual(
            FreeCAD.Vector(4000, 1500, 1250), 1e-6))
        self.assertEqual(self.colour(f["east"]), gray)
        self.select(grp)
        name = grp.Name
        self.run_command("Faceton_Ungroup")
        self.assertIsNone(self.doc.getObject(name))
        for n in ("west", "south", "north"):
            self.assertIn(f[n], model.Group)
            self.assertEqual(self.colour(f[n]), gray)
        self.assertTrue(f["west"].getGlobalPlacement().Base.isEqual(
            FreeCAD.Vector(0, 1500, 1250), 1e-6))
        self.doc.recompute()
        self.assertTrue(model.Closed)

    def test_to_solids_closed_and_open(self):
        model, f = self.box(roof=False)
        n = len(self.doc.Objects)
        self.select(model)
        # open: a message box names the facetons with open edges, nothing is made
        seen = {}

        def close_box():
            box = QtGui.QApplication.activeModalWidget()
            if isinstance(box, QtGui.QMessageBox):
                seen["text"] = box.text()
                box.accept()
            else:
                QtCore.QTimer.singleShot(50, close_box)

        os.environ.pop("FACETON_GUI_NO_DIALOGS", None)
        try:
            QtCore.QTimer.singleShot(50, close_box)
            self.run_command("Faceton_ToSolids")
        finally:
            os.environ["FACETON_GUI_NO_DIALOGS"] = "1"
        self.assertIn("not closed", seen.get("text", ""))
        self.assertIn("west", seen["text"])
        self.assertEqual(len(self.doc.Objects), n)
        from FacetonWorkbench import make
        make.make_faceton(ROOF[1], ROOF[2], parent=model)
        self.doc.recompute()
        self.run_command("Faceton_ToSolids")
        solids = [o for o in self.doc.Objects if o.TypeId == "Part::Feature"]
        self.assertEqual(len(solids), 1)
        self.assertAlmostEqual(solids[0].Shape.Volume, BOX_VOLUME, delta=1.0)
        self.assertTrue(solids[0].Shape.isValid())

    def test_export_ifc_through_the_file_dialog(self):
        from FacetonWorkbench import bim
        model, f = self.box(roof=True)
        path = os.path.join(self.tmp, "box.ifc")
        self.select(model)
        answer_file_dialog(path)
        self.run_command("Faceton_ExportIFC")
        self.assertTrue(os.path.isfile(path), "the IFC file is written")
        elements = bim.read_ifc(path)
        self.assertGreaterEqual(len(elements), 1)
        vols = [e.get("volume") for e in elements if e.get("volume")]
        self.assertTrue(any(abs(v - BOX_VOLUME) < 1e3 for v in vols), elements)

    def test_snapping_toggle_and_preferences_page(self):
        from FacetonWorkbench.gui.common import DEFAULTS, pref, ui_file
        before = pref("SnapEnabled")
        action = [a for a in FreeCADGui.getMainWindow().findChildren(QtGui.QAction)
                  if a.objectName() == "Faceton_ToggleSnap"][0]
        self.assertTrue(action.isCheckable())
        action.trigger()                      # what a click on the toolbar button does
        process()
        self.assertEqual(pref("SnapEnabled"), not before)
        self.assertEqual(action.isChecked(), not before)
        action.trigger()
        process()
        self.assertEqual(pref("SnapEnabled"), before)
        form = FreeCADGui.PySideUic.loadUi(ui_file("preferences"))
        entries = {}
        for w in form.findChildren(QtGui.QWidget):
            e = w.property("prefEntry")
            if e:
                e = bytes(e).decode() if not isinstance(e, str) else e
                entries[e] = w
                path = w.property("prefPath")
                path = bytes(path).decode() if not isinstance(path, str) else path
                self.assertEqual(path, "Mod/FacetonWorkbench")
                self.assertTrue(type(w).__name__ != "QWidget")
        self.assertEqual(set(entries), set(DEFAULTS), "every preference is on the page")
        # the page's defaults are the code's defaults
        self.assertAlmostEqual(entries["SnapAngle"].value(), DEFAULTS["SnapAngle"])
        self.assertEqual(entries["RateHz"].value(), DEFAULTS["RateHz"])


class TestDevice(GuiCase):
    def tearDown(self):
        from FacetonWorkbench.gui.common import DEFAULTS, set_pref
        for k in ("SourceKind", "SourcePort"):
            set_pref(k, DEFAULTS[k])
        super().tearDown()

    def faceton_threads(self):
        import threading
        return [t.name for t in threading.enumerate() if t.name.startswith("faceton-")
                and t.is_alive()]

    def test_missing_device_gives_a_clear_status_and_stops_cleanly(self):
        from FacetonWorkbench.gui.common import set_pref
        from FacetonWorkbench.gui.device import controller
        self.box()
        set_pref("SourceKind", 1)                       # serial
        set_pref("SourcePort", "/dev/faceton-no-such-port")
        self.run_command("Faceton_ConnectDevice")
        ctl = controller()
        self.assertTrue(ctl.connected)
        label = FreeCADGui.getMainWindow().findChild(QtGui.QLabel, "FacetonDeviceStatus")
        # the reader thread tries the port, the pump's timer shows its message: wait for it
        process_until(lambda: "faceton-no-such-port" in label.text())
        self.assertIn("faceton-no-such-port", label.text())
        self.assertNotIn("connected,", label.text())
        t0 = time.monotonic()
        self.run_command("Faceton_DisconnectDevice")
        self.assertLess(time.monotonic() - t0, 5.0)
        self.assertFalse(ctl.connected)
        self.assertEqual(self.faceton_threads(), [])
        self.assertIn("not connected", label.text())

    def test_bad_url_and_no_model_are_refused(self):
        from FacetonWorkbench.gui.device import controller
        ctl = controller()
        self.assertFalse(ctl.connect_device("serial:/dev/x?format=nonsense"))  # no model yet
        self.box()
        self.assertFalse(ctl.connect_device("nonsense"))
        self.assertFalse(ctl.connect_device("serial:/dev/x?format=nonsense"))
        self.assertFalse(ctl.connect_device("replay:" + os.path.join(self.tmp, "none.jsonl")))
        bad = os.path.join(self.tmp, "bad.jsonl")
        with open(bad, "w") as fh:
            fh.write("this is not a session\n")
        self.assertFalse(ctl.connect_device("replay:" + bad))
        self.assertFalse(ctl.connected)
        self.assertEqual(self.faceton_threads(), [])

    def test_replayed_session_places_grabs_and_undoes_in_the_gui(self):
        from FacetonWorkbench.gui.device import SPACEBALL, controller
        model, f = self.box(roof=False)
        path = os.path.join(self.tmp, "session.jsonl")
        write_session(path, roof_and_grab_session())
        self.select(model)
        sb = FreeCAD.ParamGet(SPACEBALL)
        sb.SetBool("Translations", True)
        answer_file_dialog(path)
        self.run_command("Faceton_ReplaySession")
        ctl = controller()
        self.assertTrue(ctl.connected)
        self.assertFalse(sb.GetBool("Translations", True), "camera paused while driving")
        self.assertTrue(ctl.drain(30.0), "the replay ends")
        self.assertTrue(model.Closed, "the placed roof closes the box")
        self.assertAlmostEqual(model.Volume, 5000.0 * 3000.0 * 2500.0, delta=10.0,
                               msg="the grabbed east wall moved out by 1 m")
        self.assertAlmostEqual(f["east"].Placement.Base.x, 5000.0, delta=1e-6)
        self.assertGreater(len(ctl.frames), 0, "the drag was previewed from the kernel")
        active = [o for o in self.doc.Objects if getattr(o, "State", "") == "Active"]
        self.assertEqual(len(active), 1)
        self.assertGreater(active[0].Placement.Base.x, 4800.0, "the new disk follows")
        shot("gui_replay_result")
        self.run_command("Faceton_DisconnectDevice")
        self.assertTrue(sb.GetBool("Translations", False), "camera motion restored")
        names = list(self.doc.UndoNames)
        from FacetonWorkbench import binding
        self.assertEqual(names[:4], [binding.CARRY, "Grab east", binding.CARRY, binding.CARRY],
                         "one undo step per gesture, none per pose")
        grab = [n for n in names if n.startswith("Grab")]
        self.assertEqual(len(grab), 1, names)
        # undo back to before the grab: one step for the disk's last move, one for the grab
        for _ in range(len(names)):
            if self.doc.UndoNames[0].startswith("Grab"):
                break
            self.doc.undo()
        self.assertTrue(self.doc.UndoNames[0].startswith("Grab"), self.doc.UndoNames)
        self.doc.undo()
        self.doc.recompute()
        self.assertAlmostEqual(f["east"].Placement.Base.x, 4000.0, delta=1e-6)
        self.assertAlmostEqual(model.Volume, BOX_VOLUME, delta=10.0)
        self.doc.undo()            # carrying the new disk to the wall
        self.doc.undo()            # carrying the roof up, and placing it
        self.doc.recompute()
        self.assertFalse(model.Closed)
        self.assertEqual(len(model.Group), len(BOX), "the roof left the model")

    def test_drag_preview_is_a_coin_mesh_and_shells_come_back(self):
        from FacetonWorkbench.devices import Pose
        from FacetonWorkbench.gui.device import controller
        model, f = self.box(roof=True)
        path = os.path.join(self.tmp, "anchor.jsonl")
        write_session(path, [{"t": 0.0, "p": [0, 0, 0], "q": [1, 0, 0, 0]}])
        ctl = controller()
        self.assertTrue(ctl.connect_device("replay:" + path, model=model))
        self.assertTrue(ctl.drain(10.0))
        b = ctl.binding
        b.target.Placement = FreeCAD.Placement(FreeCAD.Vector(2000, 1500, 2400),
                                               FreeCAD.Rotation())
        b._drive(b.target)
        b.feed(Pose((0, 0, 0)))
        self.assertIs(b.grab(), f["roof"])
        for i in range(1, 11):
            b.feed(Pose((0, 0, 150.0 * i)))
            ctl.pump()
        vp = model.ViewObject.Proxy
        self.assertEqual(vp.ViewObject.SwitchNode.whichChild.getValue(), -1, "shell hidden")
        self.assertIsNotNone(ctl.preview)
        self.assertEqual(ctl.preview.faces.coordIndex.getNum()
                         + ctl.preview.box_faces.coordIndex.getNum() > 0, True)
        self.assertAlmostEqual(model.Shape.BoundBox.ZMax, 2500.0, places=3,
                               msg="no B-rep rebuild while dragging")
        self.assertGreater(gc.get_freeze_count(), 0, "the heap is frozen out of gc while dragging")
        shot("gui_drag_preview")
        b.release()
        process()
        self.assertIsNone(ctl.preview)
        self.assertEqual(gc.get_freeze_count(), 0, "and back in the collector after the drag")
        self.assertNotEqual(vp.ViewObject.SwitchNode.whichChild.getValue(), -1)
        self.assertAlmostEqual(model.Shape.BoundBox.ZMax, 4000.0, places=3)
        self.assertAlmostEqual(model.Volume, 4000.0 * 3000.0 * 4000.0, delta=10.0)

    def test_preview_gc_freeze_nests_and_leaves_a_foreign_freeze_alone(self):
        from FacetonWorkbench.gui.preview import MeshPreview
        self.assertEqual(gc.get_freeze_count(), 0)
        a = MeshPreview()
        n = gc.get_freeze_count()
        self.assertGreater(n, 0)
        b = MeshPreview()                       # a second preview does not freeze again
        self.assertEqual(gc.get_freeze_count(), n)
        a.remove()
        a.remove()                              # twice: no second unfreeze
        self.assertEqual(gc.get_freeze_count(), n, "still frozen while b is shown")
        b.remove()
        self.assertEqual(gc.get_freeze_count(), 0)
        gc.freeze()                             # somebody else's freeze
        try:
            n = gc.get_freeze_count()
            c = MeshPreview()
            c.remove()
            self.assertEqual(gc.get_freeze_count(), n, "a foreign freeze is not undone")
        finally:
            gc.unfreeze()


def task_button(which):
    """The OK or Cancel button of the open task panel, as the user sees it."""
    for box in FreeCADGui.getMainWindow().findChildren(QtGui.QDialogButtonBox):
        b = box.button(which)
        if b is not None and b.isVisible():
            return b
    return None


class TestPresets(GuiCase):
    def panel_form(self):
        forms = [w for w in QtGui.QApplication.allWidgets()
                 if w.objectName() == "FacetonPresetPanel" and w.isVisible()]
        self.assertEqual(len(forms), 1, "one parameters panel is open")
        return forms[0]

    def test_each_predefined_group_with_its_task_panel(self):
        from FacetonWorkbench.gui import presets
        from FacetonWorkbench.objects.common import is_faceton
        if not presets.available():
            self.skipTest(presets.missing_message())
        model, f = self.box(roof=True)
        self.select(model)
        counts = {}
        for kind, suffix, _, _ in presets.PRESETS:
            n, undo = len(model.Group), len(self.doc.UndoNames)
            self.run_command("Faceton_Add" + suffix)
            form = self.panel_form()
            grp = model.Group[-1]
            self.assertEqual(grp.Preset, kind)
            form.findChild(QtGui.QDoubleSpinBox, "ScaleX").setValue(900.0)   # live preview
            process()
            self.assertAlmostEqual(grp.Scale.x, 900.0)
            if kind == "cylinder":
                form.findChild(QtGui.QSpinBox, "Segments").setValue(7)
                process()
                self.assertEqual(len([m for m in grp.Group if is_faceton(m)]), 7)
            task_button(QtGui.QDialogButtonBox.Ok).click()
            process()
            self.assertFalse(FreeCADGui.Control.activeDialog())
            self.assertEqual(len(model.Group), n + 1, kind)
            self.assertEqual(len(self.doc.UndoNames), undo + 1, "add + edits: one undo step")
            counts[kind] = len(grp.Group)
        self.assertEqual(counts["dual"], 2)
        self.assertEqual(counts["quad_pillar"], 4)
        # the user moves them apart, next to the box (the view shows the groups in place)
        spots = {"dual": (-3000, 0, 0), "triple_beam": (-3000, 4000, 0),
                 "triple_corner": (6000, 0, 0), "quad_pillar": (6000, 4000, 0),
                 "cylinder": (2000, 6000, 0)}
        for o in model.Group:
            if getattr(o, "Preset", "") in spots:
                o.Placement = FreeCAD.Placement(FreeCAD.Vector(*spots[o.Preset]),
                                                FreeCAD.Rotation())
        self.doc.recompute()
        shot("gui_presets")
        # Cancel on an add removes the new group again
        n = len(model.Group)
        self.run_command("Faceton_AddDual")
        self.panel_form()
        task_button(QtGui.QDialogButtonBox.Cancel).click()
        process()
        self.assertEqual(len(model.Group), n)
        # edit an existing group, then cancel: the parameters come back
        pillar = [o for o in model.Group if getattr(o, "Preset", "") == "quad_pillar"][0]
        self.select(pillar)
        self.run_command("Faceton_EditPreset")
        form = self.panel_form()
        form.findChild(QtGui.QDoubleSpinBox, "ScaleZ").setValue(5000.0)
        process()
        self.assertAlmostEqual(pillar.Scale.z, 5000.0)
        task_button(QtGui.QDialogButtonBox.Cancel).click()
        process()
        self.assertAlmostEqual(pillar.Scale.z, 300.0)


class TestMoreCommands(GuiCase):
    def tearDown(self):
        from FacetonWorkbench.gui.device import controller
        controller().disconnect_device()
        super().tearDown()

    def anchor_session(self, n=1, loop=False):
        path = os.path.join(self.tmp, "anchor.jsonl")
        recs = [{"t": 0.01 * i, "p": [10.0 * i, 0, 0], "q": [1, 0, 0, 0]} for i in range(n)]
        write_session(path, recs)
        return path

    def test_place_command_places_the_active_disk(self):
        from FacetonWorkbench.gui.device import controller
        model, f = self.box()
        ctl = controller()
        self.assertTrue(ctl.connect_device("replay:" + self.anchor_session(), model=model))
        self.assertTrue(ctl.drain(10.0))
        active = ctl.binding.target
        self.assertEqual(active.State, "Active")
        n = len(model.Group)
        self.run_command("Faceton_Place")
        self.assertEqual(active.State, "Placed")
        self.assertIn(active, model.Group)
        self.assertEqual(len(model.Group), n + 1)
        self.assertIsNot(ctl.binding.target, active)
        self.assertEqual(ctl.binding.target.State, "Active")

    def test_record_session_while_replaying(self):
        from FacetonWorkbench.devices import load_session
        from FacetonWorkbench.gui.device import controller
        model, f = self.box()
        src = os.path.join(self.tmp, "source.jsonl")
        write_session(src, [{"t": 0.01 * i, "p": [i, 0, 0], "q": [1, 0, 0, 0]}
                            for i in range(40)])
        ctl = controller()
        # looping: poses keep coming however long the file dialog takes to be answered
        self.assertTrue(ctl.connect_device("replay:" + src + "?loop=1", model=model))
        out = os.path.join(self.tmp, "recorded.jsonl")
        answer_file_dialog(out)
        self.run_command("Faceton_RecordSession")        # starts recording
        self.assertTrue(ctl.recording)
        process_until(lambda: ctl.recorder is not None and ctl.recorder.count >= 30)
        self.run_command("Faceton_RecordSession")        # stops it
        self.assertFalse(ctl.recording)
        header, records = load_session(out)
        poses = [r[2].position[0] for r in records if r[0] == "pose"]
        self.assertGreaterEqual(len(poses), 30)
        self.assertEqual(header["source"], "replay:" + src + "?loop=1")
        # what the source played, in its order: x counts up by 1 and wraps to 0 at the loop
        self.assertTrue(all(b == a + 1 or b == 0.0 for a, b in zip(poses, poses[1:])), poses)

    def test_preferences_command_shows_the_page(self):
        seen = {}

        def close_prefs():
            dlg = QtGui.QApplication.activeModalWidget()
            if dlg is None:
                QtCore.QTimer.singleShot(100, close_prefs)
                return
            seen["title"] = dlg.windowTitle()
            seen["page"] = bool([w for w in dlg.findChildren(QtGui.QWidget)
                                 if w.objectName() == "FacetonPreferences"])
            seen["source"] = bool([w for w in dlg.findChildren(QtGui.QComboBox)
                                   if w.objectName() == "comboSource"])
            dlg.reject()

        QtCore.QTimer.singleShot(300, close_prefs)
        self.run_command("Faceton_Preferences")
        self.assertTrue(seen.get("page"), seen)
        self.assertTrue(seen.get("source"), seen)

    def test_closing_the_document_while_driving_disconnects_cleanly(self):
        import threading
        from FacetonWorkbench.gui.device import controller
        model, f = self.box()
        ctl = controller()
        path = self.anchor_session(n=50)
        self.assertTrue(ctl.connect_device("replay:" + path + "?loop=1", model=model))
        # driving: the replay's poses reach the disk through the pump
        process_until(lambda: ctl.binding is not None and ctl.binding.samples >= 5)
        self.assertGreaterEqual(ctl.binding.samples, 5)
        other = FreeCAD.newDocument("Other")       # tearDown closes self.doc; keep a doc
        FreeCAD.closeDocument(self.doc.Name)
        self.doc = other
        process_until(lambda: not ctl.connected)    # the pump's next tick notices, lets go
        self.assertFalse(ctl.connected)
        alive = [t.name for t in threading.enumerate()
                 if t.name.startswith("faceton-") and t.is_alive()]
        self.assertEqual(alive, [])


class TestReopen(GuiCase):
    def test_saved_file_reopens_with_its_view_providers(self):
        from FacetonWorkbench import make
        from FacetonWorkbench.gui.viewproviders import (ViewProviderFaceton,
                                                        ViewProviderFacetonGroup)
        model, f = self.box(roof=False)
        make.make_group([f["west"], f["south"]], kernel=f["west"])
        self.doc.recompute()
        path = os.path.join(self.tmp, "box.FCStd")
        model_name = model.Name
        self.doc.saveAs(path)
        FreeCAD.closeDocument(self.doc.Name)
        process()
        self.doc = FreeCAD.openDocument(path)
        process(0.3)                                # the deferred overlay refresh runs
        objs = {o.Label: o for o in self.doc.Objects}
        self.assertIsInstance(objs["west"].ViewObject.Proxy, ViewProviderFaceton)
        self.assertEqual(objs["west"].ViewObject.DisplayMode, "Disk")
        model = self.doc.getObject(model_name)
        vp = model.ViewObject.Proxy
        self.assertIsInstance(vp, ViewProviderFacetonGroup)
        self.assertGreater(vp.edge_lines.coordIndex.getNum(), 0,
                           "open edges shown again without a recompute")
        red = tuple(round(c, 2) for c in __import__(
            "FacetonWorkbench.gui.viewproviders", fromlist=["RED"]).RED)
        self.assertEqual(self.colour(objs["south"]), red)
        self.assertEqual(objs["west"].ViewObject.Proxy.ring_switch.whichChild.getValue(), 0)


class TestSpaceball(GuiCase):
    def test_pause_restore_and_recover_after_a_crash(self):
        from FacetonWorkbench.gui.device import SPACEBALL, SpaceballPause
        grp = FreeCAD.ParamGet(SPACEBALL)
        grp.RemBool("Translations")
        grp.SetBool("Rotations", False)            # the user's own choice, kept
        p = SpaceballPause()
        p.pause()
        self.assertFalse(grp.GetBool("Translations", True))
        self.assertFalse(grp.GetBool("Rotations", True))
        p.restore()
        self.assertNotIn("Translations", grp.GetBools(), "absent before, absent after")
        self.assertFalse(grp.GetBool("Rotations", True))
        grp.SetBool("Rotations", True)
        SpaceballPause().pause()                   # ... and FreeCAD dies here
        self.assertFalse(grp.GetBool("Rotations", True))
        self.assertTrue(SpaceballPause.recover())  # what the next start does
        self.assertTrue(grp.GetBool("Rotations", False))
        self.assertNotIn("Translations", grp.GetBools())
        self.assertFalse(SpaceballPause.recover(), "nothing left to recover")


class TestSpaceMouse(GuiCase):
    def test_recorded_spacemouse_reports_carry_and_place_the_disk(self):
        """A SpaceMouse's recorded HID reports (the honest stand-in for the device): the
        cap pushed away carries the yellow disk along +Y, button 1 places it."""
        from FacetonWorkbench.devices.hid_source import write_hidlog
        from FacetonWorkbench.gui.device import controller
        model, f = self.box()
        log = os.path.join(self.tmp, "push.hidlog")

        def i16(v):
            return [v & 0xFF, (v >> 8) & 0xFF]

        zero_t, zero_r = bytes([1] + [0] * 6), bytes([2] + [0] * 6)
        push = bytes([1] + i16(0) + i16(-300 & 0xFFFF) + i16(0))   # device -y: away
        reports = [(0.0, zero_t), (0.0, zero_r)]
        reports += [(0.05 + 0.05 * i, push) for i in range(10)]
        reports += [(0.6, zero_t), (0.8, bytes([3, 0x02])), (0.85, bytes([3, 0x00])),
                    (1.0, zero_t)]
        write_hidlog(log, reports)
        ctl = controller()
        self.assertTrue(ctl.connect_device("spacemouse:?replay=" + log, model=model))
        start = ctl.binding.target
        p0 = start.getGlobalPlacement().Base
        deadline = time.monotonic() + 15.0         # a wait for the event, not a timing check
        while start.State != "Placed" and time.monotonic() < deadline:
            process(0.05)
        self.assertEqual(start.State, "Placed", "button 1 placed the disk")
        self.assertIn(start, model.Group)
        moved = start.getGlobalPlacement().Base - p0
        self.assertGreater(moved.y, 100.0, moved)
        self.assertLess(abs(moved.x) + abs(moved.z), 1.0, moved)
        nxt = ctl.binding.target
        self.assertIsNot(nxt, start)
        self.assertEqual(nxt.State, "Active")


def send_mouse(widget, kind, pos, button=QtCore.Qt.LeftButton, buttons=QtCore.Qt.LeftButton):
    """A real Qt mouse event into ``widget`` (what QTest would send; no QtTest here)."""
    ev = QtGui.QMouseEvent(kind, QtCore.QPointF(pos), button, buttons, QtCore.Qt.NoModifier)
    QtGui.QApplication.sendEvent(widget, ev)


def send_key(widget, key):
    for kind in (QtCore.QEvent.KeyPress, QtCore.QEvent.KeyRelease):
        QtGui.QApplication.sendEvent(widget, QtGui.QKeyEvent(kind, key, QtCore.Qt.NoModifier))


class TestPushPull(GuiCase):
    def test_mouse_pushes_the_roof_up_in_one_undo_step(self):
        from FacetonWorkbench.gui import pushpull
        model, f = self.box(roof=True)
        view = FreeCADGui.ActiveDocument.ActiveView
        view.viewIsometric()
        view.fitAll()
        process(0.2)
        self.run_command("Faceton_PushPull")
        tool = pushpull.current()
        self.assertFalse(tool.done)
        roof = f["roof"]
        widget = view.graphicsView().viewport()
        x, y = view.getPointOnScreen(roof.getGlobalPlacement().Base)
        h = widget.height()
        start = QtCore.QPoint(int(x), int(h - y))             # Coin counts y from the bottom
        undo = len(self.doc.UndoNames)
        z0, vol0 = roof.Placement.Base.z, model.Volume
        E = QtCore.QEvent
        send_mouse(widget, E.MouseButtonPress, start)
        process(0.1)
        self.assertIsNotNone(tool.binding, "the press on the roof's disk grabbed it")
        for i in range(1, 11):
            send_mouse(widget, E.MouseMove, QtCore.QPoint(start.x(), start.y() - 8 * i),
                       button=QtCore.Qt.NoButton)
            process(0.03)
        self.assertIsNotNone(tool.preview, "the drag is previewed from the kernel")
        send_mouse(widget, E.MouseButtonRelease, QtCore.QPoint(start.x(), start.y() - 80),
                   buttons=QtCore.Qt.NoButton)
        process(0.2)
        self.assertIsNone(tool.binding)
        self.assertGreater(roof.Placement.Base.z, z0 + 100.0, "mouse up: roof up")
        self.assertGreater(model.Volume, vol0)
        self.assertTrue(model.Closed)
        self.assertEqual(len(self.doc.UndoNames), undo + 1)
        self.assertTrue(self.doc.UndoNames[0].startswith("Grab"))
        send_key(widget, QtCore.Qt.Key_Escape)
        process(0.1)
        self.assertTrue(tool.done)
        self.doc.undo()
        self.assertAlmostEqual(roof.Placement.Base.z, z0)
