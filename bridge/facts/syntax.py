"""What a fact file may hold, checked before clingo grounds it.

clingo reads integers as 32-bit numbers and wraps what does not fit
(``visit 4000000000`` becomes -294967296) and grounds rules, scripts and
includes as well as facts: a fact file with a recursive rule can ground for
ever. So a fact file is first read as text here: every integer literal must
fit in 32 bits, and every statement must be a fact (a ground atom without
intervals, pools or arithmetic), a ``#const`` definition, a ``#show``
statement or a comment. Every problem is a :class:`FactFileError` naming the
file and line; clingo's own parse messages are rewritten the same way
(``FILE:LINE:COL: lexer error ...`` instead of ``<block>:2:1``).
"""
from __future__ import annotations

import re

import clingo
import clingo.ast as ast

#: Largest integer clingo holds (32-bit signed).
MAX_INT = 2**31 - 1
_LEXEME = re.compile(r'%\*.*?\*%|%[^\n]*|"(?:\\.|[^"\\\n])*"|(?<![A-Za-z0-9_\'])(\d+)', re.S)
_ALLOWED = {ast.ASTType.Comment, ast.ASTType.Definition, ast.ASTType.ShowSignature,
            ast.ASTType.ShowTerm}
_NOT_IN_A_FACT = {ast.ASTType.Variable: "a variable", ast.ASTType.Interval: "an interval",
                  ast.ASTType.Pool: "a pool", ast.ASTType.BinaryOperation: "arithmetic"}


class FactFileError(ValueError):
    """A fact file that cannot be read (names the file and, where known, the line)."""


def read_fact_text(path: str) -> str:
    """The text of a fact file: UTF-8, else a FactFileError naming the file and
    the line of the first byte that is not."""
    try:
        with open(path, "rb") as handle:
            data = handle.read()
    except OSError as exc:
        raise FactFileError(f"{path}: cannot read ({exc.strerror or exc})") from None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        raise FactFileError(f"{path}:{line}: not UTF-8 text (byte {exc.start}: "
                            f"{data[exc.start:exc.start + 1]!r})") from None


def check_fact_text(text: str, origin: str) -> None:
    """Raise FactFileError unless ``text`` holds only what a fact file may hold."""
    check_integers(text, origin)
    check_statements(text, origin)


def check_integers(text: str, origin: str) -> None:
    """Raise FactFileError at the first integer literal beyond 32 bits."""
    for m in _LEXEME.finditer(text):
        if m.group(1) and int(m.group(1)) > MAX_INT:
            line = text.count("\n", 0, m.start()) + 1
            raise FactFileError(f"{origin}:{line}: the integer {m.group(1)} is beyond "
                                f"{MAX_INT}, the largest clingo holds")


def clingo_message(messages: list[str], origin: str, fallback: str) -> str:
    """clingo's first error message as ``origin:LINE:COL: fallback: what`` on one
    line (clingo names the text ``<block>`` or ``<string>``)."""
    for text in messages:
        first = " ".join(part.strip() for part in text.strip().splitlines())
        m = re.match(r"^<(?:block|string)>:([\d:-]+): (?:error: )?(.*)$", first)
        if m:
            return f"{origin}:{m.group(1)}: {fallback}: {m.group(2)}"
        if first:
            return f"{origin}: {fallback}: {first}"
    return f"{origin}: {fallback}"


def check_statements(text: str, origin: str) -> None:
    """Raise FactFileError unless every statement is a fact, #const, #show or comment."""
    messages: list[str] = []
    statements: list[ast.AST] = []
    try:
        ast.parse_string(text, statements.append, logger=lambda _code, msg: messages.append(msg),
                         message_limit=1)
    except RuntimeError:
        raise FactFileError(clingo_message(messages, origin, "not a readable fact file")) from None
    for stmt in statements:
        loc = stmt.location.begin
        included = loc.filename not in ("<string>", "<block>")
        problem = "an #include" if included else _statement_problem(stmt)
        if problem:
            where = origin if not included else f"{origin} (including {loc.filename})"
            raise FactFileError(f"{where}:{loc.line}: {problem}: a fact file holds facts, "
                                "#const, #show and comments only")


def _statement_problem(stmt: ast.AST) -> str | None:
    kind = stmt.ast_type
    if kind in _ALLOWED:
        return None
    if kind == ast.ASTType.Program:
        return None if stmt.name == "base" and not stmt.parameters else f"#program {stmt.name}"
    if kind != ast.ASTType.Rule:
        return f"a #{kind.name.lower()} statement"
    if stmt.body:
        return "a rule with a body"
    head = stmt.head
    if head.ast_type != ast.ASTType.Literal or head.atom.ast_type != ast.ASTType.SymbolicAtom \
            or head.sign != ast.Sign.NoSign:
        return "a head that is not an atom"
    return _term_problem(head.atom.symbol)


def _term_problem(node: ast.AST) -> str | None:
    what = _NOT_IN_A_FACT.get(node.ast_type)
    if what:
        return f"{what} in a fact"
    for key in node.child_keys:
        child = getattr(node, key)
        for c in (child if isinstance(child, (list, tuple, ast.ASTSequence)) else [child]):
            if isinstance(c, ast.AST):
                problem = _term_problem(c)
                if problem:
                    return problem
    return None


def declared_consts(text: str) -> dict[str, int]:
    """The integer ``#const NAME=V.`` definitions of a fact file (a run records the
    constants it used this way, see :mod:`bridge.report.outputs`), in file order."""
    found: dict[str, int] = {}

    def collect(stmt: ast.AST) -> None:
        if stmt.ast_type == ast.ASTType.Definition and stmt.value.ast_type == ast.ASTType.SymbolicTerm:
            sym = stmt.value.symbol
            if sym.type == clingo.SymbolType.Number:
                found[stmt.name] = sym.number

    ast.parse_string(text, collect, logger=lambda _code, _msg: None, message_limit=1)
    return found
