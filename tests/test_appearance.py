"""Extension A9 appearance (docs/SPEC-extensions.md): conformance, schema, facts from panoramas.

Conformance in the style of tests/test_axioms.py: a candidate map only A9
rejects (hard mode), one it accepts, hard against soft behaviour, and that
files without the new predicates answer exactly as without asp/appearance.lp.
"""
from __future__ import annotations

import math

import pytest
from asp_cases import candidate_maps, crossing, has_map

import bridge.abduce.program as program
from bridge.abduce.abducer import IncrementalAbducer, solve
from bridge.abduce.online import add_visit_online
from bridge.abduce.program import ASP_DIR
from bridge.facts.appearance import (
    AppearanceConfig,
    AppearanceFacts,
    AppearanceTracker,
    appearance_errors,
    fact_accuracy,
    judge,
    with_appearance,
)
from bridge.facts.schema import LooksDifferent, LooksSame, Observations, parse_file, parse_text
from bridge.synthetic.acesgrid import aces_grid
from bridge.synthetic.appearance_runs import aces_place_map, run_appearance
from bridge.synthetic.examples import ACES_ROUTE, examples
from bridge.synthetic.graphrun import Run, simulate
from perception.radial import signature
from sim.worlds import load

EXAMPLES = ("tmaze", "around_block", "two_robots", "aces_route", "inconsistent")


def oracle_facts(run: Run) -> Observations:
    """Perfect appearance facts from the truth: every pair of equal star size."""
    sizes = run.obs_star_sizes
    same, diff = [], []
    for v in range(len(run.place_of)):
        for u in range(v):
            if sizes[u] == sizes[v]:
                (same if run.place_of[u] == run.place_of[v] else diff).append((u, v))
    return with_appearance(run.obs, AppearanceFacts([LooksSame(*p) for p in same],
                                                    [LooksDifferent(*p) for p in diff]))


def two_robot_run() -> Run:
    return simulate(aces_grid(), [ACES_ROUTE, (5, 4, 3)], frames_deg=[0.0, 137.0],
                    schedule="round_robin", seed=0)


# ------------------------------------------------------------------ conformance

def test_a9_hard_rejects_one_place_for_visits_that_look_different() -> None:
    facts = crossing(0) + crossing(1) + "looks_different(0,1).\n"
    assert not any(has_map(facts, {1: (0, r)}) for r in range(4))          # default: hard
    assert all(has_map(facts, {1: (0, r)}, appearance=0) for r in range(4))  # off
    assert all(has_map(facts, {1: (0, r)}, appearance=2) for r in range(4))  # soft never rejects
    assert has_map(facts, {1: (1, 0)})                                      # apart is fine
    # either order of writing is the same pair
    assert not has_map(crossing(0) + crossing(1) + "looks_different(1,0).\n", {1: (0, 0)})


def test_a9_accepts_visits_that_look_the_same_and_never_forces_them_together() -> None:
    facts = crossing(0) + crossing(1) + "looks_same(0,1).\n"
    for mode in (1, 2):
        assert all(has_map(facts, {1: (0, r)}, appearance=mode) for r in range(4))
        assert has_map(facts, {1: (1, 0)}, appearance=mode)   # aliasing stays possible
    assert len(candidate_maps(facts)) == len(candidate_maps(crossing(0) + crossing(1))) == 5


def test_a9_hard_trusts_a_wrong_fact_soft_outvotes_it_below_places() -> None:
    # Around the block, visit 4 is truly place 0.  A wrong looks_different(0,4):
    # hard mode must not close the loop there; soft mode still prefers the
    # fewest places (priority 2) and pays 1 at priority 0.
    ex = {e.name: e for e in examples()}["around_block"]
    obs = with_appearance(ex.run.obs, AppearanceFacts([], [LooksDifferent(0, 4)]))
    hard = solve(obs, consts={"appearance": 1})
    soft = solve(obs, consts={"appearance": 2})
    assert hard.map.place_of[4] != hard.map.place_of[0]
    assert hard.map.num_places > 4
    assert soft.map.num_places == 4 and soft.map.place_of[4] == 0
    assert soft.cost == (4, 4, 1)


def test_a9_resolves_the_symmetry_of_two_robots_on_aces() -> None:
    # Unrelated frames: with A1-A7 the second robot's trace merges in under
    # several floor rotations (not unique); perfect facts leave one map, the true one,
    # hard by pruning candidates, soft by preference over the same candidates.
    run = two_robot_run()
    obs = oracle_facts(run)
    truth = run.true_place_names()
    off = solve(obs, count=True, consts={"appearance": 0})
    hard = solve(obs, count=True, consts={"appearance": 1})
    soft = solve(obs, count=True, consts={"appearance": 2})
    assert not off.unique and off.map.num_places == 9
    assert any(m.place_of != truth for m in off.optimal)
    for result in (hard, soft):
        assert result.unique and result.map.place_of == truth
    assert soft.candidates == off.candidates
    assert hard.candidates < off.candidates


@pytest.mark.parametrize("name", EXAMPLES)
def test_files_without_the_predicate_answer_exactly_as_before(name: str, monkeypatch) -> None:
    obs = parse_file(str(ASP_DIR / "examples" / f"{name}.lp"))
    assert not obs.looks_same and not obs.looks_different
    text = obs.to_text()
    now = {mode: (solve(obs, count=True, consts={"appearance": mode}),
                  sorted(map(sorted_items, candidate_maps(text, appearance=mode))))
           for mode in (0, 1, 2)}
    monkeypatch.setattr(program, "CORE_FILES", tuple(f for f in program.CORE_FILES if f != "appearance.lp"))
    before = solve(obs, count=True)
    before_maps = sorted(map(sorted_items, candidate_maps(text)))
    for result, maps in now.values():
        assert maps == before_maps
        assert result.candidates == before.candidates
        assert result.cost == before.cost
        assert [m.key() for m in result.optimal] == [m.key() for m in before.optimal]


def sorted_items(assignment: dict) -> list:
    return sorted(assignment.items())


@pytest.mark.parametrize("mode", [1, 2])
def test_online_abducer_matches_single_shot_with_appearance(mode: int) -> None:
    run = two_robot_run()
    obs = oracle_facts(run)
    online = IncrementalAbducer({"appearance": mode})
    for v in obs.visits():
        got = online.add_visit(obs.for_visit(v))
        prefix = Observations(
            dstates=[d for d in obs.dstates if d.visit <= v],
            reverses=[r for r in obs.reverses if r.visit <= v],
            travels=[t for t in obs.travels if t.to_visit <= v],
            lengths=[x for x in obs.lengths if any(t.visit == x.visit and t.to_visit <= v for t in obs.travels)],
            headings=[h for h in obs.headings if h.visit <= v],
            looks_same=[a for a in obs.looks_same if a.later <= v],
            looks_different=[a for a in obs.looks_different if a.later <= v])
        full = solve(prefix, consts={"appearance": mode})
        assert got.cost == full.cost
        assert {m.key() for m in got.optimal} == {m.key() for m in full.optimal}


# ----------------------------------------------------------------------- schema

def test_schema_reads_writes_and_hands_facts_to_their_later_visit() -> None:
    obs = parse_text("dstate(0,0,midline). looks_same(0,3). looks_different(2,1). looks_same(a,1).")
    assert obs.looks_same == [LooksSame(0, 3)]
    assert obs.looks_different == [LooksDifferent(2, 1)]
    assert obs.malformed == ["looks_same(a,1)"]
    assert "looks_same(0,3).\n" in obs.to_text() and "looks_different(2,1).\n" in obs.to_text()
    assert obs.for_visit(3).looks_same == [LooksSame(0, 3)]
    assert obs.for_visit(2).looks_different == [LooksDifferent(2, 1)]
    assert not obs.for_visit(0).looks_same and not obs.for_visit(1).looks_different


def test_appearance_input_errors_name_the_fact() -> None:
    obs = parse_text(crossing(0) + crossing(1)
                     + "looks_same(1,1). looks_same(0,7). looks_same(0,1). looks_different(0,1).")
    errors = {e.fact: e.message for e in appearance_errors(obs)}
    assert "itself" in errors["looks_same(1,1)"]
    assert "visit 7 does not exist" in errors["looks_same(0,7)"]
    assert "also said to look the same" in errors["looks_different(0,1)"]
    assert appearance_errors(parse_text(crossing(0) + crossing(1) + "looks_same(0,1).")) == []


# ------------------------------------------------------------------- the facts

def test_tracker_judges_pairs_of_equal_star_size_only() -> None:
    base = signature([0.0, 1.0, 2.5, 4.0])
    turned = signature([0.7, 1.7, 3.2, 4.7])
    other = signature([0.0, 0.3, 3.0])
    t = AppearanceTracker()
    assert t.add(0, 4, base) == AppearanceFacts([], [])
    assert t.add(1, 2, turned) == AppearanceFacts([], [])          # other star size: no fact
    assert t.add(2, 4, turned) == AppearanceFacts([LooksSame(0, 2)], [])
    assert t.add(3, 4, other) == AppearanceFacts([], [LooksDifferent(0, 3), LooksDifferent(2, 3)])
    assert t.add(4, 4, None) == AppearanceFacts([], [])             # no panorama: no fact
    with pytest.raises(ValueError, match="already added"):
        t.add(1, 4, base)
    late = AppearanceTracker()
    late.add(5, 4, base)
    with pytest.raises(ValueError, match="in order"):
        late.add(2, 4, base)
    margin = AppearanceConfig(same_at=0.9, different_below=0.3)
    assert judge(0.95, margin) == "same" and judge(0.5, margin) is None and judge(0.1, margin) == "different"
    with pytest.raises(ValueError, match="different_below"):
        AppearanceTracker(AppearanceConfig(same_at=0.3, different_below=0.6))


def test_panoramas_on_aces_unfold_the_fold_without_headings() -> None:
    sim = load("aces")
    mapping = aces_place_map(sim)
    assert mapping == {3 * row + col: 3 * (2 - row) + col for row in range(3) for col in range(3)}
    ex = {e.name: e for e in examples()}["aces_route"]
    obs, tracker = run_appearance(ex.run, aces_grid(), sim, mapping, noise_xy=0.1, seed=0)
    acc = fact_accuracy(obs, ex.run.place_of)
    assert acc["different_wrong"] == 0 and acc["different_right"] > 80
    assert len(obs.looks_same) + len(obs.looks_different) == 15 * 14 // 2   # every star has 4 dstates
    assert appearance_errors(obs) == []
    fold = solve(obs, consts={"a7": 0, "appearance": 0})
    hard = solve(obs, consts={"a7": 0, "appearance": 1})
    assert fold.map.num_places == 5
    assert hard.unique and hard.map.place_of == ex.run.true_place_names()
    # deterministic under the seed
    again, _ = run_appearance(ex.run, aces_grid(), sim, mapping, noise_xy=0.1, seed=0)
    assert again.to_text() == obs.to_text()
    assert all(0.0 <= s <= 1.0 for s in tracker.scores.values()) and not math.isnan(sum(tracker.scores.values()))


def test_online_drops_looks_different_that_leave_no_map_before_splitting() -> None:
    """Out and straight back (A2 + A3 force visit 2 to be visit 0's place): a
    wrong looks_different(0,2) leaves no map in hard mode; the online driver
    drops exactly that fact (the fewest that allow a map) instead of
    splitting the trace, and keeps the right ones."""
    run = simulate(aces_grid(), [(0, 1, 0)], seed=0)
    obs = with_appearance(run.obs, AppearanceFacts([], [LooksDifferent(0, 1), LooksDifferent(0, 2)]))
    assert solve(obs, consts={"appearance": 1}).map is None
    online = IncrementalAbducer({"appearance": 1})
    so_far = Observations()
    kept = []
    for v in obs.visits():
        result, part, split = add_visit_online(online, obs.for_visit(v), count=False, cap=10,
                                               out=None, so_far=so_far)
        assert not split
        kept.append(part)
    assert result.map is not None and result.map.place_of[2] == 0
    assert kept[2].looks_different == [] and kept[2].travels == obs.for_visit(2).travels
    assert kept[1].looks_different == [LooksDifferent(0, 1)]      # a right fact stays
    assert online.dropped == {(0, 2)} and online.cuts == set()


def test_a9_repair_mode_puts_fewest_clashes_before_fewest_places() -> None:
    """appearance=3: a map that keeps two visits which look different apart
    wins over one with fewer places that puts them together."""
    facts = crossing(0) + crossing(1) + "looks_different(0,1).\n"
    assert has_map(facts, {1: (0, 0)}, appearance=3)          # not a constraint
    plain = solve(parse_text(crossing(0) + crossing(1)))
    repair = solve(parse_text(facts), consts={"appearance": 3})
    assert plain.map.num_places == 1                             # fewest places merges them
    assert repair.map.num_places == 2 and repair.map.place_of[1] == 1
