"""SPEC section 6 truth.correct: the partition of the visits, not only the
counts (one rule for every mode, bridge/report/truth.py), and the command
lines' handling of the noise and sweep arguments."""
from __future__ import annotations

import pytest

from bridge.cli.main import main
from bridge.report.truth import same_grouping, truth_verdict


def test_same_grouping_is_the_partition_of_the_visits() -> None:
    # visits 0..4; true places A A B C B
    truth = [10, 10, 11, 12, 11]
    assert same_grouping([0, 0, 2, 3, 2], truth)           # named by first visits
    assert same_grouping(["x", "x", "y", "z", "y"], truth)  # any labels
    assert not same_grouping([0, 1, 2, 3, 2], truth)        # a true place split in two
    assert not same_grouping([0, 0, 2, 2, 2], truth)        # two true places merged
    assert not same_grouping([0, 0, 2, 3, 2], [10, 10, 11, None, 11])   # a visit at no place
    assert not same_grouping([0, 0, 2], truth)


def test_equal_counts_with_visits_grouped_wrongly_are_not_the_true_map() -> None:
    wrong = {"num_places": 4, "num_paths": 2, "num_segments": 3, "place_of_visit": [0, 1, 3, 1],
             "correct": False}
    assert "true map" not in truth_verdict(wrong, (4, 2, 3)).replace("not the true map", "")
    assert "grouped wrongly" in truth_verdict(wrong, (4, 2, 3))
    assert "grouped wrongly" not in truth_verdict(wrong, (5, 2, 3))
    assert truth_verdict({**wrong, "correct": True}, (4, 2, 3)) == " = the true map"
    assert truth_verdict(None, (4, 2, 3)) == ""


@pytest.mark.parametrize("argv, message", [
    (["explore", "--world", "tmaze", "--out", "x", "--drop-scans", "1.5"], "--drop-scans"),
    (["explore", "--world", "tmaze", "--out", "x", "--stop-error", "-1"], "--stop-error"),
    (["sweep", "--worlds", "no-such-world", "--out", "x"], "no-such-world"),
    (["sweep", "--worlds", "tmaze", "--noise", "loud=1", "--out", "x"], "KNOB=V1"),
    (["sweep", "--worlds", "tmaze", "--modes", "dance", "--out", "x"], "dance"),
    (["sweep", "--worlds", "tmaze", "--robots", "0", "--out", "x"], "--robots"),
])
def test_bad_noise_and_sweep_arguments_exit_2_with_one_line(argv, message, capsys) -> None:
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0] and err[0].startswith("input error")
