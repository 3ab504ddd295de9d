"""The headless main job, as a user runs it: ``bin/faceton`` on good and bad scene files."""

import json
import os
import shutil
import tempfile
import unittest

import fapp_util
from fapp_util import BOX, BOX_VOLUME, EXAMPLES, FACETON_BIN, run, scene_dict

from FacetonWorkbench import bim

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


class CliTestCase(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="faceton-cli-")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def scene(self, name, data):
        path = os.path.join(self.tmp, name)
        with open(path, "w") as fh:
            fh.write(data if isinstance(data, str) else json.dumps(data))
        return path

    def build(self, *args):
        return run([FACETON_BIN, "build", *args])


class TestBuild(CliTestCase):
    def test_example_house_builds_every_output(self):
        out = os.path.join(self.tmp, "out")
        src = os.path.join(EXAMPLES, "figure2_house_pillar.json")
        proc = self.build(src, "--out", out)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assertIn("figure2_house_pillar.json", proc.stdout)
        self.assertIn("ms", proc.stdout)
        self.assertEqual(sorted(os.listdir(out)),
                         ["figure2_house_pillar.FCStd", "figure2_house_pillar.ifc", "figure2_house_pillar.png",
                          "figure2_house_pillar.step", "report.json"])
        with open(os.path.join(out, "report.json")) as fh:
            report = json.load(fh)
        from FacetonWorkbench.bounding.scene import load_scene
        names = [f.name for f in load_scene(src).tree().facetons()]
        self.assertIn("curved_roof.0", names)  # the cylinder preset's facetons
        self.assertEqual(sorted(report["facetons"]), sorted(names))
        for name, entry in report["facetons"].items():
            self.assertGreater(entry["area"], 0.0, name)
            self.assertGreaterEqual(entry["faces"], 1, name)
        self.assertEqual(len(report["shells"]), 2)  # the house and the pillar
        self.assertTrue(all(s["closed"] for s in report["shells"]))
        self.assertEqual(sum(s["faces"] for s in report["shells"]),
                         sum(e["faces"] for e in report["facetons"].values()))
        self.assertEqual(report["open_edges"], 0)
        volumes = sorted(s["volume"] for s in report["shells"])
        self.assertAlmostEqual(volumes[0], 500 * 500 * 2800.0, delta=1.0)  # the pillar
        for stage in ("load", "document", "recompute", "solids", "bim", "ifc", "step", "fcstd",
                      "png"):
            self.assertIn(stage, report["timings_ms"])
        # the files hold what the report says
        elements = bim.read_ifc(os.path.join(out, "figure2_house_pillar.ifc"))
        self.assertEqual(len(elements), 2)
        for e, v in zip(sorted(x["volume"] for x in elements), volumes):
            self.assertAlmostEqual(e / v, 1.0, delta=1e-3)
        for s, v in zip(sorted(bim.read_step(os.path.join(out, "figure2_house_pillar.step"))), volumes):
            self.assertAlmostEqual(s / v, 1.0, delta=1e-9)
        with open(os.path.join(out, "figure2_house_pillar.png"), "rb") as fh:
            png = fh.read()
        self.assertTrue(png.startswith(PNG_MAGIC))
        self.assertEqual(png[16:24], (1200).to_bytes(4, "big") + (800).to_bytes(4, "big"))
        # and the .FCStd reopens, in a fresh FreeCADCmd, with the same volume
        res = fapp_util.run_freecadcmd(
            "import FreeCAD, json, os\n"
            "from FacetonWorkbench.objects import is_model\n"
            "d = FreeCAD.openDocument(os.environ['F'])\n"
            "m = [o for o in d.Objects if is_model(o)][0]\n"
            "print('RESULT ' + json.dumps([m.Volume, len(m.Group), m.Shape.ShapeType == 'Shell',\n"
            "      [s.isClosed() for s in m.Shape.Shells]]))\n",
            F=os.path.join(out, "figure2_house_pillar.FCStd"))
        self.assertAlmostEqual(res[0], sum(volumes), delta=1.0)
        self.assertEqual(res[1], 5 + 1 + 1)  # five facetons, the curved roof, the pillar group
        self.assertFalse(res[2])  # two shells: a compound ...
        self.assertEqual(res[3], [True, True])  # ... of two closed ones

    def test_ifc_type_option(self):
        out = os.path.join(self.tmp, "o")
        proc = self.build(self.scene("box.json", scene_dict()), "--out", out, "--ifc-type", "Wall")
        self.assertEqual(proc.returncode, 0, proc.stderr)
        [e] = bim.read_ifc(os.path.join(out, "box.ifc"))
        self.assertEqual(e["class"], "IfcWall")
        self.assertAlmostEqual(e["volume"] / BOX_VOLUME, 1.0, delta=1e-3)

    def test_batch_folder(self):
        src = os.path.join(self.tmp, "scenes")
        os.makedirs(src)
        for name in ("box_house.json", "l_house.json"):
            shutil.copy(os.path.join(EXAMPLES, name), src)
        out = os.path.join(self.tmp, "batch")
        proc = self.build(src, "--out", out)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assertIn("2 built, 0 failed", proc.stdout)
        for stem in ("box_house", "l_house"):
            with open(os.path.join(out, stem, "report.json")) as fh:
                report = json.load(fh)
            self.assertTrue(all(s["closed"] for s in report["shells"]), stem)
            self.assertTrue(os.path.exists(os.path.join(out, stem, stem + ".ifc")))

    def test_open_model_is_reported_and_gets_no_solids(self):
        out = os.path.join(self.tmp, "open")
        spec = [b for b in BOX if b[0] != "roof"]
        proc = self.build(self.scene("open.json", scene_dict(spec)), "--out", out)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assertIn("not closed", proc.stderr)
        self.assertEqual(sorted(os.listdir(out)), ["open.FCStd", "open.png", "report.json"])
        with open(os.path.join(out, "report.json")) as fh:
            report = json.load(fh)
        self.assertFalse(any(s["closed"] for s in report["shells"]))
        self.assertTrue(all(s["volume"] is None for s in report["shells"]))
        # without a roof the four walls reach the scene box and carry the open edges
        walls = sorted(b[0] for b in spec if b[0] not in ("floor",))
        self.assertEqual(report["unbounded_facetons"], walls)
        self.assertEqual(report["open_facetons"], walls)


class TestBadInput(CliTestCase):
    CASES = [
        ("zero.json", lambda d: d["facetons"][2].update(normal=[0, 0, 0]),
         "zero.json: facetons[2].normal: is zero"),
        ("missing.json", lambda d: d["facetons"][0].pop("point"),
         "missing.json: facetons[0].point: is missing"),
        ("version.json", lambda d: d.update(version=7), "version.json: version"),
        ("text.json", lambda d: d["facetons"][1].update(point=[1, "a", 2]),
         "text.json: facetons[1].point[1]"),
    ]

    def assert_clean_failure(self, proc, out, expect):
        self.assertEqual(proc.returncode, 1, proc.stdout + proc.stderr)
        lines = proc.stderr.strip().splitlines()
        self.assertEqual(len(lines), 1, proc.stderr)
        self.assertIn(expect, lines[0])
        self.assertNotIn("Traceback", proc.stderr)
        self.assertEqual(os.listdir(out) if os.path.exists(out) else [], [])

    def test_bad_fields_give_one_line_and_no_output(self):
        for name, change, expect in self.CASES:
            with self.subTest(name=name):
                data = scene_dict()
                change(data)
                out = os.path.join(self.tmp, "out-" + name)
                proc = self.build(self.scene(name, data), "--out", out)
                self.assert_clean_failure(proc, out, expect)

    def test_broken_json_and_missing_file(self):
        out = os.path.join(self.tmp, "out")
        proc = self.build(self.scene("broken.json", '{"format": "faceton-scene",'), "--out", out)
        self.assert_clean_failure(proc, out, "broken.json: line 1")
        proc = self.build(os.path.join(self.tmp, "nope.json"), "--out", out)
        self.assert_clean_failure(proc, out, "nope.json")

    def test_bad_options_give_one_line_and_no_output(self):
        good = self.scene("house.json", scene_dict())
        out = os.path.join(self.tmp, "o")
        proc = self.build(good, "--out", out, "--ifc-type", "Spaceship")
        self.assert_clean_failure(proc, out, "unknown IfcType 'Spaceship'")
        blocker = self.scene("not-a-folder", "x")
        proc = self.build(good, "--out", blocker)
        self.assertEqual(proc.returncode, 1)
        self.assertIn("--out must be a folder", proc.stderr)

    def test_earlier_outputs_are_not_replaced_by_a_failed_build(self):
        out = os.path.join(self.tmp, "keep")
        good = self.scene("house.json", scene_dict())
        self.assertEqual(self.build(good, "--out", out).returncode, 0)
        before = {n: os.path.getmtime(os.path.join(out, n)) for n in os.listdir(out)}
        data = scene_dict()
        data["facetons"][0]["normal"] = [0, 0, 0]
        self.scene("house.json", data)
        proc = self.build(good, "--out", out)
        self.assertEqual(proc.returncode, 1)
        self.assertEqual({n: os.path.getmtime(os.path.join(out, n)) for n in os.listdir(out)},
                         before)


class TestOtherCommands(CliTestCase):
    def test_bound_summary(self):
        proc = run([FACETON_BIN, "bound", os.path.join(EXAMPLES, "l_house.json")])
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assertIn("10 facetons -> 10 faces", proc.stdout)
        self.assertIn("0 open edges", proc.stdout)
        self.assertIn("closed, 192.000 m^3", proc.stdout)
        proc = run([FACETON_BIN, "bound", "--json", os.path.join(EXAMPLES, "l_house.json")])
        s = json.loads(proc.stdout)
        self.assertEqual((s["faces"], s["open_edges"], s["shells"][0]["closed"]), (10, 0, True))

    def test_bound_a_scene_with_presets_and_groups(self):
        proc = run([FACETON_BIN, "bound", os.path.join(EXAMPLES, "figure2_house_pillar.json")])
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assertIn("17 facetons -> 17 faces", proc.stdout)
        self.assertIn("shell 2: 6 faces, closed, 0.700 m^3", proc.stdout)

    def test_document_back_to_scene(self):
        out = os.path.join(self.tmp, "o")
        src = os.path.join(EXAMPLES, "box_house.json")
        self.assertEqual(self.build(src, "--out", out, "--no-png").returncode, 0)
        back = os.path.join(self.tmp, "back.json")
        proc = run([FACETON_BIN, "scene", os.path.join(out, "box_house.FCStd"), back])
        self.assertEqual(proc.returncode, 0, proc.stderr)
        with open(src) as fh:
            a = json.load(fh)
        with open(back) as fh:
            b = json.load(fh)
        self.assertEqual([f["name"] for f in a["facetons"]], [f["name"] for f in b["facetons"]])
        for fa, fb in zip(a["facetons"], b["facetons"]):
            for x, y in zip(fa["point"] + fa["normal"], fb["point"] + fb["normal"]):
                self.assertAlmostEqual(x, y, places=6)

    def test_usage_errors(self):
        proc = run([FACETON_BIN, "build", os.path.join(EXAMPLES, "l_house.json")])
        self.assertEqual(proc.returncode, 2)
        self.assertIn("--out", proc.stderr)
