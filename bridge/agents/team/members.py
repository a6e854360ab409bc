"""The team's robots: each a simulated robot in an odometry frame of its own,
its state in the team, the arrivals waiting in simulated time, the run's
record, and the true start places (read for the start only)."""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from bridge.abduce.abducer import IncrementalAbducer
from bridge.abduce.topomap import Result
from bridge.agents.auction import farthest_first, graph_from_edges
from bridge.agents.explore import VisitRecord
from bridge.agents.robot import SimRobotAgent
from bridge.facts.schema import Observations
from perception.angles import wrap_angle
from sim.geometry import Pose
from sim.noise import SimNoise
from sim.robot import Robot

#: Start modes: robots at N different true places, or all at one.
START_MODES = ("dispersed", "same")
#: Metres: the half-width of the random shift of each robot's odometry frame.
FRAME_SHIFT_M = 50.0
#: Scale of the random turn of each robot's odometry frame (1: any angle).
FRAME_TURN = 1.0

#: Why a team run ends when unexplored dstates are out of every robot's reach.
STOP_NO_ROBOT = "no robot can reach an unexplored dstate through the map"


def random_kidnap_time(seed: int, most: int = 4) -> int:
    """A kidnap time (travels of the robot before it, 1..``most``) drawn from
    ``seed`` alone, apart from the team's own generator (so drawing it
    changes nothing else in the run)."""
    return int(np.random.default_rng(np.random.SeedSequence([seed, 13])).integers(1, most + 1))


class TeamError(ValueError):
    """A team run that cannot start (bad robot count, start mode, world)."""


class TeamAgent(SimRobotAgent):
    """:class:`SimRobotAgent` started at a given true pose, with its odometry in
    a frame of its own: the world frame turned by ``frame[2]`` and shifted by
    ``frame[:2]``. Control needs only the robot's own frame, so nothing else
    changes; the facts' headings are then unrelated to any other robot's."""

    def __init__(self, world, pose: tuple[float, float, float], seed: int,
                 frame: tuple[float, float, float], noise: SimNoise | None = None) -> None:
        self.robot = Robot(world, pose=Pose(*pose), seed=seed, **(noise or SimNoise()).robot_kwargs())
        tx, ty, phi = frame
        c, s = math.cos(phi), math.sin(phi)
        x, y, th = pose
        start = Pose(c * x - s * y + tx, s * x + c * y + ty,
                     wrap_angle(th + phi))
        self.robot.odometry.pose = start
        self.robot.odom_trajectory[0] = start
        self.buffer = []
        self.core = None
        self.star = None

    def relocate(self, pose: tuple[float, float, float]) -> None:
        """Kidnap: move the robot to a true pose without telling it, and forget
        the approach scans (what it reads next is the new place)."""
        self.robot.kidnap(Pose(*pose))
        self.buffer = []
        self.core = None
        self.star = None


@dataclass
class Arrival:
    """A simulated arrival waiting to become a visit (at the robot's clock)."""

    time: float
    robot: int
    star: object
    travel: tuple[int, int, float] | None          # (from visit, its dstate, length m)
    heading: float | None                          # arrival heading (odometry frame)
    true_pose: tuple[float, float, float]
    trajectory_index: int
    scans: list
    true_segment: tuple[int, int] | None = None    # the true (place, dstate) travelled
    kidnapped_to: int | None = None                # true place it was moved to


@dataclass
class TeamMember:
    """One robot's state in the team."""

    index: int
    agent: TeamAgent
    seed: int
    start_place: int
    frame: tuple[float, float, float]
    visit: int | None = None                       # its last visit (where it stands)
    busy: bool = False                             # travelling (arrival queued)
    claim: tuple[int, int] | None = None           # target as (visit, dstate of that visit)
    waited: float = 0.0                            # simulated seconds spent waiting
    travels: int = 0
    lost: str = ""                                 # why it dropped out, if it did
    star: object = None                            # the star of its last visit (its numbering)
    visits: list[int] = field(default_factory=list)

    @property
    def clock(self) -> float:
        """Simulated seconds: its robot's time plus its waiting."""
        return self.agent.robot.time + self.waited


@dataclass
class TeamRun:
    """The outcome of :func:`explore_team`."""

    obs: Observations = field(default_factory=Observations)
    visits: list[VisitRecord] = field(default_factory=list)
    robot_of: list[int] = field(default_factory=list)       # visit -> robot
    time_of: list[float] = field(default_factory=list)      # visit -> simulated time
    true_place_of: list[int | None] = field(default_factory=list)
    results: list[Result] = field(default_factory=list)
    members: list[TeamMember] = field(default_factory=list)
    cuts: list[int] = field(default_factory=list)           # visits where a trace was split
    kidnap_visit: int | None = None                          # visit made right after the kidnap
    stopped: str = ""
    interrupted: str = ""                 # why a signal stopped the run early, or ""
    end_time: float = 0.0
    cover_time: float | None = None                          # all true segments travelled
    cover_travels: int | None = None
    covered: set[tuple[int, int, int, int]] = field(default_factory=set)
    auctions: int = 0
    telling: int = 0                      # travels driven to tell equally preferred maps apart
    appearance_scores: dict[tuple[int, int], float] = field(default_factory=dict)  # (u, v) -> match
    abducer: IncrementalAbducer | None = None                # the shared abducer (final count)

    @property
    def result(self) -> Result | None:
        return self.results[-1] if self.results else None

    @property
    def unreachable(self) -> bool:
        """It stopped with unexplored dstates no robot could reach through the map."""
        return self.stopped.startswith(STOP_NO_ROBOT)

    def true_places(self) -> list[int]:
        """Visit -> its true place (scoring); a visit at no true place gets a
        place of its own, ``-1 - visit``, so it equals no other visit's."""
        return [p if p is not None else -1 - v for v, p in enumerate(self.true_place_of)]


def _truth_graph(truth) -> dict:
    """True places joined by true segments, weighted by straight-line distance."""
    return graph_from_edges(
        (a, b, math.hypot(truth.places[a].x - truth.places[b].x, truth.places[a].y - truth.places[b].y))
        for a, _, b, _ in truth.segments)


def start_places(world, robots: int, mode: str, rng: np.random.Generator) -> list[int]:
    """True start places: ``same`` = one random place for all; ``dispersed`` = a
    random first place, then again and again the place farthest (through the
    true segments) from those chosen."""
    truth = world.truth
    if truth is None or not truth.places:
        raise TeamError(f"world {world.name!r} has no ground truth: team starts are true places")
    n = len(truth.places)
    if mode not in START_MODES:
        raise TeamError(f"start mode must be one of {', '.join(START_MODES)}, got {mode!r}")
    if robots < 1:
        raise TeamError(f"--robots must be at least 1, got {robots}")
    first = int(rng.integers(n))
    if mode == "same":
        return [first] * robots
    if robots > n:
        raise TeamError(f"dispersed start: {robots} robots but the world has only {n} places")
    return farthest_first(_truth_graph(truth), n, first, robots)
