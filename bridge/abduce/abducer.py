"""The map abducer: the SSH axioms of ``asp/`` solved by clingo, single-shot or online
(the program is loaded by :mod:`bridge.abduce.program`).

The encoding writes every per-visit rule with the body literal ``step(T)``
(see ``asp/ssh.lp``). For online use this module parses the same files with
clingo's AST and moves those rules into a ``#program step(t)`` part, with
``step(T)`` replaced by ``T = t``: one :class:`clingo.Control` then grounds a
single new visit per call and never an earlier one (Gebser et al.'s
multi-shot solving). The single-shot :func:`solve` grounds the very same
parts at once, so both give the same candidate maps by construction.

Answers come back as :class:`TopoMap` objects: the place of every visit, its
rotation, the segments and the paths in order (SPEC sections 2 and 4).

>>> from bridge.facts.schema import parse_file
>>> from bridge.abduce.program import ASP_DIR
>>> result = solve(parse_file(str(ASP_DIR / "examples" / "tmaze.lp")), count=True)
>>> (result.map.num_places, result.map.num_paths, result.map.num_segments)
(4, 2, 3)
>>> result.unique, result.candidates
(True, 1)
"""
from __future__ import annotations

import dataclasses

import clingo

from bridge.abduce.program import DEFAULT_CAP, SHOW, load_program, make_control
from bridge.abduce.search import search_for
from bridge.abduce.stepbound import StepBound, solve_bounded
from bridge.abduce.topomap import Decoder, Result, TopoMap
from bridge.facts.schema import Observations

#: The priority of P7's tie-break in asp/position.lp (below every other level).
TIEBREAK_PRIORITY = -1


#: The atoms of the encoding's choices (causal.lp, misperception.lp): a
#: model's true ones fix the map and its explanation (``Result.chosen``,
#: what bridge.abduce.settle holds fixed for visits it settles).
CHOICE_NAMES = frozenset({"at_place", "mp_choice", "mp_depart", "mp_arrive", "mp_passed"})

Assumptions = list[tuple[clingo.Symbol, bool]]


def solve_preferred(ctl: clingo.Control, decoder: Decoder, assumptions: Assumptions = ()) -> Result:
    """Optimal models: the preferred map and whether it is unique. With P7's
    tie-break on, uniqueness is judged on the levels above it
    (:func:`_tied_above`): the tie-break picks the map, it does not make it
    the only one. ``assumptions``: literals every model must agree with
    (the settled past online, bridge.abduce.settle). A search the Control's
    conflict limit stopped first is said by the result (:func:`_limited`)."""
    ctl.configuration.solve.opt_mode = "optN"
    ctl.configuration.solve.models = 0
    optimal: list[TopoMap] = []
    cost: tuple[int, ...] = ()
    priority: tuple[int, ...] = ()
    chosen: frozenset[clingo.Symbol] = frozenset()
    best = None                    # the latest model not proven optimal: (shown, cost, priority)
    with ctl.solve(yield_=True, assumptions=list(assumptions)) as handle:
        for model in handle:
            if model.optimality_proven:
                shown = model.symbols(shown=True)
                optimal.append(decoder.decode(shown))
                cost, priority = tuple(model.cost), tuple(model.priority)
                chosen = chosen or frozenset(s for s in shown if s.name in CHOICE_NAMES)
                if len(optimal) >= 2:
                    break
            else:
                best = (model.symbols(shown=True), tuple(model.cost), tuple(model.priority))
        else:
            if not handle.get().exhausted:
                return _limited(decoder, optimal, best, cost, priority, chosen)
    if not optimal:
        return Result(map=None)
    if TIEBREAK_PRIORITY in priority:
        tied, finished = _tied_above(ctl, decoder, optimal[0], cost, priority, assumptions)
        if not finished:
            return _limited(decoder, optimal, best, cost, priority, chosen)
        optimal = optimal[:1] + tied
    return Result(map=optimal[0], unique=len(optimal) == 1, optimal=optimal, cost=cost,
                  priority=priority, chosen=chosen)


def _limited(decoder: Decoder, optimal: list[TopoMap], best, cost: tuple[int, ...],
             priority: tuple[int, ...], chosen: frozenset) -> Result:
    """A solve the conflict limit stopped: the map proven optimal (uniqueness unknown), else
    the best model found so far (not proven preferred), else none; never unique, ``limited``."""
    if optimal or best is None:
        return Result(map=optimal[0] if optimal else None, optimal=optimal[:1], cost=cost,
                      priority=priority, chosen=chosen, limited=True)
    shown, cost, priority = best
    return Result(map=decoder.decode(shown), optimal=[], cost=cost, priority=priority,
                  chosen=frozenset(s for s in shown if s.name in CHOICE_NAMES), limited=True)


def _tied_above(ctl: clingo.Control, decoder: Decoder, preferred: TopoMap,
                cost: tuple[int, ...], priority: tuple[int, ...],
                assumptions: Assumptions = ()) -> tuple[list[TopoMap], bool]:
    """A second model with ``preferred``'s costs at every level above P7's
    tie-break (opt-mode enum bounded by them: the lower level is left free),
    as a map, or none: what the preference alone cannot tell apart, counted
    in models as without the tie-break; and False when the conflict limit stopped it first."""
    above = [str(c) for c, p in zip(cost, priority) if p > TIEBREAK_PRIORITY]
    ctl.configuration.solve.opt_mode = "enum," + ",".join(above) if above else "ignore"
    ctl.configuration.solve.models = 2
    with ctl.solve(yield_=True, assumptions=list(assumptions)) as handle:
        found = [decoder.decode(model.symbols(shown=True)) for model in handle]
        finished = len(found) >= 2 or handle.get().exhausted
    if len(found) < 2:
        return [], finished
    return [found[1] if found[0] == preferred else found[0]], True


#: The priority of misperceptions in asp/misperception.lp (above everything).
MISPERCEPTION_PRIORITY = 4


def misperception_bound(result: Result | None) -> int | None:
    """The misperception cost of the preferred map, when misperception is on
    (its level is the first, as the highest priority), else None."""
    if result is None or MISPERCEPTION_PRIORITY not in result.priority:
        return None
    return result.cost[result.priority.index(MISPERCEPTION_PRIORITY)]


def count_models(ctl: clingo.Control, cap: int, bound: int | None = None,
                 assumptions: Assumptions = ()) -> tuple[int, bool]:
    """Every consistent candidate map (opt-mode ignore), up to ``cap``. With
    misperception on, ``bound`` is the preferred map's misperception cost:
    then the candidates are the maps that explain the facts with no more
    misperceptions than that (on facts some map explains as read, exactly
    the SPEC's candidate maps). A count the conflict limit stopped is capped."""
    ctl.configuration.solve.opt_mode = "ignore" if bound is None else f"enum,{bound}"
    ctl.configuration.solve.models = cap + 1
    n = 0
    with ctl.solve(yield_=True, assumptions=list(assumptions)) as handle:
        for _ in handle:
            n += 1
            if n > cap:
                return cap, True
        return n, not handle.get().exhausted     # stopped by the conflict limit: a lower bound


def solve(obs: Observations, *, count: bool = False, cap: int = DEFAULT_CAP,
          consts: dict[str, int] | None = None, threads: int = 1,
          search: tuple[str, ...] | None = None) -> Result:
    """Single-shot: ground all visits at once, find the preferred map, and
    count the candidate maps when ``count``. ``threads`` > 1 solves with
    clasp's threads in a portfolio (:func:`make_control`: the same costs,
    uniqueness and count; among equally good maps not deterministic).
    ``search``: clasp's options of one thread (None: :func:`search_for` the constants)."""
    search = search_for(consts) if search is None else search
    ctl = make_control(consts, search if threads == 1 else (), threads=threads)
    load_program(ctl, online=False, extra=SHOW)
    ctl.add("base", [], obs.to_text())
    ctl.ground([("base", [])])
    decoder = Decoder()
    decoder.add(obs)
    result = solve_preferred(ctl, decoder)
    if count and result.map is not None:
        result.candidates, result.capped = count_models(ctl, cap, misperception_bound(result))
    elif count:
        result.candidates = 0
    return result


#: The grounder's domains are cleaned (``Control.cleanup``: atoms the solver
#: has decided become facts or go) once the ground program has grown by this
#: fraction since the last cleanup, not before every ground call (clingo's
#: default): a cleanup walks every atom, so one per step made each step
#: grow with the whole run (a corridor driven back and forth, issue 12).
CLEANUP_GROWTH = 0.1
#: Online steps first asked at the previous optimum as a bound (bridge.abduce.stepbound).
STEP_BOUND = False


class IncrementalAbducer:
    """Online abduction: add one visit (with the travel arriving at it) at a
    time and get the preferred map after each, on one clingo.Control that
    grounds only the new visit's ``step(t)`` part.

    ``ground_log`` records every ground call (part names and arguments), so a
    test can check that no part is ever ground twice. The one exception is
    :meth:`cut` (a kidnapping), which rebuilds the Control once.

    ``conflicts`` (None: no limit): each solve and count stops after that many conflicts
    (clasp's solve-limit, deterministic): a ``limited`` Result; :attr:`most_conflicts`.
    """

    def __init__(self, consts: dict[str, int] | None = None, threads: int = 1,
                 search: tuple[str, ...] | None = None, conflicts: int | None = None,
                 step_bound: bool | None = None) -> None:
        search = search_for(consts) if search is None else search
        self._consts = consts
        self._threads = threads   # > 1: clasp's portfolio (make_control), opt-in
        self._search = search     # clasp options of one thread (ignored with threads > 1)
        self._conflicts = conflicts
        self._history: list[Observations] = []
        # A5 as a walk from each step's segment and A2 by pairs of
        # observations: the chain labels and node bits of the single-shot
        # encoding change with every segment (topology.lp, causal.lp).
        self._ctl = make_control({**(consts or {}), "a5_walk": 1, "a2_pairs": 1},
                                 extra_args=search if threads == 1 else (), threads=threads)
        self._ctl.enable_cleanup = False
        if conflicts is not None:   # every solve and count stops after this many conflicts
            if not 0 <= conflicts < 2**32:
                raise ValueError(f"conflicts: a solve limit from 0 to 2**32 - 1, got {conflicts}")
            self._ctl.configuration.solve.solve_limit = str(conflicts)
        self._cleaned_at = 0   # ground atoms at the last cleanup
        self._bound = StepBound(on=STEP_BOUND if step_bound is None else step_bound)
        if self._bound.on:   # it reads each step's minimize weights
            self._ctl.register_observer(self._bound)
        load_program(self._ctl, online=True, extra=SHOW)
        self._decoder = Decoder()
        self.ground_log: list[list[tuple[str, tuple[int, ...]]]] = []
        self._ground([("base", [])])
        self.visits: list[int] = []
        self.cuts: set[int] = set()
        self.dropped: set[tuple[int, int]] = set()   # looks_different pairs dropped by repair
        self.laws_open: set[int] = set()   # visits named mp_open (M1o, misperception.lp)
        self.externals: dict[clingo.Symbol, bool] = {}  # values set by assign, kept on rebuilds
        self.last: Result | None = None
        #: Literals every later solve and count must agree with (online: the
        #: settled past, bridge.abduce.settle); [] = none.
        self.assumptions: Assumptions = []
        self.most_conflicts = 0   # the most conflicts of one solve (kept only with a limit)

    @property
    def consts(self) -> dict[str, int]:
        """The constants this abducer was made with (beyond the defaults)."""
        return dict(self._consts or {})

    def assign(self, atom: clingo.Symbol, value: bool) -> None:
        """Set an external atom of the encoding (misperception.lp's
        ``mp_closed/1``) for every later solve; an atom not ground is ignored."""
        self.externals[atom] = value
        self._ctl.assign_external(atom, value)
        self._bound.invalidate()

    def _ground(self, parts: list[tuple[str, list[clingo.Symbol]]]) -> None:
        self.ground_log.append([(name, tuple(a.number for a in args)) for name, args in parts])
        atoms = len(self._ctl.symbolic_atoms)
        if atoms > self._cleaned_at * (1 + CLEANUP_GROWTH):
            self._ctl.cleanup()
            self._cleaned_at = len(self._ctl.symbolic_atoms)
        self._ctl.ground(parts)

    def add_visit(self, obs: Observations, *, solve: bool = True) -> Result | None:
        """Ground visit ``v`` (the only visit with dstates in ``obs``) and solve."""
        visits = obs.visits()
        if len(visits) != 1:
            raise ValueError(f"add_visit takes the facts of exactly one visit, got visits {visits}")
        v = visits[0]
        if self.visits and v <= self.visits[-1]:
            raise ValueError(f"visit {v} added after visit {self.visits[-1]}: visits come in order")
        obs = self._kept(obs) if self.cuts or self.dropped else obs
        self._history.append(obs)
        self._decoder.add(obs)
        part = f"obs_{v}"
        self._ctl.add(part, [], obs.to_text() + (f"mp_open({v}).\n" if v in self.laws_open else ""))
        self._ground([(part, []), ("step", [clingo.Number(v)])])
        self.visits.append(v)
        if not solve:
            return None
        return self.preferred()

    def cut(self, visit: int) -> Result:
        """Drop the travel arriving at ``visit``: the visit starts a new trace
        (the robot was kidnapped). The trace structure is part of every
        ground step after it, so this is the one operation that rebuilds the
        Control: it replays the visits so far, once, without that travel."""
        if visit not in self.visits:
            raise ValueError(f"visit {visit} has not been added")
        self.cuts.add(visit)
        return self._rebuild("rebuilt after cut", visit)

    def open_laws(self, visits: set[int]) -> Result:
        """Name exactly ``visits`` ``mp_open``: their control laws may be
        judged misread (misperception.lp, kind M1o; ``mp_laws=1`` is set
        from the first such call on).
        The facts are ground with each visit's step, so, as :meth:`cut`,
        this rebuilds the Control once (nothing when the set is unchanged)."""
        if set(visits) == self.laws_open:
            return self.last if self.last is not None else self.preferred()
        if visits and not self.consts.get("mp_laws"):
            self._consts = {**self.consts, "mp_laws": 1}   # from now on (main's program before)
        self.laws_open = set(visits)
        return self._rebuild("rebuilt with open laws", self.visits[-1])

    def repair_appearance(self) -> Result:
        """When hard appearance (A9) leaves no map: drop the fewest
        ``looks_different`` facts that make a map possible, and re-solve.

        The camera is a fallible sensor. The visits so far are solved once
        more with ``appearance=3`` (fewest one-place pairs that look
        different first, then the SPEC's policy); the pairs its preferred
        map puts at one place are dropped for good (:attr:`dropped`) and the
        Control is rebuilt once, as :meth:`cut` does. When even that mode
        finds no map, the travels or stars themselves contradict each other
        and nothing is dropped. Returns the new preferred result."""
        if not self.visits:
            raise ValueError("no visit has been added")
        everything = Observations()
        for obs in self._history:
            everything.extend(obs)
        repair = solve(everything, consts={**(self._consts or {}), "appearance": 3})
        if repair.map is None:
            return self.last if self.last is not None else repair
        place = repair.map.place_of
        clashes = {(min(f), max(f)) for f in everything.looks_different if place[f[0]] == place[f[1]]}
        if not clashes:
            return self.last if self.last is not None else repair
        self.dropped |= clashes
        return self._rebuild("rebuilt without looks_different", self.visits[-1])

    def _rebuild(self, why: str, visit: int) -> Result:
        history = [self._kept(o) for o in self._history]
        fresh = IncrementalAbducer(self._consts, self._threads, self._search, self._conflicts,
                                   self._bound.on)
        fresh.cuts = set(self.cuts)
        fresh.dropped = set(self.dropped)
        fresh.laws_open = set(self.laws_open)
        fresh.most_conflicts = self.most_conflicts
        for obs in history:
            fresh.add_visit(obs, solve=False)
        for atom, value in self.externals.items():
            fresh.assign(atom, value)
        self.__dict__.update(fresh.__dict__)
        self.ground_log.append([(why, (visit,))])
        self.last = solve_preferred(self._ctl, self._decoder)
        return self.last

    def _kept(self, obs: Observations) -> Observations:
        """``obs`` without the travels into cut visits and the dropped
        looks_different facts."""
        keep = [t for t in obs.travels if t.to_visit not in self.cuts]
        sources = {t.visit for t in keep}
        return dataclasses.replace(obs.without_different(self.dropped), travels=keep,
                                   lengths=[x for x in obs.lengths if x.visit in sources])

    def choice_atoms(self) -> list[clingo.Symbol]:
        """Every ground atom of the encoding's choices (:data:`CHOICE_NAMES`)
        so far, in clingo's order (what bridge.abduce.settle fixes)."""
        atoms = self._ctl.symbolic_atoms
        return [atom.symbol for name, arity, positive in atoms.signatures
                if positive and name in CHOICE_NAMES for atom in atoms.by_signature(name, arity)]

    def set_opt_strategy(self, strategy: str) -> None:
        """clasp's optimisation strategy for the next solves ("bb", "usc", ...)."""
        self._ctl.configuration.solver.opt_strategy = strategy

    @property
    def control(self) -> clingo.Control:
        """The clingo Control itself, for diagnostics that add rules or read statistics."""
        return self._ctl

    @property
    def search(self) -> tuple[str, ...]:
        """clasp's options of the one thread it solves with (bridge.abduce.search)."""
        return self._search

    @property
    def conflict_limit(self) -> int | None:
        """The conflicts one solve may take (None: no limit)."""
        return self._conflicts

    def preferred(self) -> Result:
        quick = (solve_bounded(self._bound, self._ctl, self._decoder, self.assumptions, CHOICE_NAMES)
                 if self._conflicts is None else None)
        self.last = quick or solve_preferred(self._ctl, self._decoder, self.assumptions)
        self._bound.note(self.last, self.assumptions, TIEBREAK_PRIORITY)
        if self._conflicts is not None:
            self.most_conflicts = max(self.most_conflicts,
                                      int(self._ctl.statistics["solving"]["solvers"]["conflicts"]))
        return self.last

    def preferred_if(self, name: str, rules: str) -> Result:
        """The preferred map with ``rules`` (constraints over the visits so far)
        added, for a diagnosis (benchmarks/bench_revisits.py): they are ground
        once as part ``name`` under an external switched on for this solve
        only, so later solves are as before (``last`` is not changed)."""
        guard = clingo.Function(f"if_{name}")
        guarded = "\n".join(f"{r.rstrip('.').rstrip()}, if_{name}." if ":-" in r else r
                             for r in rules.strip().splitlines())
        self._ctl.add(name, [], f"#external if_{name}.\n{guarded}\n")
        self._ground([(name, [])])
        self._ctl.assign_external(guard, True)
        try:
            return solve_preferred(self._ctl, self._decoder)
        finally:
            self._ctl.assign_external(guard, False)

    def count(self, cap: int = DEFAULT_CAP) -> tuple[int, bool]:
        """Candidate maps of the visits so far (capped count, and whether capped);
        with misperception on, those with no more misperceptions than the
        last preferred map (:func:`count_models`)."""
        return count_models(self._ctl, cap, misperception_bound(self.last), self.assumptions)
