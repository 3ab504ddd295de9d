"""Save and reopen in a fresh FreeCADCmd process; old files gain new properties;
document <-> scene file."""

import os

import fapp_util
from fapp_util import BOX, BOX_VOLUME, DocTestCase, run_freecadcmd, scene_dict

import FreeCAD

from FacetonWorkbench import docio, make
from FacetonWorkbench.bounding.scene import SceneError, load_scene, scene_from_dict

REOPEN = r'''
import json, os
import FreeCAD
from FacetonWorkbench.objects import is_faceton, is_group, is_model
from FacetonWorkbench.objects.group import faceton_of_face
doc = FreeCAD.openDocument(os.environ["FACETON_FILE"])
def shape_info(o):
    return {"volume": o.Shape.Solids[0].Volume if o.Shape.Solids else
            (__import__("Part").Solid(o.Shape).Volume if o.Shape.isClosed() else None),
            "faces": len(o.Shape.Faces), "closed": o.Shape.isClosed(), "valid": o.Shape.isValid(),
            "areas": [round(f.Area, 3) for f in o.Shape.Faces]}
out = {"roles": {o.Name: getattr(o.Proxy, "Type", None) for o in doc.Objects
                 if hasattr(o, "Proxy")},
       "saved": {o.Name: shape_info(o) for o in doc.Objects if is_group(o)},
       "map": {o.Name: [faceton_of_face(o, i).Label for i in range(len(o.Shape.Faces))]
               for o in doc.Objects if is_group(o)},
       "props": {o.Name: sorted(o.PropertiesList) for o in doc.Objects if is_faceton(o)}}
model = [o for o in doc.Objects if is_model(o)][0]
f = [o for o in model.Group if o.Label == "east"][0]
f.Placement = FreeCAD.Placement(FreeCAD.Vector(5000, 1500, 1250), f.Placement.Rotation)
doc.recompute()
out["after_move"] = {"volume": model.Volume, "closed": model.Closed,
                     "invalid": [o.Name for o in doc.Objects if "Invalid" in o.State]}
print("RESULT " + json.dumps(out))
'''


class TestSaveReopen(DocTestCase):
    def test_fresh_process_reproduces_every_shape_and_the_face_map(self):
        model, fs = self.box_model()
        g = make.make_group([fs["west"], fs["south"], fs["roof"]], kernel=fs["west"])
        self.doc.recompute()
        path = os.path.join(self.tmp, "box.FCStd")
        self.doc.saveAs(path)
        res = run_freecadcmd(REOPEN, FACETON_FILE=path)
        self.assertEqual(res["roles"][model.Name], "FacetonModel")
        self.assertEqual(res["roles"][g.Name], "FacetonGroup")
        self.assertEqual(res["roles"][fs["east"].Name], "Faceton")
        for obj in (model, g):
            saved = res["saved"][obj.Name]
            self.assertEqual(saved["faces"], len(obj.Shape.Faces))
            self.assertEqual(saved["closed"], obj.Shape.isClosed())
            self.assertTrue(saved["valid"])
            self.assertEqual(saved["areas"], [round(f.Area, 3) for f in obj.Shape.Faces])
            self.assertEqual(res["map"][obj.Name],
                             [self.doc.getObject(n).Label for n in obj.FaceFacetons])
        self.assertAlmostEqual(res["saved"][model.Name]["volume"], BOX_VOLUME, delta=1.0)
        # the reopened document still recomputes: move a faceton there
        self.assertEqual(res["after_move"]["invalid"], [])
        self.assertAlmostEqual(res["after_move"]["volume"], 5000 * 3000 * 2500.0, delta=1.0)

    def test_old_files_gain_missing_properties_on_restore(self):
        model, fs = self.box_model()
        for f in fs.values():
            f.removeProperty("Radius")  # as written by a version without Radius
        path = os.path.join(self.tmp, "old.FCStd")
        self.doc.saveAs(path)
        res = run_freecadcmd(REOPEN, FACETON_FILE=path)
        for name, props in res["props"].items():
            self.assertIn("Radius", props, name)
            self.assertIn("State", props, name)


class TestSceneDocument(DocTestCase):
    def test_scene_to_document_and_back(self):
        scene = scene_from_dict(scene_dict(ground=-200), "box.json")
        model = docio.model_from_scene(scene, self.doc)
        self.doc.recompute()
        self.assertEqual(self.doc.UndoNames[0], "Load faceton scene")
        self.assertEqual(self.doc.UndoCount, 1)
        self.assertEqual(float(model.Ground), -200.0)
        self.assertAlmostEqual(model.Volume, BOX_VOLUME, delta=1.0)  # the floor faceton bounds it
        path = os.path.join(self.tmp, "out.json")
        docio.export_scene(model, path)
        back = load_scene(path)
        self.assertEqual(back.ground, -200.0)
        self.assertEqual([f.name for f in back.facetons], [f.name for f in scene.facetons])
        for a, b in zip(back.facetons, scene.facetons):
            self.assertTrue(all(abs(x - y) < 1e-6 for x, y in zip(a.point, b.point)), a.name)
            self.assertTrue(all(abs(x - y) < 1e-9 for x, y in zip(a.normal, b.normal)), a.name)

    def test_grouped_facetons_export_in_document_coordinates(self):
        model, fs = self.box_model()
        g = make.make_group([fs["roof"], fs["north"]], kernel=fs["north"])
        g.Placement = FreeCAD.Placement(g.Placement.Base + FreeCAD.Vector(0, 0, 500),
                                        g.Placement.Rotation)
        scene = docio.scene_from_model(model)
        roof = [f for f in scene.facetons if f.name == "roof"][0]
        self.assertAlmostEqual(roof.point[2], 3000.0)
        self.assertEqual(len(scene.facetons), len(BOX))

    def test_groups_and_presets_to_document_and_back(self):
        from FacetonWorkbench.objects.group import is_preset
        src = os.path.join(fapp_util.EXAMPLES, "figure2_house_pillar.json")
        model = docio.open_scene(src, self.doc)
        self.doc.recompute()
        self.assertEqual(self.doc.UndoCount, 1)
        by_label = {o.Label: o for o in self.doc.Objects}
        roof, pillar, group = by_label["curved_roof"], by_label["pillar"], by_label["pillar_group"]
        self.assertTrue(is_preset(roof) and roof.Preset == "cylinder")
        self.assertEqual((int(roof.Segments), float(roof.Radius)), (6, 4200.0))
        self.assertEqual([m.Label for m in roof.Group], [f"curved_roof.{k}" for k in range(6)])
        self.assertIn(pillar, group.Group)
        self.assertIs(group.Kernel, by_label["pillar.0"])
        self.assertTrue(model.Closed)
        original = load_scene(src)
        path = os.path.join(self.tmp, "back.json")
        docio.export_scene(model, path)
        back = load_scene(path)
        a = {f.name: f for f in original.tree().facetons()}
        b = {f.name: f for f in back.tree().facetons()}
        self.assertEqual(sorted(a), sorted(b))
        for name in a:
            for x, y in zip(a[name].point + a[name].normal, b[name].point + b[name].normal):
                self.assertAlmostEqual(x, y, places=5, msg=name)
        self.assertEqual(sorted(p["name"] for p in back.presets), ["curved_roof", "pillar"])
        self.assertEqual(back.groups, [{"name": "pillar_group", "kernel": "pillar.0",
                                        "members": ["pillar", "pillar_cap", "pillar_base"]}])

    def test_bad_group_in_a_scene_is_refused_whole(self):
        from FacetonWorkbench.bounding.scene import Scene
        good = scene_from_dict(scene_dict(), "g.json")
        scene = Scene(good.facetons, 0.0, "mm",
                      groups=[{"name": "g", "kernel": "east", "members": ["west"]}])
        n = len(self.doc.Objects)
        with self.assertRaises(SceneError) as ctx:
            docio.model_from_scene(scene, self.doc, where="g.json")
        self.assertIn("g.json: groups[0].kernel", str(ctx.exception))
        self.assertEqual(len(self.doc.Objects), n)
