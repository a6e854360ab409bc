"""Issue 13, session 10: the explorer gives the abducer its visits' odometry
positions and P1 (``bridge/agents/positions.py``): visits further apart than
a place plus the drift the robot's odometry allows over the path between
them are two places. The drift allowance is in proportion to the odometry's
heading drift, so a loop closed after a long drifted path still closes.

The trace is ``asp/examples/around_block.lp`` (four corners of a 20 m
square, visits at places 0 1 2 3 0 1, travels 20 m): the loop closes at
visit 4 unless its position says otherwise.
"""
from __future__ import annotations

import pytest

from bridge.abduce.abducer import solve
from bridge.abduce.online import abduce_online
from bridge.abduce.program import ASP_DIR
from bridge.agents import positions
from bridge.agents.explore import explorer_consts
from bridge.agents.positions import position_consts
from bridge.facts.schema import Position, parse_text
from bridge.facts.visit import position_fact
from sim.noise import SimNoise

BLOCK = (ASP_DIR / "examples" / "around_block.lp").read_text()
CORNERS = [(0, 0), (2000, 0), (2000, 2000), (0, 2000)]
LOOP = {0: 0, 1: 1, 2: 2, 3: 3, 4: 0, 5: 1}
OPEN = {v: v for v in range(6)}


def _block(last_two: list[tuple[int, int]]):
    """around_block with positions: the corners, then visits 4 and 5 where given (cm)."""
    xy = CORNERS + last_two
    return parse_text(BLOCK + "".join(f"position({v},{x},{y}).\n" for v, (x, y) in enumerate(xy)))


def test_the_constants_scale_the_drift_allowance_with_the_odometry_drift() -> None:
    landed = position_consts(SimNoise())
    assert landed["position"] == 1 and landed["pos_near"] == 0     # P1 only, P2 inert
    assert landed["pos_drift"] == positions.POS_DRIFT_PER_CENTIRAD
    assert position_consts(SimNoise(odometry_drift=0.05))["pos_drift"] == 5 * positions.POS_DRIFT_PER_CENTIRAD
    assert position_consts(SimNoise(odometry_drift=0.5))["pos_drift"] == positions.POS_DRIFT_MAX
    assert position_consts(SimNoise(odometry_drift=0.0))["pos_drift"] == 0
    assert position_fact(3, (12.345, -0.5)) == Position(3, 1234, -50)


def test_the_explorer_sets_them_only_with_the_switch(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(positions, "POSITIONS", False)
    assert explorer_consts() is None
    assert explorer_consts("soft", True) == {"appearance": 2, "misperception": 1}
    monkeypatch.setattr(positions, "POSITIONS", True)
    assert explorer_consts() == position_consts(None)


@pytest.mark.parametrize("path", ["single-shot", "online"])
def test_far_apart_visits_are_two_places_and_a_drifted_loop_still_closes(path: str) -> None:
    consts = position_consts(SimNoise())

    def place_of(obs, c):
        if path == "single-shot":
            return solve(obs, consts=c).map.place_of
        run = abduce_online([obs.for_visit(v) for v in obs.visits()], count=False, out=None, consts=c)
        return run.result.map.place_of

    # 27 m from the corner it would revisit after 80 m of path: beyond
    # 4 m + 80 m x the allowance; without positions the loop closes anyway.
    far = _block([(0, -2700), (2000, -2700)])
    assert place_of(far, None) == LOOP
    assert place_of(far, consts) == OPEN
    # 8 m off after 80 m (drift): within the robot's allowance, beyond the
    # encoding's default 10 per mille (4 m + 0.8 m).
    drifted = _block([(0, -800), (2000, -800)])
    assert place_of(drifted, consts) == LOOP
    assert place_of(drifted, {"position": 1, "pos_near": 0}) == OPEN
