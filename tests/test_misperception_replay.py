"""Extension M on replay's outputs: run.png rings the visits the preferred map
judged misperceived (SPEC section 7; docs/SPEC-extensions.md M9)."""
from __future__ import annotations

import dataclasses
from pathlib import Path

import bridge.replay.replay as replay
from bridge.abduce.abducer import solve
from bridge.abduce.online import OnlineRun
from bridge.abduce.topomap import Misperceived
from perception.carmen import read_laser
from perception.segment import segment_run

HEAD = Path(__file__).resolve().parent / "data" / "intel-head.log.gz"  # the first 31 scans of intel-corrected


def test_run_png_rings_the_visits_of_the_misperceived_items(tmp_path, monkeypatch) -> None:
    records = read_laser(HEAD)
    seg = segment_run(records)
    obs, notes = replay.segmentation_facts(seg)
    result = solve(obs, consts={"misperception": 1})
    last = len(seg.visits) - 1
    item = Misperceived(last, "passed", None)
    result.map = dataclasses.replace(result.map, misperceived=(item,))
    rep = replay.Replay(seg, obs, OnlineRun(obs=obs, result=result), notes, [], 0.0)
    drawn: dict = {}
    monkeypatch.setattr(replay, "draw_replay_map", lambda *args, **kw: drawn.update(kw))
    replay.draw_run(records, rep, str(tmp_path))
    assert drawn["misperceived"] == {last}
    assert "1 misperceived (red rings)" in drawn["title"]
