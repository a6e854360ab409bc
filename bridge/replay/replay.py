"""Log replay: the exploration pipeline over a recorded CARMEN laser log
instead of the simulator (the command line is :mod:`bridge.cli.replay`).

perception segments the run into visits (place neighbourhoods, each with the
star read off an LPM of the scans gathered there) and travels (the dstate
left along, the one arrived on, the odometric length); this module writes
those as SPEC facts, abduces the map online, and writes the same outputs as
``explore`` (map.json's ``truth`` is filled only with ``--truth``, see
:mod:`bridge.replay.truth`). Perception ties every travel to a dstate at both
ends (perception.segment); a travel that still is not tied cannot be a fact:
the visit after it starts a new trace, and the replay says so.
"""
from __future__ import annotations

import os
import re
import time
from typing import Callable, NamedTuple

from bridge.abduce.online import OnlineRun, abduce_online
from bridge.abduce.settle import Settle
from bridge.facts.errors import describe_errors
from bridge.facts.schema import TRAVEL_LAWS, Coincide, Observations, Travel, TravelLength
from bridge.facts.validate import validate
from bridge.facts.visit import length_cm, position_fact, star_facts
from bridge.replay.truth import ReplayTruth, visit_poses, visit_record
from perception.coincide import coincident_pairs
from perception.jointstar import with_joint_stars
from perception.logtruth import LogTruth
from perception.runmap import TruthOverlay, build_run_map, draw_replay_map
from perception.segconfig import SegmentConfig
from perception.segment import segment_run


class PerceptionError(ValueError):
    """Perception produced facts that break SPEC section 1 (the message lists them)."""


class Replay(NamedTuple):
    """A replayed log: perception's segmentation, the facts, the online run, the
    notes (what perception repaired or dropped, travels left out) and each online
    step's time (s)."""

    seg: object
    obs: Observations
    run: OnlineRun
    notes: list[str]
    step_s: list[float]
    segment_s: float
    config: SegmentConfig = SegmentConfig()


def segmentation_facts(seg, records=None, coincide=None) -> tuple[Observations, list[str]]:
    """SPEC facts of a perception Segmentation, and notes on what was dropped.
    With ``records`` (the log), each visit's position in the log's odometry
    frame too (extension P, asp/position.lp: where the robot stood nearest
    the visit's place centre, cm), and the pairs of close visits whose scans
    coincide there (P4, perception.coincide; ``coincide``: those pairs when
    already computed for these visits)."""
    obs = Observations()
    notes: list[str] = []
    for v, visit in enumerate(seg.visits):
        obs.extend(star_facts(v, visit.star))
    if records is not None:
        obs.positions = [position_fact(v, (x, y)) for v, (x, y, _) in enumerate(visit_poses(seg, records))]
        pairs = coincident_pairs(records, seg.visits) if coincide is None else coincide
        obs.coincides = [Coincide(u, t) for u, t in pairs]
    for t in seg.travels:
        a, b = seg.visits[t.from_visit].star.dstates, seg.visits[t.to_visit].star.dstates
        ok = (t.leave_dstate is not None and t.arrive_dstate is not None
              and a[t.leave_dstate].law in TRAVEL_LAWS
              and b[b[t.arrive_dstate].reverse_index].law in TRAVEL_LAWS)
        if not ok:
            notes.append(f"travel {t.from_visit}->{t.to_visit} not tied to travelable dstates: "
                         f"visit {t.to_visit} starts a new trace")
            continue
        obs.travels.append(Travel(t.from_visit, t.leave_dstate, t.to_visit, t.arrive_dstate))
        obs.lengths.append(TravelLength(t.from_visit, length_cm(t.length_m)))
    return obs, notes


#: What replay adds with positions on (docs/SPEC-extensions.md P4-P7; chosen
#: on the develop logs, docs/results/real-logs.md (session 7); P7's tie-break
#: on the drifted develop proxy, docs/results/real-logs.md, "P7, a position tie-break").
POSITION_CONSTS = {"pos_coincide": 1, "pos_pass_cost": 1, "pos_tiebreak": 1}


#: What replay adds with misperception on: M1g, a bent star up to 60 degrees
#: (asp/misperception.lp; docs/results/real-logs.md, "Issue 11, session 11": inert on the four
#: shared logs with main's perception, it merges the revisits whose stars agree
#: but for one arm when perception reads the route into the stars).
MISPERCEPTION_CONSTS = {"mp_bend": 60}


def replay_consts(misperception: bool, position: bool) -> dict[str, int]:
    """The encoding constants replay runs with (and records in facts.lp):
    misperception M1-M7 and M1g, visit positions P1-P3 and with them P4-P7."""
    consts = {"misperception": 1 if misperception else 0, "position": 1 if position else 0}
    if misperception:
        consts.update(MISPERCEPTION_CONSTS)
    if position:
        consts.update(POSITION_CONSTS)
    else:
        consts["pos_coincide"] = 0
    return consts


#: Whether replay settles the past online (bridge.abduce.settle) unless told.
SETTLE = False

#: Whether replay gives the visits whose scans coincide one star read from all their
#: scans (perception.jointstar; chosen on the develop logs, held out scored once:
#: docs/results/real-logs.md, "Issue 11, session 13").
JOINT_STARS = True

#: Whether replay's online run ends with the star sweep over pairs whose stars
#: agree as read (bridge.abduce.agreeing; docs/results/real-logs.md, "Issue 11, session 12").
SWEEP_AGREEING = True


def perceive(records, config: SegmentConfig = SegmentConfig(), joint_stars: bool = False):
    """(segmentation, facts, notes) of a log's records; with ``joint_stars`` the visits
    whose scans coincide get one star (perception.jointstar), unless their facts would
    then break SPEC section 1 (the plain reading is kept, and said). PerceptionError
    when the facts break SPEC section 1."""
    seg = segment_run(records, config)
    if joint_stars:
        coincide = coincident_pairs(records, seg.visits)
        joint = with_joint_stars(records, seg, coincide, config)
        obs, notes = segmentation_facts(joint, records, coincide)
        if not validate(obs):
            return joint, obs, notes
        notes = ["the joint stars break SPEC section 1: each visit's own star kept"]
        seg = seg._replace(notes=seg.notes + tuple(notes))
    obs, notes = segmentation_facts(seg, records)
    errors = validate(obs)
    if errors:
        raise PerceptionError(describe_errors(errors))
    return seg, obs, notes


def replay_records(records, *, cap: int, out=None,
                   progress: Callable[[str], None] | None = None,
                   stop: Callable[[], str] | None = None, misperception: bool = True,
                   position: bool = True, config: SegmentConfig = SegmentConfig(),
                   consts: dict[str, int] | None = None, settle: Settle | None | bool = None,
                   joint_stars: bool | None = None) -> Replay:
    """Segment a log's records, check the facts (PerceptionError when they break SPEC
    section 1) and abduce the map online, timing each step; ``stop``, asked after
    each visit, returns why to stop early (a signal) or "". ``misperception``: the
    abducer explains a visit no map explains by the fewest perception errors
    (asp/misperception.lp) before it splits the trace. ``position``: the
    visits' positions are facts and the abducer uses them (asp/position.lp:
    far-apart visits are two places, a new place where an earlier visit stood
    is a revisit not recognised). ``config``: perception's segmentation
    (perception.segconfig.DETECTORS). ``consts``: more encoding constants (-c).
    ``settle``: the online abducer settles the past (bridge.abduce.settle):
    a Settle, True (its defaults), False, or None (SETTLE). ``joint_stars``: the visits
    whose scans coincide get one star read from all their scans (perception.jointstar;
    None: JOINT_STARS)."""
    start = time.perf_counter()
    seg, obs, notes = perceive(records, config, JOINT_STARS if joint_stars is None else joint_stars)
    segment_s = time.perf_counter() - start
    if progress:
        progress(f"{len(seg.visits)} visits, {len(obs.travels)} travels ({segment_s:.1f} s); abducing online:")
    steps: list[float] = []
    last = [time.perf_counter()]

    def on_step(_v, _result) -> None:
        now = time.perf_counter()
        steps.append(now - last[0])
        last[0] = now
    settle = SETTLE if settle is None else settle
    settle = Settle() if settle is True else settle or None
    run = abduce_online([obs.for_visit(v) for v in obs.visits()], cap=cap, out=out, on_step=on_step,
                       stop=stop, settle=settle, consts={**replay_consts(misperception, position), **(consts or {})},
                       agreeing=SWEEP_AGREEING)
    return Replay(seg, obs, run, list(seg.notes) + notes, steps, segment_s, config)


def misperceived_visits(result) -> set[int]:
    """Visits the preferred map judged misperceived (SPEC section 7), from the
    result's ``misperceived`` items when it has any: each item's first integer."""
    out: set[int] = set()
    for item in getattr(result, "misperceived", None) or ():
        found = re.search(r"-?\d+", str(item.get("visit", "") if isinstance(item, dict) else item))
        if found:
            out.add(int(found.group()))
    return out


def draw_run(records, rep: Replay, folder: str, truth: LogTruth | None = None,
             scored: ReplayTruth | None = None) -> None:
    """run.png: the map on the log: visits coloured by their place in the preferred map,
    segments between place centres, misperceived visits ringed, the truth when its
    places are in the log's frame."""
    topo = rep.run.result.map
    xy = [records[visit_record(rep.seg, records, v)].pose[:2] for v in range(len(rep.seg.visits))]
    place_of = [topo.place_of.get(v) for v in range(len(xy))]
    segments = [(s.place, s.to_place) for s in topo.undirected_segments()]
    overlay = None
    if truth is not None and scored is not None and scored.in_log_frame:
        overlay = TruthOverlay(tuple((p.x, p.y, p.radius_m) for p in truth.places), tuple(sorted(truth.segments)))
    wrong = misperceived_visits(rep.run.result)
    title = (f"{len(xy)} visits, {topo.num_places} places (colour, P), {topo.num_segments} segments"
             + (f", {len(wrong)} misperceived (red rings)" if wrong else "")
             + ("; truth: green T" if overlay else "; truth not drawn (not in this log's frame)" if truth else ""))
    draw_replay_map(build_run_map(records), records, os.path.join(folder, "run.png"), xy, place_of, segments,
                    misperceived=wrong, truth=overlay, title=title)
