"""Input validation of fact files (SPEC section 1, "Input errors", and section 3).

:func:`validate` checks parsed :class:`~bridge.facts.schema.Observations` and returns
every :class:`InputError` it finds; :func:`check` raises :class:`InvalidFacts`
carrying all of them. Each error names the offending fact as written (for
example ``reverse(3,1,1)``) and its message starts with that fact and says in
plain words what is wrong. Nothing is silently ignored or repaired.

Order of the errors (deterministic): first facts with wrong argument types,
then a file that mixes the two modes, then all other errors by the visit (or
step) of the offending fact, then by kind in the order dstate, reverse,
travel, travel_length, heading (view, act in the view mode), then by the
fact's arguments.

Rules checked, LPM mode (SPEC section 1):

* visits are numbered 0, 1, 2, ... without gaps (the visits are those that
  have dstates);
* dstates: the indices of a visit with K dstates are exactly 0..K-1; one
  control law per dstate (the same index given twice with different laws is
  reported once per extra fact, as "two control laws", which is the repeated
  index: clingo merges identical facts); the law is a known one;
* reverse: names existing dstates, ``reverse(V,I,I)`` is an error, every
  dstate has a reverse, the reverse facts are symmetric, and a dstate has
  exactly one partner;
* travel: leaves an existing visit along an existing travelable dstate,
  arrives at an existing later visit on an existing dstate whose reverse (the
  way the robot came in) is travelable; ``travel/3`` from the last visit; at
  most one travel leaves and at most one arrives at any visit;
* travel_length: positive, one per visit, only for a visit a travel leaves;
* bounds (:mod:`bridge.facts.range_checks`): visits and steps 0..100000,
  dstate indices 0..359, lengths at most 10^7 cm, so that the encoding's
  products stay within clingo's 32-bit integers;
* heading: in 0..359, one per dstate of an existing dstate, for all dstates of
  a visit or for none, pairwise different within a visit, and in clockwise
  order when K >= 3 (see :func:`clockwise_violation` for the precise rule).

View mode (SPEC section 3): views for steps 0..n without gaps, one per step;
acts for steps 0..n-1, one per step, with a known action; and a file holds
either local-topology facts or view facts, never both.
"""
from __future__ import annotations

from typing import Iterable, get_type_hints

import clingo

from bridge.facts.appearance import appearance_errors  # the A9 extension's facts
from bridge.facts.errors import InputError, InvalidFacts
from bridge.facts.findings import MALFORMED_GROUP, MIXED_GROUP, Found, Stars, unique, written
from bridge.facts.range_checks import range_errors
from bridge.facts.schema import SIGNATURES, Observations
from bridge.facts.star_checks import dstate_errors, heading_errors, reverse_errors, visit_numbering_errors
from bridge.facts.travel_checks import length_errors, travel_errors
from bridge.facts.view_checks import act_errors, view_errors

# --------------------------------------------------------------------------
# Public API
# --------------------------------------------------------------------------

def validate(obs: Observations) -> list[InputError]:
    """Every input error of ``obs``, in the deterministic order of the module doc."""
    found: list[Found] = []
    found += _malformed_errors(obs.malformed)
    found += _mixed_mode_errors(obs)
    stars = Stars.of(obs)
    found += visit_numbering_errors(obs.dstates)
    found += dstate_errors(obs.dstates)
    found += reverse_errors(unique(obs.reverses), stars)
    found += travel_errors(unique(obs.travels), stars)
    found += length_errors(unique(obs.lengths), unique(obs.travels))
    found += heading_errors(unique(obs.headings), stars)
    found += view_errors(unique(obs.views))
    found += act_errors(unique(obs.acts), unique(obs.views))
    found += range_errors(obs)
    found.sort(key=lambda f: f.key)
    return [f.error for f in found] + appearance_errors(obs)


def check(obs: Observations) -> None:
    """Raise :class:`InvalidFacts` with all errors if ``obs`` has any."""
    errors = validate(obs)
    if errors:
        raise InvalidFacts(errors)


# --------------------------------------------------------------------------
# Malformed facts and mixed modes
# --------------------------------------------------------------------------

#: Plain words for the record fields, used in messages.
_FIELD_WORDS = {"visit": "visit", "index": "dstate index", "first": "first dstate",
                "second": "second dstate", "dstate": "dstate it leaves along",
                "to_visit": "visit it arrives at", "arrival": "dstate it arrives on",
                "cm": "length", "degrees": "heading", "step": "step"}


def _integer_fields(name: str, arity: int) -> list[str]:
    """Names of the argument positions of ``name/arity`` that must be integers
    (``""`` for positions that may hold anything)."""
    kind = SIGNATURES[(name, arity)]
    fields = list(kind._fields)
    if (name, arity) == ("travel", 3):
        fields = ["visit", "dstate", "arrival"]
    hints = get_type_hints(kind)
    return [f if hints.get(f, hints.get("to_visit")) is int else "" for f in fields]


def _malformed_problem(text: str) -> str:
    """What is wrong with a fact whose arguments have the wrong type."""
    try:
        sym = clingo.parse_term(text)
        fields = _integer_fields(sym.name, len(sym.arguments))
    except (RuntimeError, KeyError):
        return "its arguments have the wrong types"
    wrong = [f"the {_FIELD_WORDS.get(f, f)} must be an integer, not {arg}"
             for f, arg in zip(fields, sym.arguments)
             if f and arg.type != clingo.SymbolType.Number]
    return "; ".join(wrong) or "its arguments have the wrong types"


def _malformed_errors(malformed: Iterable[str]) -> list[Found]:
    """One error per fact with wrong argument types."""
    return [Found((MALFORMED_GROUP, text), InputError(text, f"{text}: {_malformed_problem(text)}"))
            for text in sorted(set(malformed))]


def _mixed_mode_errors(obs: Observations) -> list[Found]:
    """A file holds local-topology facts or view facts, never both."""
    lpm = [*obs.dstates, *obs.reverses, *obs.travels, *obs.lengths, *obs.headings]
    views = [*obs.views, *obs.acts]
    if not lpm or not views:
        return []
    text = written(views[0])
    message = (f"{text}: this file mixes view facts (view, act: the classic mode) with "
               f"local-topology facts such as {written(lpm[0])}; a file holds one or the other")
    return [Found((MIXED_GROUP,), InputError(text, message))]

