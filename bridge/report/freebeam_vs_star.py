"""Free-beam nodes (paper 001) against the LPM star at the visits of a
simulated run: per visit, the free-beam node of the scan nearest the place
centre and of the detector over the visit's scans, paired with the star's
travelable headings and scored against the world's truth. Used by
``benchmarks/bench_freebeam_vs_star.py`` (the tables and SIFT matching) and
its tests."""
from __future__ import annotations

import math
from typing import NamedTuple, Sequence

from perception.angles import angle_diff, wrap_angle
from perception.freebeam import DetectorConfig, FreeBeamNode, detect_nodes
from perception.openings import FreeBeamConfig, NodeType, find_openings
from perception.star import TRAVELABLE, Star

#: A beam reading at least this (metres) is a free beam (the lidar itself reaches 10 m).
ANALYSIS_RANGE_M = 5.0
#: Openings narrower than this (metres between their bounding blocked beams) are dropped.
MIN_GAP_M = 1.1
#: The detector's dead-end rule (metres to the wall opposite a lone opening).
DEAD_END_M = 1.5
#: An opening and a dstate heading closer than this (degrees) are paired.
MATCH_DEG = 20.0
#: A detected node further than this (metres) from the star's centre is not the visit's node.
NODE_REACH_M = 1.5
#: ``place_at`` radius for the true place of a visit (metres).
PLACE_RADIUS_M = 2.0
#: Width of each SIFT view cut out of the panorama (radians).
TYPE_NAMES = {0: "-", 1: "I", 2: "II", 3: "III"}

class Settings(NamedTuple):
    """How the free-beam side is computed (see the module docstring)."""

    max_range: float = ANALYSIS_RANGE_M
    min_gap_m: float = MIN_GAP_M
    dead_end_m: float = DEAD_END_M
    match_deg: float = MATCH_DEG

    @property
    def scan_config(self) -> FreeBeamConfig:
        """The per-scan opening rules."""
        return FreeBeamConfig(min_gap_m=self.min_gap_m)

    @property
    def detector_config(self) -> DetectorConfig:
        """The detector's rules (paper 001 thresholds, plus ``dead_end_m``)."""
        return DetectorConfig(dead_end_m=self.dead_end_m, scan=self.scan_config)


class VisitComparison(NamedTuple):
    """One visit: the star, the free-beam node (scan and detector) and the truth.

    Directions and headings are radians in the odometry frame; types are 0 (no
    node / no opening), 1, 2, 3. ``true_place`` is None when no true place lies
    within :data:`PLACE_RADIUS_M`; ``true_type`` is then 0.
    """

    visit: int
    true_place: int | None
    true_type: int
    star_type: int
    star_headings: tuple[float, ...]
    scan_type: int
    scan_dirs: tuple[float, ...]
    scan_pose: tuple[float, float, float]
    det_type: int
    det_dirs: tuple[float, ...]
    scan_paired: int
    det_paired: int

    @property
    def scan_type_ok(self) -> bool:
        """The scan's node type is the star's."""
        return self.scan_type == self.star_type

    @property
    def det_type_ok(self) -> bool:
        """The detector's node type is the star's."""
        return self.det_type == self.star_type

    @property
    def scan_dirs_ok(self) -> bool:
        """Every opening of the scan pairs with a travelable heading and vice versa."""
        return self.scan_paired == len(self.scan_dirs) == len(self.star_headings)

    @property
    def det_dirs_ok(self) -> bool:
        """Every opening of the detected node pairs with a travelable heading and vice versa."""
        return self.det_paired == len(self.det_dirs) == len(self.star_headings)


# ------------------------------------------------------------------ pieces
def type_of_count(count: int) -> int:
    """Node type of a number of openings or travelable dstates: 0, 1 (I), 2 (II), 3 (III)."""
    return int(NodeType(min(max(count, 0), 3)))


def travelable_headings(star: Star) -> tuple[float, ...]:
    """Headings (radians, odometry frame) of the star's travelable dstates, clockwise."""
    return tuple(d.heading_rad for d in star.dstates if d.law in TRAVELABLE)


def true_type(world, place: int | None) -> int:
    """Node type of a true place: the number of travelable dstates of its ground-truth star."""
    if place is None:
        return 0
    return type_of_count(sum(1 for d in world.truth.places[place].star if d.law in TRAVELABLE))


def paired_directions(a: Sequence[float], b: Sequence[float], tol_deg: float) -> int:
    """How many directions of ``a`` pair one-to-one with directions of ``b`` within ``tol_deg``.

    Pairs are taken nearest first (greedy on the angle between them); openings and
    dstate headings of one place lie far more than twice the tolerance apart, so
    this is the maximum pairing in practice, and it is deterministic.
    """
    tol = math.radians(tol_deg)
    candidates = sorted((angle_diff(x, y), i, j) for i, x in enumerate(a) for j, y in enumerate(b))
    used_a: set[int] = set()
    used_b: set[int] = set()
    for gap, i, j in candidates:
        if gap > tol:
            break
        if i in used_a or j in used_b:
            continue
        used_a.add(i)
        used_b.add(j)
    return len(used_a)


def centre_scan(scans: Sequence[tuple], centre: tuple[float, float]) -> tuple:
    """The ``(Scan, Pose)`` pair of a visit whose pose is nearest the place centre (the first on ties)."""
    if not scans:
        raise ValueError("a visit with no scans")
    return min(scans, key=lambda sp: math.hypot(sp[1].x - centre[0], sp[1].y - centre[1]))


def scan_node(scan, pose, settings: Settings) -> tuple[int, tuple[float, ...]]:
    """Node type and odometry-frame opening directions of one scan."""
    result = find_openings(scan.ranges, scan.angles, settings.max_range, settings.scan_config)
    dirs = tuple(wrap_angle(pose.theta + o.direction) for o in result.openings)
    return int(result.node_type), dirs


def detector_node(scans: Sequence[tuple], centre: tuple[float, float],
                  settings: Settings) -> FreeBeamNode | None:
    """The node the free-beam detector finds over a visit's scans nearest the place centre,
    or None when none lies within :data:`NODE_REACH_M`."""
    run = [(s.ranges, s.angles, settings.max_range, (p.x, p.y, p.theta)) for s, p in scans]
    nodes = detect_nodes(run, settings.detector_config)
    near = [(math.dist(n.position, centre), n.scan_index, n) for n in nodes
            if math.dist(n.position, centre) <= NODE_REACH_M]
    return min(near, key=lambda t: (t[0], t[1]))[2] if near else None


def compare_visit(world, rec, settings: Settings) -> VisitComparison:
    """The free-beam node of one visit against its LPM star."""
    star = rec.star
    headings = travelable_headings(star)
    scan, pose = centre_scan(rec.scans, star.center)
    s_type, s_dirs = scan_node(scan, pose, settings)
    node = detector_node(rec.scans, star.center, settings)
    d_type = int(node.node_type) if node is not None else 0
    d_dirs = node.directions if node is not None else ()
    place = world.truth.place_at(*rec.true_xy, radius=PLACE_RADIUS_M)
    return VisitComparison(rec.visit, place, true_type(world, place), type_of_count(len(headings)),
                           headings, s_type, s_dirs, (pose.x, pose.y, pose.theta), d_type, d_dirs,
                           paired_directions(s_dirs, headings, settings.match_deg),
                           paired_directions(d_dirs, headings, settings.match_deg))


def compare_run(world, run, settings: Settings = Settings()) -> list[VisitComparison]:
    """Every visit of an exploration run compared."""
    return [compare_visit(world, rec, settings) for rec in run.visits]


# ------------------------------------------------------------------ tables
def degrees_text(angles: Sequence[float]) -> str:
    """Directions as integer degrees 0..359, sorted."""
    return "[" + " ".join(str(int(round(math.degrees(a))) % 360) for a in sorted(
        angles, key=lambda a: math.degrees(a) % 360)) + "]"


def rate_text(k: int, n: int) -> str:
    return f"{k}/{n} ({100.0 * k / n:.0f}%)" if n else "0/0"


def summary_row(name: str, rows: Sequence[VisitComparison]) -> str:
    """One markdown row: visits, type and direction agreement for scan and detector."""
    n = len(rows)
    return (f"| {name} | {n} | {rate_text(sum(r.scan_type_ok for r in rows), n)} | "
            f"{rate_text(sum(r.scan_dirs_ok for r in rows), n)} | "
            f"{rate_text(sum(r.det_type_ok for r in rows), n)} | "
            f"{rate_text(sum(r.det_dirs_ok for r in rows), n)} | "
            f"{rate_text(sum(r.star_type == r.true_type for r in rows), n)} |")


SUMMARY_HEADER = ("| world | visits | type agree (scan) | directions agree (scan) | type agree (detector) "
                  "| directions agree (detector) | star type = true type |\n"
                  "|---|---|---|---|---|---|---|")


def world_table(name: str, rows: Sequence[VisitComparison]) -> str:
    """The markdown table of one world: the summary row and every disagreement."""
    lines = [f"### {name}", "", SUMMARY_HEADER, summary_row(name, rows), ""]
    bad = [r for r in rows if not (r.scan_type_ok and r.scan_dirs_ok and r.det_type_ok and r.det_dirs_ok)]
    if not bad:
        lines.append("No disagreements.")
        return "\n".join(lines)
    lines += ["Disagreements (directions in degrees, odometry frame; type '-' = no node):", "",
              "| visit | true place | true type | star type | star headings | scan type | scan openings "
              "| detector type | detector openings | what disagrees |",
              "|---|---|---|---|---|---|---|---|---|---|"]
    for r in bad:
        what = []
        if not r.scan_type_ok:
            what.append("scan type")
        if not r.scan_dirs_ok:
            what.append(f"scan dirs ({r.scan_paired} paired)")
        if not r.det_type_ok:
            what.append("detector type")
        if not r.det_dirs_ok:
            what.append(f"detector dirs ({r.det_paired} paired)")
        lines.append(f"| {r.visit} | {r.true_place if r.true_place is not None else '-'} | "
                     f"{TYPE_NAMES[r.true_type]} | {TYPE_NAMES[r.star_type]} | {degrees_text(r.star_headings)} | "
                     f"{TYPE_NAMES[r.scan_type]} | {degrees_text(r.scan_dirs)} | {TYPE_NAMES[r.det_type]} | "
                     f"{degrees_text(r.det_dirs)} | {', '.join(what)} |")
    return "\n".join(lines)
