"""Objects and the scripting API: creation, recompute, the face map, groups, undo/redo."""

from fapp_util import BOX, BOX_VOLUME, DocTestCase

import FreeCAD

from FacetonWorkbench import make
from FacetonWorkbench.bounding import Faceton, bound
from FacetonWorkbench.objects import is_faceton, is_group, is_model
from FacetonWorkbench.objects.faceton import point_normal
from FacetonWorkbench.objects.group import faceton_of_face, mesh_of, tree_of, flatten

V = FreeCAD.Vector


def current_volume(model):
    """The volume the kernel gives for the facetons as they are now (independent check)."""
    mesh = bound(flatten(tree_of(model)), ground=float(model.Ground))
    return sum(s.volume for s in mesh.shells if s.closed)


def move(obj, x=None, y=None, z=None):
    b = FreeCAD.Vector(obj.Placement.Base)
    b.x, b.y, b.z = (b.x if x is None else x), (b.y if y is None else y), (b.z if z is None else z)
    obj.Placement = FreeCAD.Placement(b, obj.Placement.Rotation)


class TestCreation(DocTestCase):
    def test_model_and_facetons(self):
        model, fs = self.box_model()
        self.assertTrue(is_model(model))
        self.assertTrue(all(is_faceton(f) for f in fs.values()))
        self.assertEqual([o.Label for o in model.Group], [n for n, _, _ in BOX])
        self.assertEqual(model.Shape.ShapeType, "Shell")
        self.assertTrue(model.Shape.isClosed())
        self.assertTrue(model.Shape.isValid())
        self.assertTrue(model.Closed)
        self.assertEqual(model.OpenEdges, 0)
        self.assertAlmostEqual(model.Volume, BOX_VOLUME, delta=1e-6 * BOX_VOLUME)
        self.assertAlmostEqual(model.Shape.Area, 2 * (4000 * 3000 + 4000 * 2500 + 3000 * 2500),
                               delta=1.0)

    def test_placement_is_the_pose(self):
        _, fs = self.box_model()
        p, n = point_normal(fs["roof"])
        self.assertEqual(p, (2000.0, 1500.0, 2500.0))
        self.assertAlmostEqual(n[2], 1.0)
        p, n = point_normal(fs["west"])
        self.assertAlmostEqual(n[0], -1.0)
        z = fs["west"].Placement.Rotation.multVec(V(0, 0, 1))
        self.assertAlmostEqual(z.x, -1.0)
        self.assertFalse(fs["west"].Shape.isNull())  # the display disk
        self.assertAlmostEqual(fs["west"].Shape.Area, 3.14159265 * 500 ** 2, delta=1.0)

    def test_face_map_points_at_the_owning_faceton(self):
        model, _ = self.box_model()
        self.assertEqual(len(model.FaceFacetons), len(model.Shape.Faces))
        for i, face in enumerate(model.Shape.Faces):
            f = faceton_of_face(model, f"Face{i + 1}")
            p, n = point_normal(f)
            normal = face.normalAt(*face.Surface.parameter(face.CenterOfMass))
            self.assertAlmostEqual(normal.dot(V(*n)), 1.0, places=9, msg=f.Label)
            self.assertLess(face.distToShape(__import__("Part").Vertex(V(*p)))[0], 1e-6)
        self.assertIs(faceton_of_face(model, 0), faceton_of_face(model, "Face1"))
        self.assertRaises(IndexError, faceton_of_face, model, 99)

    def test_recompute_after_a_move_updates_the_shell(self):
        model, fs = self.box_model()
        move(fs["east"], x=6000)
        self.doc.recompute()
        self.assertAlmostEqual(model.Volume, 6000 * 3000 * 2500.0, delta=1.0)
        self.assertTrue(model.Shape.isClosed() and model.Shape.isValid())
        # tilt the roof: still closed, volume as the kernel says
        fs["roof"].Placement = FreeCAD.Placement(V(3000, 500, 2500),
                                                 FreeCAD.Rotation(V(1, 0, 0), 20))
        self.doc.recompute()
        self.assertTrue(model.Closed)
        self.assertAlmostEqual(model.Volume, current_volume(model), delta=1.0)
        self.assertNotAlmostEqual(model.Volume, 6000 * 3000 * 2500.0, delta=1e6)

    def test_open_model_reports_open_edges(self):
        model, fs = self.box_model(BOX[:-2])  # no roof, no floor
        self.assertFalse(model.Closed)
        self.assertGreater(model.OpenEdges + model.BoxFaces, 0)
        self.assertEqual(model.Volume, 0.0)

    def test_model_margin_sizes_the_scene_box(self):
        # a lone wall reaches the scene box: the model's Margin sets how far (0 = automatic)
        model = make.make_model(doc=self.doc)
        make.make_faceton((0, 0, 1000), (0, 1, 0), parent=model)
        self.doc.recompute()
        auto = model.Shape.BoundBox.XLength
        self.assertAlmostEqual(auto, 2000.0, delta=1e-6)  # no scale: 1 m each side
        model.Margin = 5000.0
        self.doc.recompute()
        self.assertAlmostEqual(model.Shape.BoundBox.XLength, 10000.0, delta=1e-6)
        self.assertAlmostEqual(mesh_of(model).vertices[:, 0].ptp(), 10000.0, delta=1e-6)

    def test_parent_defaults_and_errors(self):
        model = make.make_model(doc=self.doc)
        f = make.make_faceton((0, 0, 0), (0, 0, 1), doc=self.doc)
        self.assertIn(f, model.Group)  # the document's only model
        n = len(self.doc.Objects)
        self.assertRaises(ValueError, make.make_faceton, (0, 0, 0), (0, 0, 0), parent=model)
        self.assertRaises(TypeError, make.make_faceton, (0, 0, 0), (0, 0, 1), parent=f)
        self.assertEqual(len(self.doc.Objects), n)


class TestGroups(DocTestCase):
    def test_group_keeps_members_in_place_and_moves_them(self):
        model, fs = self.box_model()
        before = {k: point_normal(f) for k, f in fs.items()}
        g = make.make_group([fs["west"], fs["south"], fs["roof"]], kernel=fs["west"])
        self.doc.recompute()
        self.assertTrue(is_group(g))
        self.assertIn(g, model.Group)
        self.assertEqual(set(g.Group), {fs["west"], fs["south"], fs["roof"]})
        self.assertIs(g.Kernel, fs["west"])
        kp = fs["west"].getGlobalPlacement()
        self.assertLess((g.Placement.Base - kp.Base).Length, 1e-9)
        self.assertAlmostEqual(abs(g.Placement.Rotation.Q[3]), abs(kp.Rotation.Q[3]), places=9)
        for k, f in fs.items():
            for a, b in zip(point_normal(f), before[k]):
                self.assertTrue(all(abs(x - y) < 1e-9 for x, y in zip(a, b)), k)
        self.assertAlmostEqual(model.Volume, BOX_VOLUME, delta=1.0)
        self.assertGreater(len(g.Shape.Faces), 0)
        self.assertEqual(set(g.FaceFacetons) <= {f.Name for f in g.Group}, True)
        # moving the group moves its members (1 m west)
        g.Placement = FreeCAD.Placement(g.Placement.Base - V(1000, 0, 0), g.Placement.Rotation)
        self.doc.recompute()
        self.assertAlmostEqual(point_normal(fs["west"])[0][0], -1000.0)
        self.assertAlmostEqual(point_normal(fs["south"])[0][0], 1000.0)
        self.assertAlmostEqual(model.Volume, 5000 * 3000 * 2500.0, delta=1.0)
        self.assertTrue(model.Shape.isValid() and model.Shape.isClosed())

    def test_nested_groups_compose_placements(self):
        model, fs = self.box_model()
        inner = make.make_group([fs["roof"]], kernel=fs["roof"])
        outer = make.make_group([inner, fs["north"]], kernel=fs["north"])
        self.doc.recompute()
        self.assertIn(inner, outer.Group)
        self.assertIn(outer, model.Group)
        outer.Placement = FreeCAD.Placement(outer.Placement.Base + V(0, 0, 500),
                                            outer.Placement.Rotation)
        self.doc.recompute()
        self.assertAlmostEqual(point_normal(fs["roof"])[0][2], 3000.0)
        self.assertAlmostEqual(model.Volume, 4000 * 3000 * 3000.0, delta=1.0)

    def test_tree_of_matches_point_normal_bit_for_bit(self):
        """tree_of reads each group's placements once (the drag preview calls it every
        frame); the facetons must be exactly point_normal's, through rotated nested groups,
        a preset, and a model that is itself placed inside an App::Part."""
        model, fs = self.box_model()
        part = self.doc.addObject("App::Part", "Holder")
        part.addObject(model)
        part.Placement = FreeCAD.Placement(V(120.5, -33.25, 7.0), FreeCAD.Rotation(V(1, 2, 3), 17))
        model.Placement = FreeCAD.Placement(V(-4.5, 9.0, 1.0), FreeCAD.Rotation(V(0, 0, 1), 31))
        inner = make.make_group([fs["roof"], fs["east"]], kernel=fs["roof"])
        outer = make.make_group([inner, fs["north"]], kernel=fs["north"])
        inner.Placement = FreeCAD.Placement(V(10, 20, 30), FreeCAD.Rotation(V(1, 0, 1), 7.5))
        outer.Placement = FreeCAD.Placement(V(-3, 0.125, 500), FreeCAD.Rotation(V(0, 1, 1), -12))
        make.make_preset("dual", (1000, 1000, 1000), (0, 0, 1), parent=outer)
        self.doc.recompute()
        got = {f.name: f for f in flatten(tree_of(model))}
        self.assertGreater(len(got), len(fs))          # the preset's facetons are in too
        for o in fs.values():
            p, n = point_normal(o)
            want = Faceton(o.Name, p, n)
            self.assertEqual((got[o.Name].point, got[o.Name].normal), (want.point, want.normal),
                             o.Label)

    def test_bad_group_requests_make_nothing(self):
        model, fs = self.box_model()
        n, undo = len(self.doc.Objects), self.doc.UndoCount
        self.assertRaises(ValueError, make.make_group, [fs["west"]], kernel=fs["east"])
        self.assertRaises(ValueError, make.make_group, [])
        self.assertRaises(TypeError, make.make_group, [model])
        self.assertEqual(len(self.doc.Objects), n)
        self.assertEqual(self.doc.UndoCount, undo)
        self.assertEqual(set(model.Group), set(fs.values()))


class TestUndoRedo(DocTestCase):
    def test_each_action_is_one_transaction_and_undo_redo_stay_consistent(self):
        model = make.make_model(doc=self.doc)
        fs = [make.make_faceton(p, n, parent=model, label=name) for name, p, n in BOX]
        self.doc.recompute()
        self.assertEqual(self.doc.UndoCount, 1 + len(BOX))
        g = make.make_group(fs[:2], kernel=fs[0])
        gname = g.Name
        self.doc.recompute()
        self.assertEqual(self.doc.UndoNames[0], "Make faceton group")

        self.doc.undo()  # the group
        self.doc.recompute()
        self.assertIsNone(self.doc.getObject(gname))
        self.assertEqual(set(model.Group), set(fs))
        self.assertAlmostEqual(model.Volume, BOX_VOLUME, delta=1.0)

        self.doc.undo()  # the floor
        self.doc.recompute()
        self.assertEqual(len(model.Group), len(BOX) - 1)
        self.assertFalse(model.Closed)
        self.assertAlmostEqual(model.Volume, current_volume(model), delta=1.0)
        self.assertEqual(len(model.FaceFacetons), len(model.Shape.Faces))

        self.doc.redo()
        self.doc.redo()
        self.doc.recompute()
        g2 = self.doc.getObject(gname)
        self.assertIsNotNone(g2)
        self.assertTrue(is_group(g2))  # the proxy came back with the object
        self.assertTrue(model.Closed)
        self.assertAlmostEqual(model.Volume, BOX_VOLUME, delta=1.0)
        self.assertEqual(len(model.FaceFacetons), len(model.Shape.Faces))

    def test_a_move_in_a_transaction_undoes(self):
        model, fs = self.box_model()
        with make.transaction(self.doc, "Move faceton"):
            move(fs["east"], x=5000)
        self.doc.recompute()
        self.assertAlmostEqual(model.Volume, 5000 * 3000 * 2500.0, delta=1.0)
        self.doc.undo()
        self.doc.recompute()
        self.assertAlmostEqual(model.Volume, BOX_VOLUME, delta=1.0)
        self.assertEqual(point_normal(fs["east"])[0][0], 4000.0)
