"""A differential-drive disc robot with a laser range finder and odometry.

The robot is a pymunk dynamic disc (radius 0.25 m) driven by linear and
angular velocity commands ``(v, omega)``; static walls stop it. Each call of
:meth:`Robot.step` advances one sensor period (``1 / lidar.rate`` s, in
``substeps`` physics steps), integrates odometry from the true motion and
takes a scan. Robots meant to meet share one pymunk space and move together
by :func:`step_together`. Everything random draws from generators seeded by ``seed``:
the same seed and commands give the same run exactly.

Noise knobs (all default to the noise-free-of-extras behaviour, so a default
run is unchanged): the laser's range noise and dropped scans
(:class:`LidarConfig` ``noise``, ``drop``), odometry drift
(:class:`OdometryConfig`), and ``stop_error``: a robot told to stop
(:meth:`Robot.halt`) coasts on for ``|N(0, stop_error^2)|`` metres before it
stands (odometry measures the coasting, the controller did not choose it).
:class:`sim.noise.SimNoise` bundles the four.

What a controller may use: :attr:`Robot.scan` and :attr:`Robot.odom`. The
true pose (:attr:`Robot.pose`) is for pictures, tests and scoring only.

``python -m sim.robot [WORLD]`` drives forward for 5 s and prints both poses.
"""
from __future__ import annotations

import math
import sys

import numpy as np
import pymunk

from perception.angles import wrap_angle

from .geometry import Pose
from .lidar import Lidar, LidarConfig, Scan
from .odometry import Odometry, OdometryConfig
from .world import WALL_CATEGORY, World
from .worlds import load

ROBOT_CATEGORY = 0b10


class Robot:
    def __init__(self, world: World, pose: Pose | None = None, *, seed: int = 0, radius: float = 0.25,
                 lidar: LidarConfig = LidarConfig(), odometry: OdometryConfig = OdometryConfig(),
                 substeps: int = 4, max_speed: float = 1.0, max_turn: float = 2.0,
                 space: pymunk.Space | None = None, stop_error: float = 0.0):
        self.world = world
        self.radius = radius
        self.max_speed, self.max_turn = max_speed, max_turn
        # spawn(3): the first two children are those spawn(2) gave before the
        # stopping error existed, so default runs are unchanged.
        lidar_rng, odo_rng, self.stop_rng = (np.random.default_rng(s)
                                             for s in np.random.SeedSequence(seed).spawn(3))
        self.stop_error = float(stop_error)
        self.lidar = Lidar(lidar, lidar_rng)
        self.dt = 1.0 / lidar.rate
        self.substeps = substeps
        self.space = space if space is not None else world.make_space()
        pose = Pose(*map(float, pose if pose is not None else world.start))
        self.body = pymunk.Body(20.0, pymunk.moment_for_circle(20.0, 0.0, radius))
        self.body.position = (pose.x, pose.y)
        self.body.angle = pose.theta
        self.shape = pymunk.Circle(self.body, radius)
        self.shape.friction = 0.0
        self.shape.elasticity = 0.0
        self.shape.filter = pymunk.ShapeFilter(categories=ROBOT_CATEGORY, mask=WALL_CATEGORY | ROBOT_CATEGORY)
        # Velocity control through a kinematic control body and two velocity-only
        # constraints (pymunk's "tank" pattern): setting the robot's velocity
        # directly every step would let it tunnel through walls.
        self.control = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        self.control.position = self.body.position
        pivot = pymunk.PivotJoint(self.control, self.body, (0, 0), (0, 0))
        gear = pymunk.GearJoint(self.control, self.body, 0.0, 1.0)
        for joint in (pivot, gear):
            joint.max_bias = 0.0
            joint.max_force = 3000.0
        self.joints = (pivot, gear)
        self.space.add(self.body, self.shape, self.control, *self.joints)
        self.odometry = Odometry(pose, odometry, odo_rng)
        self.time = 0.0
        self.trajectory: list[Pose] = [pose]          # true poses, one per step
        self.odom_trajectory: list[Pose] = [self.odometry.pose]
        self.kidnaps: list[int] = []                  # trajectory indices where the robot was moved
        self.scan: Scan = self.lidar.scan(world, pose, 0.0)

    # ---- state --------------------------------------------------------------------
    @property
    def pose(self) -> Pose:
        """Ground-truth pose: not for control."""
        x, y = self.body.position
        return Pose(float(x), float(y), float(wrap_angle(self.body.angle)))

    @property
    def odom(self) -> Pose:
        """Odometry pose: the robot's own dead-reckoned belief."""
        return self.odometry.pose

    # ---- motion -------------------------------------------------------------------
    def step(self, v: float, omega: float) -> Scan:
        """Drive with (v m/s, omega rad/s) for one sensor period; return the new scan.
        (Robots sharing a space move together: use :func:`step_together`.)"""
        return step_together([self], [(v, omega)])[0]

    def _command(self, v: float, omega: float) -> tuple[float, float]:
        return (float(np.clip(v, -self.max_speed, self.max_speed)),
                float(np.clip(omega, -self.max_turn, self.max_turn)))

    def _drive(self, v: float, omega: float) -> None:
        th = self.body.angle
        self.control.velocity = (v * math.cos(th), v * math.sin(th))
        self.control.angular_velocity = omega

    def _sense(self, before: Pose) -> Scan:
        after = self.pose
        dtheta = float(wrap_angle(after.theta - before.theta))
        mid = before.theta + dtheta / 2
        ds = (after.x - before.x) * math.cos(mid) + (after.y - before.y) * math.sin(mid)
        self.odometry.update(ds, dtheta)
        self.time += self.dt
        self.trajectory.append(after)
        self.odom_trajectory.append(self.odometry.pose)
        if not self.lidar.dropped():
            self.scan = self.lidar.scan(self.world, after, self.time)
        return self.scan

    def halt(self, speed: float = 0.5) -> float:
        """The robot was told to stop: with ``stop_error`` > 0 it coasts on
        straight ahead for ``|N(0, stop_error^2)|`` m (at ``speed`` m/s) first.
        Returns the metres asked to coast (0 without a stopping error)."""
        if self.stop_error <= 0:
            return 0.0
        extra = abs(float(self.stop_rng.normal(0.0, self.stop_error)))
        for _ in range(int(round(extra / (speed * self.dt)))):
            self.step(speed, 0.0)
        return extra

    def kidnap(self, pose: Pose) -> Scan:
        """Move the robot to ``pose`` without telling its odometry."""
        self.body.position = (float(pose[0]), float(pose[1]))
        self.body.angle = float(pose[2])
        self.body.velocity = (0.0, 0.0)
        self.body.angular_velocity = 0.0
        self.space.reindex_shapes_for_body(self.body)
        self.kidnaps.append(len(self.trajectory))
        self.trajectory.append(self.pose)
        self.odom_trajectory.append(self.odometry.pose)
        self.scan = self.lidar.scan(self.world, self.pose, self.time)
        return self.scan

    def remove(self) -> None:
        """Take the robot out of its (possibly shared) space."""
        self.space.remove(self.body, self.shape, self.control, *self.joints)


def step_together(robots: list[Robot], commands: list[tuple[float, float]]) -> list[Scan]:
    """One sensor period for robots that share a pymunk space (or not): each
    drives with its (v, omega); every space involved is stepped once per
    substep. Returns the robots' new scans."""
    if not robots:
        return []
    dt, substeps = robots[0].dt, robots[0].substeps
    if any(r.dt != dt or r.substeps != substeps for r in robots):
        raise ValueError("robots stepped together need the same sensor period and substeps")
    cmds = [r._command(v, w) for r, (v, w) in zip(robots, commands)]
    before = [r.pose for r in robots]
    spaces = list({id(r.space): r.space for r in robots}.values())
    h = dt / substeps
    for _ in range(substeps):
        for r, (v, w) in zip(robots, cmds):
            r._drive(v, w)
        for space in spaces:
            space.step(h)
    return [r._sense(b) for r, b in zip(robots, before)]


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    robot = Robot(load(args[0] if args else "aces"), seed=0)
    for _ in range(50):
        robot.step(0.5, 0.0)
    print(f"true {tuple(round(v, 3) for v in robot.pose)}  odometry {tuple(round(v, 3) for v in robot.odom)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
