"""Plain-pytest suites (no FreeCAD): make the repository and the shared scene generators importable."""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
for p in (ROOT, HERE):
    if p not in sys.path:
        sys.path.insert(0, p)

# Fuzz suites explore new examples on every local run; CI replays a fixed set (derandomized),
# so a submission's verdict does not depend on the luck of the draw.
from hypothesis import settings  # noqa: E402

settings.register_profile("ci", derandomize=True, database=None, print_blob=True)
if os.environ.get("CI"):
    settings.load_profile("ci")
