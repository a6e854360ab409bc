"""``python -m bridge replay LOG --out DIR --truth FILE`` (issue 11): map.json's
visit_poses and truth, run.png, and bad truth input (exit 2, one line)."""
import json
import shutil
import subprocess
import sys
from pathlib import Path

from bridge.replay.replay import misperceived_visits

ROOT = Path(__file__).resolve().parents[1]
HEAD = ROOT / "tests" / "data" / "intel-head.log.gz"  # the first 31 scans of intel-corrected
TRUTH = ROOT / "tests" / "data" / "truth"


def _replay(*args, cwd=ROOT):
    return subprocess.run([sys.executable, "-m", "bridge", "replay", *map(str, args)], cwd=cwd,
                          capture_output=True, text=True, timeout=300)


def test_replay_with_truth_fills_visit_poses_and_the_true_place_of_every_visit(tmp_path):
    res = _replay(HEAD, "--out", tmp_path, "--truth", TRUTH / "intel-corrected.truth.json")
    assert res.returncode == 0, res.stderr
    data = json.loads((tmp_path / "map.json").read_text())
    n = data["visits"]
    assert n >= 2 and len(data["visit_poses"]) == n
    truth_places = json.loads((TRUTH / "intel-corrected.truth.json").read_text())["places"]
    for (x, y, th), p in zip(data["visit_poses"], data["truth"]["place_of_visit"]):
        assert -3.15 < th < 3.15
        if p is not None:  # within the radius of its true place
            tp = truth_places[p]
            assert (x - tp["x"]) ** 2 + (y - tp["y"]) ** 2 <= tp.get("r", 1.5) ** 2
    # a visit at no true place breaks the partition: never correct then
    if None in data["truth"]["place_of_visit"]:
        assert data["truth"]["correct"] is False
    assert data["truth"]["num_places"] >= 1
    assert 1 <= data["truth"]["num_paths"] <= data["truth"]["num_segments"] or data["truth"]["num_segments"] == 0
    assert "truth: " in res.stdout and "same-place precision" in res.stdout
    assert (tmp_path / "run.png").stat().st_size > 10_000


def test_a_bad_truth_file_is_an_input_error_naming_it(tmp_path):
    bad = tmp_path / "bad.truth.json"
    bad.write_text('{"places": [{"id": 3, "x": 0, "y": 0}], "segments": []}')
    res = _replay(HEAD, "--out", tmp_path / "out", "--truth", bad)
    assert res.returncode == 2 and "bad.truth.json" in res.stderr and "Traceback" not in res.stderr
    assert len(res.stderr.strip().splitlines()) == 1


def test_a_drifting_log_truth_without_its_reference_log_beside_the_log_is_an_input_error(tmp_path):
    log = tmp_path / "alone.log.gz"
    shutil.copy(HEAD, log)  # no intel-corrected.log.gz in tmp_path
    res = _replay(log, "--out", tmp_path / "out", "--truth", TRUTH / "intel-raw-odometry.truth.json")
    assert res.returncode == 2 and "intel-raw-odometry.truth.json" in res.stderr
    assert "Traceback" not in res.stderr


class _Result:
    def __init__(self, items):
        self.misperceived = items


def test_misperceived_visits_are_read_from_the_result_when_it_has_any():
    assert misperceived_visits(object()) == set()
    assert misperceived_visits(_Result(["spurious_fragment(4,2)", ("unseen", 7), {"visit": 9, "kind": "x"}])) \
        == {4, 7, 9}
    assert misperceived_visits(_Result(["phantom_place(12)"])) == {12}
    assert misperceived_visits(_Result([{"visit": 3}])) == {3}
