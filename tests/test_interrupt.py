"""Issue 14: a run stopped by a signal stops at the next visit boundary, writes
what it explored (marked interrupted), exits 130; its folder is complete and
its facts.lp replays to the map it reports."""
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from bridge.abduce.abducer import solve
from bridge.cli.interrupt import EXIT_INTERRUPTED, StopRequest
from bridge.facts.schema import parse_file
from bridge.facts.syntax import declared_consts, read_fact_text

ROOT = Path(__file__).resolve().parent.parent


def test_sigint_after_two_visits_writes_a_consistent_interrupted_folder(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    (out / "lpm_99.png").write_bytes(b"an older run's picture")
    proc = subprocess.Popen([sys.executable, "-u", "-m", "bridge", "explore", "--world", "tmaze",
                             "--out", str(out), "--appearance", "soft"], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env={**os.environ, "PYTHONPATH": str(ROOT)})
    lines = []
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        line = proc.stdout.readline()
        lines.append(line)
        if line.startswith("step   1:"):
            break
    proc.send_signal(signal.SIGINT)
    rest, err = proc.communicate(timeout=120)
    assert proc.returncode == EXIT_INTERRUPTED, err
    assert "Traceback" not in err and "SIGINT" in err
    summary = [s for s in rest.splitlines() if "preferred map:" in s]
    assert summary and summary[0].startswith("INTERRUPTED (SIGINT after visit ")
    names = sorted(os.listdir(out))
    assert {"facts.lp", "map.json", "map.png", "counts.png", "world.png", "patchwork.png"} <= set(names)
    assert "lpm_99.png" not in names and ".partial" not in names      # stale and staging gone
    data = json.loads((out / "map.json").read_text())
    assert data["interrupted"].startswith("SIGINT after visit ")
    stopped_after = int(data["interrupted"].rsplit(" ", 1)[1])
    assert 1 <= stopped_after < 4 and data["visits"] == stopped_after + 1
    assert data["constants"]["appearance"] == 2
    # facts.lp replays (with the constants it records) to the reported map
    facts = str(out / "facts.lp")
    consts = declared_consts(read_fact_text(facts))
    assert consts == {"appearance": 2}
    topo = solve(parse_file(facts), consts=consts).map
    assert [{"id": p, "visits": topo.visits_of(p)} for p in topo.places] == \
        [{"id": p["id"], "visits": p["visits"]} for p in data["places"]]
    assert (topo.num_places, topo.num_paths, topo.num_segments) == \
        (data["num_places"], data["num_paths"], data["num_segments"])
    clingo_run = subprocess.run([sys.executable, "-m", "clingo", str(ROOT / "asp" / "ssh.lp"), facts],
                                capture_output=True, text=True, cwd=ROOT)
    assert "Answer: 1" in clingo_run.stdout and "UNSATISFIABLE" not in clingo_run.stdout
    assert clingo_run.stderr == ""                  # the #const lines are accepted


def test_sigterm_sets_the_stop_request_and_a_second_signal_stops_at_once():
    with StopRequest() as stop:
        assert stop.reason() == ""
        os.kill(os.getpid(), signal.SIGTERM)
        assert stop.reason() == "SIGTERM"
        try:
            os.kill(os.getpid(), signal.SIGINT)
        except KeyboardInterrupt:
            pass
        else:
            raise AssertionError("a second signal must stop at once")
    assert signal.getsignal(signal.SIGTERM) == signal.SIG_DFL
