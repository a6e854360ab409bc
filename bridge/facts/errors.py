"""Input errors of fact files: what :func:`bridge.facts.validate.validate` returns."""
from __future__ import annotations

from typing import NamedTuple, Sequence


class InputError(NamedTuple):
    """One input error: the offending fact as written and what is wrong with it."""

    fact: str  # the offending fact as written, e.g. 'reverse(3,1,1)'
    message: str


class InvalidFacts(ValueError):
    """Raised by :func:`check`; ``errors`` holds every input error found."""

    def __init__(self, errors: Sequence[InputError]) -> None:
        self.errors: list[InputError] = list(errors)
        super().__init__(describe_errors(self.errors))


def describe_errors(errors: Sequence[InputError]) -> str:
    """A readable report of ``errors`` for the command line, one error a line."""
    if not errors:
        return "no input errors"
    count = len(errors)
    head = f"{count} input error{'s' if count != 1 else ''} in the facts:"
    return "\n".join([head, *(f"  - {e.message}" for e in errors)])
