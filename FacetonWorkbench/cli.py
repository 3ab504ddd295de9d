"""The Faceton Workbench command line (``bin/faceton``): the headless main job.

::

    faceton bound SCENE                 kernel only (no FreeCAD): bound and summarise
    faceton build SCENE|DIR --out DIR   the full job: .FCStd, .ifc, .step, .png, report.json
    faceton scene FILE.FCStd OUT.json   export a document's model back to a scene file

``build`` runs under Debian's ``/usr/bin/python3`` and finds FreeCAD by itself: it appends
FreeCAD's library folder (``/usr/lib/freecad-python3/lib``, or ``$FACETON_FREECAD_LIB``) to
``sys.path`` and then the same ``Ext`` and ``Mod/*`` folders that FreeCAD's own start-up adds,
which Arch and the IFC exporter need. Importing FreeCAD in-process (rather than re-running
under ``freecadcmd``) keeps arguments, exit codes and error messages plain Python.

Exit status: 0 done (an open model is built and reported, with a warning naming the facetons
with open edges, but gives no solids, IFC or STEP); 1 bad input (one line on stderr naming
the file and field; nothing written); 2 usage.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import os
import shutil
import sys
import tempfile
import time
from typing import Dict, List, Optional

FREECAD_LIB_DIRS = ("/usr/lib/freecad-python3/lib", "/usr/lib/freecad/lib")


class CliError(Exception):
    """An error to report on one line, with exit status 1."""


# --------------------------------------------------------------------------------------
# FreeCAD discovery


def import_freecad():
    """Import FreeCAD into this interpreter (no-op under freecadcmd); return the module."""
    if "FreeCAD" in sys.modules:
        return sys.modules["FreeCAD"]
    candidates = [os.environ["FACETON_FREECAD_LIB"]] if os.environ.get("FACETON_FREECAD_LIB") \
        else list(FREECAD_LIB_DIRS)
    for lib in candidates:
        if os.path.exists(os.path.join(lib, "FreeCAD.so")) and lib not in sys.path:
            sys.path.append(lib)
    try:
        import FreeCAD
    except ImportError as e:
        raise CliError(f"cannot import FreeCAD ({e}); install Debian's freecad-python3 or set "
                       f"FACETON_FREECAD_LIB to the folder holding FreeCAD.so") from None
    home, res = FreeCAD.getHomePath(), FreeCAD.getResourceDir()
    extra = [os.path.join(res, "Ext"), os.path.join(home, "Ext")]
    for base in (os.path.join(res, "Mod"), os.path.join(home, "Mod")):
        if os.path.isdir(base):
            extra += [os.path.join(base, d) for d in sorted(os.listdir(base))
                      if os.path.isdir(os.path.join(base, d))]
    for p in extra:
        if os.path.isdir(p) and p not in sys.path:
            sys.path.append(p)
    return FreeCAD


@contextlib.contextmanager
def quiet(FreeCAD):
    """Silence FreeCAD's console messages and stray prints (e.g. the IFC exporter's)."""
    console = FreeCAD.Console
    states = {}
    for kind in ("Msg", "Log", "Wrn"):
        try:
            states[kind] = console.GetStatus("Console", kind)
            console.SetStatus("Console", kind, False)
        except Exception:
            pass
    try:
        with contextlib.redirect_stdout(io.StringIO()):
            yield
    finally:
        for kind, state in states.items():
            try:
                console.SetStatus("Console", kind, state)
            except Exception:
                pass


# --------------------------------------------------------------------------------------
# bound


def cmd_bound(args) -> int:
    from .bounding import bound
    from .bounding.scene import load_scene

    scene = load_scene(args.scene)
    t0 = time.perf_counter()
    tree = scene.tree() if scene.groups or scene.presets else None
    mesh = bound(tree if tree is not None else scene.facetons, ground=scene.ground)
    dt = 1000 * (time.perf_counter() - t0)
    s = mesh.summary()
    if args.json:
        s["facetons"] = len(tree.facetons()) if tree is not None else len(scene.facetons)
        s["owners"] = len(set(mesh.owners))
        s["time_ms"] = dt
        print(json.dumps(s, indent=1))
        return 0
    n = len(tree.facetons()) if tree is not None else len(scene.facetons)
    print(f"{os.path.basename(args.scene)}: {n} facetons -> {s['faces']} faces "
          f"({len(set(mesh.owners))} owners), {s['vertices']} vertices, "
          f"{s['open_edges']} open edges, {s['box_faces']} box faces, bound in {dt:.1f} ms")
    for i, sh in enumerate(s["shells"]):
        state = f"closed, {sh['volume'] / 1e9:.3f} m^3" if sh["closed"] else "open"
        print(f"  shell {i + 1}: {sh['faces']} faces, {state}")
    if mesh.unbounded_facetons:
        print(f"  faces still reaching the scene box: {', '.join(mesh.unbounded_facetons)}")
    if mesh.open_facetons:
        print(f"  open edges on: {', '.join(mesh.open_facetons)}")
    if mesh.empty:
        print(f"  facetons owning no face: {', '.join(mesh.empty)}")
    return 0


# --------------------------------------------------------------------------------------
# build


def build_one(scene_path: str, out_dir: str, ifc_type: str, png: bool = True) -> dict:
    """Build one scene into ``out_dir``; returns the report. Raises CliError/SceneError.

    Everything is written into a staging folder inside ``out_dir`` and renamed into place at
    the end, so a failure leaves no partial file behind.
    """
    FreeCAD = import_freecad()
    from .bounding.scene import load_scene
    from . import bim, docio, render
    from .objects.group import mesh_of

    timings: Dict[str, float] = {}

    def lap(name, t):
        timings[name] = round(1000 * (time.perf_counter() - t), 3)
        return time.perf_counter()

    stem = os.path.splitext(os.path.basename(scene_path))[0]
    t = time.perf_counter()
    scene = load_scene(scene_path)
    t = lap("load", t)
    os.makedirs(out_dir, exist_ok=True)
    stage = tempfile.mkdtemp(prefix=f".faceton-{stem}-", dir=out_dir)
    doc = None
    try:
        with quiet(FreeCAD):
            doc = FreeCAD.newDocument(docio._doc_name(stem))
            model = docio.model_from_scene(scene, doc, name="Building",
                                           where=os.path.basename(scene_path))
            model.Label = stem
            t = lap("document", t)
            doc.recompute()
            bad = [o.Name for o in doc.Objects if "Invalid" in o.State]
            if bad:
                raise CliError(f"{os.path.basename(scene_path)}: recompute failed for {', '.join(bad)}")
            t = lap("recompute", t)
            timings.update({f"recompute.{k}": round(v, 3)
                            for k, v in getattr(model.Proxy, "timings_ms", {}).items()})
            mesh = mesh_of(model)
            labels = {o.Name: o.Label for o in doc.Objects}
            files = {"fcstd": f"{stem}.FCStd"}
            closed = model.Closed
            warning = None
            solids = []
            if closed:
                solid_objs = bim.make_solids(model)
                solids = [o.Shape for o in solid_objs]
                t = lap("solids", t)
                site = bim.make_bim(model, ifc_type)
                t = lap("bim", t)
                bim.export_ifc([site], os.path.join(stage, f"{stem}.ifc"))
                files["ifc"] = f"{stem}.ifc"
                t = lap("ifc", t)
                bim.export_step(solids, os.path.join(stage, f"{stem}.step"))
                files["step"] = f"{stem}.step"
                t = lap("step", t)
            else:
                names = [labels.get(n, n) for n in mesh.open_facetons]
                warning = (f"{os.path.basename(scene_path)}: the model is not closed "
                           f"({len(mesh.open_edges)} open edges on {', '.join(names) or 'no faceton'}"
                           f"{'; ' + str(len(mesh.box_faces)) + ' faces reach the scene box' if mesh.box_faces else ''}"
                           f"): no solids, IFC or STEP written")
            doc.saveAs(os.path.join(stage, files["fcstd"]))
            t = lap("fcstd", t)
        all_facetons = scene.tree().facetons()
        if png:
            render.render(mesh, os.path.join(stage, f"{stem}.png"), ground=scene.ground,
                          points=[f.point for f in all_facetons])
            files["png"] = f"{stem}.png"
            t = lap("png", t)
        report = make_report(scene_path, all_facetons, mesh, labels, timings, files, solids,
                             ifc_type)
        report["files"]["report"] = "report.json"
        with open(os.path.join(stage, "report.json"), "w", encoding="utf-8") as fh:
            json.dump(report, fh, indent=1)
            fh.write("\n")
        for name in list(files.values()) + ["report.json"]:
            os.replace(os.path.join(stage, name), os.path.join(out_dir, name))
        report["warning"] = warning
        return report
    finally:
        shutil.rmtree(stage, ignore_errors=True)
        if doc is not None:
            FreeCAD.closeDocument(doc.Name)


def make_report(scene_path, facetons, mesh, labels, timings, files, solids, ifc_type) -> dict:
    """report.json: per faceton (scene names; a preset's are ``<preset>.<k>``) its area (mm^2)
    and face count, the shells, open edges, box faces, solids, files and timings (ms)."""
    per: Dict[str, dict] = {f.name: {"area": 0.0, "faces": 0} for f in facetons}
    for fi, owner in enumerate(mesh.owners):
        name = labels.get(owner, owner)
        entry = per.setdefault(name, {"area": 0.0, "faces": 0})
        entry["area"] += mesh.face_area(fi)
        entry["faces"] += 1
    shells = [{"closed": s.closed, "faces": len(s.faces), "volume": s.volume}
              for s in mesh.shells]
    return {
        "scene": os.path.basename(scene_path),
        "units": "mm",
        "facetons": per,
        "faces": len(mesh.faces),
        "shells": shells,
        "closed": bool(shells) and all(s["closed"] for s in shells),
        "volume": sum(s["volume"] for s in shells if s["closed"]),
        "open_edges": int(len(mesh.open_edges)),
        "box_faces": int(len(mesh.box_faces)),
        "open_facetons": sorted(labels.get(n, n) for n in mesh.open_facetons),
        "unbounded_facetons": sorted(labels.get(n, n) for n in mesh.unbounded_facetons),
        "solids": [s.Volume for s in solids],
        "ifc_type": ifc_type if "ifc" in files else None,
        "files": dict(files),
        "timings_ms": timings,
    }


def cmd_build(args) -> int:
    import_freecad()
    from .bim import DEFAULT_IFC_TYPE
    from .bounding.scene import SceneError

    src = args.scene
    if os.path.isdir(src):
        scenes = sorted(os.path.join(src, n) for n in os.listdir(src) if n.endswith(".json"))
        if not scenes:
            raise CliError(f"{src}: no scene files (*.json) in this folder")
        targets = [(p, os.path.join(args.out, os.path.splitext(os.path.basename(p))[0]))
                   for p in scenes]
    elif os.path.exists(src):
        targets = [(src, args.out)]
    else:
        raise CliError(f"{src}: no such file or folder")
    if os.path.exists(args.out) and not os.path.isdir(args.out):
        raise CliError(f"{args.out}: --out must be a folder, and this is a file")
    ifc_type = args.ifc_type or DEFAULT_IFC_TYPE
    failures = 0
    t_all = time.perf_counter()
    for path, out in targets:
        t0 = time.perf_counter()
        try:
            report = build_one(path, out, ifc_type, png=not args.no_png)
        except (SceneError, CliError, ValueError, OSError) as e:
            if len(targets) == 1:
                raise
            print(f"faceton: error: {e}", file=sys.stderr)
            failures += 1
            continue
        dt = 1000 * (time.perf_counter() - t0)
        print(summary_line(report, out, dt))
        if report.get("warning"):
            print(f"faceton: warning: {report['warning']}", file=sys.stderr)
    if len(targets) > 1:
        print(f"batch: {len(targets) - failures} built, {failures} failed, "
              f"{1000 * (time.perf_counter() - t_all):.0f} ms")
    return 1 if failures else 0


def summary_line(report: dict, out: str, dt: float) -> str:
    t = report["timings_ms"]
    shells = report["shells"]
    vol = f"{report['volume'] / 1e9:.2f} m^3" if report["closed"] else "open"
    stages = " ".join(f"{k} {v:.0f}" for k, v in t.items() if "." not in k)
    rc = t.get("recompute.kernel"), t.get("recompute.shapes")
    inner = f" (kernel {rc[0]:.1f} + shapes {rc[1]:.1f})" if None not in rc else ""
    return (f"{report['scene']}: {len(report['facetons'])} facetons -> {report['faces']} faces, "
            f"{len(shells)} shell(s), {vol}, {report['open_edges']} open edges -> {out}/ "
            f"[{', '.join(sorted(report['files'].values()))}]\n"
            f"  {dt:.0f} ms: {stages} ms; recompute{inner} ms")


# --------------------------------------------------------------------------------------
# scene (document -> scene file)


def cmd_scene(args) -> int:
    FreeCAD = import_freecad()
    from . import docio
    from .objects.common import is_model

    if not os.path.exists(args.fcstd):
        raise CliError(f"{args.fcstd}: no such file")
    with quiet(FreeCAD):
        doc = FreeCAD.openDocument(os.path.abspath(args.fcstd))
    try:
        models = [o for o in doc.Objects if is_model(o)]
        if len(models) != 1:
            raise CliError(f"{os.path.basename(args.fcstd)}: expected one faceton model, "
                           f"found {len(models)}")
        scene = docio.export_scene(models[0], args.out)
    finally:
        FreeCAD.closeDocument(doc.Name)
    print(f"{args.out}: {len(scene.facetons)} facetons")
    return 0


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="faceton", description="Faceton Workbench, headless.")
    sub = p.add_subparsers(dest="command", required=True)
    b = sub.add_parser("bound", help="bound a scene with the kernel only (no FreeCAD)")
    b.add_argument("scene")
    b.add_argument("--json", action="store_true", help="print the summary as JSON")
    b.set_defaults(func=cmd_bound)
    c = sub.add_parser("build", help="build .FCStd, .ifc, .step, .png and report.json")
    c.add_argument("scene", help="a scene file, or a folder of scene files (batch)")
    c.add_argument("--out", required=True, help="output folder (batch: one subfolder a scene)")
    c.add_argument("--ifc-type", default=None,
                   help='IfcType of the exported solids (default "Building Element Proxy")')
    c.add_argument("--no-png", action="store_true", help="skip the PNG preview")
    c.set_defaults(func=cmd_build)
    s = sub.add_parser("scene", help="export the model of an .FCStd file as a scene file")
    s.add_argument("fcstd")
    s.add_argument("out")
    s.set_defaults(func=cmd_scene)
    return p


def main(argv: Optional[List[str]] = None) -> int:
    args = parser().parse_args(argv)
    try:
        return args.func(args)
    except (CliError, ValueError, OSError) as e:  # SceneError is a ValueError
        print(f"faceton: error: {e}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
