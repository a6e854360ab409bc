"""Online place detection: is the robot in a place neighbourhood, from the LPM alone?

The detector keeps a robot-centred LPM (re-centred as the robot moves, so
what was seen behind stays in it) and, every ``analyse_every_m`` of travel,
looks for a place core near the robot (a junction, dead end or sharp turn of
the medial axis, perception.places) and reads the star there.  The robot is
*in* the place neighbourhood when the star is more than a plain corridor and
the robot stands in the free region that the place's gateways bound
(Beeson et al., section 4.1: gateways are the boundary of the place
neighbourhood).

``star_from_scans`` builds the LPM of a neighbourhood from all the scans
gathered there and returns its star: what a driver calls on leaving a place.
"""
from __future__ import annotations

import math
from typing import Callable, NamedTuple

import cv2
import numpy as np

from perception.gateways import GatewayConfig
from perception.grid_rays import GridFrame
from perception.lpm import LocalPerceptualModel, LpmConfig, Pose, Scan, build_lpm
from perception.places import PlaceCore, PlaceCoreConfig, find_place_cores
from perception.skeleton import SkeletonConfig, SkeletonGraph, build_skeleton_graph
from perception.star import Star, StarConfig, extract_star, star_at


class DetectorConfig(NamedTuple):
    """analyse_every_m: travel between two analyses of the LPM (metres).
    recenter_m: the LPM follows the robot once it is this far from the grid centre.
    core_reach_m: a place core further than this from the robot is not considered.
    keep_core_m: while in a place, a core this close to the place's core is the same place.
    hall_ratio: a path running straight through a core this many times as far from the walls as
        its gateways is a place too (Star.is_open_place: a hall the corridor crosses); 0: not
        (the old rule).
    hall_min_clearance_m: and only when its core is at least this far from the walls (metres;
        0: any): a hall is metres across, a corridor widened by an alcove is not (session 16)."""

    lpm: LpmConfig = LpmConfig()
    skeleton: SkeletonConfig = SkeletonConfig()
    gateway: GatewayConfig = GatewayConfig()
    star: StarConfig = StarConfig()
    cores: PlaceCoreConfig = PlaceCoreConfig()
    analyse_every_m: float = 0.3
    recenter_m: float = 1.0
    core_reach_m: float = 3.0
    keep_core_m: float = 1.2
    hall_ratio: float = 0.0
    hall_min_clearance_m: float = 0.0


def is_place(star: Star | None, config: DetectorConfig = DetectorConfig()) -> bool:
    """Whether ``star`` is a place: :meth:`Star.is_place`, or a hall the path runs straight
    through (:meth:`Star.is_open_place` with the configuration's ``hall_ratio``, its core at
    least ``hall_min_clearance_m`` from the walls)."""
    return star is not None and (star.is_place() or (star.is_open_place(config.hall_ratio)
                                                     and star.core_clearance_m >= config.hall_min_clearance_m))


class DetectorState(NamedTuple):
    """in_place: the robot is in a place neighbourhood; entered / left: that changed at this update.
    core_xy: centre of the place (odometry frame) while in it; star: its star as last read."""

    in_place: bool
    entered: bool
    left: bool
    core_xy: tuple[float, float] | None
    star: Star | None


def inside_place_region(graph: SkeletonGraph, frame: GridFrame, star: Star, xy) -> bool:
    """Is `xy` in the free region around the star's centre that its gateway lines bound?"""
    free = graph.free.astype(np.uint8)
    for g in star.gateways:
        a = np.round(frame.to_cell(g.ends[0])).astype(int)
        b = np.round(frame.to_cell(g.ends[1])).astype(int)
        cv2.line(free, (int(a[1]), int(a[0])), (int(b[1]), int(b[0])), 0, thickness=2)
    n, labels = cv2.connectedComponents(free, connectivity=4)
    c = np.round(frame.to_cell(star.center)).astype(int)
    r = np.round(frame.to_cell(xy)).astype(int)
    h, w = free.shape
    if not (0 <= r[0] < h and 0 <= r[1] < w and 0 <= c[0] < h and 0 <= c[1] < w):
        return False
    core_label = labels[c[0], c[1]]
    if core_label == 0:
        return math.dist(xy, star.center) < 0.5
    if labels[r[0], r[1]] == core_label:
        return True
    # the robot's cell may be unknown or just outside the free mask: look a little around it
    k = 3
    window = labels[max(0, r[0] - k):r[0] + k + 1, max(0, r[1] - k):r[1] + k + 1]
    return bool((window == core_label).any())


class PlaceDetector:
    """Feed it scans and poses; it says when the robot is in a place neighbourhood.
    ``refine``: applied to each core's star before the place test (a log replay
    adds the doors its route crosses, perception.crossed); None: the star as read."""

    def __init__(self, config: DetectorConfig = DetectorConfig(),
                 refine: Callable[[Star], Star] | None = None):
        self.config = config
        self.refine = refine
        self.lpm: LocalPerceptualModel | None = None
        self._since_analysis = math.inf
        self._last_xy: tuple[float, float] | None = None
        self._state = DetectorState(False, False, False, None, None)

    def update(self, scan: Scan, pose: Pose) -> DetectorState:
        cfg = self.config
        if self.lpm is None:
            self.lpm = LocalPerceptualModel((pose.x, pose.y), cfg.lpm)
        elif math.dist(self.lpm.center, (pose.x, pose.y)) > cfg.recenter_m:
            self.lpm.recenter((pose.x, pose.y))
        self.lpm.update(scan, pose)
        if self._last_xy is not None:
            self._since_analysis += math.dist(self._last_xy, (pose.x, pose.y))
        self._last_xy = (pose.x, pose.y)
        prev = self._state
        if self._since_analysis < cfg.analyse_every_m:
            self._state = prev._replace(entered=False, left=False)
            return self._state
        self._since_analysis = 0.0
        in_place, core_xy, star = self._analyse((pose.x, pose.y), prev)
        self._state = DetectorState(in_place, in_place and not prev.in_place, prev.in_place and not in_place,
                                    core_xy, star)
        return self._state

    def _analyse(self, robot_xy, prev: DetectorState):
        cfg = self.config
        graph, frame = _graph_of(self.lpm, cfg)
        anchor = prev.core_xy if prev.in_place else robot_xy
        reach = cfg.keep_core_m if prev.in_place else cfg.core_reach_m
        for core, star in _place_stars_near(graph, frame, anchor, reach, cfg, self.refine):
            if inside_place_region(graph, frame, star, robot_xy):
                return True, core.xy, star
            if prev.in_place:
                break
        return False, None, None


def place_centre(scans_and_poses, xy, config: DetectorConfig = DetectorConfig(),
                 reach_m: float = 4.0) -> tuple[float, float] | None:
    """The centre of the place neighbourhood a robot at ``xy`` is in, from all
    the scans gathered so far (an LPM centred at ``xy``): the nearest place
    core within ``reach_m`` metres whose star is a place and whose region
    (bounded by its gateways) contains ``xy``; None when there is none.

    Why: the detector reports a core as soon as the robot enters a place, from
    the scans of the approach; in a wide place (an atrium entered from one
    side) that core can be the junction of the entrance, metres from the
    centre, and a star read there is wrong. With the scans taken on the way
    into the place the skeleton's junction moves to the true centre."""
    graph, frame = _graph_of(build_lpm(scans_and_poses, xy, config.lpm), config)
    for core, star in _place_stars_near(graph, frame, xy, reach_m, config):
        if inside_place_region(graph, frame, star, xy):
            return (float(core.xy[0]), float(core.xy[1]))
    return None


def _graph_of(lpm: LocalPerceptualModel, config: DetectorConfig) -> tuple[SkeletonGraph, GridFrame]:
    """The LPM's medial-axis graph and the frame of its grid."""
    return build_skeleton_graph(lpm.occupancy(), lpm.resolution, config.skeleton), GridFrame(lpm.origin, lpm.resolution)


def _cores_near(graph: SkeletonGraph, frame: GridFrame, anchor, reach_m: float,
                config: DetectorConfig) -> list[PlaceCore]:
    """The place cores within ``reach_m`` of ``anchor``, nearest first (ties by node)."""
    cores = find_place_cores(graph, frame, config.cores)
    near = sorted((math.dist(c.xy, anchor), c.node, c) for c in cores if math.dist(c.xy, anchor) <= reach_m)
    return [core for _, _, core in near]


def _place_stars_near(graph: SkeletonGraph, frame: GridFrame, anchor, reach_m: float,
                      config: DetectorConfig, refine: Callable[[Star], Star] | None = None):
    """(core, star) of the place cores within ``reach_m`` of ``anchor`` whose
    star (after ``refine``, when given) is a place, nearest first."""
    for core in _cores_near(graph, frame, anchor, reach_m, config):
        star = star_at(graph, frame, core.node, None, config.gateway, config.star)
        if refine is not None:
            star = refine(star)
        if is_place(star, config):
            yield core, star


def stars_near(scans_and_poses, xy, arrival_heading: float | None = None,
               config: DetectorConfig = DetectorConfig(), reach_m: float = 5.0) -> list[Star]:
    """The stars of every place core (perception.places) within ``reach_m`` metres of ``xy``,
    nearest first, from all the scans gathered so far (an LPM centred at ``xy``), numbered from
    ``arrival_heading``; whether each is a place is for the caller to judge. What a robot
    stopped by a wall asks: which of the places around it is the one it is in (the centre of a
    hall whose far wall stopped it, rather than the nearest node of the hall's medial axis)."""
    graph, frame = _graph_of(build_lpm(scans_and_poses, xy, config.lpm), config)
    return [star_at(graph, frame, core.node, arrival_heading, config.gateway, config.star)
            for core in _cores_near(graph, frame, xy, reach_m, config)]


def star_from_scans(scans_and_poses, center_xy, arrival_heading: float | None = None,
                    config: DetectorConfig = DetectorConfig()) -> Star | None:
    """The star of the place at `center_xy` from all the scans gathered in its neighbourhood
    (an LPM centred there); None when the LPM shows no place near that point."""
    lpm = build_lpm(scans_and_poses, center_xy, config.lpm)
    return extract_star(lpm, center_xy, arrival_heading, config.skeleton, config.gateway, config.star,
                        config.cores)
