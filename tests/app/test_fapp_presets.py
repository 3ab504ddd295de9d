"""Predefined groups: parameters as properties, members regenerated, one undo step each."""

from fapp_util import DocTestCase

import FreeCAD

from FacetonWorkbench import make
from FacetonWorkbench.objects.faceton import point_normal
from FacetonWorkbench.objects.group import faceton_of_face, is_preset


class TestPresets(DocTestCase):
    def test_pillar_with_cap_closes(self):
        model = make.make_model(doc=self.doc)
        p = make.make_preset("quad_pillar", (1000, 1000, 0), (0, 0, 1), parent=model,
                             scale=[400, 600, 3000])
        cap = make.make_faceton((1000, 1000, 3000), (0, 0, 1), parent=model, label="cap")
        base = make.make_faceton((1000, 1000, 0), (0, 0, -1), parent=model, label="base")
        make.make_group([p, cap, base], kernel=p.Kernel)
        self.doc.recompute()
        self.assertTrue(is_preset(p))
        self.assertEqual([m.Label for m in p.Group], [f"{p.Label}.{k}" for k in range(4)])
        self.assertTrue(model.Closed)
        self.assertAlmostEqual(model.Volume, 400 * 600 * 3000.0, delta=1.0)
        owners = {faceton_of_face(model, i).Label for i in range(len(model.Shape.Faces))}
        self.assertEqual(owners, {f"{p.Label}.{k}" for k in range(4)} | {"cap", "base"})

    def test_update_regenerates_members_and_undoes(self):
        model = make.make_model(doc=self.doc)
        c = make.make_preset("cylinder", (0, 0, 0), (0, 0, 1), parent=model, radius=800,
                             segments=8, scale=3000)
        self.doc.recompute()
        self.assertEqual(len(c.Group), 8)
        self.assertEqual(len(c.Shape.Faces), 8)
        p, n = point_normal(c.Group[0])
        self.assertAlmostEqual((p[0] ** 2 + p[1] ** 2) ** 0.5, 800.0, places=6)
        self.assertAlmostEqual(p[2], 1500.0, places=6)
        make.update_preset(c, segments=12, radius=1000)
        self.doc.recompute()
        self.assertEqual((len(c.Group), int(c.Segments), float(c.Radius)), (12, 12, 1000.0))
        self.assertEqual(len(c.Shape.Faces), 12)
        self.assertEqual(self.doc.UndoNames[0], "Change predefined faceton group")
        self.doc.undo()
        self.doc.recompute()
        self.assertEqual((len(c.Group), int(c.Segments)), (8, 8))
        self.assertEqual(len(c.Shape.Faces), 8)
        self.assertIs(faceton_of_face(c, 0), c.Group[0])

    def test_parameters_are_the_truth(self):
        # an edit in the property editor changes the shell at once; update_preset() then
        # brings the member facetons in step
        model = make.make_model(doc=self.doc)
        c = make.make_preset("cylinder", (0, 0, 0), (0, 0, 1), parent=model, segments=6)
        self.doc.recompute()
        c.Segments = 9
        self.doc.recompute()
        self.assertEqual(len(c.Shape.Faces), 9)
        self.assertEqual(len(c.Group), 6)
        make.update_preset(c)
        self.doc.recompute()
        self.assertEqual(len(c.Group), 9)
        self.assertEqual(sorted(set(c.FaceFacetons)), sorted(m.Name for m in c.Group))

    def test_cylinder_only_parameters_are_ignored_for_other_kinds(self):
        model = make.make_model(doc=self.doc)
        d = make.make_preset("dual", (0, 0, 0), (0, 0, 1), parent=model, segments=5, sweep=90)
        self.assertEqual(len(d.Group), 2)
        make.update_preset(d, segments=7, radius=150)
        self.assertEqual((len(d.Group), float(d.Radius)), (2, 150.0))
        self.assertEqual(float(d.Group[0].Radius), 150.0)  # the members' disks follow

    def test_moving_the_group_moves_the_preset(self):
        model = make.make_model(doc=self.doc)
        d = make.make_preset("dual", (0, 0, 2500), (0, 0, 1), parent=model, scale=300)
        self.doc.recompute()
        before = point_normal(d.Kernel)[0]
        d.Placement = FreeCAD.Placement(d.Placement.Base + FreeCAD.Vector(1000, 0, 0),
                                        d.Placement.Rotation)
        self.doc.recompute()
        after = point_normal(d.Kernel)[0]
        self.assertAlmostEqual(after[0] - before[0], 1000.0)

    def test_bad_parameters_make_nothing(self):
        model = make.make_model(doc=self.doc)
        n, undo = len(self.doc.Objects), self.doc.UndoCount
        self.assertRaises(ValueError, make.make_preset, "cylinder", (0, 0, 0), (0, 0, 1),
                          parent=model, segments=2)
        self.assertRaises(ValueError, make.make_preset, "dual", (0, 0, 0), (0, 0, 1),
                          parent=model, scale=-5)
        self.assertRaises(ValueError, make.make_preset, "pyramid", (0, 0, 0), (0, 0, 1))
        self.assertEqual((len(self.doc.Objects), self.doc.UndoCount), (n, undo))
        c = make.make_preset("cylinder", (0, 0, 0), (0, 0, 1), parent=model)
        undo = self.doc.UndoCount
        self.assertRaises(ValueError, make.update_preset, c, segments=1000)
        self.assertEqual(int(c.Segments), 12)
        self.assertEqual(self.doc.UndoCount, undo)
