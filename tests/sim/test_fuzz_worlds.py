"""Fuzzing the world readers (JSON world files; ROS map YAML with its PGM or
PNG image): every file ends in a world a robot can start exploring (finite
walls, the start clear of them and enclosed) or in one error line naming the
file, never a traceback, a hang or an allocation sized by a coordinate."""
import io
import json
import math

import numpy as np
from fuzzing import assert_one_line_error, fuzz_settings, limits
from hypothesis import event, given
from hypothesis import strategies as st
from PIL import Image

from sim.worldfile import ROBOT_RADIUS_M, WorldFileError
from sim.worlds import NoSuchWorld, load

JSON_EXAMPLES = 150
ROS_EXAMPLES = 120

# ---- JSON world files ------------------------------------------------------------
odd_number = st.sampled_from([float("nan"), float("inf"), -float("inf"), 1e9, -1e300, True, None, "1"])
coord = st.one_of(*[st.floats(-30.0, 30.0)] * 6, odd_number)
point = st.one_of(*[st.lists(coord, min_size=2, max_size=2)] * 6, st.lists(coord, max_size=4), coord)
json_leaf = st.one_of(st.none(), st.booleans(), st.integers(-5, 5), st.floats(allow_nan=True), st.text(max_size=5))
any_json = st.recursive(json_leaf, lambda kids: st.lists(kids, max_size=4)
                        | st.dictionaries(st.text(max_size=6), kids, max_size=4), max_leaves=12)


@st.composite
def box(draw, odd: bool = True):
    """A free-space rectangle (a room), sometimes (``odd``) with an odd corner."""
    x0, y0 = draw(st.floats(-20, 10)), draw(st.floats(-20, 10))
    w, h = draw(st.floats(0.8, 15.0)), draw(st.floats(0.8, 15.0))
    corners = [[x0, y0], [x0 + w, y0], [x0 + w, y0 + h], [x0, y0 + h]]
    if odd and draw(st.integers(0, 9)) == 0:
        corners[draw(st.integers(0, 3))] = draw(point)
    return corners


@st.composite
def world_doc(draw):
    """A world document: rooms of free space with a start inside the first, walls,
    polygons; half the time with one fault: a field of the wrong type, a
    non-finite or huge number, a missing key, an odd truth, or any JSON at all."""
    rooms = [draw(box(odd=False))] + draw(st.lists(box(), max_size=2))
    (x0, y0), (x1, y1) = rooms[0][0], rooms[0][2]
    doc: dict = {"free": rooms, "start": [(x0 + x1) / 2, (y0 + y1) / 2, draw(st.floats(-4, 4))]}
    if draw(st.booleans()):
        doc["walls"] = draw(st.lists(st.lists(st.floats(-30, 30), min_size=4, max_size=4), max_size=3))
    if draw(st.integers(0, 3)) == 0:
        doc["polylines"] = draw(st.lists(st.lists(st.lists(st.floats(-30, 30), min_size=2, max_size=2),
                                                  min_size=2, max_size=4), max_size=2))
    fault = draw(st.sampled_from(["none", "none", "none", "value", "value", "drop", "truth", "json"]))
    event(f"fault: {fault}")
    if fault == "value":
        key = draw(st.sampled_from(["free", "walls", "polygons", "polylines", "start", "name", "meta",
                                    "format"]))
        doc[key] = draw(st.one_of(any_json, st.lists(point, max_size=4), st.lists(st.lists(point), max_size=3)))
    elif fault == "drop":
        doc.pop(draw(st.sampled_from(sorted(doc))))
    elif fault == "truth":
        doc["truth"] = draw(st.one_of(any_json, truth_doc()))
    elif fault == "json":
        return draw(any_json)
    return doc


@st.composite
def truth_doc(draw):
    star = st.lists(st.fixed_dictionaries({"heading": coord, "law": st.sampled_from(
        ["midline", "deadend", "none", "wall", 3]), "reverse": st.integers(-1, 3)}), max_size=3)
    places = draw(st.lists(st.fixed_dictionaries({"x": coord, "y": coord, "star": star}), max_size=3))
    for i, p in enumerate(places):
        p["id"] = i if draw(st.integers(0, 5)) else draw(json_leaf)
    segs = draw(st.lists(st.lists(st.integers(-1, 3), min_size=3, max_size=5), max_size=3))
    return {"places": places, "segments": segs}


def check_explorable_world(world) -> None:
    walls = world.walls
    assert len(walls) and np.isfinite(walls).all()
    assert all(math.isfinite(v) for v in world.start)
    assert world.clearance(world.start.x, world.start.y) > ROBOT_RADIUS_M


def load_or_error(path: str) -> None:
    try:
        world = load(path)
    except (WorldFileError, NoSuchWorld) as exc:
        assert_one_line_error(str(exc), path)
        event("rejected")
        return
    check_explorable_world(world)
    event("loaded")


@fuzz_settings(JSON_EXAMPLES)
@given(world_doc(), st.sampled_from(["w.json", "w.world"]))
def test_every_json_world_loads_explorable_or_one_line_error(tmp_path, doc, name):
    path = tmp_path / name
    path.write_text(json.dumps(doc))
    with limits(seconds=10.0):
        load_or_error(str(path))


@fuzz_settings(40)
@given(st.binary(max_size=60) | st.text(max_size=60).map(str.encode))
def test_every_byte_string_as_a_json_world_is_a_world_or_one_line_error(tmp_path, data):
    path = tmp_path / "b.json"
    path.write_bytes(data)
    with limits(seconds=5.0):
        load_or_error(str(path))


# ---- ROS maps: YAML + PGM/PNG ------------------------------------------------------
@st.composite
def map_pixels(draw) -> np.ndarray:
    """A small occupancy image: a walled room (254 free, 0 wall), sometimes with
    unknown grey (205) blobs, sometimes noise."""
    h, w = draw(st.integers(1, 60)), draw(st.integers(1, 60))
    rng = np.random.default_rng(draw(st.integers(0, 999)))
    if draw(st.integers(0, 5)) == 0:
        return rng.integers(0, 256, (h, w)).astype(np.uint8)
    img = np.full((h, w), 254, np.uint8)
    if draw(st.booleans()):
        img[rng.random((h, w)) < 0.05] = 205
    t = draw(st.sampled_from([1, 1, 2, 3, 0]))
    if t:
        img[:t], img[-t:], img[:, :t], img[:, -t:] = 0, 0, 0, 0
    return img


def encode(img: np.ndarray, kind: str) -> bytes:
    h, w = img.shape
    if kind == "P5":
        return b"P5\n# fuzz\n%d %d\n255\n" % (w, h) + img.tobytes()
    if kind == "P2":
        return b"P2\n%d %d\n255\n" % (w, h) + b" ".join(b"%d" % v for v in img.ravel()) + b"\n"
    buf = io.BytesIO()
    Image.fromarray(img).save(buf, format="PNG")
    return buf.getvalue()


yaml_number = st.sampled_from(["0.05", "0.1", "0.5", "0", "-0.05", "nan", "inf", "1e300", "abc", ""])
yaml_origin = st.sampled_from(["[0.0, 0.0, 0.0]", "[-8, -8, 0]", "[1, 2]", "[nan, 0, 0]", "[1]", "[a, b]",
                               "0", "[1e300, 0, 0]"])


GOOD_YAML = {"image": None, "resolution": "0.1", "origin": "[0.0, 0.0, 0.0]", "negate": "0",
             "occupied_thresh": "0.65", "free_thresh": "0.196"}
BAD_YAML = {"image": st.sampled_from([".", "", "missing.pgm", "'map.pgm"]), "resolution": yaml_number,
            "origin": yaml_origin, "negate": st.sampled_from(["1", "2", "x"]),
            "occupied_thresh": st.sampled_from(["1.5", "x", "0.1"]), "free_thresh": st.sampled_from(["-1", "0.9"])}


@st.composite
def ros_map(draw) -> tuple[str, bytes, str]:
    """(YAML text, image bytes, image file name): a good map (a walled room) with,
    half the time, one fault: a bad or missing YAML value, a cut image, random bytes."""
    kind = draw(st.sampled_from(["P5", "P5", "P2", "PNG"]))
    data = encode(draw(map_pixels()), kind)
    image = draw(st.sampled_from(["map.pgm", "map.png", "map.img"]))
    keys = dict(GOOD_YAML, image=image)
    fault = draw(st.sampled_from(["none", "none", "none", "value", "drop", "cut", "bytes"]))
    if fault == "value":
        key = draw(st.sampled_from(sorted(BAD_YAML)))
        keys[key] = draw(BAD_YAML[key])
    elif fault == "drop":
        del keys[draw(st.sampled_from(sorted(keys)))]
    elif fault == "cut":
        data = data[: draw(st.integers(0, len(data)))]
    elif fault == "bytes":
        data = draw(st.binary(max_size=40))
    event(f"fault: {fault}")
    return "".join(f"{k}: {v}\n" for k, v in keys.items()), data, image


@fuzz_settings(ROS_EXAMPLES)
@given(ros_map())
def test_every_ros_map_loads_explorable_or_one_line_error(tmp_path, example):
    text, data, image = example
    (tmp_path / image).write_bytes(data)
    path = tmp_path / "map.yaml"
    path.write_text(text)
    with limits(seconds=10.0):
        try:
            world = load(str(path))
        except WorldFileError as exc:
            msg = str(exc)
            named = str(path) if str(path) in msg else str(tmp_path / image)
            assert_one_line_error(msg, named)
            event("rejected")
            return
        check_explorable_world(world)
        event("loaded")
