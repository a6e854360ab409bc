"""``replay --scan-match on|off`` (issue 11, perception.scanmatch): the matcher's line,
a corrected log kept as it is, a drifting log's matched poses scored in its truth's frame."""
import subprocess
import sys
from pathlib import Path

from bridge.replay import inputs
from bridge.replay.inputs import ReplayInput, read_input
from bridge.replay.replay import replay_records
from bridge.replay.truth import score_replay, truth_for_matched
from perception.drift import STRONG, drifted
from perception.logtruth import load_truth
from perception.scanmatch import scan_matched

ROOT = Path(__file__).resolve().parents[1]
HEAD = ROOT / "tests" / "data" / "intel-head.log.gz"  # the first 31 scans of intel-corrected
TRUTH = ROOT / "tests" / "data" / "truth" / "intel-corrected.truth.json"


def test_matching_keeps_a_corrected_log_and_says_so():
    plain, _ = read_input(ReplayInput(str(HEAD)))
    matched, what = read_input(ReplayInput(str(HEAD), scan_match=True))
    assert "scan matching" in what and "kept as they are" in what
    assert [r.pose for r in matched] == [r.pose for r in plain]


def test_replay_prints_the_matcher_line_only_when_on(tmp_path):
    def run(flag):
        return subprocess.run([sys.executable, "-m", "bridge", "replay", str(HEAD), "--out", str(tmp_path / flag),
                               "--scan-match", flag], cwd=ROOT, capture_output=True, text=True, timeout=300)
    on, off = run("on"), run("off")
    assert on.returncode == 0 and off.returncode == 0, on.stderr + off.stderr
    assert "scan matching (" in on.stdout and "scan matching" not in off.stdout


def test_a_drifted_logs_matched_poses_are_scored_in_the_truths_frame():
    plain, _ = read_input(ReplayInput(str(HEAD)))
    matched, report = scan_matched(drifted(plain, STRONG._replace(length_scale=1.2, heading_deg_per_m=3.0)))
    assert report.used
    truth = load_truth(TRUTH)
    rep = replay_records(matched, cap=100)
    carried = score_replay(truth._replace(reference_log=HEAD.name), rep.seg, matched, str(HEAD), rep.run.result.map)
    assert not carried.in_log_frame            # the matched poses are not the log's: not drawn over its truth
    own = score_replay(truth._replace(reference_log=HEAD.name), rep.seg, plain, str(HEAD), rep.run.result.map)
    assert own.in_log_frame                    # carried through its own unchanged scans: the log's frame


def test_the_truth_for_a_matched_log_is_carried_through_its_own_scans_once():
    truth = load_truth(TRUTH)
    assert truth.reference_log is None
    own = truth_for_matched(truth, str(HEAD))
    assert own.reference_log == HEAD.name and own.places == truth.places   # the log itself, by name
    drifting = truth._replace(reference_log="intel-corrected.log.gz")
    assert truth_for_matched(drifting, str(HEAD)) == drifting              # a reference already named: kept


def test_loop_close_reaches_the_matcher(monkeypatch):
    seen = []

    def spy(records, config):
        seen.append(config.loop_close)
        return scan_matched(records, config)
    monkeypatch.setattr(inputs, "scan_matched", spy)
    read_input(ReplayInput(str(HEAD), scan_match=True))
    read_input(ReplayInput(str(HEAD), scan_match=True, loop_close=True))
    assert seen == [False, True]


def test_loop_close_without_scan_matching_is_an_input_error(tmp_path):
    run = subprocess.run([sys.executable, "-m", "bridge", "replay", str(HEAD), "--out", str(tmp_path / "o"),
                          "--loop-close", "on"], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert run.returncode == 2 and "Traceback" not in run.stderr
    assert run.stderr.strip().count("\n") == 0 and "--scan-match on" in run.stderr and HEAD.name in run.stderr
