"""benchmarks/bench_passes.py: the reasons it gives for a missed pass bite on a small synthetic run."""
import math

from benchmarks.bench_passes import diagnose
from perception.crossed import CrossedConfig
from perception.logtruth import LogTruth, TruthPlace
from perception.segconfig import SegmentConfig
from tests.perception import synthetic as syn


def test_a_door_junction_driven_past_is_missed_for_its_gateways_and_seen_with_crossed_doors():
    """Past the door, to the east end, back, into the room and out, to the west end: with the
    gateway rule alone every pass at the door is missed because its gateways open no
    fragment; with the doors the route crosses every one is seen, and the room's pass
    is folded into the door junction's visit ("visit elsewhere")."""
    world = syn.corridor_with_door()
    route = [(-6.0, 0.0), (9.3, 0.0), (0.0, 0.0), (0.0, 3.0), (0.0, 0.0), (-9.3, 0.0)]
    records = syn.drive(world, route, step=0.5, n_beams=181, fov=math.pi)
    truth = LogTruth((TruthPlace(0, 0.0, 0.0, 1.0, "junction"), TruthPlace(1, 9.0, 0.0, 1.0, "end"),
                      TruthPlace(2, 0.0, 3.2, 1.0, "room"), TruthPlace(3, -9.0, 0.0, 1.0, "end")),
                     frozenset({(0, 1), (0, 2), (0, 3)}))
    off, _, _ = diagnose(records, truth, SegmentConfig())
    on, _, truth_of = diagnose(records, truth, SegmentConfig(crossed=CrossedConfig()))
    assert [(p, r) for p, _, _, r, _ in off] == [(0, "gateways: no fragment"), (1, "seen"),
                                                 (0, "gateways: no fragment"), (2, "gateways: no fragment"),
                                                 (0, "gateways: no fragment"), (3, "seen")]
    assert [(p, r) for p, _, _, r, _ in on] == [(0, "seen"), (1, "seen"), (0, "seen"), (2, "visit elsewhere"),
                                                (0, "seen"), (3, "seen")]
    assert truth_of == [0, 1, 0, 3]
