"""FreeCADCmd tests of the Faceton Workbench: ``freecadcmd -t TestFacetonApp``.

Registered with ``FreeCAD.__unit_test__`` in Init.py; the tests live in tests/app/.
"""

import os
import sys

_here = os.path.dirname(os.path.abspath(__file__))
for _p in (_here, os.path.join(_here, "tests", "app")):
    if _p not in sys.path:
        sys.path.insert(0, _p)

from test_fapp_shapes import *      # noqa: E402,F401,F403
from test_fapp_objects import *     # noqa: E402,F401,F403
from test_fapp_presets import *     # noqa: E402,F401,F403
from test_fapp_persist import *     # noqa: E402,F401,F403
from test_fapp_bim import *         # noqa: E402,F401,F403
from test_fapp_cli import *         # noqa: E402,F401,F403
