"""Input validation of fact files (SPEC section 1, "Input errors", and section 3).

:func:`validate` checks parsed :class:`~bridge.schema.Observations` and returns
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
* heading: in 0..359, one per dstate of an existing dstate, for all dstates of
  a visit or for none, pairwise different within a visit, and in clockwise
  order when K >= 3 (see :func:`clockwise_violation` for the precise rule).

View mode (SPEC section 3): views for steps 0..n without gaps, one per step;
acts for steps 0..n-1, one per step, with a known action; and a file holds
either local-topology facts or view facts, never both.
"""
from __future__ import annotations

from collections import defaultdict
from typing import Iterable, NamedTuple, Sequence, get_type_hints

import clingo

from bridge.schema import (ACTIONS, CONTROL_LAWS, SIGNATURES, TERMINAL_LAWS, Act,
                           Dstate, Fact, Heading, Observations, Reverse, Travel,
                           TravelLength, View)


class InputError(NamedTuple):
    """One input error: the offending fact as written and what is wrong with it."""

    fact: str  # the offending fact as written, e.g. 'reverse(3,1,1)'
    message: str


class InvalidFacts(ValueError):
    """Raised by :func:`check`; ``errors`` holds every input error found."""

    def __init__(self, errors: Sequence[InputError]) -> None:
        self.errors: list[InputError] = list(errors)
        super().__init__(describe_errors(self.errors))


# --------------------------------------------------------------------------
# Public API
# --------------------------------------------------------------------------

def validate(obs: Observations) -> list[InputError]:
    """Every input error of ``obs``, in the deterministic order of the module doc."""
    found: list[_Found] = []
    found += _malformed_errors(obs.malformed)
    found += _mixed_mode_errors(obs)
    stars = _Stars.of(obs)
    found += _visit_numbering_errors(obs.dstates)
    found += _dstate_errors(obs.dstates)
    found += _reverse_errors(_unique(obs.reverses), stars)
    found += _travel_errors(_unique(obs.travels), stars)
    found += _length_errors(_unique(obs.lengths), _unique(obs.travels))
    found += _heading_errors(_unique(obs.headings), stars)
    found += _view_errors(_unique(obs.views))
    found += _act_errors(_unique(obs.acts), _unique(obs.views))
    found.sort(key=lambda f: f.key)
    from bridge.appearance import appearance_errors  # the A9 extension's facts
    return [f.error for f in found] + appearance_errors(obs)


def check(obs: Observations) -> None:
    """Raise :class:`InvalidFacts` with all errors if ``obs`` has any."""
    errors = validate(obs)
    if errors:
        raise InvalidFacts(errors)


def describe_errors(errors: Sequence[InputError]) -> str:
    """A readable report of ``errors`` for the command line, one error a line."""
    if not errors:
        return "no input errors"
    count = len(errors)
    head = f"{count} input error{'s' if count != 1 else ''} in the facts:"
    return "\n".join([head, *(f"  - {e.message}" for e in errors)])


def clockwise_violation(degrees: Sequence[int]) -> int | None:
    """The first index whose heading breaks the clockwise numbering, or None.

    ``degrees[i]`` is the heading of dstate i (counter-clockwise degrees, all
    different). Clockwise numbering means the headings decrease from one
    dstate to the next modulo 360. Precisely: let ``a[i] = (h[0] - h[i]) mod
    360`` be the clockwise angle from dstate 0 to dstate i; the numbering is
    clockwise iff ``a[1] < a[2] < ... < a[K-1]``. Equivalently, going around the
    dstates in index order (i = 0..K-1, back to 0), the clockwise steps
    ``(h[i] - h[i+1]) mod 360`` sum to exactly 360 (one turn; a wrong order
    winds around more than once). The index returned is the first i with
    ``a[i] < a[i-1]``. With K <= 2 every order is clockwise.
    """
    angles = [(degrees[0] - h) % 360 for h in degrees]
    for i in range(2, len(angles)):
        if angles[i] < angles[i - 1]:
            return i
    return None


# --------------------------------------------------------------------------
# Building errors
# --------------------------------------------------------------------------

#: Rank of each kind of check in the error order (module doc).
_KIND_RANK = {kind: rank for rank, kind in enumerate(
    ("visits", "dstate", "reverse", "travel", "travel_length", "heading", "view", "act"))}
_MALFORMED_GROUP, _MIXED_GROUP, _FACT_GROUP = 0, 1, 2


class _Found(NamedTuple):
    """An error with its sort key."""

    key: tuple
    error: InputError


def written(fact: Fact) -> str:
    """A fact as written in a fact file, without the final period."""
    return fact.to_fact()[:-1]  # type: ignore[attr-defined]


def _argument_key(fact: Fact) -> tuple:
    """Sort key of a fact's arguments (integers before names)."""
    return tuple((0, a) if isinstance(a, int) else (1, str(a)) for a in fact)


def _error(kind: str, fact: Fact, problem: str) -> _Found:
    """An error of check ``kind`` about ``fact``; the message starts with the fact."""
    text = written(fact)
    key = (_FACT_GROUP, fact[0], _KIND_RANK[kind], _argument_key(fact), problem)
    return _Found(key, InputError(text, f"{text}: {problem}"))


def _unique(facts: Iterable[Fact]) -> list[Fact]:
    """Facts without repeats (``travel(3,0,1)`` and ``travel(3,0,4,1)`` are one), sorted."""
    return sorted(set(facts), key=_argument_key)


def _counted(count: int, noun: str) -> str:
    """``1 dstate``, ``3 dstates``."""
    return f"{count} {noun}{'' if count == 1 else 's'}"


def _listed(numbers: Iterable[int]) -> str:
    """Numbers as ``0, 1 and 3``."""
    items = [str(n) for n in numbers]
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


class _Stars:
    """The dstates of every visit, indexed for the checks."""

    def __init__(self, laws: dict[tuple[int, int], object],
                 partners: dict[tuple[int, int], list[int]]) -> None:
        self.laws = laws
        self.partners = partners
        self.indices: dict[int, list[int]] = defaultdict(list)
        for visit, index in sorted(laws):
            self.indices[visit].append(index)

    @classmethod
    def of(cls, obs: Observations) -> "_Stars":
        """The first-given law of each dstate and the reverse partners among them."""
        laws: dict[tuple[int, int], object] = {}
        for d in obs.dstates:
            laws.setdefault((d.visit, d.index), d.law)
        partners: dict[tuple[int, int], set[int]] = defaultdict(set)
        for r in obs.reverses:
            if r.first != r.second and (r.visit, r.first) in laws and (r.visit, r.second) in laws:
                partners[(r.visit, r.first)].add(r.second)
                partners[(r.visit, r.second)].add(r.first)
        return cls(laws, {k: sorted(v) for k, v in partners.items()})

    def has_visit(self, visit: int) -> bool:
        """Whether ``visit`` has dstates."""
        return visit in self.indices

    def has(self, visit: int, index: int) -> bool:
        """Whether dstate ``index`` of ``visit`` exists."""
        return (visit, index) in self.laws

    def is_numbered(self, visit: int) -> bool:
        """Whether the indices of ``visit`` are exactly 0..K-1."""
        return self.indices[visit] == list(range(len(self.indices[visit])))

    def last_visit(self) -> int | None:
        """The highest visit number, None when there are no dstates."""
        return max(self.indices) if self.indices else None

    def only_reverse(self, visit: int, index: int) -> int | None:
        """The reverse of a dstate when it has exactly one, else None."""
        partners = self.partners.get((visit, index), [])
        return partners[0] if len(partners) == 1 else None

    def no_such_dstate(self, visit: int, index: int) -> str:
        """Why dstate ``index`` of ``visit`` does not exist, in plain words."""
        if not self.has_visit(visit):
            return f"visit {visit} does not exist (no dstate facts for it)"
        return (f"visit {visit} has no dstate {index} "
                f"(its dstates are {_listed(self.indices[visit])})")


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


def _malformed_errors(malformed: Iterable[str]) -> list[_Found]:
    """One error per fact with wrong argument types."""
    return [_Found((_MALFORMED_GROUP, text), InputError(text, f"{text}: {_malformed_problem(text)}"))
            for text in sorted(set(malformed))]


def _mixed_mode_errors(obs: Observations) -> list[_Found]:
    """A file holds local-topology facts or view facts, never both."""
    lpm = [*obs.dstates, *obs.reverses, *obs.travels, *obs.lengths, *obs.headings]
    views = [*obs.views, *obs.acts]
    if not lpm or not views:
        return []
    text = written(views[0])
    message = (f"{text}: this file mixes view facts (view, act: the classic mode) with "
               f"local-topology facts such as {written(lpm[0])}; a file holds one or the other")
    return [_Found((_MIXED_GROUP,), InputError(text, message))]


# --------------------------------------------------------------------------
# dstate
# --------------------------------------------------------------------------

def _by(facts: Iterable[Fact], *fields: int) -> dict[tuple, list[Fact]]:
    """Facts grouped by the arguments at ``fields``, each group in order."""
    groups: dict[tuple, list[Fact]] = defaultdict(list)
    for fact in facts:
        groups[tuple(fact[i] for i in fields)].append(fact)
    return groups


def _visit_numbering_errors(dstates: Sequence[Dstate]) -> list[_Found]:
    """Visits are numbered 0, 1, 2, ... without gaps."""
    first_fact = {v[0]: facts[0] for v, facts in sorted(_by(_unique(dstates), 0).items())}
    visits = sorted(first_fact)
    expected = range(len(visits))
    missing = [v for v in expected if v not in first_fact]
    gap = f"; visit {_listed(missing)} has no dstates" if missing else ""
    return [_error("visits", first_fact[v],
                   f"visit {v} is out of place: visits must be numbered 0, 1, 2, ... without "
                   f"gaps, but the {_counted(len(visits), 'visit')} here are numbered "
                   f"{_listed(visits)}{gap}")
            for v in visits if v not in expected]


def _dstate_errors(dstates: Sequence[Dstate]) -> list[_Found]:
    """Index gaps, two control laws for one dstate, unknown control laws."""
    found: list[_Found] = []
    for (visit,), facts in sorted(_by(_unique(dstates), 0).items()):
        found += _index_errors(visit, facts)
        found += _two_law_errors(facts)
    found += [_error("dstate", d, f"unknown control law {d.law}; the control laws are "
                     + ", ".join(sorted(CONTROL_LAWS)))
              for d in _unique(dstates) if d.law not in CONTROL_LAWS]
    return found


def _index_errors(visit: int, facts: Sequence[Dstate]) -> list[_Found]:
    """The indices of a visit with K distinct indices must be exactly 0..K-1."""
    first_fact = {d.index: d for d in reversed(facts)}
    indices = sorted(first_fact)
    count = len(indices)
    missing = [i for i in range(count) if i not in first_fact]
    gap = f"; index {_listed(missing)} is missing" if missing else ""
    return [_error("dstate", first_fact[i],
                   f"index {i} is out of place: the {_counted(count, 'dstate')} of visit "
                   f"{visit} must be numbered 0..{count - 1}, but they are numbered "
                   f"{_listed(indices)}{gap}")
            for i in indices if not 0 <= i < count]


def _two_law_errors(facts: Sequence[Dstate]) -> list[_Found]:
    """The same index given again with another law (clingo merges identical facts)."""
    found = []
    for (_, index), same in sorted(_by(facts, 0, 1).items()):
        for extra in same[1:]:
            found.append(_error(
                "dstate", extra,
                f"dstate {index} of visit {extra.visit} is given twice (a repeated index), "
                f"with two control laws: {written(same[0])} and {written(extra)}; "
                "a dstate has exactly one control law"))
    return found


# --------------------------------------------------------------------------
# reverse
# --------------------------------------------------------------------------

def _reverse_errors(reverses: Sequence[Reverse], stars: _Stars) -> list[_Found]:
    """Unknown dstates, self-reverses, missing, asymmetric and multiple partners."""
    found: list[_Found] = []
    valid: list[Reverse] = []
    for r in reverses:
        unknown = [i for i in (r.first, r.second) if not stars.has(r.visit, i)]
        if unknown:
            found.append(_error("reverse", r, stars.no_such_dstate(r.visit, unknown[0])))
        elif r.first == r.second:
            found.append(_error("reverse", r, f"dstate {r.first} is given as its own reverse; "
                                "the two directions of a fragment are two different dstates"))
        else:
            valid.append(r)
    found += _asymmetry_errors(valid)
    found += _several_partner_errors(valid, stars)
    found += _missing_reverse_errors(reverses, stars)
    return found


def _asymmetry_errors(reverses: Sequence[Reverse]) -> list[_Found]:
    """Every ``reverse(V,I,J)`` needs ``reverse(V,J,I)``."""
    given = set(reverses)
    return [_error("reverse", r, f"its mirror {written(Reverse(r.visit, r.second, r.first))} "
                   "is missing; reverse facts must be symmetric")
            for r in reverses if Reverse(r.visit, r.second, r.first) not in given]


def _several_partner_errors(reverses: Sequence[Reverse], stars: _Stars) -> list[_Found]:
    """A dstate has exactly one reverse; reported once per dstate, on its second partner."""
    given = set(reverses)
    found = []
    for (visit, index), partners in sorted(stars.partners.items()):
        if len(partners) < 2:
            continue
        second = Reverse(visit, index, partners[1])
        fact = second if second in given else Reverse(visit, partners[1], index)
        found.append(_error("reverse", fact,
                            f"dstate {index} of visit {visit} has several reverses "
                            f"({_listed(partners)}); each dstate has exactly one"))
    return found


def _missing_reverse_errors(reverses: Sequence[Reverse], stars: _Stars) -> list[_Found]:
    """Every dstate appears in some reverse fact (its partner is given)."""
    mentioned = {(r.visit, i) for r in reverses for i in (r.first, r.second)}
    return [_error("reverse", Dstate(visit, index, stars.laws[(visit, index)]),
                   f"no reverse fact gives the reverse of dstate {index} of visit {visit}; "
                   "every dstate has one (the other direction of its fragment)")
            for visit, index in sorted(stars.laws) if (visit, index) not in mentioned]


# --------------------------------------------------------------------------
# travel
# --------------------------------------------------------------------------

def _travel_errors(travels: Sequence[Travel], stars: _Stars) -> list[_Found]:
    """Departure, arrival, and one travel per leaving and per arriving visit."""
    found: list[_Found] = []
    for t in travels:
        found += _departure_errors(t, stars)
        found += _arrival_errors(t, stars)
    found += _shared_end_errors(travels, 0, "leaving", "leaves")
    found += _shared_end_errors(travels, 2, "arriving at", "arrives at")
    return found


def _departure_errors(t: Travel, stars: _Stars) -> list[_Found]:
    """A travel leaves an existing visit along an existing, travelable dstate."""
    if not stars.has(t.visit, t.dstate):
        return [_error("travel", t, "it leaves along a dstate that does not exist: "
                       + stars.no_such_dstate(t.visit, t.dstate))]
    law = stars.laws[(t.visit, t.dstate)]
    if law in TERMINAL_LAWS:
        return [_error("travel", t, f"it leaves visit {t.visit} along dstate {t.dstate}, "
                       f"whose control law is {law}: no travel is possible along it")]
    return []


def _arrival_errors(t: Travel, stars: _Stars) -> list[_Found]:
    """A travel arrives at an existing later visit, on a dstate it can come in by."""
    if t.to_visit <= t.visit:
        return [_error("travel", t, f"it arrives at visit {t.to_visit}, which is not later "
                       f"than visit {t.visit} it leaves; visits are numbered in the order "
                       "they happen, so a travel always arrives at a later visit")]
    if not stars.has_visit(t.to_visit):
        if t.to_visit == t.visit + 1 and t.visit == stars.last_visit():
            return [_error("travel", t, f"it leaves the last visit, {t.visit}, for the next "
                           f"visit {t.to_visit}, which does not exist")]
        return [_error("travel", t, f"it arrives at visit {t.to_visit}, which does not exist "
                       "(no dstate facts for it)")]
    if not stars.has(t.to_visit, t.arrival):
        return [_error("travel", t, "it arrives on a dstate that does not exist: "
                       + stars.no_such_dstate(t.to_visit, t.arrival))]
    back = stars.only_reverse(t.to_visit, t.arrival)
    law = stars.laws.get((t.to_visit, back)) if back is not None else None
    if law in TERMINAL_LAWS:
        return [_error("travel", t, f"it arrives on dstate {t.arrival} of visit {t.to_visit}, "
                       f"so the robot came in through its reverse, dstate {back}, whose "
                       f"control law is {law}: no travel is possible along it")]
    return []


def _shared_end_errors(travels: Sequence[Travel], field: int, role: str,
                       verb: str) -> list[_Found]:
    """At most one travel leaves (field 0) or arrives at (field 2) any visit."""
    found = []
    for (visit,), same in sorted(_by(travels, field).items()):
        for extra in same[1:]:
            found.append(_error("travel", extra,
                                f"a second travel {role} visit {visit} (the first is "
                                f"{written(same[0])}); at most one travel {verb} a visit"))
    return found


# --------------------------------------------------------------------------
# travel_length
# --------------------------------------------------------------------------

def _length_errors(lengths: Sequence[TravelLength], travels: Sequence[Travel]) -> list[_Found]:
    """Positive, one per visit, and only for a visit that a travel leaves."""
    leaving = {t.visit for t in travels}
    found = [_error("travel_length", x, f"the length must be a positive number of cm, "
                    f"not {x.cm}") for x in lengths if x.cm <= 0]
    found += [_error("travel_length", x, f"no travel leaves visit {x.visit}, so there is "
                     "no travel for this length") for x in lengths if x.visit not in leaving]
    for (visit,), same in sorted(_by(lengths, 0).items()):
        found += [_error("travel_length", extra, f"a second length for the travel leaving "
                         f"visit {visit} (the first is {written(same[0])})")
                  for extra in same[1:]]
    return found


# --------------------------------------------------------------------------
# heading
# --------------------------------------------------------------------------

def _heading_errors(headings: Sequence[Heading], stars: _Stars) -> list[_Found]:
    """Range, existing dstates, one per dstate, all or none, distinct, clockwise."""
    found: list[_Found] = []
    known: list[Heading] = []
    for h in headings:
        if not stars.has(h.visit, h.index):
            found.append(_error("heading", h, "it is the heading of a dstate that does not "
                                "exist: " + stars.no_such_dstate(h.visit, h.index)))
            continue
        if not 0 <= h.degrees <= 359:
            found.append(_error("heading", h, f"the heading {h.degrees} is outside "
                                "0..359 degrees"))
        known.append(h)
    for (visit,), facts in sorted(_by(known, 0).items()):
        found += _visit_heading_errors(visit, facts, stars)
    return found


def _visit_heading_errors(visit: int, facts: Sequence[Heading], stars: _Stars) -> list[_Found]:
    """The heading checks that look at all headings of one visit together."""
    by_index = _by(facts, 1)
    found = [_error("heading", extra, f"a second heading for dstate {index} of visit {visit} "
                    f"(the first is {written(same[0])}); a dstate has one heading")
             for (index,), same in sorted(by_index.items()) for extra in same[1:]]
    found += [_error("heading", Dstate(visit, i, stars.laws[(visit, i)]),
                     f"visit {visit} has headings for some dstates but none for dstate {i}; "
                     "give a heading for every dstate of a visit or for none")
              for i in stars.indices[visit] if (i,) not in by_index]
    first = {i: same[0] for (i,), same in by_index.items()}
    found += _equal_heading_errors(visit, first)
    if not found and all(0 <= h.degrees <= 359 for h in facts):
        found += _clockwise_errors(visit, first, stars)
    return found


def _equal_heading_errors(visit: int, first: dict[int, Heading]) -> list[_Found]:
    """Two dstates of one visit never point the same way."""
    seen: dict[int, int] = {}
    found = []
    for index in sorted(first):
        h = first[index]
        if h.degrees in seen:
            found.append(_error("heading", h, f"dstates {seen[h.degrees]} and {index} of visit "
                                f"{visit} have the same heading, {h.degrees}; the dstates "
                                "of a visit point in different directions"))
        seen.setdefault(h.degrees, index)
    return found


def _clockwise_errors(visit: int, first: dict[int, Heading], stars: _Stars) -> list[_Found]:
    """With K >= 3 numbered dstates, headings must follow the clockwise numbering."""
    if not stars.is_numbered(visit) or len(first) < 3:
        return []
    degrees = [first[i].degrees for i in range(len(first))]
    bad = clockwise_violation(degrees)
    if bad is None:
        return []
    angle = [(degrees[0] - d) % 360 for d in degrees]
    return [_error("heading", first[bad],
                   f"the headings of visit {visit} contradict the clockwise numbering of its "
                   f"dstates: going clockwise from dstate 0 (at {degrees[0]} degrees), dstate "
                   f"{bad - 1} comes {angle[bad - 1]} degrees round but dstate {bad} only "
                   f"{angle[bad]}; headings must decrease from one dstate to the next "
                   "(modulo 360), going round exactly once")]


# --------------------------------------------------------------------------
# View mode
# --------------------------------------------------------------------------

def _view_errors(views: Sequence[View]) -> list[_Found]:
    """Steps 0..n without gaps, one view per step."""
    found: list[_Found] = []
    by_step = _by(views, 0)
    for (step,), same in sorted(by_step.items()):
        found += [_error("view", extra, f"a second view for step {step} (the first is "
                         f"{written(same[0])}); a step has one view") for extra in same[1:]]
        if step < 0:
            found.append(_error("view", same[0], "steps are numbered from 0"))
    steps = sorted(s for (s,) in by_step if s >= 0)
    previous = -1
    for step in steps:
        if step > previous + 1:
            gap = _listed(range(previous + 1, step))
            found.append(_error("view", by_step[(step,)][0],
                                f"there is no view for step {gap}; views must be given "
                                f"for every step 0..{steps[-1]}"))
        previous = step
    return found


def _act_errors(acts: Sequence[Act], views: Sequence[View]) -> list[_Found]:
    """Known actions, one act per step, acts exactly for steps 0..n-1."""
    view_at = {v.step: v for v in reversed(views)}
    last = max(view_at, default=None)
    found = [_error("act", a, f"unknown action {a.action}; the actions are "
                    + ", ".join(sorted(ACTIONS))) for a in acts if a.action not in ACTIONS]
    by_step = _by(acts, 0)
    for (step,), same in sorted(by_step.items()):
        found += [_error("act", extra, f"a second act for step {step} (the first is "
                         f"{written(same[0])}); the robot does one action between two steps")
                  for extra in same[1:]]
        if step < 0 or last is None or step >= last:
            found.append(_error("act", same[0], _stray_act_problem(step, last)))
    found += [_error("act", view_at[step + 1], f"no act({step},_) says what the robot did "
                     f"between step {step} and step {step + 1}")
              for step in range(0 if last is None else last)
              if (step,) not in by_step and step in view_at and step + 1 in view_at]
    return found


def _stray_act_problem(step: int, last: int | None) -> str:
    """Why an act outside steps 0..n-1 is wrong."""
    if step < 0:
        return "steps are numbered from 0"
    if last is None:
        return "there are no view facts, so no steps for an action to join"
    acts = f"acts are for steps 0..{last - 1}" if last > 0 else "there are no acts"
    return (f"there is no view for step {step + 1} for this action to lead to; the last "
            f"view is at step {last}, so {acts}")
