"""What a forced true merge needs opened (issue 11, session 7 diagnosis).

    PYTHONPATH=. .venv/bin/python benchmarks/bench_chain.py [LOG ...] [-c NAME=V ...]

Replays a develop log online as replay does (misperception, positions,
coincident scans; more constants with -c), then, for each visit the
preferred map keeps apart from an earlier visit of its true place (the
first such pair per visit, tests/data/truth), forces the two into one place
on the same Control with every travel closed to M7 made free again and
asks, by clingo's unsat cores over the assumptions "travel T did not pass
a place" (``not mp_passed(T)``), for a minimal set of closed travels that
must pass a place for the merge to exist: "none" (it exists as online),
the travels (and where they lie, relative to the revisit: 0 the travel
into it, +1 the one out of it), or "impossible" (no opening explains it:
the stars, P1 or A6). For a possible merge, the preferred map with just
those travels open, its cost against the online map's (priority 4, places,
paths). Only on the develop logs while designing (bench_replay's HELD_OUT).
"""
from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

import clingo

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from benchmarks.bench_replay import LOGS, LOGS_DIR, TRUTH_DIR, truth_name  # noqa: E402
from bridge.abduce.abducer import IncrementalAbducer  # noqa: E402
from bridge.abduce.online import _closed, _closed_travels, add_visit_online  # noqa: E402
from bridge.replay.replay import replay_consts, segmentation_facts  # noqa: E402
from bridge.replay.truth import score_replay  # noqa: E402
from perception.carmen import read_laser  # noqa: E402
from perception.logtruth import load_truth  # noqa: E402
from perception.segment import segment_run  # noqa: E402


class Forcing:
    """The online Control after the last visit, every closed travel free, and
    the literals that close them again as assumptions."""

    def __init__(self, abducer: IncrementalAbducer, pairs: list[tuple[int, int]]) -> None:
        self.ctl = abducer.control
        rules = "".join(f"#external f({u},{t}).\n:- f({u},{t}), at_place({t},P,_), not at_place({u},P,_).\n"
                        f":- f({u},{t}), not at_place({t},_,_).\n" for u, t in pairs)
        self.ctl.add("force", [], rules)
        self.ctl.ground([("force", [])])
        atoms = self.ctl.symbolic_atoms
        self.lit = {}
        for t in _closed_travels(abducer):
            self.ctl.assign_external(_closed(t), False)
            sym = clingo.Function("mp_passed", [clingo.Number(t)])
            if sym in atoms:
                self.lit[t] = atoms[sym].literal
        self.back = {lit: t for t, lit in self.lit.items()}

    def check(self, shut) -> tuple[bool, list[int]]:
        """Whether a map exists with the travels ``shut`` closed; else a core of them."""
        self.ctl.configuration.solve.opt_mode = "ignore"
        self.ctl.configuration.solve.models = 1
        core: list[int] = []
        sat = self.ctl.solve(assumptions=[-self.lit[t] for t in shut], on_core=core.extend).satisfiable
        return bool(sat), sorted({self.back[-c] for c in core if -c in self.back})

    def minimal_opening(self) -> list[int] | None:
        """Travels to open, latest of each minimal core first, then made minimal; None: impossible."""
        shut, opened = set(self.lit), []
        while True:
            sat, core = self.check(shut)
            if sat:
                break
            keep = list(core)
            for t in core:
                if not self.check([x for x in keep if x != t])[0]:
                    keep.remove(t)
            if not keep:
                return None
            opened.append(max(keep))
            shut.discard(max(keep))
        for t in list(opened):
            if self.check(shut | {t})[0]:
                opened.remove(t)
                shut.add(t)
        return sorted(opened)

    def cost_with(self, opened: list[int]) -> list[int]:
        """The optimum's cost with only ``opened`` of the closed travels free."""
        self.ctl.configuration.solve.opt_mode = "opt"
        self.ctl.configuration.solve.models = 0
        cost: list[int] = []
        self.ctl.solve(assumptions=[-lit for t, lit in self.lit.items() if t not in opened],
                       on_model=lambda m: cost.__setitem__(slice(None), list(m.cost)))
        return cost


def kept_apart(truth_of: list, place_of: dict) -> list[tuple[int, int]]:
    """Each visit with the first earlier visit of its true place that the map puts elsewhere."""
    pairs = []
    for t, here in enumerate(truth_of):
        apart = [u for u in range(t) if here is not None and truth_of[u] == here
                 and place_of.get(u) != place_of.get(t)]
        if apart:
            pairs.append((apart[0], t))
    return pairs


def diagnose(log: str, consts: dict[str, int]) -> None:
    records = read_laser(LOGS_DIR / log)
    seg = segment_run(records)
    obs, _ = segmentation_facts(seg, records)
    abducer = IncrementalAbducer({**replay_consts(True, True), **consts})
    for v in obs.visits():
        add_visit_online(abducer, obs.for_visit(v), count=False, cap=10, out=None)
    topo, cost = abducer.last.map, list(abducer.last.cost)
    truth_of = score_replay(load_truth(TRUTH_DIR / truth_name(log)), seg, records, str(LOGS_DIR / log),
                            topo).place_of_visit
    pairs = kept_apart(truth_of, topo.place_of)
    print(f"{log.split('.')[0]}: {len(pairs)} visits kept apart from an earlier visit of their true place; "
          f"online map {topo.num_places} places, cost {cost}")
    forcing = Forcing(abducer, pairs)
    tally: dict[str, int] = {}
    for u, t in pairs:
        guard = clingo.Function("f", [clingo.Number(u), clingo.Number(t)])
        forcing.ctl.assign_external(guard, True)
        opened = forcing.minimal_opening()
        kind = "impossible" if opened is None else "none" if not opened else f"{len(opened)} opened"
        tally[kind] = tally.get(kind, 0) + 1
        more = "" if opened is None else (f" {opened} (relative {[x - t for x in opened]})" if opened else "") \
            + f", cost {forcing.cost_with(opened)} against {cost}"
        print(f"  {u}-{t}: {kind}{more}")
        forcing.ctl.assign_external(guard, False)
    print(f"  summary: {tally}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("logs", nargs="*", default=list(LOGS[:2]))
    ap.add_argument("-c", "--const", action="append", default=[], metavar="NAME=V")
    args = ap.parse_args(argv)
    consts = {k: int(v) for k, v in (c.split("=", 1) for c in args.const)}
    for log in args.logs:
        diagnose(os.path.basename(log), consts)
    return 0


if __name__ == "__main__":
    sys.exit(main())
