"""The map viewer page (bridge.export.viewer) in a real browser: headless
Chromium opens DIR/index.html from disk, the page renders without console
errors and without a network, a click on a place shows its panel (LPM
picture, star, visits), and a screenshot is taken (``python tests/browser.py PAGE PNG`` makes docs/viewer.png)."""
import io
import json
import re
from pathlib import Path

import matplotlib
import pytest

from bridge.abduce.abducer import solve
from bridge.export import Underlay, ViewerInputs, write_viewer
from bridge.export.viewer import page_data
from bridge.facts.schema import parse_file
from bridge.report.layout import relax
from bridge.report.mapjson import map_json

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from browser import Browser, chromium_binary  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent


def tiny_png(text: str) -> bytes:
    fig, ax = plt.subplots(figsize=(2, 2), dpi=50)
    ax.text(0.5, 0.5, text, ha="center")
    ax.set_axis_off()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", metadata={"Software": None})
    plt.close(fig)
    return buf.getvalue()


@pytest.fixture(scope="module")
def page(tmp_path_factory):
    obs = parse_file(ROOT / "asp" / "examples" / "aces_route.lp")
    result = solve(obs, count=True)
    data = map_json(result, visits=len(obs.visits()), travels=len(obs.travels))
    data["misperceived"] = [{"kind": "dstate_law", "visit": 3, "dstate": 1}]
    positions = relax(result.map, obs).positions
    xs = [x for x, _ in positions.values()]
    ys = [y for _, y in positions.values()]
    under = Underlay(image=tiny_png("under"), extent=(min(xs) - 2, max(xs) + 2, min(ys) - 2, max(ys) + 2),
                     path=[positions[p] for p in sorted(positions)], label="test underlay")
    inputs = ViewerInputs(title="ACES </script> test", summary="9 places",
                          lpm_images={p["id"]: tiny_png(f"lpm {p['id']}") for p in data["places"]},
                          counts=[1, 1, 2, 4, 16], capped=[False] * 4 + [True], underlay=under,
                          truth_image=tiny_png("truth"), truth_label="world")
    data["truth"] = {"num_places": 9, "num_paths": 6, "num_segments": 12, "correct": True}
    folder = tmp_path_factory.mktemp("viewer")
    write_viewer(str(folder / "index.html"), data, positions, inputs)
    return folder / "index.html", data


def test_the_page_is_self_contained(page):
    path, data = page
    html = path.read_text()
    assert not re.search(r"(src|href)=\"(https?:)?//", html)      # nothing fetched
    assert "http://" not in html.replace("http://www.w3.org/2000/svg", "")
    assert "https://" not in html
    blob = re.search(r'<script type="application/json" id="map-data">(.*?)</script>', html, re.S).group(1)
    embedded = json.loads(blob)
    assert [p["id"] for p in embedded["places"]] == [p["id"] for p in data["places"]]
    assert all(p["lpm"].startswith("data:image/png;base64,") for p in embedded["places"])
    assert embedded["title"] == "ACES </script> test"          # escaped, still one script element


def test_page_data_ties_each_segment_to_its_path():
    data = {"places": [{"id": 0, "visits": [0], "star": ["midline", "midline"]},
                       {"id": 1, "visits": [1], "star": ["midline", "deadend"]}],
            "paths": [{"id": [0, 0], "places": [0, 1]}], "segments": [[0, 0, 1, 1]],
            "num_places": 2, "num_paths": 1, "num_segments": 1, "unique": True}
    got = page_data(data, {0: (0, 0), 1: (2, 0)}, ViewerInputs())
    assert got["segments"] == [{"from": 0, "dstate": 0, "to": 1, "to_dstate": 1, "path": 0}]
    assert got["misperceived"] == [] and got["truth"] is None


@pytest.fixture(scope="module")
def browser():
    binary = chromium_binary()
    if binary is None:
        pytest.skip("no chromium (.ci/run installs Debian's chromium package)")
    b = Browser(binary)
    yield b
    b.close()


def test_renders_without_errors_and_a_click_shows_the_place(page, browser, tmp_path):
    path, data = page
    browser.open(path.as_uri())
    assert browser.evaluate("document.body.dataset.ready") == "yes"
    assert browser.evaluate("document.querySelectorAll('svg.map .place').length") == data["num_places"]
    assert browser.evaluate("document.querySelectorAll('svg.map line.segment').length") == data["num_segments"]
    assert browser.evaluate("document.querySelectorAll('#counts-svg circle').length") == 5
    assert browser.evaluate("document.querySelectorAll('#misperceived li').length") == 1
    assert "true map" in browser.evaluate("document.getElementById('truth').textContent")
    target = data["places"][3]
    box = browser.evaluate(f"(() => {{ const r = document.querySelector('#place-{target['id']} circle')"
                           ".getBoundingClientRect(); return [r.x + r.width / 2, r.y + r.height / 2]; })()")
    browser.click(*box)
    panel = browser.evaluate("document.getElementById('panel').textContent")
    assert f"place P{target['id']}" in panel
    assert "visits: " + ", ".join(str(v) for v in target["visits"]) in panel
    assert all(law in panel for law in target["star"])
    assert browser.evaluate("document.getElementById('lpm-image').complete && "
                            "document.getElementById('lpm-image').naturalWidth > 0")
    assert browser.evaluate(f"document.querySelector('#place-{target['id']}').classList.contains('selected')")
    assert browser.errors() == []
    browser.screenshot(str(tmp_path / "shot.png"))
    assert (tmp_path / "shot.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
