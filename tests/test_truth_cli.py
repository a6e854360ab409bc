"""``ssh-abducer truth``: drawing and checking a log's topological truth, so a
user can score replays of their own robot's log (docs/own-data.md)."""
from __future__ import annotations

import json
from pathlib import Path

from bridge.cli.main import main
from perception.logtruth import load_truth

LOG = Path(__file__).resolve().parent / "data" / "intel-head.log.gz"
#: The 30-scan head of Intel drives from (0.7, 0) east to (9, -0.7), then
#: south-east to (12.8, -6.6): three places along that route.
PLACES = [{"id": 0, "x": 0.7, "y": 0.0, "kind": "end"},
          {"id": 1, "x": 8.5, "y": -0.5, "kind": "turn"},
          {"id": 2, "x": 12.8, "y": -6.6, "kind": "end"}]


def _truth(tmp_path: Path, segments, places=PLACES) -> Path:
    path = tmp_path / "head.truth.json"
    path.write_text(json.dumps({"log": LOG.name, "radius_m": 1.5, "places": places, "segments": segments}))
    return path


def test_without_a_truth_it_writes_the_log_picture_and_a_template_that_loads(tmp_path, capsys) -> None:
    out = tmp_path / "t"
    assert main(["truth", str(LOG), "--out", str(out)]) == 0
    assert (out / "log.png").stat().st_size > 10_000
    template = out / "truth.template.json"
    assert json.loads(template.read_text())["log"] == LOG.name
    assert load_truth(template).places == ()          # a valid truth, with nothing drawn yet
    assert "then run this again with --truth" in capsys.readouterr().out


def test_a_truth_is_drawn_and_its_route_coverage_reported(tmp_path, capsys) -> None:
    out = tmp_path / "t"
    assert main(["truth", str(LOG), "--out", str(out), "--truth", str(_truth(tmp_path, [[0, 1], [1, 2]]))]) == 0
    printed = capsys.readouterr().out
    assert "3 places (end 2, turn 1), 2 segments, 2 paths by the path rule" in printed
    assert "the route enters 3 of the 3 places" in printed and "drives along 2 of the 2 segments" in printed
    assert "no segment joins them" not in printed
    assert (out / "truth.png").stat().st_size > 10_000


def test_a_missing_segment_and_a_place_off_the_route_are_named(tmp_path, capsys) -> None:
    off_route = PLACES + [{"id": 3, "x": 30.0, "y": 30.0, "kind": "room"}]
    truth = _truth(tmp_path, [[0, 1], [2, 3]], off_route)
    assert main(["truth", str(LOG), "--out", str(tmp_path / "t"), "--truth", str(truth)]) == 0
    printed = capsys.readouterr().out
    assert "places the route never enters (no replay can visit them): 3" in printed
    assert "from place 1 to place 2 with no place between, but no segment joins them" in printed


def test_a_bad_truth_is_one_input_error_naming_the_file(tmp_path, capsys) -> None:
    bad = _truth(tmp_path, [[0, 0]])
    assert main(["truth", str(LOG), "--out", str(tmp_path / "t"), "--truth", str(bad)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and str(bad) in err[0] and "segment [0, 0]" in err[0]
    assert not (tmp_path / "t" / "log.png").exists()      # nothing drawn for a bad truth
