"""The SSH encoding of ``asp/`` loaded into a clingo Control, single-shot or online.

The encoding writes every per-visit rule with the body literal ``step(T)``
(see ``asp/ssh.lp``). For online use this module parses the same files with
clingo's AST and moves those rules into a ``#program step(t)`` part, with
``step(T)`` replaced by ``T = t``: one :class:`clingo.Control` then grounds a
single new visit per call and never an earlier one (Gebser et al.'s
multi-shot solving). The single-shot program grounds the very same parts at
once, so both give the same candidate maps by construction.
"""
from __future__ import annotations

from pathlib import Path as FsPath
from typing import Sequence

import clingo
from clingo import ast

from bridge.abduce.constants import DEFAULT_CONSTS, check_consts

ASP_DIR = FsPath(__file__).resolve().parent.parent.parent / "asp"
#: The files holding the axioms and the preference (display.lp is for the CLI).
CORE_FILES = ("input.lp", "local.lp", "causal.lp", "topology.lp", "metrical.lp",
              "preference.lp", "appearance.lp", "misperception.lp", "position.lp")
DEFAULT_CAP = 100_000


class _StepTransformer(ast.Transformer):
    """Turn ``step(T)`` body literals into ``T = t`` (the part's parameter)."""

    def __init__(self) -> None:
        self.found = False

    def visit_Literal(self, node: ast.AST) -> ast.AST:
        atom = node.atom
        if (node.sign == ast.Sign.NoSign and atom.ast_type == ast.ASTType.SymbolicAtom
                and atom.symbol.ast_type == ast.ASTType.Function
                and atom.symbol.name == "step" and len(atom.symbol.arguments) == 1):
            self.found = True
            param = ast.Function(node.location, "t", [], False)
            guard = ast.Guard(ast.ComparisonOperator.Equal, param)
            return ast.Literal(node.location, ast.Sign.NoSign,
                               ast.Comparison(atom.symbol.arguments[0], [guard]))
        return node.update(**self.visit_children(node))


def _defines_step(stm: ast.AST) -> bool:
    """The rule ``step(T) :- ...`` of the single-shot program."""
    if stm.ast_type != ast.ASTType.Rule or stm.head.ast_type != ast.ASTType.Literal:
        return False
    atom = stm.head.atom
    return (atom.ast_type == ast.ASTType.SymbolicAtom
            and atom.symbol.ast_type == ast.ASTType.Function and atom.symbol.name == "step")


def load_program(ctl: clingo.Control, *, online: bool, extra: str = "") -> None:
    """Add the core axioms to ``ctl``: per-visit rules into ``step(t)`` when
    ``online``, else as written (into ``base``, with ``step(T)`` from facts)."""
    files = [str(ASP_DIR / f) for f in CORE_FILES]
    with ast.ProgramBuilder(ctl) as builder:
        if not online:
            ast.parse_string("step(T) :- dstate(T,_,_).", builder.add)
            ast.parse_files(files, builder.add)
            if extra:
                ast.parse_string(extra, builder.add)
            return
        loc = ast.Location(ast.Position("<step>", 1, 1), ast.Position("<step>", 1, 1))
        stepped: list[ast.AST] = []
        base: list[ast.AST] = []

        def collect(stm: ast.AST) -> None:
            if stm.ast_type == ast.ASTType.Program or _defines_step(stm):
                return
            tr = _StepTransformer()
            new = tr.visit(stm)
            (stepped if tr.found else base).append(new)

        ast.parse_files(files, collect)
        if extra:
            ast.parse_string(extra, collect)
        builder.add(ast.Program(loc, "base", []))
        for stm in base:
            builder.add(stm)
        builder.add(ast.Program(loc, "step", [ast.Id(loc, "t")]))
        for stm in stepped:
            builder.add(stm)


#: What the decoder reads (misperception.lp also shows misperceived/2, and
#: mp_node/4: the dstates of a visit whose star is aligned by a fragment).
#: The choices misperception.lp adds are shown too (the online driver's
#: settled past, bridge.abduce.settle, holds them fixed); showing them
#: changes no answer set and no count.
SHOW = ("#show at_place/3. #show src/4. #show dst/4. #show mp_node/4. "
        "#show mp_choice/2. #show mp_depart/2. #show mp_arrive/2. #show mp_passed/1.")


#: The optimisation strategy of each thread when solving with several
#: (``threads`` > 1): model-guided descent in the first (clasp's default, its
#: models give the upper bound), core-guided (unclasp's OLL) in the others
#: (they raise the lower bound). Threads share the bounds and learnt
#: nogoods, so the optimum is proven where the two meet: on the 14x14
#: office the places level is proven in 64 s CPU of two threads, where one
#: thread of either kind alone has no proof after 61 s CPU
#: (docs/results/scale.md, session 9).
PORTFOLIO = ("bb,lin", "usc,oll")


def make_control(consts: dict[str, int] | None, extra_args: Sequence[str] = (),
                 threads: int = 1) -> clingo.Control:
    """A Control with every constant of ``asp/`` set: the encoding's defaults
    (read from its ``#const`` lines), overridden by ``consts``. ValueError
    names an unknown constant or a value outside its range, or a thread
    count below 1. With ``threads`` > 1 clasp runs :data:`PORTFOLIO` in
    parallel: the same optimum, uniqueness and candidate count, but among
    equally good maps which one comes first depends on the threads' timing
    (not deterministic), so one thread is the default."""
    check_consts(consts or {})
    if threads < 1:
        raise ValueError(f"threads must be at least 1, not {threads}")
    args = ["--warn=none", *extra_args, *(["-t", str(threads)] if threads > 1 else [])]
    for name, value in {**DEFAULT_CONSTS, **(consts or {})}.items():
        args += ["-c", f"{name}={int(value)}"]
    ctl = clingo.Control(args)
    if threads > 1:
        ctl.configuration.solver[0].opt_strategy = PORTFOLIO[0]
        for i in range(1, threads):
            ctl.configuration.solver[i].opt_strategy = PORTFOLIO[1]
    return ctl
