"""The encoding's constants, read from the ``#const`` lines of ``asp/*.lp``.

One definition of every constant: its default is the ``#const`` statement
and its allowed range the ``[LO..HI]`` at the start of the comment on the
same line (it applies to every ``#const`` of that line)::

    #const head_tol = 30.    % [0..180] degrees: A1 radial angles, A7 base tolerance
    #const a1 = 1.  #const a2 = 1.   % [0..1] axiom switches

Every ``.lp`` file of ``asp/`` is read (not the examples), so an extension's
file with its own ``#const`` is picked up without a change here. A constant
without a range accepts any integer (``tests/test_constants.py`` asks for
one on every constant).

>>> CONSTANTS["head_tol"].default, CONSTANTS["head_tol"].low, CONSTANTS["head_tol"].high
(30, 0, 180)
>>> check_consts({"a7": 5})
Traceback (most recent call last):
...
ValueError: -c a7=5: a7 must be in 0..1
"""
from __future__ import annotations

import re
from pathlib import Path
from typing import Mapping, NamedTuple

ASP_DIR = Path(__file__).resolve().parent.parent.parent / "asp"

_CONST = re.compile(r"#const\s+([a-z][A-Za-z0-9_]*)\s*=\s*(-?\d+)\s*\.")
_RANGE = re.compile(r"%\s*\[(-?\d+)\s*\.\.\s*(-?\d+)\]")


class Constant(NamedTuple):
    """One ``#const``: its name, default, allowed range (None: any integer)
    and the file that defines it."""

    name: str
    default: int
    low: int | None
    high: int | None
    file: str

    def allows(self, value: int) -> bool:
        return ((self.low is None or value >= self.low)
                and (self.high is None or value <= self.high))

    def range_text(self) -> str:
        return "any integer" if self.low is None else f"{self.low}..{self.high}"


def read_constants(asp_dir: Path = ASP_DIR) -> dict[str, Constant]:
    """Every ``#const`` of the ``.lp`` files in ``asp_dir``, by name.

    ValueError when two lines define one name, or a range is empty."""
    out: dict[str, Constant] = {}
    for path in sorted(asp_dir.glob("*.lp")):
        for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            code, _, comment = line.partition("%")
            bounds = _RANGE.match("%" + comment) if comment else None
            low, high = (int(bounds.group(1)), int(bounds.group(2))) if bounds else (None, None)
            if low is not None and low > high:
                raise ValueError(f"{path.name}:{number}: empty range [{low}..{high}]")
            for name, value in _CONST.findall(code):
                if name in out:
                    raise ValueError(f"{path.name}:{number}: #const {name} is also defined in "
                                     f"{out[name].file}")
                out[name] = Constant(name, int(value), low, high, path.name)
    return out


#: The encoding's constants (read once, at import).
CONSTANTS: dict[str, Constant] = read_constants()
#: name -> default value, for the clingo Controls of the library.
DEFAULT_CONSTS: dict[str, int] = {c.name: c.default for c in CONSTANTS.values()}


def check_consts(consts: Mapping[str, int]) -> None:
    """ValueError naming the first unknown constant or value out of its range."""
    for name, value in consts.items():
        const = CONSTANTS.get(name)
        if const is None:
            raise ValueError(f"-c {name}={value}: unknown constant {name!r} "
                             f"(known: {', '.join(sorted(CONSTANTS))})")
        if not const.allows(int(value)):
            raise ValueError(f"-c {name}={value}: {name} must be in {const.range_text()}")
