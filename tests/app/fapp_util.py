"""Shared helpers of the FreeCADCmd tests (tests/app): documents, scenes, subprocesses."""

import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import FreeCAD

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
if REPO not in sys.path:
    sys.path.insert(0, REPO)

FACETON_BIN = os.path.join(REPO, "bin", "faceton")
EXAMPLES = os.path.join(REPO, "examples")

#: a 4 m x 3 m x 2.5 m box: walls, roof and floor (volume 30 m^3)
BOX = [
    ("west", (0, 1500, 1250), (-1, 0, 0)),
    ("east", (4000, 1500, 1250), (1, 0, 0)),
    ("south", (2000, 0, 1250), (0, -1, 0)),
    ("north", (2000, 3000, 1250), (0, 1, 0)),
    ("roof", (2000, 1500, 2500), (0, 0, 1)),
    ("floor", (2000, 1500, 0), (0, 0, -1)),
]
BOX_VOLUME = 4000.0 * 3000.0 * 2500.0


class DocTestCase(unittest.TestCase):
    """A fresh document per test (undo enabled), closed afterwards; a temp folder too."""

    def setUp(self):
        self.doc = FreeCAD.newDocument("FacetonTest")
        self.doc.UndoMode = 1
        self.tmp = tempfile.mkdtemp(prefix="faceton-app-")

    def tearDown(self):
        FreeCAD.closeDocument(self.doc.Name)
        shutil.rmtree(self.tmp, ignore_errors=True)

    def box_model(self, spec=BOX):
        from FacetonWorkbench import make
        model = make.make_model(doc=self.doc)
        facetons = {name: make.make_faceton(p, n, parent=model, label=name)
                    for name, p, n in spec}
        self.doc.recompute()
        return model, facetons

    def write_scene(self, name, data):
        path = os.path.join(self.tmp, name)
        with open(path, "w") as fh:
            fh.write(data if isinstance(data, str) else json.dumps(data))
        return path


def scene_dict(spec=BOX, ground=0):
    return {"format": "faceton-scene", "version": 1, "units": "mm", "ground": ground,
            "facetons": [{"name": n, "point": list(p), "normal": list(q)} for n, p, q in spec]}


def run(cmd, **kw):
    """Run a command; return CompletedProcess with text output (never raises on rc != 0)."""
    env = dict(os.environ)
    env.pop("PYTHONHOME", None)
    env["PYTHONPATH"] = REPO
    return subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=300, **kw)


def run_freecadcmd(script: str, **env_extra):
    """Run ``script`` (Python source) in a fresh FreeCADCmd process; return its JSON result.

    The script must print one line ``RESULT <json>``.
    """
    folder = tempfile.mkdtemp(prefix="faceton-fc-")
    try:
        path = os.path.join(folder, "probe.py")
        with open(path, "w") as fh:
            fh.write(f"import sys\nsys.path.insert(0, {REPO!r})\n" + script)
        env = dict(os.environ, **{k: str(v) for k, v in env_extra.items()})
        proc = subprocess.run(["freecadcmd", path], capture_output=True, text=True, env=env,
                              timeout=300)
        for line in proc.stdout.splitlines():
            if "RESULT " in line:
                return json.loads(line.split("RESULT ", 1)[1])
        raise AssertionError(f"no RESULT from freecadcmd (rc {proc.returncode}):\n"
                             f"{proc.stdout[-2000:]}\n{proc.stderr[-2000:]}")
    finally:
        shutil.rmtree(folder, ignore_errors=True)
