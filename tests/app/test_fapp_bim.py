"""Solids, Arch/IFC (read back with ifcopenshell) and STEP (read back with FreeCAD)."""

import os

import fapp_util
from fapp_util import BOX, BOX_VOLUME, DocTestCase

from FacetonWorkbench import bim, shapes
from FacetonWorkbench.objects.group import mesh_of


def two_houses(tc):
    """Two separate boxes in one model: two closed shells."""
    far = [(n + "_2", (p[0] + 10000, p[1], p[2]), q) for n, p, q in BOX]
    return tc.box_model(BOX + far)


class TestSolids(DocTestCase):
    def test_one_solid_per_closed_shell(self):
        model, _ = two_houses(self)
        self.assertEqual(len(mesh_of(model).shells), 2)
        solids = bim.make_solids(model)
        self.assertEqual(len(solids), 2)
        for s in solids:
            self.assertEqual(s.Shape.ShapeType, "Solid")
            self.assertTrue(s.Shape.isValid())
            self.assertAlmostEqual(s.Shape.Volume, BOX_VOLUME, delta=1.0)
        self.assertEqual(self.doc.UndoNames[0], "Faceton model to solids")
        self.doc.undo()
        self.assertTrue(all(self.doc.getObject(n) is None for n in ("Solid", "Solid001")))

    def test_open_model_names_the_facetons_and_makes_nothing(self):
        model, fs = self.box_model([b for b in BOX if b[0] != "roof"])
        self.doc.recompute()
        n, undo = len(self.doc.Objects), self.doc.UndoCount
        with self.assertRaises(shapes.OpenShellError) as ctx:
            bim.make_solids(model)
        msg = str(ctx.exception)
        self.assertIn("not closed", msg)
        names = {self.doc.getObject(x).Label for x in ctx.exception.facetons}
        self.assertTrue(names, msg)
        self.assertTrue(names <= {"west", "east", "south", "north"}, names)
        with self.assertRaises(shapes.OpenShellError):
            bim.make_bim(model)
        self.assertEqual((len(self.doc.Objects), self.doc.UndoCount), (n, undo))


class TestIfc(DocTestCase):
    def test_ifc_read_back_with_ifcopenshell(self):
        import ifcopenshell
        model, _ = two_houses(self)
        site = bim.make_bim(model)
        path = os.path.join(self.tmp, "houses.ifc")
        bim.export_ifc([site], path)
        self.assertEqual([n for n in os.listdir(self.tmp)], ["houses.ifc"])  # no temp left
        elements = bim.read_ifc(path)
        self.assertEqual(len(elements), 2)
        for e in elements:
            self.assertEqual(e["class"], "IfcBuildingElementProxy")
            self.assertAlmostEqual(e["volume"] / BOX_VOLUME, 1.0, delta=1e-3)
        f = ifcopenshell.open(path)
        for cls in ("IfcProject", "IfcSite", "IfcBuilding", "IfcBuildingStorey"):
            self.assertEqual(len(f.by_type(cls)), 1, cls)
        storey = f.by_type("IfcBuildingStorey")[0]
        contained = [e for rel in storey.ContainsElements for e in rel.RelatedElements]
        self.assertEqual(sorted(e.is_a() for e in contained), ["IfcBuildingElementProxy"] * 2)

    def test_ifc_type_chosen_by_the_user(self):
        model, _ = self.box_model(fapp_util.BOX)
        site = bim.make_bim(model, ifc_type="Wall")
        path = os.path.join(self.tmp, "wall.ifc")
        bim.export_ifc([site], path)
        [e] = bim.read_ifc(path)
        self.assertEqual(e["class"], "IfcWall")
        self.assertAlmostEqual(e["volume"] / BOX_VOLUME, 1.0, delta=1e-3)

    def test_unknown_ifc_type_is_refused_before_anything_is_made(self):
        model, _ = self.box_model()
        n = len(self.doc.Objects)
        with self.assertRaises(ValueError) as ctx:
            bim.make_bim(model, ifc_type="Spaceship")
        self.assertIn("Spaceship", str(ctx.exception))
        self.assertEqual(len(self.doc.Objects), n)

    def test_sloped_roof_house_volume_survives_ifc(self):
        scene_path = os.path.join(fapp_util.EXAMPLES, "box_house.json")
        from FacetonWorkbench import docio
        model = docio.open_scene(scene_path, self.doc)
        self.doc.recompute()
        self.assertTrue(model.Closed)
        site = bim.make_bim(model, ifc_type="Building Element Proxy")
        path = os.path.join(self.tmp, "box_house.ifc")
        bim.export_ifc([site], path)
        [e] = bim.read_ifc(path)
        self.assertAlmostEqual(e["volume"] / model.Volume, 1.0, delta=1e-3)


class TestStep(DocTestCase):
    def test_step_read_back_by_freecad(self):
        model, _ = two_houses(self)
        solids = bim.model_solids(model)
        path = os.path.join(self.tmp, "houses.step")
        bim.export_step(solids, path)
        self.assertEqual(os.listdir(self.tmp), ["houses.step"])
        vols = bim.read_step(path)
        self.assertEqual(len(vols), 2)
        for v in vols:
            self.assertAlmostEqual(v / BOX_VOLUME, 1.0, delta=1e-9)

    def test_failed_export_leaves_no_file(self):
        path = os.path.join(self.tmp, "nothing.step")
        self.assertRaises(ValueError, bim.export_step, [], path)
        self.assertEqual(os.listdir(self.tmp), [])
