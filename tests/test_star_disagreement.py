"""benchmarks/star_disagreement.py: the held-out logs are refused; dstates matched under one rotation."""
import math

from benchmarks import star_disagreement as sd


def test_a_held_out_log_is_refused_with_exit_2(capsys):
    assert sd.main(["csail-corrected.log.gz"]) == 2
    assert "held-out" in capsys.readouterr().err


def test_outward_dstates_are_matched_under_the_rotation_that_matches_most():
    a = [(0.0, None), (math.pi / 2, None), (math.pi, None)]
    b = [(math.radians(35), None), (math.radians(125), None), (math.radians(215), None), (math.radians(305), None)]
    rot, pairs = sd.best_rotation(a, b)
    assert len(pairs) == 3 and abs(math.degrees(rot) + 35) < 1e-6   # b turned back by 35 degrees
    far = [(math.radians(120), None)]
    rot, pairs = sd.best_rotation([(0.0, None)], far)   # 120 degrees: more than any rotation allowed
    assert pairs == [] and rot == 0.0
