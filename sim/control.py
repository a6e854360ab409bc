"""Control laws and the travel behaviour, on the robot's own sensing only.

Everything here reads the robot's scan (:attr:`Robot.scan`) and odometry
(:attr:`Robot.odom`), never the world or the true pose.

Trajectory-following laws (names as in the facts, SPEC section 1):

- ``midline``: keep to the centre between the left and right walls;
- ``leftwall`` / ``rightwall``: keep the distance to the wall on that side
  (the distance found when the travel starts, clamped to 0.5..1.2 m).

Each step the walls beside the robot are fitted robustly (:func:`fit_walls`:
a line through the nearest return per 0.2 m bin along the axis, outliers dropped); their direction gives the
corridor axis in the odometry frame, low-pass filtered and held while no wall
is seen. A law whose wall is missing falls back to the wall that is there,
and to holding the axis in open space.

``travel(robot, law, stop)`` follows a law until the robot enters the next
place neighbourhood: until ``stop(scan, odom)`` says so, counted only after the
robot has left the start neighbourhood (``LEAVE_DISTANCE`` m of travel, and
``stop`` has answered False over a run of ``CLEAR_RUN`` m). The default stop test is
:class:`PlaceCue`, a scan-only detector of junctions, dead ends and open halls.
The law of a fragment seen in a scan is :func:`scan_law`, by the same rule
(:func:`sim.laws.law_rule`) the ground truth uses.

``python -m sim.control [WORLD]`` travels once from the start pose and prints
where the robot stopped.
"""
from __future__ import annotations

import math
import sys
from dataclasses import dataclass
from typing import Callable, NamedTuple

import numpy as np

from .geometry import Pose, wrap
from .laws import SWEEP_HALF_WIDTH, TRAVEL_LAWS, WALL_RANGE, geometric_law
from .lidar import Scan

#: Odometric distance a travel covers before its stop test may end it ...
LEAVE_DISTANCE = 1.0
#: ... and a run of this many metres on which the stop test said "no place".
CLEAR_RUN = 0.5
#: A dead end: free distance ahead (robot-wide sweep) below this stops travel.
STOP_FRONT = 1.0
#: Side openings narrower than this (along the axis) are doors, alcoves, cubicles.
MIN_OPENING = 1.4
#: ... and so are openings shallower than this beyond the wall line.
MIN_DEPTH = 1.5
#: An opening wider than this on both sides is open space: settle at its centre.
OPEN_WIDTH = 3.0
#: A side opening stops the robot abreast of its middle, or this far past its start ...
CENTRE_CAP = 1.5
#: ... within this distance past that point (an opening left behind is no cue).
CENTRE_WINDOW = 0.4

StopTest = Callable[[Scan, Pose], bool]


class Wall(NamedTuple):
    """A wall beside the robot, in the robot frame: ``distance`` perpendicular
    to the wall line and ``angle`` of the wall relative to the robot heading."""

    distance: float
    angle: float


class Walls(NamedTuple):
    left: Wall | None
    right: Wall | None


def _line_fit2(x: np.ndarray, y: np.ndarray, w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Least-squares lines y = a + b x, one per row, over the entries where ``w``."""
    w = w.astype(float)
    sw = np.maximum(w.sum(axis=1), 1e-9)
    xm = (w * x).sum(axis=1) / sw
    ym = (w * y).sum(axis=1) / sw
    dx = (x - xm[:, None]) * w
    sxx = (dx * (x - xm[:, None])).sum(axis=1)
    b = np.where(sxx > 1e-9, (dx * (y - ym[:, None])).sum(axis=1) / np.maximum(sxx, 1e-9), 0.0)
    return ym - b * xm, b


#: The last fit, keyed by the scan object itself (the controller and the stop test share it).
_last_fit: dict = {"scan": None, "args": None, "walls": None}


def fit_walls(scan: Scan, ahead: float = 2.5, behind: float = 1.5, reach: float = WALL_RANGE + 0.6,
              bin_size: float = 0.2, min_bins: int = 5, min_span: float = 1.2) -> Walls:
    """The walls beside the robot from one scan (each side ``None`` when too few
    returns lie within ``reach`` on that side between ``behind`` and ``ahead``,
    or the wall found spans less than ``min_span`` along the axis).

    Per side: the nearest return in each ``bin_size`` bin along the robot's
    axis (at the bin's centre), those within 0.3 m of their median kept, a
    least-squares line through them, the returns within 0.1 m of it refitted."""
    args = (ahead, behind, reach, bin_size, min_bins, min_span)
    if _last_fit["scan"] is scan and _last_fit["args"] == args:
        return _last_fit["walls"]
    pts = scan.points()
    x, y = pts[:, 0], pts[:, 1]
    ay = np.abs(y)
    sel = (x > -behind) & (x < ahead) & (ay > 0.05) & (ay < reach)
    x, y, ay = x[sel], y[sel], ay[sel]
    nb = int(math.ceil((ahead + behind) / bin_size))
    key = np.minimum(((x + behind) / bin_size).astype(np.intp), nb - 1) + nb * (y < 0)
    near = np.full(2 * nb, np.inf)
    np.minimum.at(near, key, ay)                 # nearest return per bin, both sides at once
    near = near.reshape(2, nb)
    xs = np.broadcast_to((np.arange(nb) + 0.5) * bin_size - behind, (2, nb))
    ok = np.isfinite(near)
    count = ok.sum(axis=1)
    med = np.sort(near, axis=1)[[0, 1], np.maximum(count // 2, 0)]
    ys = np.where(ok, near, 0.0)
    keep = ok & (np.abs(ys - med[:, None]) < 0.3)
    a, slope = _line_fit2(xs, ys, keep)
    keep = keep & (np.abs(ys - (a[:, None] + slope[:, None] * xs)) < 0.1)
    a, slope = _line_fit2(xs, ys, keep)
    n = keep.sum(axis=1)
    span = np.where(keep, xs, -np.inf).max(axis=1) - np.where(keep, xs, np.inf).min(axis=1)
    out = []
    for i, sign in enumerate((1.0, -1.0)):
        if n[i] < min_bins or a[i] <= 0 or span[i] < min_span:
            out.append(None)
            continue
        ang = math.atan(float(slope[i]))
        out.append(Wall(float(a[i]) * math.cos(ang), sign * ang))
    walls = Walls(*out)
    _last_fit.update(scan=scan, args=args, walls=walls)
    return walls


def free_ahead(scan: Scan, direction: float = 0.0, half_width: float = SWEEP_HALF_WIDTH) -> float:
    """Free distance of a robot-wide sweep along ``direction`` (robot frame)."""
    pts = scan.points()
    c, s = math.cos(direction), math.sin(direction)
    u = pts[:, 0] * c + pts[:, 1] * s
    v = -pts[:, 0] * s + pts[:, 1] * c
    hit = (u > 0) & (np.abs(v) <= half_width)
    return float(u[hit].min()) if hit.any() else math.inf


def scan_law(scan: Scan, direction: float = 0.0) -> str:
    """The control law of the fragment leaving along ``direction`` (robot frame,
    radians), from the scan alone: the same rule and the same measurement as
    the ground truth (:func:`sim.laws.geometric_law`), made on the walls the
    scan shows (:meth:`Scan.walls`) instead of the world's."""
    return geometric_law(scan.walls(), 0.0, 0.0, direction)


@dataclass
class Gap:
    """A run of beams passing a side wall line: axis extent at the wall line,
    depth beyond it."""

    start: float
    end: float
    depth: float

    @property
    def width(self) -> float:
        return self.end - self.start


class _AxisView:
    """A scan's beams seen from an axis (robot frame): angle from it, its sine,
    lateral range."""

    __slots__ = ("phi", "sin", "lateral", "none")

    def __init__(self, scan: Scan, axis: float):
        self.phi = wrap(scan.angles - axis)
        self.sin = np.sin(self.phi)
        self.none = ~np.isfinite(scan.ranges)          # no return: passes any wall line
        self.lateral = np.where(self.none, 0.0, scan.ranges) * self.sin


_SIN20 = math.sin(math.radians(20))


def _gaps(view: _AxisView, distance: float, side: float, margin: float = 0.1) -> list[Gap]:
    """Openings in the wall line ``distance`` m to one side (``side`` +1 left,
    -1 right) of the axis: runs of beams that pass the line by more than
    ``margin``, with their extent along the axis where they cross the line
    and their depth beyond it."""
    look = np.flatnonzero(side * view.sin > _SIN20)
    lateral = np.where(view.none[look], np.inf, side * view.lateral[look])
    pas = lateral > distance + margin
    if not pas.any():
        return []
    x_c = distance / np.tan(side * view.phi[look])
    edges = np.diff(np.concatenate([[0], pas.astype(np.int8), [0]]))
    gaps = []
    for s0, e0 in zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)):
        xs = x_c[s0:e0]
        gaps.append(Gap(float(xs.min()), float(xs.max()), float(lateral[s0:e0].max()) - distance))
    return gaps


class PlaceCue:
    """The default stop test: a scan-only detector of place neighbourhoods.

    Stops (returns True) when the robot

    - is abreast of the middle (up to ``CENTRE_WINDOW`` past it) of a side
      opening at least ``MIN_OPENING`` wide
      and ``MIN_DEPTH`` deep (a junction; doors, alcoves and cubicle openings
      are narrower or shallower), or ``CENTRE_CAP`` past the start of a wider one;
    - faces a wall closer than ``STOP_FRONT`` (a dead end or a corner);
    - has entered open space (openings wider than ``OPEN_WIDTH`` on both
      sides, as at a hall or atrium) and reached its centre along the axis,
      where the returns ahead and behind balance (hill-climbing, in the SSH
      sense, to a symmetric point).

    The corridor axis and wall distances come from :func:`fit_walls`; the last
    wall distance seen on each side stands in while that wall is missing
    (1 m before any is seen).
    """

    def __init__(self):
        self.half = [1.0, 1.0]        # remembered wall distance, left / right

    def __call__(self, scan: Scan, odom: Pose, axis: float = 0.0) -> bool:
        walls = fit_walls(scan)
        for i, w in enumerate(walls):
            if w is not None and w.distance < WALL_RANGE + 0.3:
                self.half[i] = w.distance
        if free_ahead(scan, axis) < STOP_FRONT:
            return True
        wide = []
        hit = False
        view = _AxisView(scan, axis)
        for i, side in enumerate((1.0, -1.0)):
            gaps = [g for g in _gaps(view, self.half[i], side)
                    if g.width >= MIN_OPENING and g.depth >= MIN_DEPTH and g.start <= 0.0 <= g.end]
            for g in gaps:
                if -CENTRE_WINDOW <= min((g.start + g.end) / 2, g.start + CENTRE_CAP) <= 0.0:
                    hit = True
                wide.append(g.width >= OPEN_WIDTH)
        if len(wide) >= 2 and all(wide):
            return self._centred(scan, axis)
        return hit

    @staticmethod
    def _centred(scan: Scan, axis: float) -> bool:
        """Whether the returns ahead no longer outrange those behind."""
        ang = wrap(scan.angles - axis)
        diffs = []
        for deg in range(15, 76, 5):
            a = math.radians(deg)
            for s in (1.0, -1.0):
                f = scan.ranges[int(np.argmin(np.abs(wrap(ang - s * a))))]
                b = scan.ranges[int(np.argmin(np.abs(wrap(ang - s * (math.pi - a)))))]
                if math.isfinite(f) and math.isfinite(b):
                    diffs.append(f - b)
        return bool(diffs) and float(np.median(diffs)) <= 0.0


def scan_star(scan: Scan, odom: Pose, axis: float, directions: int = 4) -> tuple[tuple[float, str, int], ...]:
    """The small-scale star a scan shows at a place, for worlds whose paths
    meet at right angles (all built-in ones): for each of ``directions``
    evenly spaced directions from the corridor ``axis`` (odometry frame), its
    law by :func:`scan_law`; a fragment (a direction and its opposite) is in
    the star when either direction is travelable. Returns ``(heading, law,
    reverse)`` triples, heading in the odometry frame in [0, 2 pi), listed
    clockwise like the ground truth (Beeson et al. 2005, section 4.3: a
    fragment through the place gives two travelable dstates, one ending there
    its outward dstate and an inward deadend/none). Not an LPM: perception's
    detector is the real thing; this is the simulator's own stand-in."""
    step = 2 * math.pi / directions
    heads = [float((axis + k * step) % (2 * math.pi)) for k in range(directions)]
    laws = [scan_law(scan, float(wrap(h - odom.theta))) for h in heads]
    half = directions // 2
    keep = [k for k in range(directions)
            if laws[k] in TRAVEL_LAWS or laws[(k + half) % directions] in TRAVEL_LAWS]
    order = sorted(keep, key=lambda k: -heads[k])
    pos = {k: i for i, k in enumerate(order)}
    return tuple((heads[k], laws[k], pos[(k + half) % directions]) for k in order)


class TravelResult(NamedTuple):
    reason: str          # "stop": entered a place neighbourhood; "blocked"; "timeout"
    distance: float      # odometric distance travelled, m
    steps: int
    axis: float          # corridor axis at the end, odometry frame, rad
    start_index: int     # trajectory indices of the travel
    end_index: int


@dataclass
class LawFollower:
    """One trajectory-following law, as a step-by-step controller."""

    law: str
    speed: float = 0.6
    axis: float | None = None              # corridor axis, odometry frame
    target: float | None = None            # wall distance kept by leftwall/rightwall
    half_width: float = 1.0                # corridor half-width, remembered
    gain_lateral: float = 1.2
    gain_heading: float = 2.5
    smoothing: float = 0.2
    max_axis_change: float = 0.35

    def __post_init__(self):
        if self.law not in TRAVEL_LAWS:
            raise ValueError(f"not a travel law: {self.law!r} (one of {', '.join(TRAVEL_LAWS)})")

    def command(self, scan: Scan, odom: Pose) -> tuple[float, float]:
        walls = fit_walls(scan)
        left, right = (w if w is not None and w.distance < WALL_RANGE + 0.3 else None for w in walls)
        if self.axis is None:
            self.axis = odom.theta
        # corridor direction seen from the walls (the walls' angles are relative to the
        # heading); only straight walls close to the held axis count, parallel if two
        seen = [w.angle for w in (left, right) if w is not None and w.distance < WALL_RANGE]
        if len(seen) == 2 and abs(seen[0] - seen[1]) > 0.1:
            seen = []
        if seen:
            est = odom.theta + float(np.mean(seen))
            if abs(wrap(est - self.axis)) < self.max_axis_change:
                self.axis = float(wrap(self.axis + self.smoothing * wrap(est - self.axis)))
        if left is not None and right is not None:
            self.half_width = 0.5 * (left.distance + right.distance)
        if self.target is None and self.law != "midline":
            w = left if self.law == "leftwall" else right
            self.target = float(np.clip(w.distance if w is not None else 0.8, 0.5, 1.2))
        offset = self._offset(left, right)     # where to go, metres to the left
        desired = self.axis + float(np.clip(math.atan(self.gain_lateral * offset), -0.6, 0.6))
        err = float(wrap(desired - odom.theta))
        omega = self.gain_heading * err
        front = free_ahead(scan)
        v = min(self.speed, 0.6 * max(front - 0.4, 0.0)) * max(0.0, math.cos(err)) ** 2
        return v, omega

    def _offset(self, left: Wall | None, right: Wall | None) -> float:
        if self.law == "leftwall" and left is not None:
            return left.distance - self.target
        if self.law == "rightwall" and right is not None:
            return self.target - right.distance
        if left is not None and right is not None:
            return 0.5 * (left.distance - right.distance)
        want = self.target if self.target is not None else self.half_width
        if left is not None:
            return left.distance - want
        if right is not None:
            return want - right.distance
        return 0.0


def turn_to(robot, heading: float, tol: float = 0.02, gain: float = 3.0, max_steps: int = 200) -> int:
    """Turn in place until the odometry heading is within ``tol`` of ``heading``;
    returns the steps taken."""
    for k in range(max_steps):
        err = float(wrap(heading - robot.odom.theta))
        if abs(err) < tol:
            return k
        omega = float(np.clip(gain * err, -1.5, 1.5))
        if abs(omega) < 0.1:
            omega = math.copysign(0.1, err)
        robot.step(0.0, omega)
    return max_steps


def travel(robot, law: str, stop: StopTest | None = None, *, speed: float = 0.6,
           max_distance: float = 200.0, max_time: float = 600.0, axis: float | None = None) -> TravelResult:
    """Follow ``law`` until the robot enters the next place neighbourhood.

    ``stop(scan, odom)`` is asked every step; it ends the travel only once the
    robot has left the start neighbourhood: after ``LEAVE_DISTANCE`` m of
    odometric travel, and once it has answered False over ``CLEAR_RUN`` m of
    travel in a row.
    Default: a fresh :class:`PlaceCue`. ``axis`` (odometry frame) seeds the
    corridor direction; default the current heading. Ends "blocked" when the
    robot has not moved for 3 s, "timeout" past ``max_distance``/``max_time``.
    """
    follower = LawFollower(law, speed=speed, axis=axis)
    cue = PlaceCue() if stop is None else None
    start_index = len(robot.trajectory) - 1
    start_dist = robot.odometry.distance
    t0 = robot.time
    armed = False
    clear = 0.0                      # metres travelled since the stop test last said True
    still = 0
    steps = 0
    reason = "timeout"
    while robot.time - t0 < max_time and robot.odometry.distance - start_dist < max_distance:
        scan, odom = robot.scan, robot.odom
        rel_axis = float(wrap(follower.axis - odom.theta)) if follower.axis is not None else 0.0
        here = cue(scan, odom, rel_axis) if cue is not None else bool(stop(scan, odom))
        gone = robot.odometry.distance - start_dist
        if armed and here:
            reason = "stop"
            robot.halt()            # a stopping error, when the robot has one
            break
        if gone >= LEAVE_DISTANCE and clear >= CLEAR_RUN:
            armed = True
        v, omega = follower.command(scan, odom)
        before = robot.odometry.distance
        robot.step(v, omega)
        steps += 1
        clear = 0.0 if here else clear + robot.odometry.distance - before
        still = still + 1 if robot.odometry.distance - before < 0.002 and abs(omega) < 0.05 else 0
        if still >= int(3.0 / robot.dt):
            reason = "blocked"
            break
    return TravelResult(reason, robot.odometry.distance - start_dist, steps, float(follower.axis),
                        start_index, len(robot.trajectory) - 1)


def main(argv: list[str] | None = None) -> int:
    from .robot import Robot
    from .worlds import load
    args = sys.argv[1:] if argv is None else argv
    robot = Robot(load(args[0] if args else "aces"), seed=0)
    law = scan_law(robot.scan)
    if law not in TRAVEL_LAWS:
        print(f"no travel from the start pose: the fragment ahead is {law}")
        return 1
    res = travel(robot, law)
    p = robot.pose
    print(f"{law}: {res.reason} after {res.distance:.2f} m, {res.steps} steps; "
          f"true pose ({p.x:.2f}, {p.y:.2f}, {math.degrees(p.theta):.0f} deg)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
