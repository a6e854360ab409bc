"""Regression tests of issue 14 for world files: each bad file is one error
naming it (exit 2 from the mains), checked when it loads, never a hang."""
import json
import subprocess
import sys
import time

import numpy as np
import pytest
from PIL import Image

from sim import camera, render, world
from sim.world import World
from sim.worldfile import WorldFileError
from sim.worlds import NoSuchWorld, load

ROOM = [[[0, 0], [4, 0], [4, 3], [0, 3]]]


def write_map(folder, image_bytes, name="map.pgm", **keys):
    (folder / name).write_bytes(image_bytes)
    meta = {"image": name, "resolution": "0.1", "origin": "[0.0, 0.0, 0.0]", **keys}
    text = "".join(f"{k}: {v}\n" for k, v in meta.items() if v is not None)
    (folder / "map.yaml").write_text(text)
    return str(folder / "map.yaml")


def room_pgm(h=30, w=40) -> bytes:
    img = np.full((h, w), 254, np.uint8)
    img[:2], img[-2:], img[:, :2], img[:, -2:] = 0, 0, 0, 0
    return b"P5\n%d %d\n255\n" % (w, h) + img.tobytes()


def error_of(path) -> str:
    with pytest.raises(WorldFileError) as info:
        load(str(path))
    msg = str(info.value)
    assert "\n" not in msg
    return msg


@pytest.mark.parametrize("data", [b"", b"P5", b"P5\n10 10", b"hello world", b"P5 10 10 255"])
def test_pgm_ending_in_its_header_is_an_error_not_a_hang(tmp_path, data):
    path = write_map(tmp_path, data)
    t = time.perf_counter()
    msg = error_of(path)
    assert time.perf_counter() - t < 2.0
    assert "map.pgm" in msg


def test_truncated_pgm_pixels_are_named_with_the_byte_counts(tmp_path):
    msg = error_of(write_map(tmp_path, room_pgm()[:500]))
    assert "map.pgm" in msg and "truncated" in msg and "of 1200 bytes" in msg


def test_pgm_header_cannot_make_the_reader_allocate_a_huge_grid(tmp_path):
    msg = error_of(write_map(tmp_path, b"P5\n999999 999999\n255\n" + b"\0" * 100))
    assert "exceeds" in msg and "cells" in msg


def test_ros_yaml_without_origin_names_the_missing_key(tmp_path):
    msg = error_of(write_map(tmp_path, room_pgm(), origin=None))
    assert "map.yaml" in msg and "origin: missing" in msg


def test_ros_yaml_image_dot_names_no_image_file(tmp_path):
    msg = error_of(write_map(tmp_path, room_pgm(), image="."))
    assert "map.yaml:1: image: '.'" in msg


@pytest.mark.parametrize("resolution", ["nan", "0", "-0.1", "0.0"])
def test_ros_resolution_not_positive_is_rejected_with_its_line(tmp_path, resolution):
    msg = error_of(write_map(tmp_path, room_pgm(), resolution=resolution))
    assert "map.yaml:2: resolution" in msg


def test_png_map_image_is_read_by_its_magic_bytes(tmp_path):
    img = np.full((30, 40), 254, np.uint8)
    img[:2], img[-2:], img[:, :2], img[:, -2:] = 0, 0, 0, 0
    Image.fromarray(img).save(tmp_path / "pic.pgm", format="PNG")   # a PNG whatever its name
    pgm_world = load(write_map(tmp_path, room_pgm(), name="room.pgm"))
    (tmp_path / "map.yaml").write_text("image: pic.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n")
    png_world = load(str(tmp_path / "map.yaml"))
    assert np.allclose(np.sort(png_world.walls, axis=0), np.sort(pgm_world.walls, axis=0))


@pytest.mark.parametrize("doc, what", [
    ({"walls": 5}, "walls: expected a list, got int"),
    ({"free": ROOM, "start": None}, "start: expected a list, got NoneType"),
    ({"free": ROOM, "truth": [1, 2]}, "truth: expected an object, got list"),
    ([1, 2], "a world file holds a JSON object, not a list"),
    ({"walls": [[0, 0, 1]]}, "walls[0]: expected 4 numbers, got 3"),
    ({"free": [[[0, 0], [4, 0], [0, 3], [4, 3]]]}, "free[0]: not a convex polygon"),
    ({"free": ROOM, "start": [1, "a"]}, "start[1]: 'a' is not a number"),
])
def test_world_json_of_wrong_types_is_named(tmp_path, doc, what):
    path = tmp_path / "w.json"
    path.write_text(json.dumps(doc))
    assert error_of(path).startswith(f"{path}: {what}")


def test_world_json_that_is_a_folder_or_not_json_is_named(tmp_path):
    (tmp_path / "d.json").mkdir()
    assert "d.json: cannot read a world" in error_of(tmp_path / "d.json")
    (tmp_path / "bad.json").write_text('{"walls":\n [1,\n')
    assert "bad.json:3: not JSON" in error_of(tmp_path / "bad.json")


@pytest.mark.parametrize("doc, what", [
    ({}, "no walls"),
    ({"walls": [], "start": [0, 0]}, "no walls"),
    ({"free": ROOM, "start": [9, 9]}, "outside the walls"),
    ({"free": ROOM, "start": [0.1, 1.5]}, "does not fit there"),
    ({"free": ROOM, "start": [0, 1.5]}, "does not fit there"),
])
def test_world_that_cannot_be_explored_fails_when_it_loads(tmp_path, doc, what):
    path = tmp_path / "w.json"
    path.write_text(json.dumps(doc))
    msg = error_of(path)
    assert msg.startswith(f"{path}: cannot be explored") and what in msg


def test_nan_wall_is_rejected_when_it_loads(tmp_path):
    path = tmp_path / "w.json"
    path.write_text('{"walls": [[0, 0, NaN, 1]], "free": [[[0, 0], [4, 0], [4, 3], [0, 3]]]}')
    assert error_of(path) == f"{path}: walls[0][2]: nan is not a finite number"


def test_a_wall_a_thousand_km_long_loads_quickly(tmp_path):
    t = time.perf_counter()
    w = World.from_dict({"walls": [[-1e6, -1, 1e6, -1]], "free": ROOM, "start": [2, 1.5]})
    assert time.perf_counter() - t < 1.0
    assert len(w.near(2.0, 1.5, 3.0)) == 5      # the four room walls and the long one


def test_unknown_and_malformed_world_names_are_no_such_world():
    for name in ("nosuch", "random-office:x", "random-office:99:0", "random-office:3:0:1"):
        with pytest.raises(NoSuchWorld, match="no such world"):
            load(name)


def test_sim_mains_give_one_line_errors(tmp_path, capsys):
    bad = tmp_path / "w.json"
    bad.write_text("[]")
    assert world.main([str(bad)]) == 2
    assert render.main(["nosuch", str(tmp_path / "a.png")]) == 2
    assert camera.main(["nosuch", str(tmp_path / "b.png")]) == 2
    assert render.main(["tmaze", str(tmp_path / "nofolder" / "a.png")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 4 and all(line.startswith("error: ") for line in err)
    assert "w.json" in err[0] and "nosuch" in err[1] and "nosuch" in err[2] and "nofolder" in err[3]


def test_python_m_sim_world_on_a_bad_file_prints_one_line(tmp_path):
    bad = tmp_path / "w.json"
    bad.write_text('{"walls": 5}')
    proc = subprocess.run([sys.executable, "-m", "sim.world", str(bad)], capture_output=True, text=True)
    assert proc.returncode == 2 and proc.stdout == ""
    assert proc.stderr.strip() == f"error: {bad}: walls: expected a list, got int"
