# Faceton Workbench: App-side initialisation, run by FreeCAD and FreeCADCmd at start-up.
# Nothing here imports the GUI; FreeCADCmd must be able to load everything App side.
import FreeCAD

FreeCAD.__unit_test__ += ["TestFacetonApp"]
