"""Extension P4, coincident scans (asp/position.lp, perception/coincide.py): conformance.

asp/examples/around_block.lp (the loop 0 1 2 3 0 1 round a 20 m square) with
positions, its loop-closing revisit (visit 4) misread, and odometry's drift
allowance large enough (pos_drift=20 per mille: 160 cm over the loop's 80 m)
that P2 cannot say visit 4 stood where visit 0 did. ``coincide(0,4)``
(perception checked that their scans agree as posed) lifts the allowance:

- DOOR (visit 4 reads a door that is not there, one spurious fragment): with
  P4 the loop closes (4 places, the one item M3); without, 6 places.
- DOORS (the door, and its blocked west read as a corridor: as P3 reads
  it, two unmatched dstates and a misread law, 3 items): a revisit not
  recognised costs 2 (P2), so P2 alone keeps it apart; when the scans
  coincide it costs pos_seen_cost (2) more, and the loop closes.

On the command line and the library path (single-shot and online). With
``pos_coincide=0`` (the default) every answer equals the one without the
coincide facts; perception's check tells a drift from a revisit.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from test_position import (
    CORNERS,
    DOOR,
    LOOP,
    OPEN,
    _answers,
    clingo_json,
    optimal,
    places,
    positions,
    with_visit_4,
)

from bridge.abduce.abducer import solve
from bridge.abduce.online import abduce_online
from bridge.abduce.program import ASP_DIR
from bridge.facts.schema import Coincide, parse_text
from bridge.replay.replay import segmentation_facts
from perception.carmen import read_laser
from perception.coincide import CoincideConfig, agreement, coincident_pairs, coincides, visit_position
from perception.lpm import Pose
from perception.segment import segment_run

MISREAD = with_visit_4([(270, "deadend"), (225, "midline"), (180, "midline"), (90, "midline"),
                      (45, "deadend"), (0, "midline")], [(0, 3), (2, 5), (1, 4)], 5) + positions(CORNERS)
DRIFT = ("-c", "misperception=1", "-c", "position=1", "-c", "pos_drift=20")



def test_p4_bites_on_the_command_line() -> None:
    facts = DOOR + "coincide(0,4).\n"
    args = ("--opt-mode=optN", "-n", "0") + DRIFT
    off = optimal(clingo_json(facts, *args))
    on = optimal(clingo_json(facts, *args, "-c", "pos_coincide=1"))
    assert [places(a) for a in off] == [OPEN]  # beyond P2's reach: drift 160 cm > pos_near 150 cm
    assert not [a for a in off[0] if a.startswith("misperceived(")]
    assert len(on) == 1 and places(on[0]) == LOOP
    items = [a for a in on[0] if a.startswith("misperceived(")]
    assert items == ["misperceived(4,spurious(1))"]


def test_p4_bites_on_the_library_path() -> None:
    obs = parse_text(DOOR + "coincide(0,4).\n")
    assert obs.coincides == [Coincide(0, 4)] and obs.for_visit(4).coincides == [Coincide(0, 4)]
    consts = {"misperception": 1, "position": 1, "pos_drift": 20}
    assert solve(obs, consts=consts).map.place_of == OPEN
    assert solve(obs, consts={**consts, "pos_coincide": 1}).map.place_of == LOOP
    run = abduce_online([obs.for_visit(v) for v in obs.visits()], count=False, out=None,
                        consts={**consts, "pos_coincide": 1})
    assert run.result.map.place_of == LOOP and not run.cuts


@pytest.mark.parametrize("seen", [0, 2, 5])
def test_a_revisit_not_recognised_where_the_scans_coincide_costs_more(seen: int) -> None:
    # MISREAD stays a new place; the revisit not recognised costs P2's 2 plus pos_seen_cost.
    facts = MISREAD + "coincide(0,4).\n"
    data = clingo_json(facts, "--opt-mode=optN", "-n", "0", *DRIFT, "-c", "pos_coincide=1",
                       "-c", f"pos_seen_cost={seen}")
    best = optimal(data)
    assert [places(a) for a in best] == [OPEN] and "misperceived(4,unrecognised)" in best[0]
    assert data["Call"][0]["Witnesses"][-1]["Costs"][0] == 2 + seen
    result = solve(parse_text(facts), consts={"misperception": 1, "position": 1, "pos_drift": 20,
                                              "pos_coincide": 1, "pos_seen_cost": seen})
    assert result.map.place_of == OPEN and result.cost[0] == 2 + seen


@pytest.mark.parametrize("facts", [DOOR, MISREAD], ids=["DOOR", "MISREAD"])
def test_switch_off_leaves_every_answer_unchanged(facts: str) -> None:
    entry = str(ASP_DIR / "ssh.lp")
    for args in (("-n", "0", "--opt-mode=ignore"), ("-n", "0", "--opt-mode=optN", "--quiet=1") + DRIFT):
        assert _answers(facts + "coincide(0,4).\n", entry, *args) == _answers(facts, entry, *args)


def _room(shift=(0.0, 0.0), turn=0.0) -> np.ndarray:
    """Beam ends on the walls of an L-shaped junction (a 2 m corridor and a side
    corridor), every 2 cm, moved by ``shift`` (m) and turned by ``turn`` (rad)."""
    walls = [((-5, -1), (5, -1)), ((-5, 1), (-1, 1)), ((1, 1), (5, 1)), ((-1, 1), (-1, 5)), ((1, 1), (1, 5))]
    pts = np.concatenate([np.linspace(a, b, int(math.dist(a, b) / 0.02)) for a, b in walls])
    c, s = math.cos(turn), math.sin(turn)
    return pts @ np.array([[c, s], [-s, c]]) + shift


def test_the_scans_tell_a_drift_from_a_revisit() -> None:
    cfg = CoincideConfig()
    assert coincides(agreement(_room(), _room(), (0.0, 0.0), cfg), cfg)
    drifted = agreement(_room((0.3, 0.2)), _room(), (0.0, 0.0), cfg)
    assert not coincides(drifted, cfg) and drifted.best > drifted.forward
    assert abs(drifted.dx + 0.3) <= 0.11 and abs(drifted.dy + 0.2) <= 0.11  # within hit_m: ties
    assert not coincides(agreement(_room(turn=math.radians(4)), _room(), (0.0, 0.0), cfg), cfg)
    # a heading drifted beyond the turns tried: the walls agree too little as posed
    assert agreement(_room(turn=math.radians(15)), _room(), (0.0, 0.0), cfg).unshifted < cfg.min_agree


def test_replay_writes_the_coincident_pairs_of_close_visits() -> None:
    # On the first 240 scans of the Intel log (its first loop and a half, ../shared):
    # some visits coincide; every coincide(U,T) is of two visits, U < T,
    # that stood within near_m; and a drifted copy of the log (a heading bias of
    # 0.1 degree per metre driven) has fewer (the scans see the drift).
    log = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "logs" / "intel-corrected.log.gz"
    if not log.exists():
        pytest.skip("../shared/data/logs/intel-corrected.log.gz is not there")
    records = read_laser(log)[:240]
    seg = segment_run(records)
    obs, _ = segmentation_facts(seg, records)
    at = [visit_position(records, v) for v in seg.visits]
    assert obs.coincides and all(u < t and math.dist(at[u], at[t]) <= CoincideConfig().near_m
                                 for u, t in obs.coincides)
    assert len(coincident_pairs(_drifted(records, 0.1), seg.visits)) < len(obs.coincides)


def _drifted(records, deg_per_m: float):
    """The records with their poses re-integrated from the log's motion plus a heading bias."""
    out, (x, y, th), prev = [], records[0].pose, records[0].pose
    for r in records:
        p = r.pose
        d = math.hypot(p.x - prev.x, p.y - prev.y)
        c, s = math.cos(prev.theta), math.sin(prev.theta)
        fx, fy = c * (p.x - prev.x) + s * (p.y - prev.y), -s * (p.x - prev.x) + c * (p.y - prev.y)
        x, y = x + math.cos(th) * fx - math.sin(th) * fy, y + math.sin(th) * fx + math.cos(th) * fy
        turn = math.atan2(math.sin(p.theta - prev.theta), math.cos(p.theta - prev.theta))
        th += turn + math.radians(deg_per_m) * d
        out.append(r._replace(pose=Pose(x, y, th)))
        prev = p
    return out


# Freiburg 079 (a develop log) as replay perceives it, visits 0-18: visit 18 (true
# place 16) coincides with visits 0 and 2 (true place 16 too), which the map
# keeps apart, so visit 18 stays a revisit not recognised wherever it goes.
# Opening the travel into visit 16 to M7 then allows a map one place smaller
# that puts visit 18 at visits 1 and 15's place (true place 20, 3.9 and 4.4 m
# away), still unrecognised: cheaper, but not by recognising the revisit the
# travel was opened for. open_for_revisit must not take it.
FREIBURG = (Path(__file__).resolve().parent / "data" / "freiburg-079-facts.lp").read_text()
REPLAY = {"misperception": 1, "position": 1, "pos_coincide": 1}
#: The travels the online run leaves open to M7 by visit 18 (its notes, "passed a place unseen").
OPEN_BY_18 = (2, 6, 8, 9, 10, 13, 15, 17)


def _freiburg_upto(last: int) -> str:
    keep = []
    for line in FREIBURG.splitlines():
        if line.startswith("%"):
            continue
        name, rest = line.rstrip(").").split("(", 1)
        first = [int(a) for a in rest.split(",")[:2 if name == "coincide" else 1]]
        if max(first) + (name.startswith("travel")) <= last:  # travel(V,..): V to V+1
            keep.append(line)
    return "\n".join(keep) + "\n"


def test_an_opened_travel_does_not_buy_a_merge_that_leaves_the_revisit_unrecognised() -> None:
    obs = parse_text(_freiburg_upto(18))
    run = abduce_online([obs.for_visit(v) for v in obs.visits()], count=False, out=None, consts=REPLAY)
    topo = run.result.map
    assert topo.place_of[18] != topo.place_of[1] == topo.place_of[15]
    assert any(m.visit == 18 and m.kind == "unrecognised" for m in topo.misperceived)


def _closed_facts(open_: tuple[int, ...]) -> str:
    return "".join(f"mp_closed({v}).\n" for v in range(1, 19) if v not in open_)


def test_the_map_refused_is_cheaper_on_the_command_line() -> None:
    # The same program, the online run's M7 state as facts: with the travel into 16
    # closed, visit 18 is a new place; opened, the cheaper map merges it with visits
    # 1 and 15 and still says misperceived(18,unrecognised).
    facts = _freiburg_upto(18)
    args = ("--opt-mode=optN", "-n", "0", "-c", "misperception=1", "-c", "position=1", "-c", "pos_coincide=1")
    kept = clingo_json(facts + _closed_facts(OPEN_BY_18), *args)
    refused = clingo_json(facts + _closed_facts(OPEN_BY_18 + (16,)), *args)
    at = [places(a) for a in optimal(kept)]
    assert at and all(p[18] != p[1] for p in at)
    assert all(p[18] == p[1] == p[15] for p in (places(a) for a in optimal(refused)))
    assert all("misperceived(18,unrecognised)" in a for a in optimal(refused))
    # as much misperception (priority 4), fewer places: cheaper, the revisit as unrecognised as before
    cost_kept, cost_refused = kept["Models"]["Costs"], refused["Models"]["Costs"]
    assert cost_refused[0] == cost_kept[0] and cost_refused < cost_kept
