"""Pictures and the modules' headless main()s."""

from pathlib import Path

from sim import control, lidar, odometry, render, robot, world, worlds
from sim.control import travel
from sim.robot import Robot
from sim.worlds import load

PNG = b"\x89PNG\r\n\x1a\n"


def test_render_world_trajectory_and_scan(tmp_path):
    w = load("tmaze")
    r = Robot(w, seed=0)
    travel(r, "midline")
    out = render.render(w, str(tmp_path / "t.png"), r.trajectory, r.scan, r.pose, r.odom_trajectory)
    data = open(out, "rb").read()
    assert data.startswith(PNG) and len(data) > 5000


def test_render_main_draws_builtin_worlds(tmp_path, capsys):
    for name in ("aces", "around-the-block"):
        out = tmp_path / f"{name}.png"
        assert render.main([name, str(out)]) == 0
        assert out.read_bytes().startswith(PNG)
    out = tmp_path / "tour.png"
    assert render.main(["tmaze", str(out), "--travel", "2"]) == 0
    assert out.read_bytes().startswith(PNG)


def test_module_mains(capsys):
    assert worlds.main(["aces", "tmaze"]) == 0
    assert "aces: 148 walls, 9 places, 6 paths, 12 segments, 36 dstates" in capsys.readouterr().out
    assert world.main([str(Path(worlds.HERE) / "tmaze.json")]) == 0
    assert lidar.main(["tmaze"]) == 0
    assert odometry.main([]) == 0
    assert robot.main(["tmaze"]) == 0
    assert control.main(["tmaze"]) == 0
    out = capsys.readouterr().out
    assert "midline: stop" in out
