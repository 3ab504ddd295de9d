"""GUI tests of the Faceton Workbench, run inside the real FreeCAD GUI by run_gui_tests.py.

Nothing is mocked: commands are run with ``FreeCADGui.runCommand``, file dialogs are the
real (Qt) dialogs answered from a timer, devices are real sources (a replayed session file,
a serial port that does not exist), screenshots come from the 3D view.
"""

import json
import math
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
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        QtGui.QApplication.processEvents()
        time.sleep(0.005)


def shot(name, w=1000, h=700, iso=True):
    """Save the active 3D view to SHOTS/name.png and return the path."""
    view = FreeCADGui.ActiveDocument.ActiveView
    if iso:
        view.viewIsometric()
    view.fitAll()
    process(0.1)
    path = os.path.join(SHOTS, name + ".png")
    view.saveImage(path, w, h, "White")
    return path


def answer_file_dialog(path, timeout=10.0):
    """Fill in and accept the next modal file dialog, as a user would."""
    deadline = time.monotonic() + timeout

    def poll():
        dlg = QtGui.QApplication.activeModalWidget()
        if isinstance(dlg, QtGui.QFileDialog):
            dlg.selectFile(path)
            dlg.accept()
        elif time.monotonic() < deadline:
            QtCore.QTimer.singleShot(50, poll)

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
    recs += [{"t": round(t, 4), "button": 1, "pressed": True},
             {"t": round(t + 0.01, 4), "button": 1, "pressed": False}]
    t += 0.02
    for i in range(1, 21):          # disk to (3900, 1500, 1250)
        s = i / 20
        recs.append({"t": round(t, 4), "p": [2000 + 1900 * s, 1500, 2500 - 1250 * s], "q": q})
        t += 0.01
    recs.append({"t": round(t, 4), "button": 0, "pressed": True})
    t += 0.01
    for i in range(1, 21):          # the wall follows: +1000 mm in x
        recs.append({"t": round(t, 4), "p": [3900 + 50 * i, 1500, 1250], "q": q})
        t += 0.01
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
