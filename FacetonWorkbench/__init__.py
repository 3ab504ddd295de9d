"""Faceton Workbench: face primitives with adaptive bounds, as a FreeCAD workbench.

Layers (see README): ``bounding`` and ``devices`` are pure Python/numpy and never import
FreeCAD or Qt; ``objects``, ``shapes``, ``bim`` and ``make`` are App side and load in
FreeCADCmd; ``gui`` holds everything that imports FreeCADGui, PySide or pivy.
"""

__version__ = "0.1.0"
