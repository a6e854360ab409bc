"""The command line of perception/freebeam.py (``python -m perception.freebeam LOG``) on small
synthetic CARMEN logs written to tmp_path: scans ray-cast exactly against wall segments
(corridors 2 m wide, arms 20 m long), written as ROBOTLASER1 lines (a 360-degree scan) or
FLASER lines (180 degrees, the real logs' format), read back by perception/carmen.py."""
from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from perception.freebeam import main
from tests.perception.synthetic import segment_ranges

DATA = Path(__file__).resolve().parent.parent / "data"
ARM = 20.0
#: The sensor's maximum range written in the logs (also its "no return" reading), metres.
SENSOR_RANGE = 8.0
#: Through corridor along x (|y| < 1), stem to -y (|x| < 1); walls as (x0, y0, x1, y1).
T_JUNCTION = [(-ARM, 1, ARM, 1), (-ARM, -1, -1, -1), (1, -1, ARM, -1), (-1, -1, -1, -ARM),
              (1, -1, 1, -ARM), (-ARM, -1, -ARM, 1), (ARM, -1, ARM, 1), (-1, -ARM, 1, -ARM)]
#: Two corridors crossing at the origin.
CROSSROADS = [(-ARM, 1, -1, 1), (1, 1, ARM, 1), (-ARM, -1, -1, -1), (1, -1, ARM, -1),
              (-1, 1, -1, ARM), (1, 1, 1, ARM), (-1, -1, -1, -ARM), (1, -1, 1, -ARM)]
NODE = re.compile(r"^node +\d+ +scan +(\d+) +t +\S+ +type (I|II|III) +at \( *([-+][\d.]+), *([-+][\d.]+)\) m "
                  r"+openings ((?:[-+]\d+ ?)+) deg$", re.M)
SUMMARY = re.compile(r"^(\d+) scans, (\d+) nodes \(I (\d+), II (\d+), III (\d+)\)", re.M)


def cast(walls, pose, angles: np.ndarray) -> np.ndarray:
    """Exact ranges from pose (x, y, theta) along robot-frame beam angles; SENSOR_RANGE where
    no wall is that near (the logs' "no return")."""
    return np.minimum(segment_ranges(walls, pose, angles), SENSOR_RANGE)


def poses(waypoints, step: float = 0.2):
    """Poses every ``step`` metres along straight legs, heading along each leg."""
    for (x0, y0), (x1, y1) in zip(waypoints, waypoints[1:]):
        n = max(1, round(math.dist((x0, y0), (x1, y1)) / step))
        th = math.atan2(y1 - y0, x1 - x0)
        for k in range(n):
            yield x0 + (x1 - x0) * k / n, y0 + (y1 - y0) * k / n, th


def numbers(values) -> str:
    return " ".join(f"{v:.4f}" for v in values)


def robotlaser_line(walls, pose, time: float, beams: int = 360) -> str:
    """A ROBOTLASER1 line of a 360-degree scan (start -pi, ``beams`` beams), laser pose = robot pose."""
    res = 2 * math.pi / beams
    ranges = cast(walls, pose, -math.pi + np.arange(beams) * res)
    return (f"ROBOTLASER1 0 {-math.pi:.8f} {2 * math.pi - res:.8f} {res:.10f} {SENSOR_RANGE} 0.01 0 "
            f"{beams} {numbers(ranges)} 0 {numbers(pose)} {numbers(pose)} 0 0 0.3 0.3 0.5 "
            f"{time:.2f} synth {time:.2f}")


def flaser_line(walls, pose, time: float) -> str:
    """A FLASER line of 181 beams over the front 180 degrees (odometry pose = laser pose)."""
    ranges = cast(walls, pose, -math.pi / 2 + np.arange(181) * math.pi / 180)
    return f"FLASER 181 {numbers(ranges)} {numbers(pose)} {numbers(pose)} {time:.2f} synth {time:.2f}"


def write_log(path: Path, lines) -> str:
    path.write_text("# synthetic log\nPARAM robot_width 0.5\n" + "\n".join(lines) + "\n")
    return str(path)


def run(capsys, *args: str) -> tuple[int, str, str]:
    code = main(list(args))
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def nodes_of(out: str) -> list[tuple[int, str, float, float, list[int]]]:
    return [(int(s), t, float(x), float(y), [int(d) for d in dirs.split()])
            for s, t, x, y, dirs in NODE.findall(out)]


def near_deg(a: int, b: float, tol: float = 10.0) -> bool:
    return abs((a - b + 180) % 360 - 180) <= tol


def test_drive_up_the_stem_into_a_t_junction_finds_a_type_iii_node_there(tmp_path, capsys):
    """360-degree scans from (0, -10) up the stem to the junction, then 10 m along the +x arm."""
    route = list(poses([(0, -10), (0, 0), (10, 0)]))
    log = write_log(tmp_path / "tee.log", (robotlaser_line(T_JUNCTION, p, 0.5 * i) for i, p in enumerate(route)))
    code, out, err = run(capsys, log, "--max-range", "5")
    assert code == 0 and err == ""
    nodes = nodes_of(out)
    junction = [n for n in nodes if n[1] == "III"]
    assert len(junction) == 1, out
    scan, _, x, y, dirs = junction[0]
    assert math.hypot(x, y) < 0.5
    assert math.hypot(*route[scan][:2]) < 1.5             # reported from a scan at the junction
    assert sorted(d % 360 for d in dirs) == pytest.approx([0, 180, 270], abs=10)   # +x, -x arms, the stem
    found = SUMMARY.search(out)
    assert found and int(found.group(1)) == len(route) and int(found.group(2)) == len(nodes)
    assert int(found.group(5)) == 1 and "max range 5 m" in out


def test_flaser_log_at_a_crossroads_finds_a_type_iii_node(tmp_path, capsys):
    """The real logs' 180-degree FLASER scans see left, ahead and right at a crossroads."""
    route = list(poses([(0, -10), (0, 10)]))
    log = write_log(tmp_path / "cross.log", (flaser_line(CROSSROADS, p, 0.5 * i) for i, p in enumerate(route)))
    code, out, _ = run(capsys, log, "--max-range", "5")
    assert code == 0
    junction = [n for n in nodes_of(out) if n[1] == "III"]
    assert len(junction) == 1 and math.hypot(junction[0][2], junction[0][3]) < 0.5, out
    assert sorted(d % 360 for d in junction[0][4]) == pytest.approx([0, 90, 180], abs=10)


def test_limit_stops_before_the_junction(tmp_path, capsys):
    route = list(poses([(0, -10), (0, 0), (10, 0)]))
    log = write_log(tmp_path / "tee.log", (robotlaser_line(T_JUNCTION, p, 0.5 * i) for i, p in enumerate(route)))
    code, out, _ = run(capsys, log, "--max-range", "5", "--limit", "30")   # scan 30 is 4 m short of it
    assert code == 0
    assert SUMMARY.search(out).group(1) == "30"
    assert all(t != "III" for _, t, *_ in nodes_of(out))


def test_progress_on_stderr_every_1000_scans(tmp_path, capsys):
    line = robotlaser_line(T_JUNCTION, (0.0, -10.0, math.pi / 2), 0.0, beams=36)
    log = write_log(tmp_path / "long.log", [line] * 2100)
    code, out, err = run(capsys, log)
    assert code == 0 and SUMMARY.search(out).group(1) == "2100"
    assert [int(n) for n in re.findall(r"(\d+) scans", err)] == [1000, 2000]


def test_real_log_head(capsys):
    code, out, _ = run(capsys, str(DATA / "intel-head.log.gz"), "--max-range", "5")
    assert code == 0
    found = SUMMARY.search(out)
    assert found and found.group(1) == "30" and int(found.group(2)) == len(nodes_of(out))


def test_missing_log_is_an_input_error(tmp_path, capsys):
    missing = tmp_path / "nope.log"
    code, out, err = run(capsys, str(missing))
    assert code == 2 and out == ""
    assert err.startswith("input error: ") and str(missing) in err


def test_log_without_laser_lines_is_an_input_error(tmp_path, capsys):
    log = write_log(tmp_path / "odom.log", ["ODOM 0.0 0.0 0.0 0 0 0 1.0 synth 1.0",
                                            "ODOM 0.5 0.0 0.0 0 0 0 2.0 synth 2.0"])
    code, out, err = run(capsys, log)
    assert code == 2 and out == ""
    assert err.startswith("input error: ") and log in err and "no laser scans" in err


def test_parse_error_names_file_and_line(tmp_path, capsys):
    good = robotlaser_line(T_JUNCTION, (0.0, -10.0, math.pi / 2), 0.0)
    log = write_log(tmp_path / "broken.log", [good, "FLASER 181 1.0 2.0 3.0"])
    code, _, err = run(capsys, log)
    assert code == 2
    assert err.startswith("input error: ") and f"{log}:4" in err and "Traceback" not in err
