"""The command line of perception/radial.py (``python -m perception.radial IMAGE [OTHER]``) on
panoramas rendered by the simulator's camera in the ``aces`` world and saved as PNG files."""
from __future__ import annotations

import math
import re
import subprocess
import sys
from pathlib import Path

import cv2
import numpy as np
import pytest

from perception.panorama import radial_edges
from perception.radial import SAME_PLACE_SCORE, image_signature, main, match, view_code
from sim.camera import Camera
from sim.worlds import load

ROOT = Path(__file__).resolve().parents[2]
#: name -> pose (x, y, theta): two headings at one place of aces, and another place of it.
POSES = {"here": (0.0, 0.0, 0.0), "here_turned": (0.0, 0.0, 1.3), "elsewhere": (20.0, 20.0, 0.0)}
SCORE = re.compile(r"match score (\d\.\d{3}) \(threshold 0\.60\): (same place|different places)$", re.M)


@pytest.fixture(scope="module")
def renders(tmp_path_factory):
    """name -> (PNG path, the RGB image rendered in memory)."""
    camera = Camera(load("aces"), seed=0)
    out = tmp_path_factory.mktemp("panoramas")
    files = {}
    for name, pose in POSES.items():
        image = camera.render(pose).image
        path = out / f"{name}.png"
        assert cv2.imwrite(str(path), cv2.cvtColor(image, cv2.COLOR_RGB2BGR))
        files[name] = (str(path), image)
    return files


def run(capsys, *args: str) -> tuple[int, str, str]:
    code = main(list(args))
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_one_image_lists_the_edges_and_view_code_of_the_render(renders, capsys):
    path, image = renders["here"]
    code, out, err = run(capsys, path)
    assert code == 0 and err == ""
    edges = radial_edges(image)
    printed = [(float(b), float(l)) for b, l in re.findall(r"bearing\s+([-+]\d+\.\d) deg\s+length (\d\.\d\d)", out)]
    assert len(edges) >= 3 and len(printed) == len(edges)   # the PNG round trip keeps every edge
    for (bearing, length), edge in zip(printed, edges):
        assert bearing == pytest.approx(math.degrees(edge.bearing), abs=0.051)
        assert length == pytest.approx(edge.length, abs=0.0051)
    assert f"{len(edges)} radial edges" in out
    assert f"view code: {view_code(image_signature(image))}" in out
    assert "match score" not in out


def test_same_place_other_heading_is_the_same_place(renders, capsys):
    (a, img_a), (b, img_b) = renders["here"], renders["here_turned"]
    code, out, _ = run(capsys, a, b)
    assert code == 0
    found = SCORE.search(out)
    assert found, out
    score = float(found.group(1))
    assert score >= SAME_PLACE_SCORE == 0.60
    assert found.group(2) == "same place"
    assert score == pytest.approx(match(image_signature(img_a), image_signature(img_b)).score, abs=5e-4)


def test_another_place_of_aces_is_a_different_place(renders, capsys):
    """Measured, not assumed: (20, 20) against (0, 0) scores 0.415 (9 edges, view r3 against
    13 edges, view r0)."""
    (a, _), (d, img_d) = renders["here"], renders["elsewhere"]
    code, out, _ = run(capsys, a, d)
    assert code == 0
    found = SCORE.search(out)
    assert found, out
    assert float(found.group(1)) < SAME_PLACE_SCORE and found.group(2) == "different places"
    assert out.count("view code:") == 2 and f"view code: {view_code(image_signature(img_d))}" in out


@pytest.mark.parametrize("case", ["missing", "text", "tiny"])
def test_bad_input_is_an_input_error_naming_the_file(case, renders, tmp_path, capsys):
    bad = tmp_path / {"missing": "nope.png", "text": "notes.png", "tiny": "tiny.png"}[case]
    if case == "text":
        bad.write_text("not an image\n")
    elif case == "tiny":
        assert cv2.imwrite(str(bad), np.zeros((3, 3, 3), dtype=np.uint8))
    code, out, err = run(capsys, renders["here"][0], str(bad))
    assert code == 2 and out == ""
    assert err.startswith("input error: ") and str(bad) in err and "Traceback" not in err
    assert {"missing": "No such file", "text": "not a readable image", "tiny": "too small"}[case] in err


def test_module_entry_point_runs(renders):
    (a, _), (b, _) = renders["here"], renders["here_turned"]
    done = subprocess.run([sys.executable, "-m", "perception.radial", a, b], cwd=ROOT,
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert SCORE.search(done.stdout).group(2) == "same place"
    missing = subprocess.run([sys.executable, "-m", "perception.radial", "no-such.png"], cwd=ROOT,
                             capture_output=True, text=True, timeout=60)
    assert missing.returncode == 2 and "no-such.png" in missing.stderr and "Traceback" not in missing.stderr
