"""Mesh -> Part: shells on shared edges, solids, the BREP writer against Part's API."""

import math
import os
import unittest

import numpy as np

import fapp_util  # noqa: F401  (puts the repo on sys.path)
import Part

from FacetonWorkbench import shapes
from FacetonWorkbench.bounding import Mesh, bound
from FacetonWorkbench.bounding.scene import load_scene


def prism(n, r=1000.0, h=3000.0, dx=0.0, base=0):
    """An n-sided prism, faces wound outwards: caps first, then the sides."""
    ang = [2 * math.pi * k / n for k in range(n)]
    verts = [(dx + r * math.cos(a), r * math.sin(a), 0.0) for a in ang] + \
            [(dx + r * math.cos(a), r * math.sin(a), h) for a in ang]
    faces = [tuple(reversed(range(n))), tuple(range(n, 2 * n))]
    faces += [(i, (i + 1) % n, n + (i + 1) % n, n + i) for i in range(n)]
    return np.array(verts), [tuple(base + i for i in f) for f in faces]


def prism_volume(n, r=1000.0, h=3000.0):
    return 0.5 * n * r * r * math.sin(2 * math.pi / n) * h


class TestShapes(unittest.TestCase):
    def test_closed_prism_gives_closed_valid_shell_and_solid(self):
        v, f = prism(12)
        mesh = Mesh(v, f, [f"F{i}" for i in range(len(f))])
        built = shapes.mesh_to_shape(mesh)
        s = built.shape
        self.assertEqual(s.ShapeType, "Shell")
        self.assertTrue(s.isClosed())
        self.assertTrue(s.isValid())
        self.assertEqual((len(s.Faces), len(s.Edges), len(s.Vertexes)), (14, 36, 24))
        [solid] = shapes.mesh_to_solids(mesh)
        self.assertTrue(solid.isValid())
        self.assertAlmostEqual(solid.Volume / prism_volume(12), 1.0, places=9)

    def test_faces_follow_the_mesh_and_its_owners(self):
        v, f = prism(6)
        mesh = Mesh(v, f, [f"F{i}" for i in range(len(f))])
        built = shapes.mesh_to_shape(mesh)
        for i, face in enumerate(built.shape.Faces):
            fi = built.mesh_faces[i]
            self.assertEqual(built.owners[i], f"F{fi}")
            self.assertAlmostEqual(face.Area, mesh.face_area(fi), delta=1e-6 * face.Area)
            n = face.normalAt(*face.Surface.parameter(face.CenterOfMass))
            self.assertGreater(np.dot([n.x, n.y, n.z], mesh.face_normal(fi)), 0.999999)

    def test_brep_writer_matches_part_api(self):
        v, f = prism(9)
        mesh = Mesh(v, f, ["x"] * len(f))
        a = shapes.mesh_to_shape(mesh, "brep").shape
        b = shapes.mesh_to_shape(mesh, "api").shape
        self.assertTrue(b.isClosed() and b.isValid())
        self.assertEqual(len(a.Faces), len(b.Faces))
        self.assertEqual(len(a.Edges), len(b.Edges))
        self.assertAlmostEqual(Part.Solid(a).Volume, Part.Solid(b).Volume, delta=1e-3)
        self.assertRaises(ValueError, shapes.mesh_to_shape, mesh, "nurbs")

    def test_two_components_give_a_compound_of_two_shells(self):
        v1, f1 = prism(4)
        v2, f2 = prism(5, dx=5000.0, base=len(v1))
        mesh = Mesh(np.vstack([v1, v2]), f1 + f2, ["a"] * len(f1) + ["b"] * len(f2))
        s = shapes.mesh_to_shape(mesh).shape
        self.assertEqual(s.ShapeType, "Compound")
        self.assertEqual(len(s.Shells), 2)
        self.assertTrue(all(sh.isClosed() for sh in s.Shells))
        vols = sorted(x.Volume for x in shapes.mesh_to_solids(mesh))
        self.assertAlmostEqual(vols[0], prism_volume(4), delta=1e-3)
        self.assertAlmostEqual(vols[1], prism_volume(5), delta=1e-3)

    def test_open_box_is_a_valid_open_shell_and_refuses_to_become_a_solid(self):
        v, f = prism(4)
        mesh = Mesh(v, f[1:], ["top", "w0", "w1", "w2", "w3"])  # no floor
        s = shapes.mesh_to_shape(mesh).shape
        self.assertTrue(s.isValid())
        self.assertFalse(s.isClosed())
        with self.assertRaises(shapes.OpenShellError) as ctx:
            shapes.mesh_to_solids(mesh)
        self.assertEqual(ctx.exception.facetons, ("w0", "w1", "w2", "w3"))
        self.assertIn("w0, w1, w2, w3", str(ctx.exception))
        self.assertEqual(ctx.exception.open_edges, 4)

    def test_t_junction_vertices_keep_the_shell_closed(self):
        # a 2 x 1 x 1 m block whose top is two faces: the front and back walls carry the
        # top's middle vertices as collinear T-junction vertices (five-vertex faces)
        v = 1000.0 * np.array([(0, 0, 0), (2, 0, 0), (2, 1, 0), (0, 1, 0), (0, 0, 1), (2, 0, 1),
                               (2, 1, 1), (0, 1, 1), (1, 0, 1), (1, 1, 1)], dtype=float)
        f = [(0, 3, 2, 1), (4, 8, 9, 7), (8, 5, 6, 9), (0, 1, 5, 8, 4), (2, 3, 7, 9, 6),
             (0, 4, 7, 3), (1, 2, 6, 5)]
        mesh = Mesh(v, f, ["floor", "roof_a", "roof_b", "front", "back", "left", "right"])
        s = shapes.mesh_to_shape(mesh).shape
        self.assertTrue(s.isClosed() and s.isValid())
        self.assertEqual(len(s.Faces[3].Edges), 5)
        self.assertEqual(len(s.Vertexes), 10)
        [solid] = shapes.mesh_to_solids(mesh)
        self.assertTrue(solid.isValid())
        self.assertAlmostEqual(solid.Volume, 2e9, delta=1e-3)

    def test_kernel_mesh_of_the_l_house_gives_a_valid_solid(self):
        # coplanar roof and floor facetons split at their bisector (examples/l_house.json)
        scene = load_scene(os.path.join(fapp_util.EXAMPLES, "l_house.json"))
        mesh = bound(scene.facetons, ground=scene.ground)
        self.assertTrue(mesh.is_closed)
        s = shapes.mesh_to_shape(mesh).shape
        self.assertTrue(s.isClosed() and s.isValid())
        self.assertEqual(len(s.Vertexes), len(mesh.vertices))
        self.assertEqual(sum(len(x.Edges) for x in s.Faces), sum(len(x) for x in mesh.faces))
        [solid] = shapes.mesh_to_solids(mesh)
        self.assertTrue(solid.isValid())
        self.assertAlmostEqual(solid.Volume, mesh.shells[0].volume, delta=1e-6 * solid.Volume)

    def test_empty_mesh_gives_empty_shape(self):
        built = shapes.mesh_to_shape(Mesh(np.zeros((0, 3)), [], []))
        self.assertEqual(len(built.shape.Faces), 0)
        self.assertEqual(built.owners, [])
        self.assertRaises(shapes.OpenShellError, shapes.mesh_to_solids, Mesh(np.zeros((0, 3)), [], []))


class TestMeshShells(unittest.TestCase):
    """``Mesh.shells`` (vectorised in the kernel) agrees with the shells OCC builds."""

    def test_mesh_shells_match_part_shells(self):
        v1, f1 = prism(7)
        v2, f2 = prism(4, dx=5000.0, base=len(v1))
        meshes = [
            Mesh(np.vstack([v1, v2]), f1 + f2, ["a"] * len(f1) + ["b"] * len(f2)),
            Mesh(v1, f1[1:], ["x"] * (len(f1) - 1)),  # open
            Mesh(v1, f1, ["x"] * len(f1)),
        ]
        for name in ("box_house.json", "l_house.json", "figure2_house_pillar.json"):
            scene = load_scene(os.path.join(fapp_util.EXAMPLES, name))
            meshes.append(bound(scene.tree(), ground=scene.ground))
        for shell, n in zip(meshes[0].shells, (7, 4)):
            self.assertAlmostEqual(abs(shell.volume), prism_volume(n), delta=1e-9 * prism_volume(n))
        for mesh in meshes:
            built = shapes.mesh_to_shape(mesh).shape
            self.assertEqual(len(built.Shells), len(mesh.shells))
            for part_shell, shell in zip(built.Shells, mesh.shells):
                self.assertEqual(len(part_shell.Faces), len(shell.faces))
                self.assertEqual(part_shell.isClosed(), shell.closed)
                if shell.closed:
                    solid = Part.Solid(part_shell)
                    self.assertAlmostEqual(solid.Volume, shell.volume, delta=1e-6 * shell.volume)
                else:
                    self.assertIsNone(shell.volume)
