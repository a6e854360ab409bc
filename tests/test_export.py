"""Exports of the preferred map (bridge.export): map.tmap2.yaml loads back as
YAML in the tmap2 layout of ROS topological navigation, map.graphml as a
networkx graph; both carry map.json's places, segments (both ways in tmap2)
and the relaxed layout's positions."""
import math
from collections import Counter
from pathlib import Path

import networkx as nx
import pytest
import yaml

from bridge.abduce.abducer import solve
from bridge.export import write_graphml, write_tmap2
from bridge.export.common import place_positions
from bridge.facts.schema import parse_file
from bridge.report.layout import relax
from bridge.report.mapjson import map_json

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module", params=["aces_route.lp", "two_robots.lp"])
def solved(request):
    obs = parse_file(ROOT / "asp" / "examples" / request.param)
    result = solve(obs, count=False)
    data = map_json(result, visits=len(obs.visits()), travels=len(obs.travels))
    return data, relax(result.map, obs).positions


def test_tmap2_loads_back_with_every_place_segment_and_pose(tmp_path, solved):
    data, positions = solved
    out = tmp_path / "map.tmap2.yaml"
    write_tmap2(str(out), data, positions)
    tmap = yaml.safe_load(out.read_text())
    # the keys tmap-schema.yaml of topological_navigation requires
    assert {"meta", "metric_map", "name", "nodes", "pointset"} <= set(tmap)
    assert len(tmap["meta"]["last_updated"]) == len("YYYY-MM-DD_HH-MM-SS")
    nodes = {n["node"]["name"]: n for n in tmap["nodes"]}
    assert set(nodes) == {f"P{p['id']}" for p in data["places"]}
    for place in data["places"]:
        n = nodes[f"P{place['id']}"]
        assert {"map", "node", "pointset"} <= set(n["meta"]) and n["meta"]["node"] == n["node"]["name"]
        assert {"edges", "name", "parent_frame"} <= set(n["node"])
        pos = n["node"]["pose"]["position"]
        assert (pos["x"], pos["y"]) == pytest.approx(positions[place["id"]], abs=1e-6)
        assert n["node"]["properties"]["star"] == place["star"]
        assert n["node"]["properties"]["visits"] == place["visits"]
    directed = Counter((n["node"]["name"], e["node"]) for n in tmap["nodes"] for e in n["node"]["edges"])
    expected = Counter()
    for p, d, q, e in data["segments"]:
        expected[(f"P{p}", f"P{q}")] += 1
        if p != q:
            expected[(f"P{q}", f"P{p}")] += 1
    assert directed == expected
    ids = [e["edge_id"] for n in tmap["nodes"] for e in n["node"]["edges"]]
    assert len(ids) == len(set(ids))
    assert all(e["action"] and e["node"] in nodes for n in tmap["nodes"] for e in n["node"]["edges"])


def test_tmap2_edges_name_the_dstates_of_their_segment(tmp_path, solved):
    data, positions = solved
    out = tmp_path / "map.tmap2.yaml"
    write_tmap2(str(out), data, positions)
    tmap = yaml.safe_load(out.read_text())
    seen = set()
    for n in tmap["nodes"]:
        a = int(n["node"]["name"][1:])
        for e in n["node"]["edges"]:
            b, props = int(e["node"][1:]), e["properties"]
            seen.add((a, props["leave_dstate"], b, props["arrive_dstate"]))
    for p, d, q, e in data["segments"]:
        assert (p, d, q, e) in seen and (q, e, p, d) in seen


def test_graphml_loads_in_networkx_with_places_segments_and_positions(tmp_path, solved):
    data, positions = solved
    out = tmp_path / "map.graphml"
    write_graphml(str(out), data, positions)
    graph = nx.read_graphml(out, force_multigraph=True)
    assert set(graph.nodes) == {f"P{p['id']}" for p in data["places"]}
    for place in data["places"]:
        attrs = graph.nodes[f"P{place['id']}"]
        assert (attrs["x"], attrs["y"]) == pytest.approx(positions[place["id"]])
        assert attrs["star"].split() == place["star"]
        assert [int(v) for v in attrs["visits"].split()] == place["visits"]
    assert graph.number_of_edges() == data["num_segments"] == len(data["segments"])
    got = Counter((a["from_place"], a["dstate"], a["to_place"], a["to_dstate"])
                  for _, _, a in graph.edges(data=True))
    assert got == Counter((f"P{p}", d, f"P{q}", e) for p, d, q, e in data["segments"])
    assert graph.graph["num_places"] == data["num_places"]


def test_two_segments_between_the_same_places_stay_two(tmp_path):
    """A loop of two corridors between two places: a multigraph, distinct edge ids."""
    data = {"places": [{"id": 0, "visits": [0, 2], "star": ["midline"] * 4},
                       {"id": 1, "visits": [1], "star": ["midline"] * 4}],
            "paths": [{"id": [0, 0], "places": [0, 1]}, {"id": [0, 1], "places": [0, 1]}],
            "segments": [[0, 0, 1, 2], [0, 1, 1, 3]], "num_places": 2, "num_paths": 2,
            "num_segments": 2, "unique": True}
    pos = {0: (0.0, 0.0), 1: (3.0, math.pi)}
    write_graphml(str(tmp_path / "m.graphml"), data, pos)
    write_tmap2(str(tmp_path / "m.yaml"), data, pos)
    assert nx.read_graphml(tmp_path / "m.graphml", force_multigraph=True).number_of_edges() == 2
    tmap = yaml.safe_load((tmp_path / "m.yaml").read_text())
    ids = [e["edge_id"] for n in tmap["nodes"] for e in n["node"]["edges"]]
    assert len(ids) == 4 == len(set(ids))


def test_a_place_without_a_position_is_named():
    data = {"places": [{"id": 0, "visits": [0], "star": []}, {"id": 3, "visits": [3], "star": []}]}
    with pytest.raises(ValueError, match="place 3"):
        place_positions(data, {0: (0.0, 0.0)})
