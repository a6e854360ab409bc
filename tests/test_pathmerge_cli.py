"""``python -m bridge pathmerge FACTS``: path merging against the abducer on a fact file."""
from __future__ import annotations

import re
import subprocess
import sys

from bridge.cli.main import main
from bridge.merge.agreement import cross_trace_agreement, place_classes


def test_two_robot_example_is_merged_and_compared(capsys) -> None:
    assert main(["pathmerge", "asp/examples/two_robots.lp"]) == 0
    out = capsys.readouterr().out
    assert "8 visits in 2 traces" in out
    assert "ASP abducer: 5 places" in out
    m = re.search(r"different traces: (\d+); at one place: ASP (\d+), path merging (\d+), both (\d+)", out)
    assert m is not None
    pairs, asp, pm, both = map(int, m.groups())
    assert pairs == 3 * 5                 # traces of 3 and 5 visits
    assert asp == 3                       # the abducer puts 3 cross pairs at one place (true map)
    assert 0 <= both <= min(asp, pm)


def test_one_trace_views_and_bad_files_are_input_errors(tmp_path, capsys) -> None:
    assert main(["pathmerge", "asp/examples/tmaze.lp"]) == 2
    assert "one trace only" in capsys.readouterr().err
    views = tmp_path / "views.lp"
    views.write_text("view(0,a).\nview(1,b).\nact(0,travel).\n")
    assert main(["pathmerge", str(views)]) == 2
    assert "view facts" in capsys.readouterr().err
    assert main(["pathmerge", str(tmp_path / "missing.lp")]) == 2
    assert "missing.lp" in capsys.readouterr().err


def test_agreement_counts_only_pairs_of_different_traces() -> None:
    trace = {0: 0, 1: 0, 2: 1}
    # Visits 0 and 1 (one trace) at one place count for nothing; 0-2 counts.
    assert cross_trace_agreement(trace, {0: 0, 1: 0, 2: 0}, {0: 0, 1: 0, 2: 2}) == (2, 2, 0, 0)
    assert place_classes({0: 0, 1: 0, 2: 2}) == [[0, 1], [2]]


def test_module_entry_runs() -> None:
    proc = subprocess.run([sys.executable, "-m", "bridge", "pathmerge", "asp/examples/two_robots.lp",
                           "--both-directions"], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert "path merging:" in proc.stdout and "agree on" in proc.stdout
