"""Drawing a log's topological truth by hand (the rule and format are in
docs/log-truth.md): what ``ssh-abducer truth`` gives a user who wants to
score replays of their own robot's log.

A truth is drawn by eye on the log's own map. This module writes the two
things that takes, a picture of the log with a metre grid to read place
centres off and a template to fill in, and checks a filled-in truth
against the route the robot drove: which places it enters, which segments
it drives along, and where it goes from one place straight to another that
no segment joins (a segment or a place left out of the drawing).
"""
from __future__ import annotations

import os
from collections import Counter

from perception.logtruth import LogTruth, path_count, route_passes, route_places, route_segments
from perception.lpm import LocalPerceptualModel
from perception.runmap import TruthOverlay, draw_replay_map, draw_run_map

#: Default radius of a place in a new truth file (metres), as the shared logs' truths use.
TEMPLATE_RADIUS_M = 1.5
#: Grid spacing of the picture to draw a truth on (metres).
GRID_M = 1.0


def truth_template(log_path: str) -> dict:
    """A truth file to fill in for the log at ``log_path``: no places yet."""
    return {"log": os.path.basename(log_path),
            "frame": "the log's own laser poses (m)",
            "provenance": "drawn by hand on log.png (ssh-abducer truth) by WHO on DATE",
            "rule": "docs/log-truth.md: junctions, turns and ends of the corridors the robot drove; "
                    "doors and niches are no place unless the route goes through them",
            "notes": "",
            "radius_m": TEMPLATE_RADIUS_M,
            "places": [],
            "segments": []}


def _listed(ids, most: int = 12) -> str:
    ids = sorted(ids)
    text = ", ".join(str(i) for i in ids[:most])
    return text + (f" and {len(ids) - most} more" if len(ids) > most else "")


def unjoined_steps(truth: LogTruth, trajectory_xy) -> list[tuple[int, int]]:
    """Pairs of truth places the route goes between directly (within no
    other place's radius between) that neither a segment of the truth joins
    nor a place both are joined to (a route that cuts a corner of that
    place's circle), each pair once."""
    seq = route_places(truth, trajectory_xy)
    steps = {(min(a, b), max(a, b)) for a, b in zip(seq, seq[1:])}
    neighbours: dict[int, set[int]] = {}
    for a, b in truth.segments:
        neighbours.setdefault(a, set()).add(b)
        neighbours.setdefault(b, set()).add(a)
    return sorted((a, b) for a, b in steps - truth.segments
                  if not neighbours.get(a, set()) & neighbours.get(b, set()))


def truth_report(truth: LogTruth, trajectory_xy) -> list[str]:
    """What a truth says about the log's route, one line per finding."""
    kinds = Counter(p.kind for p in truth.places)
    lines = [f"{len(truth.places)} places ("
             + ", ".join(f"{kind} {n}" for kind, n in sorted(kinds.items()))
             + f"), {len(truth.segments)} segments, {path_count(truth, truth.segments)} paths by the path rule"]
    entered = set(route_places(truth, trajectory_xy))
    passes = route_passes(truth, trajectory_xy)
    driven = route_segments(truth, trajectory_xy)
    lines.append(f"the route enters {len(entered)} of the {len(truth.places)} places ({len(passes)} passes) "
                 f"and drives along {len(driven)} of the {len(truth.segments)} segments")
    never = [p.id for p in truth.places if p.id not in entered]
    if never:
        lines.append(f"places the route never enters (no replay can visit them): {_listed(never)}")
    for a, b in unjoined_steps(truth, trajectory_xy):
        lines.append(f"the route goes from place {a} to place {b} with no place between, but no "
                     f"segment joins them, nor a place joined to both: a segment or a place missing?")
    return lines


def draw_log(grid: LocalPerceptualModel, records, path: str, title: str) -> None:
    """The log's map (``grid``: perception.runmap.build_run_map of its
    scans) with the route and a metre grid."""
    draw_run_map(grid, records, path, title=title, tick_m=GRID_M)


def draw_truth(grid: LocalPerceptualModel, records, truth: LogTruth, path: str) -> None:
    """The truth over the log's map: places (T<id>, radius circles) and segments."""
    overlay = TruthOverlay(tuple((p.x, p.y, p.radius_m) for p in truth.places), tuple(sorted(truth.segments)))
    draw_replay_map(grid, records, path, [], [], truth=overlay,
                    title=f"truth: {len(truth.places)} places (green T), {len(truth.segments)} segments")
