# Faceton Workbench: GUI registration, run by FreeCAD's GUI at start-up.
#
# FreeCAD executes this file with exec() inside its start-up function, so names defined at
# the top level here are not visible inside the class's methods: every method imports what
# it needs. All the GUI code lives in FacetonWorkbench/gui/; this file only registers it.


class FacetonWorkbench(Workbench):  # noqa: F821 (Workbench is FreeCAD's, given by exec)
    """Facetons: massing with face primitives bounded against each other (the paper's
    adaptive bounding), placed with the mouse or a 6-DoF device."""

    MenuText = "Facetons"
    ToolTip = "Building massing with facetons: oriented points bounded into shells"

    def Initialize(self):
        from FacetonWorkbench.gui import workbench
        workbench.initialize(self)

    def Activated(self):
        from FacetonWorkbench.gui import workbench
        workbench.activated()

    def Deactivated(self):
        from FacetonWorkbench.gui import workbench
        workbench.deactivated()

    def ContextMenu(self, recipient):
        from FacetonWorkbench.gui import workbench
        workbench.context_menu(self, recipient)

    def GetClassName(self):
        return "Gui::PythonWorkbench"


def _faceton_icon():
    import os
    import FacetonWorkbench as package  # the Python package beside this file
    return os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(package.__file__))),
                        "resources", "icons", "FacetonWorkbench.svg")


FacetonWorkbench.Icon = _faceton_icon()
Gui.addWorkbench(FacetonWorkbench())  # noqa: F821
