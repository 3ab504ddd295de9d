"""The binding of a pose stream to a model's active faceton (App side, works in FreeCADCmd).

A :class:`Binding` turns device poses and button events into document edits, on the thread
that owns the document (the Qt main thread in the GUI, the script's thread in FreeCADCmd).
It never starts threads and never imports FreeCADGui or Qt: the GUI (``gui/device.py``)
adds only the pump (a QTimer polling a ``PoseStream``) and the visuals (the Coin preview);
:func:`drive_session` replays a recorded session synchronously, headless.

What the user does, after section 4 of the paper
------------------------------------------------
* **Follow.** The active faceton (``State == "Active"``, the yellow disk) is carried by the
  device as if attached to it. The motion is clutched (``devices.Clutch``): the faceton
  follows the device's motion *from where the faceton is*, so connecting a device never makes
  the faceton jump; ``mode="absolute"`` puts it exactly at the device pose instead.
  A ``toggle`` button pauses / resumes following (ratcheting past the arm's reach).
* **Place** (button ``place``). The active faceton becomes Placed (gray, it now bounds the
  others) and a new active faceton appears at the same pose, ready for the next one.
* **Grab** (button ``hold`` while held, or ``grab`` / ``release``). The placed faceton nearest
  the active disk -- or, for a group, its kernel, which moves the whole group -- is attached
  to the device until the button is released; the active disk waits meanwhile.

Transactions: one per gesture, never one per pose sample. A follow gesture opens lazily on
the first sample that moves the active faceton and ends at ``place`` (so undo takes back the
placing together with the motion that led to it) or when following is paused or the binding
is closed; a grab gesture runs from press to release. While a gesture runs, poses only set
``Placement`` (cheap: a faceton's own shape is its disk) and call ``on_preview``; the model's
Part shells are rebuilt once, by ``recompute()`` when the gesture ends.

Snapping (:class:`Snapper`): angle steps for the normal, a position grid, and "snap to
coplanar" with a nearby placed faceton -- the paper's remedy for near-coplanar facetons whose
intersection line would run off far away and jump around.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, List, Optional, Sequence, Tuple

import FreeCAD

from .devices import ButtonEvent, ButtonMap, Clutch, Pose, load_session
from .objects.common import is_faceton, is_group, is_model, parent_of

#: undo step names
CARRY = "Carry faceton"      # the active disk's motion, up to and including its placing
PLACE = "Place faceton"      # a placing with no motion before it

IDLE = "idle"
FOLLOWING = "following"      # the active faceton is carried by the device
GRABBING = "grabbing"        # a placed faceton (or a group by its kernel) is carried
PAUSED = "paused"            # following paused by the clutch (toggle)

Vec = Tuple[float, float, float]


# --- conversions ---------------------------------------------------------------------------

def pose_of(placement) -> Pose:
    """A devices ``Pose`` for a FreeCAD Placement (quaternion (w, x, y, z))."""
    x, y, z, w = placement.Rotation.Q
    b = placement.Base
    return Pose((b.x, b.y, b.z), (w, x, y, z))


def placement_of(pose: Pose):
    w, x, y, z = pose.rotation
    return FreeCAD.Placement(FreeCAD.Vector(*pose.position), FreeCAD.Rotation(x, y, z, w))


def _normal(rotation) -> Vec:
    v = rotation.multVec(FreeCAD.Vector(0, 0, 1))
    return (v.x, v.y, v.z)


def _same(a, b, tol: float = 1e-9) -> bool:
    """Placements equal up to ``tol`` (FreeCAD 0.20 has no Placement.isSame)."""
    if not a.Base.isEqual(b.Base, tol):
        return False
    qa, qb = a.Rotation.Q, b.Rotation.Q
    d = abs(sum(x * y for x, y in zip(qa, qb)))
    return d > 1.0 - tol


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _unit(v):
    n = math.sqrt(_dot(v, v))
    return (v[0] / n, v[1] / n, v[2] / n) if n > 0 else v


# --- snapping ------------------------------------------------------------------------------

@dataclass
class Snapper:
    """Snaps a pose (point and normal) while it is driven.

    ``angle``: step in degrees for the normal's azimuth (about Z) and elevation (0 = off);
    ``grid``: step in mm for the point's coordinates (0 = off); ``coplanar``: when another
    faceton's plane is within ``coplanar_angle`` degrees and ``coplanar_distance`` mm of the
    driven faceton, the driven one takes that plane exactly (same or opposite normal, point
    projected onto it). Coplanar wins over angle and grid: it exists to remove exactly the
    near-coplanar configurations whose intersection lines are unstable. Among candidates the
    one whose point is nearest wins (ties: the smaller plane distance).
    """

    enabled: bool = True
    angle: float = 15.0
    grid: float = 0.0
    coplanar: bool = True
    coplanar_angle: float = 5.0
    coplanar_distance: float = 200.0

    def snap(self, point: Vec, normal: Vec, others: Sequence[Tuple[Vec, Vec]] = ()):
        """``(point, normal, how)``: the snapped point and unit normal, and what snapped
        (``""``, or a combination of ``"angle"``, ``"grid"``, ``"coplanar"``)."""
        normal = _unit(normal)
        if not self.enabled:
            return point, normal, ""
        how = []
        if self.coplanar and others:
            hit = self._coplanar(point, normal, others)
            if hit is not None:
                return hit[0], hit[1], "coplanar"
        if self.angle > 0:
            n2 = snap_direction(normal, self.angle)
            if n2 != normal:
                normal = n2
                how.append("angle")
        if self.grid > 0:
            g = self.grid
            p2 = tuple(round(c / g) * g for c in point)
            if p2 != tuple(point):
                point = p2
                how.append("grid")
        return tuple(point), normal, "+".join(how)

    def _coplanar(self, point, normal, others):
        cos_tol = math.cos(math.radians(self.coplanar_angle))
        best = None
        for q, m in others:
            m = _unit(m)
            c = _dot(normal, m)
            if abs(c) < cos_tol:
                continue
            d = _dot(_sub(point, q), m)          # signed distance of point to the plane
            if abs(d) > self.coplanar_distance:
                continue
            key = (math.dist(point, q), abs(d))
            if best is None or key < best[0]:
                n2 = m if c > 0 else (-m[0], -m[1], -m[2])
                p2 = (point[0] - d * m[0], point[1] - d * m[1], point[2] - d * m[2])
                best = (key, p2, n2)
        return None if best is None else (best[1], best[2])


def snap_direction(n: Vec, step_deg: float) -> Vec:
    """``n`` with azimuth (about Z) and elevation rounded to multiples of ``step_deg``."""
    step = math.radians(step_deg)
    x, y, z = n
    el = math.asin(max(-1.0, min(1.0, z)))
    el2 = round(el / step) * step
    el2 = max(-math.pi / 2, min(math.pi / 2, el2))
    if abs(abs(el2) - math.pi / 2) < 1e-12:
        return (0.0, 0.0, 1.0 if el2 > 0 else -1.0)
    az = math.atan2(y, x) if (x or y) else 0.0
    az2 = round(az / step) * step
    c = math.cos(el2)
    out = (c * math.cos(az2), c * math.sin(az2), math.sin(el2))
    # exact zeros instead of 1e-17 so that snapped planes are exactly axis aligned
    return tuple(0.0 if abs(v) < 1e-12 else v for v in out)


# --- the binding ---------------------------------------------------------------------------

def active_faceton(model):
    """The active faceton driven for ``model``: a faceton with ``State == "Active"`` at the
    document's top level (where :class:`Binding` keeps it, outside the model, so that it does
    not bound anything until it is placed), else one inside the model's tree."""
    for o in model.Document.Objects:
        if is_faceton(o) and getattr(o, "State", "") == "Active" and parent_of(o) is None:
            return o
    stack = list(model.Group)
    while stack:
        o = stack.pop(0)
        if is_faceton(o) and getattr(o, "State", "") == "Active":
            return o
        if is_group(o):
            stack.extend(o.Group)
    return None


def _model_facetons(model):
    out, stack = [], list(model.Group)
    while stack:
        o = stack.pop(0)
        if is_faceton(o):
            out.append(o)
        elif is_group(o):
            stack.extend(o.Group)
    return out


def handle_of(obj, model):
    """What grabbing ``obj`` moves: the faceton itself when it sits directly in the model,
    else the outermost group under the model that holds it (grabbed by its kernel)."""
    top, p = obj, parent_of(obj)
    while p is not None and not is_model(p):
        top, p = p, parent_of(p)
    return top


class BindingError(RuntimeError):
    """A gesture could not be carried out (no model, no faceton to grab...)."""


class Binding:
    """Device poses and button events -> the model's active faceton (see the module doc).

    ``model``: a FacetonModel object. ``mode``: ``"offset"`` (default) or ``"rigid"`` clutch
    (``devices.Clutch``), or ``"absolute"``. ``scale``: device mm -> model mm for the clutched
    modes. ``snapper``: a :class:`Snapper` or None. ``buttons``: the ``devices.ButtonMap``
    used by :meth:`button` when an event carries no action (default: 0 = hold to grab,
    1 = place). Callbacks, all called on the caller's thread: ``on_preview(binding)`` after
    every pose that moved something during a gesture; ``on_state(binding, old, new)`` when
    the state changes; ``on_gesture(binding, name)`` after a gesture was committed.
    ``grab_radius``: grab only within this distance (mm) of the disk; 0 = the nearest.
    ``follows`` (attribute, default True): False for a grab-only tool (the mouse's
    push/pull), which makes and follows no active disk.
    """

    def __init__(self, model, mode: str = "offset", scale: float = 1.0,
                 snapper: Optional[Snapper] = None, buttons: Optional[ButtonMap] = None,
                 on_preview: Optional[Callable] = None, on_state: Optional[Callable] = None,
                 on_gesture: Optional[Callable] = None, grab_radius: float = 0.0):
        if model is None or not is_model(model):
            raise BindingError("no faceton model: make one first (Facetons > New model)")
        if mode not in ("offset", "rigid", "absolute"):
            raise BindingError(f"mode={mode!r}: expected 'offset', 'rigid' or 'absolute'")
        self.model = model
        self.doc = model.Document
        self.mode = mode
        self.scale = float(scale)
        self.snapper = snapper
        self.buttons = buttons or ButtonMap()
        self.on_preview = on_preview
        self.on_state = on_state
        self.on_gesture = on_gesture
        self.grab_radius = float(grab_radius)   # 0: no limit
        #: False for tools that only grab (the mouse's push/pull): no active disk is made
        #: or followed
        self.follows = True
        self.state = IDLE
        self.target = None          # object being moved (active faceton, faceton or group)
        self.last_device: Optional[Pose] = None
        self.gesture: Optional[str] = None   # name of the open transaction, if any
        self.snapped = ""
        self.samples = 0
        self.gestures = 0
        self._clutch: Optional[Clutch] = None
        self._others: List[Tuple[Vec, Vec]] = []

    # --- lifecycle -----------------------------------------------------------------------

    def start(self, placement=None):
        """Begin following with the active faceton (made at ``placement`` -- document
        coordinates -- or at the origin facing up, when the model has none)."""
        active = active_faceton(self.model)
        if active is None:
            active = self._new_active(placement or FreeCAD.Placement())
        self._follow(active)
        return active

    def close(self) -> None:
        """End any gesture (committed, shells rebuilt) and stop driving."""
        self._end_gesture()
        self._set_state(IDLE)
        self.target = None
        self._clutch = None

    # --- input ---------------------------------------------------------------------------

    def feed(self, pose: Pose) -> bool:
        """One device pose. Returns True when an object moved."""
        self.last_device = pose
        self.samples += 1
        if self.state not in (FOLLOWING, GRABBING) or self.target is None:
            if self._clutch is not None:
                self._clutch.update(pose)     # keep the clutch's idea of the device current
            return False
        if not self._alive(self.target):
            # deleted under us (an undo, the user): carry on with the active faceton the
            # document has now (an undone placing brings the previous one back), else stop
            self._end_gesture()
            self.target = None
            active = active_faceton(self.model)
            if active is not None:
                self._follow(active)
            else:
                self._set_state(IDLE)
            return False
        if self._clutch is None:            # absolute following: the disk is the device
            obj_pose = pose
        else:
            obj_pose = self._clutch.update(pose)
            if obj_pose is None:
                return False
        self._apply(obj_pose)
        return True

    def button(self, ev: ButtonEvent) -> None:
        """One button event; its ``action`` (or the button map's) says what it does."""
        action = ev.action or self.buttons.action(ev.button)
        if not action:
            return
        if action == "place":
            if ev.pressed:
                self.place()
        elif action == "hold":
            if ev.pressed:
                self.grab()
            else:
                self.release()
        elif action == "grab" and ev.pressed:
            self.grab()
        elif action == "release" and ev.pressed:
            self.release()
        elif action == "toggle" and ev.pressed:
            self.toggle()

    # --- gestures ------------------------------------------------------------------------

    def place(self):
        """Place the active faceton (gray) and make a new active one at its pose."""
        if self.state == GRABBING:
            self.release()
        active = self.target if self.state in (FOLLOWING, PAUSED) else active_faceton(self.model)
        if active is None:
            raise BindingError("nothing to place: there is no active faceton")
        self._open(PLACE)
        glob = active.getGlobalPlacement()
        if parent_of(active) is None:          # join the model: from now on it bounds
            self.model.addObject(active)
            active.Placement = self.model.getGlobalPlacement().inverse().multiply(glob)
        active.State = "Placed"
        nxt = self._new_active(glob, radius=float(active.Radius))
        self._end_gesture()
        self._follow(nxt)
        return active

    def grab(self, target=None):
        """Attach the placed faceton (or group kernel) nearest the active disk to the device;
        or ``target`` (a faceton or group of the model: what a mouse picked), grabbed by what
        moves it (:func:`handle_of`)."""
        if self.state == GRABBING:
            return self.target
        if target is not None:
            best = handle_of(target, self.model) if is_faceton(target) else target
            self._end_gesture()
            self._open("Grab " + best.Label)
            self._drive(best, grab=True)
            self._set_state(GRABBING)
            return best
        pointer = self._pointer()
        best, best_d = None, None
        active = self.target if self.state in (FOLLOWING, PAUSED) else None
        for f in _model_facetons(self.model):
            if f is active or getattr(f, "State", "") == "Active":
                continue
            handle = handle_of(f, self.model)
            if handle is not f and getattr(handle, "Kernel", None) not in (None, f):
                continue                       # groups are grabbed by their kernel only
            d = math.dist(pointer, tuple(f.getGlobalPlacement().Base))
            if best_d is None or d < best_d:
                best, best_d = handle, d
        if best is None or (self.grab_radius > 0 and best_d > self.grab_radius):
            FreeCAD.Console.PrintWarning("Facetons: nothing to grab near the device\n")
            return None
        self._end_gesture()                   # a follow gesture ends here
        self._open("Grab " + best.Label)
        self._drive(best, grab=True)
        self._set_state(GRABBING)
        return best

    def release(self):
        """End a grab: commit it and go back to following the active faceton."""
        if self.state != GRABBING:
            return
        self._end_gesture()
        active = active_faceton(self.model) if self.follows else None
        if active is not None:
            self._follow(active)
            if self._clutch is None and self.last_device is not None:
                self._apply(self.last_device)     # absolute: the disk is back on the device
        else:
            self._set_state(IDLE)
            self.target = None

    def toggle(self):
        """Pause or resume following (the clutch)."""
        if self.state == FOLLOWING:
            self._end_gesture()
            self._set_state(PAUSED)
        elif self.state == PAUSED and self.target is not None:
            self._follow(self.target)

    def end_gesture(self):
        """Commit the gesture in progress now (shells rebuilt), e.g. before another
        command edits the document; driving goes on with a new gesture."""
        self._end_gesture()

    # --- internals -----------------------------------------------------------------------

    def _alive(self, obj) -> bool:
        """False once ``obj`` was deleted (by undo or by the user) or its document closed."""
        try:
            return obj.Document is not None and self.doc.getObject(obj.Name) is not None
        except (ReferenceError, RuntimeError):
            return False

    def _pointer(self) -> Vec:
        """Where the device points in the model: the active disk, else the device pose."""
        if self.target is not None and self.state in (FOLLOWING, PAUSED):
            return tuple(self.target.getGlobalPlacement().Base)
        if self.last_device is not None:
            return tuple(self.last_device.position)
        return (0.0, 0.0, 0.0)

    def _new_active(self, placement, radius: Optional[float] = None):
        """A new active faceton at ``placement`` (document coordinates), kept at the
        document's top level -- outside the model -- until it is placed."""
        from . import make
        n = _normal(placement.Rotation)
        obj = make.make_faceton(tuple(placement.Base), n, parent=self.model, radius=radius)
        self.model.removeObject(obj)
        obj.Placement = placement
        obj.State = "Active"
        return obj

    def _follow(self, obj):
        self._drive(obj)
        self._set_state(FOLLOWING)

    def _drive(self, obj, grab: bool = False):
        """Make ``obj`` the moved object, clutched from its current pose."""
        self.target = obj
        if self.mode == "absolute" and not grab:
            self._clutch = None
        else:
            # a grabbed object is always clutched (it must not jump onto the device); in
            # absolute mode it is held rigidly, as a real object in the hand
            mode = "rigid" if self.mode == "absolute" else self.mode
            self._clutch = Clutch(pose_of(obj.getGlobalPlacement()), mode=mode,
                                  scale=self.scale)
            self._clutch.grab(self.last_device)   # None: the next sample anchors
        skip = set()
        if is_group(obj):
            skip = {f.Name for f in _model_facetons(obj)}
        skip.add(obj.Name)
        self._others = []
        for f in _model_facetons(self.model):
            if f.Name in skip or getattr(f, "State", "") == "Active":
                continue
            pl = f.getGlobalPlacement()
            self._others.append((tuple(pl.Base), _normal(pl.Rotation)))

    def _apply(self, obj_pose: Pose):
        target = self.target
        glob = placement_of(obj_pose)
        if self.snapper is not None and self.snapper.enabled:
            n = _normal(glob.Rotation)
            p, n2, how = self.snapper.snap(tuple(glob.Base), n, self._others)
            self.snapped = how
            turn = FreeCAD.Rotation(FreeCAD.Vector(*n), FreeCAD.Vector(*n2))
            glob = FreeCAD.Placement(FreeCAD.Vector(*p), turn.multiply(glob.Rotation))
        parent = parent_of(target)
        local = parent.getGlobalPlacement().inverse().multiply(glob) if parent is not None \
            else glob
        if _same(local, target.Placement):
            return
        if self.gesture is None:
            self._open(CARRY if self.state == FOLLOWING else "Grab " + target.Label)
        target.Placement = local
        if self.on_preview is not None:
            self.on_preview(self)

    def _open(self, name: str):
        if self.gesture is not None:
            return
        if self.doc.HasPendingTransaction:
            self.doc.commitTransaction()     # somebody else's step ends before ours
        self.doc.openTransaction(name)
        self.gesture = name

    def _end_gesture(self):
        """Rebuild the shells (one recompute) and commit the open gesture, if any."""
        name, self.gesture = self.gesture, None
        if name is None:
            return
        try:
            self.doc.recompute()
        finally:
            self.doc.commitTransaction()
        self.gestures += 1
        if self.on_gesture is not None:
            self.on_gesture(self, name)

    def _set_state(self, new: str):
        old, self.state = self.state, new
        if old != new and self.on_state is not None:
            self.on_state(self, old, new)


# --- a live stream -----------------------------------------------------------------------

def apply_stream(binding: Binding, stream) -> int:
    """Hand ``binding`` what ``stream`` (a ``devices.PoseStream``) delivered since the last
    call, in the order it happened: before each button event the pose it followed
    (``ev.pose``) is fed, unless it was the last one fed, then the event; the newest pose
    comes last. So a grab or a place acts where the device was when the button went,
    even when the caller is slow and newer poses have overtaken that one in
    ``stream.latest()``. The stream has no clutch of its own (the binding clutches). Call it
    from the thread that owns the document (the GUI's QTimer, a script's loop); it never
    blocks. Returns the number of poses fed plus events applied."""
    n = 0
    newest = stream.poll()
    for ev in stream.events():
        before = ev.pose
        if before is not None and before is not binding.last_device:
            binding.feed(before)
            n += 1
        binding.button(ev)
        n += 1
    if newest is not None and newest is not binding.last_device:
        binding.feed(newest)
        n += 1
    return n


# --- headless replay -----------------------------------------------------------------------

def drive_session(binding: Binding, path: str, buttons: Optional[ButtonMap] = None,
                  every: int = 1) -> dict:
    """Replay the session file ``path`` into ``binding`` synchronously (no threads, no
    timing): every ``every``-th pose is fed, every button event is applied in order (the
    pose just before an event is always fed first). Returns counters. The binding is
    started if idle and closed at the end, so every gesture is committed."""
    _, records = load_session(path)
    buttons = buttons or binding.buttons
    if binding.state == IDLE:
        binding.start()
    fed = events = 0
    pending = None
    n = 0
    for rec in records:
        if rec[0] == "pose":
            n += 1
            pending = rec[2]
            if n % every == 0:
                binding.feed(pending)
                fed += 1
                pending = None
        else:
            if pending is not None:
                binding.feed(pending)
                fed += 1
                pending = None
            _, t, b, pressed = rec
            binding.button(ButtonEvent(b, pressed, t, "replay", buttons.action(b)))
            events += 1
    if pending is not None:
        binding.feed(pending)
        fed += 1
    binding.close()
    return {"poses": fed, "events": events, "gestures": binding.gestures}
