"""The truth side of a team run (scoring only, never control): which true
segment a travel took, where a kidnapped robot is put, and how the run did
against the world's ground truth."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from bridge.agents.auction import repeat_coverage_rate
from bridge.agents.team.members import TeamAgent, TeamRun
from bridge.facts.appearance import fact_accuracy
from bridge.facts.schema import TRAVEL_LAWS
from bridge.report.truth import partition_is_true

#: Metres of true motion after which a departure's true heading is read (scoring).
HEADING_BASE_M = 1.0


def true_departure(world, agent: TeamAgent, start_index: int) -> tuple[int, int] | None:
    """The true (place, dstate) a travel left by: the true place where it began and
    the direction of the first HEADING_BASE_M metres of true motion (scoring only)."""
    truth = world.truth
    traj = agent.robot.trajectory
    x0, y0, _ = traj[start_index]
    place = truth.place_at(x0, y0, radius=2.0)
    if place is None:
        return None
    for pose in traj[start_index:]:
        if math.hypot(pose.x - x0, pose.y - y0) >= HEADING_BASE_M:
            return place, truth.dstate_at(place, math.atan2(pose.y - y0, pose.x - x0))
    return None


def segment_lookup(truth) -> dict[tuple[int, int], tuple[int, int, int, int]]:
    """(place, dstate) leaving along either direction of a true segment -> the segment."""
    out = {}
    for seg in truth.segments:
        a, da, b, db = seg
        out[(a, da)] = seg
        out[(b, truth.places[b].star[db].reverse)] = seg
    return out


def kidnap_destination(world, here: int, rng: np.random.Generator,
                       same_size: bool = False) -> tuple[int, tuple[float, float, float]]:
    """Another true place (preferably one whose star differs in size from the
    place the robot truly reached; with ``same_size``, preferably one of the
    same size, which local topology alone cannot tell from it) and a pose
    there facing along a dstate the robot could have arrived on."""
    truth = world.truth
    k_here = len(truth.places[here].star)
    others = [p.id for p in truth.places if p.id != here]
    differ = [p for p in others if (len(truth.places[p].star) == k_here) == same_size]
    pool = differ or others
    dest = pool[int(rng.integers(len(pool)))]
    place = truth.places[dest]
    ok = [d for d in place.star if place.star[d.reverse].law in TRAVEL_LAWS]
    heading = (ok or list(place.star))[0].heading
    return dest, (place.x, place.y, heading)


@dataclass
class TeamScore:
    """How a team run did against the ground truth (scoring only)."""

    robots: int
    start: str
    places: int
    paths: int
    segments: int
    truth: tuple[int, int, int]
    sizes_true: bool          # places, paths, segments equal the truth's
    partition_true: bool      # every map place is exactly the visits at one true place
    unique: bool
    visits: int
    travels: int
    cover_time: float | None
    cover_travels: int | None
    end_time: float
    node_repeat: float        # paper's repeat coverage rate over places, percent
    segment_repeat: float     # the same formula over segments (travels), percent
    cuts: int
    stopped: str


def score(world, run: TeamRun, start: str) -> TeamScore:
    """Score ``run`` against ``world.truth``."""
    truth = world.truth
    result = run.result
    topo = result.map if result is not None else None
    t = (len(truth.places), truth.num_paths(), truth.num_segments())
    sizes = (topo.num_places, topo.num_paths, topo.num_segments) if topo else (0, 0, 0)
    travels = len(run.obs.travels) + len(run.cuts)
    return TeamScore(
        robots=len(run.members), start=start, places=sizes[0], paths=sizes[1], segments=sizes[2],
        truth=t, sizes_true=sizes == t,
        partition_true=bool(topo) and partition_is_true(topo, run.true_place_of),
        unique=bool(result and result.unique), visits=len(run.visits), travels=travels,
        cover_time=run.cover_time, cover_travels=run.cover_travels, end_time=run.end_time,
        node_repeat=repeat_coverage_rate(len(run.visits), len(truth.places)),
        segment_repeat=repeat_coverage_rate(travels, len(truth.segments)) if truth.segments else 0.0,
        cuts=len(run.cuts), stopped=run.stopped)


def appearance_report(run: TeamRun) -> str:
    """How many looks_same / looks_different facts of the run are right (scoring)."""
    a = fact_accuracy(run.obs, run.true_places())
    return (f"looks_same {a['same_right']} right, {a['same_wrong']} wrong; "
            f"looks_different {a['different_right']} right, {a['different_wrong']} wrong")
