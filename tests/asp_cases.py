"""Small helpers for the axiom conformance tests: write a visit's facts in one
line, and ask the encoding whether a given candidate map exists.

A candidate map is written as ``{visit: (place, rotation)}``; visits not
named are left free.
"""
from __future__ import annotations

import functools
import subprocess
import sys
import tempfile
from typing import Iterable, Sequence

import clingo

from bridge.abduce.abducer import IncrementalAbducer, solve
from bridge.abduce.constants import DEFAULT_CONSTS
from bridge.abduce.program import ASP_DIR, load_program
from bridge.facts.schema import parse_text

Assignment = dict[int, tuple[int, int]]


def visit(v: int, laws: Sequence[str], pairs: Iterable[tuple[int, int]],
          headings: Sequence[int] | None = None) -> str:
    """Facts of visit ``v``: its dstates (laws by index), its reverse pairs
    (each pair once) and, optionally, one heading per dstate (degrees)."""
    out = [f"dstate({v},{i},{law})." for i, law in enumerate(laws)]
    for i, j in pairs:
        out += [f"reverse({v},{i},{j}).", f"reverse({v},{j},{i})."]
    if headings is not None:
        out += [f"heading({v},{i},{a})." for i, a in enumerate(headings)]
    return " ".join(out) + "\n"


def dead_end(v: int, out_heading: int | None = None) -> str:
    """A dead end: dstate 0 leads out (midline), dstate 1 points in (deadend)."""
    heads = None if out_heading is None else [out_heading, (out_heading + 180) % 360]
    return visit(v, ["midline", "deadend"], [(0, 1)], heads)


def corridor_place(v: int, heading: int | None = None) -> str:
    """A place on a through corridor: two midline dstates, reverses of each other."""
    heads = None if heading is None else [heading, (heading + 180) % 360]
    return visit(v, ["midline", "midline"], [(0, 1)], heads)


def crossing(v: int, first_heading: int | None = None) -> str:
    """A four-way crossing, all midline, dstates 90 degrees apart clockwise."""
    heads = None if first_heading is None else [(first_heading - 90 * i) % 360 for i in range(4)]
    return visit(v, ["midline"] * 4, [(0, 2), (1, 3)], heads)


def _control(consts: dict[str, int]) -> clingo.Control:
    args = ["--warn=none"]
    for name, value in {**DEFAULT_CONSTS, **consts}.items():
        args += ["-c", f"{name}={value}"]
    return clingo.Control(args)


def candidate_maps(facts: str, **consts: int) -> list[Assignment]:
    """Every candidate map of the facts, as {visit: (place, rotation)}."""
    ctl = _control(consts)
    load_program(ctl, online=False, extra="#show at_place/3.")
    ctl.add("base", [], facts)
    ctl.ground([("base", [])])
    ctl.configuration.solve.models = 0
    ctl.configuration.solve.opt_mode = "ignore"
    maps: list[Assignment] = []
    with ctl.solve(yield_=True) as handle:
        for model in handle:
            maps.append({s.arguments[0].number: (s.arguments[1].number, s.arguments[2].number)
                         for s in model.symbols(shown=True)})
    return maps


def has_map(facts: str, assignment: Assignment, **consts: int) -> bool:
    """Whether a candidate map with (at least) this assignment exists."""
    forced = "".join(f":- not at_place({v},{p},{r})." for v, (p, r) in assignment.items())
    return bool(candidate_maps(facts + forced, **consts))


def preferred_places(facts: str, **consts: int) -> int | None:
    """Number of places of the preferred map (None when no map exists)."""
    result = solve(parse_text(facts), consts=consts)
    return None if result.map is None else result.map.num_places


#: The single-shot encoding, and the online one (pairs, the A5 walk) ground at once.
ENCODINGS = ({}, {"a2_pairs": 1, "a5_walk": 1})


def same_maps_either_way(facts: str, switch: str, **consts: int) -> int:
    """With ``switch`` 0 and 1: the same candidate maps and preferred cost, in
    both :data:`ENCODINGS`; the number of candidate maps (the same in both)."""
    counts = set()
    for encoding in ENCODINGS:
        maps = [{tuple(sorted(m.items())) for m in candidate_maps(facts, **{switch: w}, **encoding, **consts)}
                for w in (0, 1)]
        assert maps[0] == maps[1]
        obs = parse_text(facts)
        costs = {tuple(solve(obs, consts={switch: w, **encoding, **consts}).cost) for w in (0, 1)}
        assert len(costs) == 1
        counts.add(len(maps[0]))
    assert len(counts) == 1
    return counts.pop()


def online_steps(obs, **consts: int) -> list[tuple]:
    """Every online step: cost, uniqueness, candidate count, and the
    preferred map's places when it is the only optimal one."""
    abducer = IncrementalAbducer(consts)
    steps = []
    for v in obs.visits():
        result = abducer.add_visit(obs.for_visit(v))
        if result.map is None:
            steps.append((v, None))
            break
        count = abducer.count(1000)
        place_of = tuple(sorted(result.map.place_of.items())) if result.unique else None
        steps.append((v, tuple(result.cost), result.unique, count, place_of))
    return steps


def run_clingo(*args: str) -> str:
    """Run ``python -m clingo asp/ssh.lp ARGS`` as a user would; its stdout."""
    proc = subprocess.run([sys.executable, "-m", "clingo", str(ASP_DIR / "ssh.lp"), *args],
                          capture_output=True, text=True, timeout=120)
    return proc.stdout


def shown_may_be(facts: str, show: str, *args: str) -> tuple[int, str]:
    """The command line's preferred map with may_be/3 shown: the number of
    may_be atoms (facts, the same in every model) and its cost line."""
    out = run_clingo(facts, show, "--opt-mode=opt", "--warn=none", *args)
    models = [line for line in out.splitlines() if line.startswith("at_place") or "may_be(" in line]
    optimum = [line for line in out.splitlines() if line.startswith("Optimization:")]
    return (models[-1].count("may_be(") if models else 0), (optimum[-1] if optimum else "")


@functools.lru_cache(maxsize=None)
def entry_without(kind_file: str) -> str:
    """The path of an entry file like asp/ssh.lp without the ``#include`` of
    ``kind_file`` (e.g. "misperception.lp"): the encoding as it was before
    that extension, to show that switching it off changes no answer."""
    text = (ASP_DIR / "ssh.lp").read_text()
    lines = [line.replace('#include "', f'#include "{ASP_DIR}/') for line in text.splitlines()
             if kind_file not in line]
    handle = tempfile.NamedTemporaryFile("w", suffix=".lp", delete=False)
    handle.write("\n".join(lines) + "\n")
    handle.close()
    return handle.name


def switch_consts(switch: str) -> dict[str, int]:
    """An axiom switch as the tests name it (``"a5=0"``) as constants; ``""``: none."""
    if not switch:
        return {}
    name, value = switch.split("=")
    return {name: int(value)}


def assert_same_answers(result, reference) -> None:
    """Two solves of one program (``bridge.abduce.abducer.Result``) agree on
    what no search option may change: the optimal cost, uniqueness and the
    candidate count (capped or not), no map where the other has none, and the
    map itself where it is the unique optimum (among equal ones the search
    may report another)."""
    assert (result.cost, result.unique, result.candidates, result.capped) == \
        (reference.cost, reference.unique, reference.candidates, reference.capped)
    if reference.map is None:
        assert result.map is None
    elif reference.unique:
        assert result.map.key() == reference.map.key()


#: The example fact files of local-topology (LPM) visits that some map explains.
CONSISTENT_LPM_EXAMPLES = ["aces_route", "around_block", "tmaze", "two_robots"]


def assert_switch_changes_no_answer(obs, switch: dict[str, int]) -> None:
    """With misperception off and on, the constants ``switch`` change neither
    the preferred map, its cost nor the candidate count of ``obs``."""
    for consts in ({}, {"misperception": 1}):
        base = solve(obs, consts=consts, count=True)
        on = solve(obs, consts={**consts, **switch}, count=True)
        assert (on.map, on.cost, on.candidates) == (base.map, base.cost, base.candidates), consts
