"""Input validation (bridge.facts.validate): one test per input error of SPEC sections 1 and 3.

Each case is a small fact text with one mistake, the fact the error must name,
a word or phrase the message must contain, and the corrected text, which must
validate without errors.
"""
from __future__ import annotations

import itertools

import pytest

from bridge.facts.errors import InputError, InvalidFacts, describe_errors
from bridge.facts.schema import parse_text
from bridge.facts.star_checks import clockwise_violation
from bridge.facts.validate import check, validate


def corridor(v: int) -> str:
    """Visit v: two travelable dstates, reverses of each other."""
    return f"dstate({v},0,midline). dstate({v},1,midline). reverse({v},0,1). reverse({v},1,0). "


def dead_end(v: int) -> str:
    """Visit v: dstate 0 travelable, dstate 1 facing a dead end."""
    return f"dstate({v},0,midline). dstate({v},1,deadend). reverse({v},0,1). reverse({v},1,0). "


#: A T-junction seen from above: 0 east, 1 south, 2 west, 3 north (the stem's end).
T_JUNCTION = ("dstate(0,0,midline). dstate(0,1,midline). dstate(0,2,midline). dstate(0,3,none). "
              "reverse(0,0,2). reverse(0,2,0). reverse(0,1,3). reverse(0,3,1). ")
#: Its headings, decreasing clockwise.
T_HEADINGS = "heading(0,0,0). heading(0,1,270). heading(0,2,180). heading(0,3,90). "

#: Five steps of the classic view mode.
VIEWS = "view(0,a). act(0,travel). view(1,b). act(1,turn_left). view(2,c). "

CASES = [
    # id, bad text, offending fact, phrase in the message, corrected text
    # --- visits and dstates
    ("visit-gap", corridor(0) + corridor(2), "dstate(2,0,midline)", "without gaps",
     corridor(0) + corridor(1)),
    ("index-gap", "dstate(0,0,midline). dstate(0,2,midline). reverse(0,0,2). reverse(0,2,0).",
     "dstate(0,2,midline)", "index 1 is missing", corridor(0)),
    ("repeated-index-two-laws", corridor(0) + "dstate(0,1,deadend).", "dstate(0,1,midline)",
     "two control laws", corridor(0)),
    ("unknown-law", "dstate(0,0,midline). dstate(0,1,corridor). reverse(0,0,1). reverse(0,1,0).",
     "dstate(0,1,corridor)", "unknown control law", corridor(0)),
    # --- reverse
    ("reverse-missing", "dstate(0,0,midline). dstate(0,1,midline).", "dstate(0,0,midline)",
     "no reverse", corridor(0)),
    ("reverse-not-symmetric", "dstate(0,0,midline). dstate(0,1,midline). reverse(0,0,1).",
     "reverse(0,0,1)", "symmetric", corridor(0)),
    ("reverse-self", corridor(0) + "reverse(0,1,1).", "reverse(0,1,1)", "its own reverse",
     corridor(0)),
    ("reverse-several-partners",
     "dstate(0,0,midline). dstate(0,1,midline). dstate(0,2,midline). dstate(0,3,none). "
     "reverse(0,0,1). reverse(0,1,0). reverse(0,0,2). reverse(0,2,0). "
     "reverse(0,1,3). reverse(0,3,1).",
     "reverse(0,0,2)", "several reverses", T_JUNCTION),
    ("reverse-unknown-dstate", corridor(0) + "reverse(0,0,2). reverse(0,2,0).",
     "reverse(0,0,2)", "no dstate 2", corridor(0)),
    ("reverse-unknown-visit", corridor(0) + "reverse(4,0,1). reverse(4,1,0).",
     "reverse(4,0,1)", "visit 4 does not exist", corridor(0)),
    # --- travel
    ("travel-along-deadend", dead_end(0) + corridor(1) + "travel(0,1,0).", "travel(0,1,0)",
     "control law is deadend", dead_end(0) + corridor(1) + "travel(0,0,0)."),
    ("travel-along-none", T_JUNCTION + corridor(1) + "travel(0,3,0).", "travel(0,3,0)",
     "control law is none", T_JUNCTION + corridor(1) + "travel(0,1,0)."),
    ("travel-arrives-through-deadend", corridor(0) + dead_end(1) + "travel(0,0,0).",
     "travel(0,0,0)", "came in through its reverse, dstate 1",
     corridor(0) + dead_end(1) + "travel(0,0,1)."),
    ("two-travels-leaving", corridor(0) + corridor(1) + corridor(2)
     + "travel(0,0,0). travel(0,1,2,0).", "travel(0,1,2,0)", "second travel leaving visit 0",
     corridor(0) + corridor(1) + corridor(2) + "travel(0,0,0). travel(1,1,0)."),
    ("two-travels-arriving", corridor(0) + corridor(1) + corridor(2)
     + "travel(0,0,2,0). travel(1,1,0).", "travel(1,1,0)", "second travel arriving at visit 2",
     corridor(0) + corridor(1) + corridor(2) + "travel(0,0,2,0)."),
    ("travel3-from-last-visit", corridor(0) + corridor(1) + "travel(0,0,0). travel(1,0,0).",
     "travel(1,0,0)", "last visit", corridor(0) + corridor(1) + "travel(0,0,0)."),
    ("travel-to-missing-visit", corridor(0) + corridor(1) + "travel(0,0,5,0).",
     "travel(0,0,5,0)", "visit 5, which does not exist", corridor(0) + corridor(1) + "travel(0,0,1,0)."),
    ("travel-along-missing-dstate", corridor(0) + corridor(1) + "travel(0,4,0).",
     "travel(0,4,0)", "visit 0 has no dstate 4", corridor(0) + corridor(1) + "travel(0,1,0)."),
    ("travel-arrives-on-missing-dstate", corridor(0) + corridor(1) + "travel(0,0,4).",
     "travel(0,0,4)", "visit 1 has no dstate 4", corridor(0) + corridor(1) + "travel(0,0,1)."),
    ("travel4-not-later", corridor(0) + corridor(1) + "travel(1,0,0,0).", "travel(1,0,0,0)",
     "not later", corridor(0) + corridor(1) + "travel(0,0,1,0)."),
    # --- travel_length
    ("length-not-positive", corridor(0) + corridor(1) + "travel(0,0,0). travel_length(0,0).",
     "travel_length(0,0)", "positive",
     corridor(0) + corridor(1) + "travel(0,0,0). travel_length(0,250)."),
    ("length-without-travel", corridor(0) + corridor(1) + "travel(0,0,0). travel_length(1,250).",
     "travel_length(1,250)", "no travel leaves visit 1",
     corridor(0) + corridor(1) + "travel(0,0,0). travel_length(0,250)."),
    ("length-twice", corridor(0) + corridor(1)
     + "travel(0,0,0). travel_length(0,250). travel_length(0,260).",
     "travel_length(0,260)", "second length",
     corridor(0) + corridor(1) + "travel(0,0,0). travel_length(0,250)."),
    # --- heading
    ("heading-out-of-range", T_JUNCTION + T_HEADINGS.replace("heading(0,0,0)", "heading(0,0,360)"),
     "heading(0,0,360)", "outside 0..359", T_JUNCTION + T_HEADINGS),
    ("heading-negative", T_JUNCTION + T_HEADINGS.replace("heading(0,0,0)", "heading(0,0,-10)"),
     "heading(0,0,-10)", "outside 0..359", T_JUNCTION + T_HEADINGS),
    ("heading-some-not-all", T_JUNCTION + "heading(0,0,0). heading(0,1,270). heading(0,2,180).",
     "dstate(0,3,none)", "none for dstate 3", T_JUNCTION + T_HEADINGS),
    ("heading-equal", T_JUNCTION + "heading(0,0,0). heading(0,1,270). heading(0,2,270). heading(0,3,90).",
     "heading(0,2,270)", "same heading", T_JUNCTION + T_HEADINGS),
    ("heading-order-swapped", T_JUNCTION + "heading(0,0,0). heading(0,1,270). heading(0,2,90). heading(0,3,180).",
     "heading(0,3,180)", "clockwise", T_JUNCTION + T_HEADINGS),
    ("heading-order-counter-clockwise",
     T_JUNCTION + "heading(0,0,0). heading(0,1,90). heading(0,2,180). heading(0,3,270).",
     "heading(0,2,180)", "clockwise", T_JUNCTION + T_HEADINGS),
    ("heading-unknown-dstate", T_JUNCTION + T_HEADINGS + "heading(0,4,45).", "heading(0,4,45)",
     "no dstate 4", T_JUNCTION + T_HEADINGS),
    ("heading-twice", T_JUNCTION + T_HEADINGS + "heading(0,0,5).", "heading(0,0,5)",
     "second heading", T_JUNCTION + T_HEADINGS),
    # --- wrong argument types
    ("malformed-dstate", "dstate(a,0,midline). dstate(0,1,midline). reverse(0,0,1). reverse(0,1,0).",
     "dstate(a,0,midline)", "visit must be an integer", corridor(0)),
    ("malformed-travel", corridor(0) + corridor(1) + 'travel(0,"0",0).', 'travel(0,"0",0)',
     "must be an integer", corridor(0) + corridor(1) + "travel(0,0,0)."),
    # --- view mode
    ("act-unknown-action", VIEWS.replace("turn_left", "jump"), "act(1,jump)", "unknown action",
     VIEWS),
    ("view-gap", VIEWS.replace("view(1,b). ", ""), "view(2,c)", "no view for step 1", VIEWS),
    ("view-negative-step", "view(-1,z). " + VIEWS, "view(-1,z)", "numbered from 0", VIEWS),
    ("act-gap", VIEWS.replace("act(0,travel). ", ""), "view(1,b)", "no act(0,_)", VIEWS),
    ("act-after-last-view", VIEWS + "act(2,travel).", "act(2,travel)", "no view for step 3",
     VIEWS),
    ("two-views-one-step", VIEWS + "view(1,z).", "view(1,z)", "second view for step 1", VIEWS),
    ("two-acts-one-step", VIEWS + "act(1,travel).", "act(1,turn_left)", "second act for step 1",
     VIEWS),
    ("mixed-modes", corridor(0) + "view(0,a).", "view(0,a)", "mixes", corridor(0)),
]


@pytest.mark.parametrize("bad, fact, phrase, good", [c[1:] for c in CASES],
                         ids=[c[0] for c in CASES])
def test_input_error_is_reported_with_its_fact(bad: str, fact: str, phrase: str, good: str) -> None:
    errors = validate(parse_text(bad))
    named = [e for e in errors if e.fact == fact]
    assert named, f"no error names {fact}: {errors}"
    assert any(phrase in e.message and e.message.startswith(fact) for e in named), named
    assert validate(parse_text(good)) == []


def test_valid_multi_robot_file_with_headings_and_lengths() -> None:
    text = (T_JUNCTION + T_HEADINGS + dead_end(1) + corridor(2) + corridor(3)
            + "heading(1,0,90). heading(1,1,270). "
            "travel(0,1,1). travel_length(0,420). "  # robot 1: visit 0 -> 1
            "travel(2,0,3,1). travel_length(2,300).")  # robot 2: visit 2 -> 3
    assert validate(parse_text(text)) == []


def test_travel3_and_equal_travel4_are_one_travel() -> None:
    text = corridor(0) + corridor(1) + "travel(0,0,0). travel(0,0,1,0)."
    assert validate(parse_text(text)) == []


def test_two_dstates_any_heading_order() -> None:
    """With K = 2 the numbering cannot contradict the headings."""
    assert validate(parse_text(corridor(0) + "heading(0,0,10). heading(0,1,100).")) == []


def test_clockwise_rule_is_one_turn() -> None:
    """The returned violation agrees with the step-sum rule on all orders of 4 headings."""
    for order in itertools.permutations([0, 80, 190, 300]):
        steps = sum((order[i] - order[(i + 1) % 4]) % 360 for i in range(4))
        assert (clockwise_violation(order) is None) == (steps == 360), order


def test_errors_are_sorted_by_visit_then_kind_and_deterministic() -> None:
    text = (dead_end(0) + "dstate(1,0,midline). dstate(1,1,corridor). reverse(1,0,1). "
            "travel(0,1,0). travel_length(0,-5). heading(0,0,400). dstate(x,0,midline).")
    errors = validate(parse_text(text))
    assert [e.fact for e in errors] == [
        "dstate(x,0,midline)",  # wrong types come first
        "travel(0,1,0)", "travel_length(0,-5)", "heading(0,0,400)",  # visit 0
        "dstate(0,1,deadend)",  # headings for some dstates of visit 0 but not dstate 1
        "dstate(1,1,corridor)", "reverse(1,0,1)",  # visit 1
    ]
    facts = [f.strip() for f in text.split(".") if f.strip()]
    shuffled = "".join(f + ". " for f in reversed(facts))
    assert validate(parse_text(shuffled)) == errors


def test_check_raises_with_all_errors() -> None:
    obs = parse_text("dstate(0,0,midline). dstate(0,1,midline). reverse(0,0,1). reverse(0,0,0).")
    with pytest.raises(InvalidFacts) as info:
        check(obs)
    assert isinstance(info.value, ValueError)
    assert info.value.errors == validate(obs)
    assert {e.fact for e in info.value.errors} == {"reverse(0,0,1)", "reverse(0,0,0)"}
    assert "reverse(0,0,0)" in str(info.value)
    check(parse_text(corridor(0)))  # valid facts: no exception


def test_describe_errors() -> None:
    errors = [InputError("reverse(3,1,1)", "reverse(3,1,1): dstate 1 is given as its own reverse")]
    text = describe_errors(errors)
    assert text.splitlines() == ["1 input error in the facts:",
                                 "  - reverse(3,1,1): dstate 1 is given as its own reverse"]
    assert describe_errors([]) == "no input errors"
