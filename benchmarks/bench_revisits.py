"""Why a replayed map keeps apart two visits of one true place (issue 11 diagnosis).

    PYTHONPATH=. .venv/bin/python benchmarks/bench_revisits.py [LOG ...] [--position on|off] [--force]
    PYTHONPATH=. .venv/bin/python benchmarks/bench_revisits.py [LOG ...] --why [--star NAME=V ...]
        [--settle on|off] [--drift SEED] [--free near|all] [--ablate NAME ...] [-c NAME=V ...]

For every pair of visits at one truth place (tests/data/truth) that the
preferred map puts at two places: how their perceived stars differ, read in
the log's frame (each dstate of the later visit matched to the earlier one's
pointing within 35 degrees): "same star" (every dstate matched, same laws),
"laws in class" (midline/leftwall/rightwall, deadend/none: kind M1),
"laws across classes" (a corridor read as a dead end or the reverse: M1b, or
P3 with positions), "one fragment" (one more or fewer, else the same: M2/M3),
"other"; and the distance between the two visits' positions (m) and the path
driven between them (m). Counts per category, then the pairs. With
``--force``, each visit with its first kept-apart earlier visit is forced
into one place on the online Control after the last visit (travels closed
to M7 as online): "no map", or what that costs more. Only on the develop
logs while designing (benchmarks/bench_replay.py HELD_OUT).

``--why`` (session 11): the pairs whose stars *agree* (bench_replay.same_star)
and that the map still keeps apart, each given the class of what keeps them
apart (benchmarks/why_apart.py). The log is replayed as replay does (its
constants, its online driver and end sweep; ``--star``: perception's
StarRead, ``--settle on``: the settled past); on the last online Control the
pair is forced into one place (a guarded constraint) with the settled past
released and the travels near the pair (``--free near``: into and out of
either visit; ``all``: every travel) opened to M7, and the forced optimum is
compared with the unforced one under the same freedom.
"""
from __future__ import annotations

import argparse
import math
import os
import sys
import time
from collections import defaultdict
from pathlib import Path

import clingo

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from benchmarks.bench_replay import (  # noqa: E402
    LOGS,
    LOGS_DIR,
    TRUTH_DIR,
    read_log,
    refuse_held_out,
    same_star,
    truth_name,
)
from benchmarks.star_disagreement import star_settings  # noqa: E402
from bridge.abduce.abducer import TIEBREAK_PRIORITY, IncrementalAbducer  # noqa: E402
from bridge.abduce.online import _closed, _closed_travels, abduce_online, add_visit_online  # noqa: E402
from bridge.abduce.program import load_program, make_control  # noqa: E402
from bridge.abduce.settle import Settle  # noqa: E402
from bridge.facts.rotations import a1_rotations, star_triples  # noqa: E402
from bridge.replay import replay as replay_module  # noqa: E402
from bridge.replay.replay import replay_consts, segmentation_facts  # noqa: E402
from bridge.replay.truth import score_replay, visit_record  # noqa: E402
from perception.angles import angle_diff, wrap_angle  # noqa: E402
from perception.carmen import read_laser  # noqa: E402
from perception.logtruth import load_truth  # noqa: E402
from perception.segment import segment_run  # noqa: E402
from perception.star import TRAVELABLE  # noqa: E402

MATCH_DEG = 35.0

#: Whether --why's replay ends with the star sweep (--sweep-agreeing; default: as replay).
REPLAY_SWEEP = {"on": replay_module.SWEEP_AGREEING}


def compare(a, b) -> str:
    """How star b differs from star a, dstates matched by heading in the log's frame."""
    used: set[int] = set()
    in_class = across = unmatched = 0
    for d in a.dstates:
        j = min(range(len(b.dstates)), key=lambda k: angle_diff(d.heading_rad, b.dstates[k].heading_rad))
        if angle_diff(d.heading_rad, b.dstates[j].heading_rad) > math.radians(MATCH_DEG) or j in used:
            unmatched += 1
            continue
        used.add(j)
        law = b.dstates[j].law
        if law != d.law:
            same_class = (law in TRAVELABLE) == (d.law in TRAVELABLE)
            in_class += same_class
            across += not same_class
    unmatched += len(b.dstates) - len(used)
    if unmatched == 0:
        return "same star" if in_class + across == 0 else "laws across classes" if across else "laws in class"
    if unmatched == 2 and in_class + across == 0 and abs(len(a.dstates) - len(b.dstates)) == 2:
        return "one fragment"
    return "other"


def online(records, position: bool):
    """Replay's segmentation and its online abducer after the last visit."""
    seg = segment_run(records)
    obs, _ = segmentation_facts(seg, records)
    abducer = IncrementalAbducer({"misperception": 1, "position": int(position), "pos_coincide": int(position)})
    for v in obs.visits():
        add_visit_online(abducer, obs.for_visit(v), count=False, cap=10, out=None)
    return seg, abducer


def forced(abducer, t: int, u: int) -> str:
    """What putting visits t and u at one place costs on the online Control."""
    rules = f"same_{t}_{u} :- at_place({t},P,_), at_place({u},P,_).\n:- not same_{t}_{u}."
    result = abducer.preferred_if(f"force_{t}_{u}", rules)
    if result.map is None:
        return "no map"
    return "+" + "/".join(str(a - b) for a, b in zip(result.cost, abducer.last.cost))


def diagnose(log: str, position: bool, force: bool) -> None:
    path = LOGS_DIR / log
    records = read_laser(path)
    truth = load_truth(TRUTH_DIR / truth_name(log))
    seg, abducer = online(records, position)
    topo = abducer.last.map
    truth_of = score_replay(truth, seg, records, str(path), topo).place_of_visit
    at = [records[visit_record(seg, records, v)] for v in range(len(seg.visits))]
    walked = [0.0]
    for r0, r1 in zip(records, records[1:]):
        walked.append(walked[-1] + math.hypot(r1.pose.x - r0.pose.x, r1.pose.y - r0.pose.y))
    index = {id(r): i for i, r in enumerate(records)}
    apart: dict[str, list[str]] = defaultdict(list)
    outcomes: dict[str, int] = defaultdict(int)
    pairs = 0
    for t in range(len(seg.visits)):
        first = True
        for u in range(t):
            if truth_of[t] is None or truth_of[t] != truth_of[u]:
                continue
            pairs += 1
            if topo.place_of.get(t) == topo.place_of.get(u):
                continue
            d = math.hypot(at[t].pose.x - at[u].pose.x, at[t].pose.y - at[u].pose.y)
            s = walked[index[id(at[t])]] - walked[index[id(at[u])]]
            note = ""
            if force and first:
                note = ", forced: " + forced(abducer, t, u)
                outcomes["no map" if note.endswith("no map") else "a map"] += 1
            first = False
            apart[compare(seg.visits[u].star, seg.visits[t].star)].append(f"{u}-{t} ({d:.1f} m, {s:.0f} m{note})")
    kept = sum(len(v) for v in apart.values())
    print(f"{log.split('.')[0]}: {pairs} pairs of visits at one true place, {kept} kept apart "
          f"(position {'on' if position else 'off'})"
          + (f"; forced: {dict(outcomes)} (cost increase per priority, highest first)" if force else ""))
    for kind, items in sorted(apart.items(), key=lambda kv: -len(kv[1])):
        print(f"  {len(items):3d} {kind}: " + ", ".join(items))


def a1_turn(a, b, tol_deg: float = 30.0) -> int | None:
    """Of the rotations R under which star b is star a as A1 reads them (asp/local.lp:
    b's dstate I is a's (I+R) mod K, laws in one class (M1 misreads the rest), reverse
    pairs kept, radial angles within tol_deg), the least turn (degrees: the largest
    heading difference of a dstate and its image); None when there is none."""
    k = len(a.dstates)
    turns = [max(angle_diff(b.dstates[i].heading_rad, a.dstates[(i + r) % k].heading_rad) for i in range(k))
             for r in a1_rotations(star_triples(b), star_triples(a), same_law=_same_class,
                                   turn=lambda x, y: angle_diff(wrap_angle(x), wrap_angle(y)),
                                   tol=math.radians(tol_deg))]
    return math.degrees(min(turns)) if turns else None


def _same_class(x: str, y: str) -> bool:
    """Two laws in one class: both travelable or both not (M1 misreads within one)."""
    return (x in TRAVELABLE) == (y in TRAVELABLE)


def a7_tolerance(travels: int, tol_deg: float = 30.0, drift_deg: float = 10.0) -> float:
    """A7's heading tolerance (degrees) between visits this many travels apart in one
    trace (asp/metrical.lp, head_tol + head_drift * sqrt(N), the encoding's defaults)."""
    return tol_deg + drift_deg * math.sqrt(travels)


def replayed(records, config, settle: bool, consts: dict[str, int]):
    """Replay's segmentation, facts and online abducer after the last visit and
    the end sweep (replay's constants and driver, bridge.abduce.online.abduce_online)."""
    seg = segment_run(records, config)
    obs, _ = segmentation_facts(seg, records)
    run = abduce_online([obs.for_visit(v) for v in obs.visits()], count=False, cap=10, out=None,
                        consts={**replay_consts(True, True), **consts}, settle=Settle() if settle else None,
                        agreeing=REPLAY_SWEEP["on"])
    return seg, obs, run.abducer, run.result


def optimum(abducer: IncrementalAbducer, guard: clingo.Symbol | None, held: bool):
    """(cost above P7's tie-break, misperceived items) of the optimum on the
    abducer's Control, with ``guard`` (a forcing part's external) on; the
    settled past held when ``held``. (None, ()) when no map exists."""
    ctl = abducer.control
    if guard is not None:
        ctl.assign_external(guard, True)
    ctl.configuration.solve.opt_mode = "opt"
    ctl.configuration.solve.models = 0
    best: list = []

    def keep(model) -> None:
        best[:] = [tuple(c for c, p in zip(model.cost, model.priority) if p > TIEBREAK_PRIORITY),
                   model.symbols(shown=True)]
    with ctl.solve(async_=True, on_model=keep,
                   assumptions=list(abducer.assumptions) if held else []) as handle:
        proven = handle.wait(SOLVE_S)
        handle.cancel()
    if guard is not None:
        ctl.assign_external(guard, False)
    if not best:
        return (None, ()) if proven else (("timeout",), ())
    return best[0] + (() if proven else ("unproven",)), abducer._decoder.decode(best[1]).misperceived


#: Seconds a forced or unforced optimum may take (--why); past it the best map
#: found is used, its cost marked "unproven" (or "timeout" with none).
SOLVE_S = 60.0


def merge_rules(pairs: list[tuple[int, int]], guard: str = "") -> str:
    """Constraints putting each pair (u, t) of visits at one place (each a place)."""
    g = f"{guard}, " if guard else ""
    return "".join(f":- {g}at_place({t},P,_), not at_place({u},P,_).\n:- {g}not at_place({t},_,_).\n"
                   f":- {g}not at_place({u},_,_).\n" for u, t in pairs)


def force_part(abducer: IncrementalAbducer, u: int, t: int,
               more: list[tuple[int, int]] = ()) -> clingo.Symbol:
    """Ground a guarded constraint putting visits u and t (and the pairs ``more``) at
    one place; its external."""
    name = f"why_{u}_{t}" + "".join(f"_{a}_{b}" for a, b in more)
    abducer.control.add(name, [], f"#external {name}.\n" + merge_rules([(u, t), *more], name))
    abducer.control.ground([(name, [])])
    return clingo.Function(name)


def chain_pairs(truth_of: list, u: int, t: int) -> list[tuple[int, int]]:
    """The neighbours of revisit t (t-1, t+1), each with the first other visit of its
    true place (earlier first), for forcing the chain with the pair (u, t)."""
    out = []
    for n in (t - 1, t + 1):
        if n < 0 or n >= len(truth_of) or truth_of[n] is None or n in (u, t):
            continue
        mates = [m for m in range(len(truth_of)) if m != n and truth_of[m] == truth_of[n] and m not in (u, t)]
        if mates:
            out.append((min(mates[0], n), max(mates[0], n)))
    return out


def chain_verdict(abducer, obs, truth_of: list, u: int, t: int, unforced, free: str) -> str:
    """The pair forced with its chain (chain_pairs): its cost against the unforced
    optimum, or the first single-shot ablation that allows it."""
    more = chain_pairs(truth_of, u, t)
    if not more:
        return "no neighbour with a true mate"
    near = opened(abducer, None if free == "all" else sorted({x for p in [(u, t), *more] for v in p for x in (v, v + 1)}))
    forced = optimum(abducer, force_part(abducer, u, t, more), False)
    reclose(abducer, near)
    if forced[0] is None:
        for name, off in ABLATIONS:
            if single_shot_sat(obs, {**abducer.consts, **off}, [(u, t), *more]):
                return f"chain {more}: impossible, allowed with {name} off"
        return f"chain {more}: impossible under every single ablation"
    return f"chain {more}: forced {forced[0]} against {unforced[0]}, forced only: {item_list(set(forced[1]) - set(unforced[1]))}"


def item_kinds(items) -> str:
    """Misperceived items as kind counts: ``passed 2, unseen 1``."""
    counts: dict[str, int] = defaultdict(int)
    for m in items:
        counts[m.kind] += 1
    return ", ".join(f"{k} {n}" for k, n in sorted(counts.items())) or "none"


def item_list(items) -> str:
    """Misperceived items one by one: ``passed@43 unseen(1)@12``."""
    return " ".join(f"{m.kind}{'' if m.dstate is None else f'({m.dstate})'}@{m.visit}" for m in sorted(items)) or "-"


def opened(abducer: IncrementalAbducer, visits: list[int] | None) -> list[int]:
    """Open the closed travels into ``visits`` (None: every one) to M7; the ones opened."""
    closed = set(_closed_travels(abducer))
    chosen = sorted(closed if visits is None else closed & set(visits))
    for t in chosen:
        abducer.control.assign_external(_closed(t), False)
    return chosen


def reclose(abducer: IncrementalAbducer, travels: list[int]) -> None:
    for t in travels:
        abducer.control.assign_external(_closed(t), True)


#: Single-shot ablations tried on a forced merge no map explains online: the
#: first (in this order) under which some map has the merge names what forbids it.
ABLATIONS = (("every travel open", {}), ("A6 lengths", {"a6": 0}), ("A7 headings", {"a7": 0}),
             ("P1-P3 positions", {"position": 0, "pos_coincide": 0}), ("A1 stars", {"a1": 0}),
             ("A3 reverses", {"a3": 0}), ("A2 determinism", {"a2": 0}))


def single_shot_sat(obs, consts: dict[str, int], pairs: list[tuple[int, int]]) -> bool:
    """Whether a map with each pair of visits at one place exists single-shot (every
    travel open to M7, nothing settled), under ``consts``."""
    ctl = make_control(consts)
    load_program(ctl, online=False)
    ctl.add("base", [], obs.to_text() + merge_rules(pairs))
    ctl.ground([("base", [])])
    ctl.configuration.solve.opt_mode = "ignore"
    ctl.configuration.solve.models = 1
    return bool(ctl.solve().satisfiable)


#: What a forced merge breaks when an axiom is off: the instances of its
#: constraint the map violates (atoms shown), minimised above every other level.
VIOLATIONS = {
    "A7 headings": "w7(T,U,I,C,N) :- step(T), same_trace(T,U,N), k(T,K), k(U,K), D = 0..K-1, hd(T,I,A), "
                   "hd(U,(I+D)\\K,B), C = 180 - |(|A-B|) - 180|, C > head_tol, "
                   "(C-head_tol)*(C-head_tol) > head_drift*head_drift*N, at_place(T,P,R), at_place(U,P,S), "
                   "D = (R-S+K)\\K, not mp_star(T), not mp_star(U).\n"
                   "w7(T,U) :- w7(T,U,_,_,_).\n#minimize { 1@10,T,U : w7(T,U) }.\n#show w7/5.\n",
    "A6 lengths": "w6(T,U,L,M) :- length_clash(T,U), src(T,X,P,D), src(U,Y,P,D), map_len(T,L), map_len(U,M).\n"
                  "#minimize { 1@10,T,U : w6(T,U,_,_) }.\n#show w6/4.\n",
}


def violated(obs, consts: dict[str, int], u: int, t: int, name: str, seconds: float = 30.0) -> list[str]:
    """With the axiom ``name`` off, the fewest instances of it a map merging u and t
    breaks (best found in ``seconds``), as atoms."""
    ctl = make_control({**consts, **dict(ABLATIONS)[name]})
    load_program(ctl, online=False)
    ctl.add("base", [], obs.to_text() + merge_rules([(u, t)]) + VIOLATIONS[name])
    ctl.ground([("base", [])])
    best: list[str] = []
    with ctl.solve(async_=True, on_model=lambda m: best.__setitem__(
            slice(None), sorted(str(x) for x in m.symbols(shown=True) if x.name in ("w6", "w7")))) as handle:
        handle.wait(seconds)
        handle.cancel()
    return best


def what_forbids(obs, consts: dict[str, int], u: int, t: int) -> str:
    """The first ablation (ABLATIONS) under which the merge of u and t has a map."""
    for name, off in ABLATIONS:
        if single_shot_sat(obs, {**consts, **off}, [(u, t)]):
            return name
    return "none of them alone"


def why_class(forced, free, held, online_cost) -> str:
    """A kept-apart pair's class from the costs: forced and unforced optimum with
    the past and the near travels free, the forced one with the settled past held,
    and the online map's."""
    if forced[0] is None:
        return "impossible"
    if any(not isinstance(c, int) for c in forced[0] + (free[0] or ()) + (held[0] or ())):
        return f"undecided in {SOLVE_S:.0f} s"
    if forced[0] < online_cost:
        return "past held" if held[0] is None or held[0] > forced[0] else "closed travels"
    if forced[0] == free[0] or forced[0] == online_cost:
        return "tie"
    level = next(i for i, (a, b) in enumerate(zip(forced[0], free[0])) if a != b)
    return ("preference: misperception", "preference: places", "preference: paths")[min(level, 2)]


def why(log: str, drift: int | None, config, settle: bool, free: str, consts: dict[str, int],
        chain: bool = False) -> dict[str, int]:
    """Every agreeing pair the replayed map keeps apart, with its class (stderr: one line a pair)."""
    records, truth = read_log(log, drift)
    start = time.perf_counter()
    seg, obs, abducer, result = replayed(records, config, settle, consts)
    print(f"  {log}: replayed in {time.perf_counter() - start:.0f} s", file=sys.stderr, flush=True)
    topo, online_cost = result.map, tuple(c for c, p in zip(result.cost, result.priority) if p > TIEBREAK_PRIORITY)
    truth_of = score_replay(truth, seg, records, str(LOGS_DIR / log), topo).place_of_visit
    tied = {t.to_visit for t in obs.travels}
    classes: dict[str, int] = defaultdict(int)
    agree = 0
    for u in range(len(seg.visits)):
        for t in range(u + 1, len(seg.visits)):
            if truth_of[u] is None or truth_of[u] != truth_of[t]:
                continue
            if not same_star(seg.visits[u].star, seg.visits[t].star):
                continue
            agree += 1
            if topo.place_of.get(u) == topo.place_of.get(t):
                continue
            turn = a1_turn(seg.visits[u].star, seg.visits[t].star)
            if turn is None or turn > a7_tolerance(t - u):
                cls = "A1: radial angles differ" if turn is None else "A7: A1's rotations turned"
                classes[cls] += 1
                print(f"  {log.split('.')[0]} T{truth_of[u]} {u}-{t}: {cls}"
                      + ("" if turn is None else f" ({turn:.0f} deg, A7 allows {a7_tolerance(t - u):.0f})"),
                      file=sys.stderr, flush=True)
                continue
            guard = force_part(abducer, u, t)
            near = opened(abducer, None if free == "all" else [u, u + 1, t, t + 1])
            unforced, forced = optimum(abducer, None, False), optimum(abducer, guard, False)
            held = optimum(abducer, guard, True) if abducer.assumptions else forced
            reclose(abducer, near)
            cls = why_class(forced, unforced, held, online_cost)
            broken: list[str] = []
            if cls == "impossible":
                cls = f"impossible: {what_forbids(obs, abducer.consts, u, t)}"
                if cls[12:] in VIOLATIONS:
                    broken = ["breaks " + " ".join(violated(obs, abducer.consts, u, t, cls[12:]))]
            if chain and cls.startswith("preference"):
                broken.append(chain_verdict(abducer, obs, truth_of, u, t, unforced, free))
            classes[cls] += 1
            untied = [v for v in (u, u + 1, t, t + 1) if v < len(seg.visits) and v not in tied]
            print(f"  {log.split('.')[0]} T{truth_of[u]} {u}-{t}: {cls}; online {online_cost}, free {unforced[0]}, "
                  f"forced {forced[0]}, held {held[0]}; items forced: {item_kinds(forced[1])}; free: "
                  f"{item_kinds(unforced[1])}; forced only: {item_list(set(forced[1]) - set(unforced[1]))}; "
                  f"free only: {item_list(set(unforced[1]) - set(forced[1]))}; opened {near}" + (f"; untied into {untied}" if untied else "") + "".join(f"; {b}" for b in broken),
                  file=sys.stderr, flush=True)
    classes["agreeing pairs"] = agree
    classes["places"] = topo.num_places
    return dict(classes)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("logs", nargs="*", default=list(LOGS[:2]))
    ap.add_argument("--position", choices=["on", "off"], default="on")
    ap.add_argument("--force", action="store_true", help="force each visit's first kept-apart pair into one place")
    ap.add_argument("--why", action="store_true", help="the agreeing pairs kept apart, each with its class")
    ap.add_argument("--star", action="append", default=[], metavar="NAME=V", help="a StarRead setting (--why)")
    ap.add_argument("--settle", choices=["on", "off"], default="off", help="the settled past (--why)")
    ap.add_argument("--drift", type=int, metavar="SEED", help="the log with seeded drift (--why)")
    ap.add_argument("--free", choices=["near", "all"], default="near", help="travels opened to M7 (--why)")
    ap.add_argument("-c", "--const", action="append", default=[], metavar="NAME=V", help="a constant (--why)")
    ap.add_argument("--chain", action="store_true",
                    help="(--why) a pair the preference keeps apart is forced again with the revisit's neighbours "
                         "each at the place of another visit of its true place")
    ap.add_argument("--sweep-agreeing", choices=["on", "off"], default="on" if replay_module.SWEEP_AGREEING else "off",
                    help="(--why) the end sweep over pairs whose stars agree as read (bridge.abduce.agreeing), as replay")
    args = ap.parse_args(argv)
    REPLAY_SWEEP["on"] = args.sweep_agreeing == "on"
    if refuse_held_out("bench_revisits", args.logs):
        return 2
    consts = {k: int(v) for k, v in (c.split("=", 1) for c in args.const)}
    for log in args.logs:
        if args.why:
            got = why(os.path.basename(log), args.drift, star_settings(args.star), args.settle == "on",
                      args.free, consts, args.chain)
            print(f"{os.path.basename(log).split('.')[0]}"
                  + ("" if args.drift is None else f" + drift {args.drift}") + f": {got}", flush=True)
        else:
            diagnose(os.path.basename(log), args.position == "on", args.force)
    return 0


if __name__ == "__main__":
    sys.exit(main())
