"""FreeCADCmd tests of FacetonWorkbench.binding: a pose stream driving a real document.

Run: ``freecadcmd tests/app/test_binding.py`` (writes a summary line and exits non-zero on
failure), or import into a ``freecadcmd -t`` module (``from test_binding import *``).
Sessions are real session files written with ``devices.Recorder``'s format and replayed by
``binding.drive_session`` (synchronously) or by a real ``ReplaySource`` + ``PoseStream``.
"""

import json
import math
import os
import shutil
import sys
import tempfile
import time
import unittest

import FreeCAD

_HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(_HERE))
if REPO not in sys.path:
    sys.path.insert(0, REPO)

from FacetonWorkbench import binding, make  # noqa: E402
from FacetonWorkbench.devices import ButtonEvent, Pose  # noqa: E402
from FacetonWorkbench.objects.common import parent_of  # noqa: E402

BOX = [
    ("west", (0, 1500, 1250), (-1, 0, 0)),
    ("east", (4000, 1500, 1250), (1, 0, 0)),
    ("south", (2000, 0, 1250), (0, -1, 0)),
    ("north", (2000, 3000, 1250), (0, 1, 0)),
    ("floor", (2000, 1500, 0), (0, 0, -1)),
]


def quat_z_to(n):
    """(w, x, y, z) of the shortest rotation taking +Z to ``n``."""
    r = FreeCAD.Rotation(FreeCAD.Vector(0, 0, 1), FreeCAD.Vector(*n))
    x, y, z, w = r.Q
    return (w, x, y, z)


def write_session(path, records):
    """A session file in the devices package's format (header + one JSON object a line)."""
    with open(path, "w") as f:
        f.write(json.dumps({"faceton_session": 1, "source": "test", "created": "now"}) + "\n")
        for r in records:
            f.write(json.dumps(r) + "\n")


def roof_session(t0=0.0):
    """Start at the origin facing up, rise to 2.5 m over the box's centre, press place
    (button 1), then move on a little: the roof closes the box."""
    recs = []
    q = [1.0, 0.0, 0.0, 0.0]
    steps = 30
    for i in range(steps + 1):
        s = i / steps
        recs.append({"t": t0 + 0.01 * i, "p": [2000 * s, 1500 * s, 2500 * s], "q": q})
    t = t0 + 0.01 * (steps + 1)
    recs.append({"t": t, "button": 1, "pressed": True})
    recs.append({"t": t + 0.01, "button": 1, "pressed": False})
    for i in range(1, 6):
        recs.append({"t": t + 0.01 + 0.01 * i, "p": [2000, 1500 + 100 * i, 2500], "q": q})
    return recs


class BindingCase(unittest.TestCase):
    def setUp(self):
        self.doc = FreeCAD.newDocument("BindingTest")
        self.doc.UndoMode = 1
        self.tmp = tempfile.mkdtemp(prefix="faceton-binding-")
        self.model = make.make_model(doc=self.doc)
        self.f = {n: make.make_faceton(p, nn, parent=self.model, label=n) for n, p, nn in BOX}
        self.doc.recompute()

    def tearDown(self):
        FreeCAD.closeDocument(self.doc.Name)
        shutil.rmtree(self.tmp, ignore_errors=True)

    def undo_count(self):
        return self.doc.UndoCount


class TestBindingGestures(BindingCase):
    def test_start_makes_active_outside_the_model(self):
        b = binding.Binding(self.model)
        active = b.start()
        self.assertEqual(active.State, "Active")
        self.assertIsNone(parent_of(active), "the active faceton must not bound anything yet")
        self.assertEqual(b.state, binding.FOLLOWING)
        self.assertIs(binding.active_faceton(self.model), active)

    def test_follow_is_clutched_from_where_the_faceton_is(self):
        b = binding.Binding(self.model)
        active = b.start(FreeCAD.Placement(FreeCAD.Vector(100, 200, 300), FreeCAD.Rotation()))
        b.feed(Pose((5000, 5000, 5000)))          # anchors: nothing jumps
        self.assertTrue(active.Placement.Base.isEqual(FreeCAD.Vector(100, 200, 300), 1e-9))
        b.feed(Pose((5010, 5000, 4990)))
        self.assertTrue(active.Placement.Base.isEqual(FreeCAD.Vector(110, 200, 290), 1e-9),
                        active.Placement.Base)

    def test_roof_session_closes_the_box_in_one_undo_step(self):
        self.assertFalse(self.model.Closed)
        path = os.path.join(self.tmp, "roof.jsonl")
        write_session(path, roof_session())
        before = self.undo_count()
        b = binding.Binding(self.model, mode="absolute")
        counts = binding.drive_session(b, path)
        self.assertEqual(counts["events"], 2)
        self.assertTrue(self.model.Closed, "the placed roof must close the box")
        self.assertAlmostEqual(self.model.Volume, 4000.0 * 3000.0 * 2500.0, delta=1.0)
        placed = [o for o in self.model.Group if o.Label not in self.f]
        self.assertEqual(len(placed), 1)
        self.assertEqual(placed[0].State, "Placed")
        # the gestures: making the first active faceton, "place", the move after it
        self.assertGreaterEqual(self.undo_count() - before, 2)
        # undo the last move, then the placing: the roof leaves the model
        self.doc.undo()
        self.doc.undo()
        self.doc.recompute()
        self.assertFalse(self.model.Closed)
        self.assertEqual(len(self.model.Group), len(BOX))

    def test_grab_moves_the_nearest_placed_faceton_one_step(self):
        east = self.f["east"]
        b = binding.Binding(self.model)
        active = b.start(FreeCAD.Placement(FreeCAD.Vector(3900, 1500, 1250), FreeCAD.Rotation()))
        b.feed(Pose((0, 0, 0)))
        n_undo = self.undo_count()
        b.button(ButtonEvent(0, True, 0.0, "t", "hold"))
        self.assertEqual(b.state, binding.GRABBING)
        self.assertIs(b.target, east)
        for i in range(1, 11):
            b.feed(Pose((100.0 * i, 0, 0)))
        self.assertTrue(east.Placement.Base.isEqual(FreeCAD.Vector(5000, 1500, 1250), 1e-6))
        self.assertTrue(active.Placement.Base.isEqual(FreeCAD.Vector(3900, 1500, 1250), 1e-9),
                        "the active disk waits while something is grabbed")
        b.button(ButtonEvent(0, False, 0.0, "t", "hold"))
        self.assertEqual(b.state, binding.FOLLOWING)
        self.assertEqual(self.undo_count() - n_undo, 1, "one undo step per gesture")
        self.assertAlmostEqual(self.model.Volume, 0.0)  # open (no roof): no volume
        self.doc.undo()
        self.assertTrue(east.Placement.Base.isEqual(FreeCAD.Vector(4000, 1500, 1250), 1e-6))

    def test_undo_of_a_placing_hands_the_device_the_previous_disk(self):
        b = binding.Binding(self.model, mode="absolute")
        first = b.start()
        b.feed(Pose((2000, 1500, 2500)))
        b.place()
        second_name = b.target.Name
        self.assertNotEqual(second_name, first.Name)
        self.doc.undo()                       # the placing (and the motion before it)
        self.assertIsNone(self.doc.getObject(second_name), "the new disk is gone")
        b.feed(Pose((2000, 1500, 2600)))      # the device goes on
        self.assertEqual(b.state, binding.FOLLOWING)
        self.assertEqual(b.target.Name, first.Name)
        self.assertEqual(b.target.State, "Active")
        b.feed(Pose((100, 200, 300)))
        self.assertTrue(b.target.Placement.Base.isEqual(FreeCAD.Vector(100, 200, 300), 1e-9))

    def test_grab_a_group_by_its_kernel(self):
        g = make.make_group([self.f["west"], self.f["south"]], kernel=self.f["west"],
                            parent=self.model)
        self.doc.recompute()
        b = binding.Binding(self.model)
        b.start(FreeCAD.Placement(FreeCAD.Vector(100, 1400, 1250), FreeCAD.Rotation()))
        b.feed(Pose((0, 0, 0)))
        grabbed = b.grab()
        self.assertIs(grabbed, g)
        b.feed(Pose((0, 0, 500)))
        b.release()
        self.assertTrue(self.f["south"].getGlobalPlacement().Base.isEqual(
            FreeCAD.Vector(2000, 0, 1750), 1e-6))

    def test_grab_a_given_member_moves_its_group(self):
        g = make.make_group([self.f["west"], self.f["south"]], kernel=self.f["west"],
                            parent=self.model)
        self.doc.recompute()
        b = binding.Binding(self.model)
        b.follows = False
        b.last_device = Pose((0, 0, 0))
        self.assertIs(b.grab(self.f["south"]), g, "a member is grabbed by its group")
        b.feed(Pose((0, -250, 0)))
        b.release()
        self.assertEqual(b.state, binding.IDLE)
        self.assertIsNone(binding.active_faceton(self.model), "no disk made by a grab tool")
        self.assertTrue(self.f["west"].getGlobalPlacement().Base.isEqual(
            FreeCAD.Vector(0, 1250, 1250), 1e-6))

    def test_place_without_active_is_a_clear_error(self):
        b = binding.Binding(self.model)
        with self.assertRaises(binding.BindingError):
            b.place()

    def test_no_model_is_a_clear_error(self):
        with self.assertRaises(binding.BindingError) as cm:
            binding.Binding(None)
        self.assertIn("model", str(cm.exception))

    def test_preview_per_pose_and_shells_rebuilt_once_at_release(self):
        seen = []
        b = binding.Binding(self.model, on_preview=lambda bb: seen.append(bb.target.Label))
        b.start(FreeCAD.Placement(FreeCAD.Vector(3900, 1500, 1250), FreeCAD.Rotation()))
        b.feed(Pose((0, 0, 0)))
        self.assertIs(b.grab(), self.f["east"])
        xmax = self.model.Shape.BoundBox.XMax
        for i in range(5):
            b.feed(Pose((100.0 * (i + 1), 0, 0)))
        self.assertEqual(seen, ["east"] * 5)
        self.assertAlmostEqual(self.model.Shape.BoundBox.XMax, xmax, msg="no rebuild per pose")
        b.release()
        self.assertAlmostEqual(self.model.Shape.BoundBox.XMax, xmax + 500.0, places=3)


class TestSnapper(unittest.TestCase):
    def test_angle_steps(self):
        s = binding.Snapper(angle=15, grid=0, coplanar=False)
        n = (math.cos(math.radians(44)), math.sin(math.radians(44)), 0.02)
        _, n2, how = s.snap((0, 0, 0), n)
        self.assertEqual(how, "angle")
        self.assertAlmostEqual(math.degrees(math.atan2(n2[1], n2[0])), 45.0)
        self.assertEqual(n2[2], 0.0)

    def test_grid(self):
        s = binding.Snapper(angle=0, grid=100, coplanar=False)
        p, _, how = s.snap((149, -51, 1001), (0, 0, 1))
        self.assertEqual(p, (100, -100, 1000))
        self.assertEqual(how, "grid")

    def test_coplanar_wins_and_is_exact(self):
        s = binding.Snapper(angle=15, grid=100, coplanar=True, coplanar_angle=5,
                            coplanar_distance=200)
        other = ((0.0, 0.0, 2500.0), (0.0, 0.0, 1.0))
        tilt = (math.sin(math.radians(3)), 0.0, math.cos(math.radians(3)))
        p, n, how = s.snap((1234.0, 10.0, 2580.0), tilt, [other])
        self.assertEqual(how, "coplanar")
        self.assertEqual(n, (0.0, 0.0, 1.0))
        self.assertAlmostEqual(p[2], 2500.0)
        self.assertAlmostEqual(p[0], 1234.0)

    def test_coplanar_ignores_far_planes(self):
        s = binding.Snapper(angle=0, grid=0, coplanar=True, coplanar_distance=200)
        p, n, how = s.snap((0, 0, 3000.0), (0, 0, 1), [((0, 0, 2500.0), (0, 0, 1))])
        self.assertEqual(how, "")

    def test_snapping_in_the_binding(self):
        doc = FreeCAD.newDocument("SnapTest")
        try:
            model = make.make_model(doc=doc)
            make.make_faceton((0, 0, 2500), (0, 0, 1), parent=model)
            doc.recompute()
            b = binding.Binding(model, mode="absolute", snapper=binding.Snapper(angle=0))
            a = b.start()
            tilt = quat_z_to((math.sin(math.radians(2)), 0, math.cos(math.radians(2))))
            b.feed(Pose((500, 0, 2550), tilt))
            self.assertEqual(b.snapped, "coplanar")
            self.assertAlmostEqual(a.Placement.Base.z, 2500.0, places=6)
            n = a.Placement.Rotation.multVec(FreeCAD.Vector(0, 0, 1))
            self.assertTrue(n.isEqual(FreeCAD.Vector(0, 0, 1), 1e-9), n)
            b.close()
        finally:
            FreeCAD.closeDocument(doc.Name)


class TestReplayThroughPoseStream(BindingCase):
    """The real threaded path headless: ReplaySource -> PoseStream, polled on this thread."""

    def start_roof_replay(self):
        """The roof session replayed at 4x through a real PoseStream into a started Binding;
        returns (stream, binding, deadline): 20 s, a bound for a slow machine, not a check."""
        from FacetonWorkbench.devices import PoseStream, open_source
        path = os.path.join(self.tmp, "roof.jsonl")
        write_session(path, roof_session())
        stream = PoseStream(open_source("replay:" + path + "?speed=4"), rate_hz=200)
        b = binding.Binding(self.model, mode="absolute")
        b.start()
        stream.start()
        return stream, b, time.monotonic() + 20.0

    def assert_placed_at_the_press(self, b):
        """One roof placed, where the device was when "place" was pressed (the top of the
        rise), even if newer poses had overtaken that one before the consumer looked."""
        b.close()
        self.assertTrue(self.model.Closed)
        placed = [o for o in self.model.Group if o.Label not in self.f]
        self.assertEqual(len(placed), 1)
        self.assertTrue(placed[0].Placement.Base.isEqual(FreeCAD.Vector(2000, 1500, 2500),
                                                         1e-6), placed[0].Placement.Base)

    def test_threaded_replay_places_the_roof(self):
        stream, b, deadline = self.start_roof_replay()
        drained = False
        try:
            # what the GUI's timer does: apply in arrival order until the replay has ended
            # *and* the stream has handed over its last poses and events (they reach the
            # dispatcher thread after the source says "finished")
            while not drained and time.monotonic() < deadline:
                drained = stream.drained()      # then this last call applies everything
                binding.apply_stream(b, stream)
                time.sleep(0.002)
        finally:
            self.assertTrue(stream.stop(timeout=2.0), "the device threads must end")
        self.assertTrue(drained, "the replay ended and was handed over")
        self.assertEqual(b.last_device.position, (2000.0, 2000.0, 2500.0), "the last pose")
        self.assert_placed_at_the_press(b)

    def test_a_late_consumer_still_places_where_the_button_was(self):
        # the whole session is played and handed over before this thread looks once (a
        # GUI busy with a recompute): the newest pose is past the place, yet the roof goes
        # where the device was when "place" was pressed
        stream, b, deadline = self.start_roof_replay()
        try:
            while not stream.drained() and time.monotonic() < deadline:
                time.sleep(0.005)
            self.assertTrue(stream.drained(), stream.status())
            self.assertEqual(stream.latest().position, (2000.0, 2000.0, 2500.0))
            self.assertEqual(binding.apply_stream(b, stream), 4)   # 2 events, 2 poses
        finally:
            self.assertTrue(stream.stop(timeout=2.0), "the device threads must end")
        self.assert_placed_at_the_press(b)


def run():
    suite = unittest.defaultTestLoader.loadTestsFromModule(sys.modules[__name__])
    result = unittest.TextTestRunner(verbosity=2, stream=sys.stdout).run(suite)
    failed = len(result.failures) + len(result.errors)
    print(f"binding: {result.testsRun - failed} passed, {failed} failed")
    return failed == 0 and result.testsRun > 0


if __name__ in ("__main__", "test_binding") and os.environ.get("FACETON_RUN_BINDING_TESTS"):
    ok = run()
    sys.stdout.flush()
    os._exit(0 if ok else 1)
