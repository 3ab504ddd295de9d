"""Drag-preview benchmark in the real FreeCAD GUI (under Xvfb).

Run ``/usr/bin/python3 bench/bench_gui.py [frames]``: it starts ``freecad`` under
``xvfb-run`` with a temporary HOME that links this repository as a user module, runs itself
inside the GUI and prints the table. (Inside FreeCAD it is ``freecad bench/bench_gui.py``.)

What is measured, for two 100-faceton models -- ``grid``: 16 closed boxes of 6 facetons and
a 4-faceton pillar; ``tower``: one round tower whose 100 facetons all bound each other --
while a device grab drags a roof up and down, frame by frame:

* **preview** (what the workbench does): the binding applies the pose (clutch, Placement),
  the kernel bounds the model (``bounding.bound`` via the model's tree) and the mesh is
  uploaded into Coin (``gui.preview.MeshPreview``); the split is kernel / upload / binding,
  and the kernel row includes reading the facetons from the document (``tree_of``, also
  shown on its own line);
* **bound alone here**: the same facetons bounded in the same process with no drag and no
  redraw in between (best of 20) -- the reference for the kernel row. It is ~10-15 % above
  the same call in a plain ``/usr/bin/python3``, because FreeCAD runs CPython from the
  shared ``libpython3.11.so`` (Debian's ``/usr/bin/python3`` is linked statically); a
  redraw between frames adds ~1 ms of CPU time to the next kernel call (the software
  renderer under Xvfb evicts the caches);
* **release**: the one Part rebuild when the gesture ends (``doc.recompute()``);
* **baseline**, side by side on the same model and poses: rebuild the Part shells every
  frame (Placement + ``doc.recompute()``: kernel, B-rep, view-provider updates), i.e. what
  a drag costs without the preview. The redraw (``processEvents``) is outside both timings.

Times are medians (and 90th percentiles) of wall-clock milliseconds per frame on this
machine; the ratio is baseline / preview. The 16 ms target is one 60 Hz frame.
"""

import os
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
TARGET_MS = 16.0


def model_100(make, doc):
    """16 closed 4 m x 3 m x 2.5 m boxes on a 4 x 4 grid (96 facetons) and a pillar (4)."""
    model = make.make_model(doc=doc, name="Bench")
    k = 0
    for i in range(4):
        for j in range(4):
            x0, y0 = i * 7000.0, j * 6000.0
            for p, n in (((x0, y0 + 1500, 1250), (-1, 0, 0)),
                         ((x0 + 4000, y0 + 1500, 1250), (1, 0, 0)),
                         ((x0 + 2000, y0, 1250), (0, -1, 0)),
                         ((x0 + 2000, y0 + 3000, 1250), (0, 1, 0)),
                         ((x0 + 2000, y0 + 1500, 2500), (0, 0, 1)),
                         ((x0 + 2000, y0 + 1500, 0), (0, 0, -1))):
                make.make_faceton(p, n, parent=model, label=f"F{k}")
                k += 1
    for p, n in (((-3000, -3000, 2000), (-1, 0, 0)), ((-2600, -3000, 2000), (1, 0, 0)),
                 ((-2800, -3200, 2000), (0, -1, 0)), ((-2800, -2800, 2000), (0, 1, 0))):
        make.make_faceton(p, n, parent=model, label=f"F{k}")
        k += 1
    doc.recompute()
    return model, k


def tower_100(make, doc):
    """One round tower: 98 walls round a circle of 5 m radius, a roof and a floor (100
    facetons bounding each other in one closed shell -- the kernel's harder case)."""
    import math
    model = make.make_model(doc=doc, name="Tower")
    n = 98
    for k in range(n):
        a = 2 * math.pi * k / n
        make.make_faceton((5000 * math.cos(a), 5000 * math.sin(a), 1500),
                          (math.cos(a), math.sin(a), 0), parent=model, label=f"W{k}")
    make.make_faceton((0, 0, 3000), (0, 0, 1), parent=model, label="roof")
    make.make_faceton((0, 0, 0), (0, 0, -1), parent=model, label="floor")
    doc.recompute()
    return model, n + 2


MODELS = {
    "grid": (model_100, "F28", "16 closed boxes on a grid and a pillar"),
    "tower": (tower_100, "roof", "one round tower, 98 walls + roof + floor, one shell"),
}


def pct(values, q):
    s = sorted(values)
    return s[min(len(s) - 1, int(round(q * (len(s) - 1))))]


def run_in_gui(frames=120, which="grid"):
    import FreeCAD
    import FreeCADGui
    from PySide import QtGui

    from FacetonWorkbench import binding as bindmod
    from FacetonWorkbench import bounding
    from FacetonWorkbench import make
    from FacetonWorkbench.devices import Pose
    from FacetonWorkbench.gui.preview import MeshPreview, model_mesh
    from FacetonWorkbench.objects import group

    FreeCADGui.activateWorkbench("FacetonWorkbench")
    doc = FreeCAD.newDocument("BenchGui")
    build, grab_label, what = MODELS[which]
    model, n = build(make, doc)
    view = FreeCADGui.ActiveDocument.ActiveView
    view.viewIsometric()
    view.fitAll()
    QtGui.QApplication.processEvents()
    mesh0 = model_mesh(model)
    roof = [o for o in model.Group if o.Label == grab_label][0]   # a roof is dragged

    def poses():
        # up 600 mm and back down, 10 mm a frame (a smooth hand)
        for i in range(frames):
            z = 10.0 * (i if i < frames // 2 else frames - i)
            yield Pose((0.0, 0.0, z))

    # --- preview: the binding drives, the GUI previews --------------------------------
    b = bindmod.Binding(model)
    b.start(roof.getGlobalPlacement())           # the active disk sits on the roof
    b.feed(Pose((0.0, 0.0, 0.0)))
    grabbed = b.grab()
    assert grabbed is roof, grabbed.Label
    preview = MeshPreview(view)
    vp = model.ViewObject.Proxy
    vp.hide_shell()
    t_bind, t_tree, t_kernel, t_upload, t_frame = [], [], [], [], []
    ground, margin = model.Proxy.ground(model), model.Proxy.margin(model)
    for pose in poses():
        t0 = time.perf_counter()
        b.feed(pose)
        t1 = time.perf_counter()
        tree = group.tree_of(model)               # model_mesh(model), in its two steps
        t1b = time.perf_counter()
        mesh = group.bound_tree(tree, ground, margin)
        t2 = time.perf_counter()
        preview.show(mesh)
        t3 = time.perf_counter()
        QtGui.QApplication.processEvents()
        t_bind.append((t1 - t0) * 1e3)
        t_tree.append((t1b - t1) * 1e3)
        t_kernel.append((t2 - t1) * 1e3)     # document read + bound, as model_mesh
        t_upload.append((t3 - t2) * 1e3)
        t_frame.append((t3 - t0) * 1e3)
    faces = len(mesh.faces)
    # the same facetons bounded in this process with no drag and no redraw in between
    facetons = group.flatten(group.tree_of(model))
    t_alone = []
    for _ in range(20):
        t0 = time.perf_counter()
        bounding.bound(facetons, ground=ground, margin=margin)
        t_alone.append((time.perf_counter() - t0) * 1e3)
    t0 = time.perf_counter()
    b.release()                                   # one recompute: Part shells rebuilt
    t_release = (time.perf_counter() - t0) * 1e3
    preview.remove()
    vp.show_shell()
    b.close()
    undo_steps = [u for u in doc.UndoNames if u.startswith("Grab")]

    # --- baseline: Part rebuild every frame ----------------------------------------------
    base = roof.Placement
    t_base = []
    for pose in poses():
        t0 = time.perf_counter()
        roof.Placement = FreeCAD.Placement(base.Base + FreeCAD.Vector(*pose.position),
                                           base.Rotation)
        doc.recompute()
        t_base.append((time.perf_counter() - t0) * 1e3)
        QtGui.QApplication.processEvents()          # the redraw, outside both timings
    roof.Placement = base
    doc.recompute()

    med = statistics.median
    rows = [
        ("binding (clutch + Placement)", t_bind),
        ("kernel (bound 100 facetons)", t_kernel),
        ("  of which reading the document", t_tree),
        ("mesh upload to Coin", t_upload),
        ("preview frame total", t_frame),
        ("baseline: Part rebuild per frame", t_base),
    ]
    lines = [f"bench_gui [{which}: {what}]: {n} facetons, {faces} faces in the preview mesh, "
             f"{frames} frames (FreeCAD {'.'.join(FreeCAD.Version()[:3])}, GUI under Xvfb)",
             f"{'step':36s} {'median ms':>10s} {'p90 ms':>9s}"]
    for name, v in rows:
        lines.append(f"{name:36s} {med(v):10.2f} {pct(v, 0.9):9.2f}")
    lines.append(f"{'Part rebuild on release (once)':36s} {t_release:10.2f}")
    lines.append(f"{'bound alone here, no drag (best/20)':36s} {min(t_alone):10.2f}")
    ratio = med(t_base) / med(t_frame)
    lines.append(f"ratio baseline / preview per frame: {ratio:.2f}x")
    verdict = "meets" if med(t_frame) <= TARGET_MS else "MISSES"
    lines.append(f"preview frame median {med(t_frame):.2f} ms {verdict} the {TARGET_MS:.0f} ms "
                 f"(60 Hz) target; undo steps for the drag: {len(undo_steps)}")
    lines.append(f"(mesh before the drag: {len(mesh0.faces)} faces)")
    FreeCAD.closeDocument(doc.Name)
    return "\n".join(lines)


def run_all(frames):
    return "\n\n".join(run_in_gui(frames, which) for which in MODELS)


def inside_freecad():
    try:
        import FreeCADGui  # noqa: F401
        return True
    except ImportError:
        return False


def main_inside():
    out = os.environ.get("FACETON_BENCH_OUT")
    frames = int(os.environ.get("FACETON_BENCH_FRAMES", "120"))
    code = 0
    try:
        text = run_all(frames)
    except Exception:
        import traceback
        text = "bench_gui failed:\n" + traceback.format_exc()
        code = 1
    if out:
        with open(out, "w") as f:
            f.write(text + "\n")
    else:
        print(text)
    sys.stdout.flush()
    os._exit(code)


def main_outside(argv):
    frames = argv[1] if len(argv) > 1 else "120"
    with tempfile.TemporaryDirectory(prefix="faceton-bench-") as tmp:
        home = os.path.join(tmp, "home")
        mod = os.path.join(home, ".local", "share", "FreeCAD", "Mod")
        os.makedirs(mod)
        os.symlink(REPO, os.path.join(mod, "FacetonWorkbench"))
        out = os.path.join(tmp, "bench.txt")
        env = dict(os.environ, HOME=home, QTWEBENGINE_CHROMIUM_FLAGS="--no-sandbox",
                   FACETON_BENCH_OUT=out, FACETON_BENCH_FRAMES=frames,
                   PYTHONDONTWRITEBYTECODE="1")
        cmd = ["timeout", "600", "xvfb-run", "-a", "-s", "-screen 0 1600x1000x24",
               "freecad", os.path.abspath(__file__)]
        proc = subprocess.run(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        if not os.path.exists(out):
            sys.stderr.write(proc.stderr.decode(errors="replace")[-3000:])
            sys.exit(f"bench_gui: FreeCAD ended (exit {proc.returncode}) without a result")
        text = open(out).read()
        print(text, end="")
        sys.exit(1 if text.startswith("bench_gui failed") else 0)


if inside_freecad():
    from PySide import QtCore
    QtCore.QTimer.singleShot(200, main_inside)
elif __name__ == "__main__":
    main_outside(sys.argv)
