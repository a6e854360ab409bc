"""Every misperception kind the encodings can derive has a line for a person.

Replay of freiburg-079-corrected crashed in session 12 (``KeyError: 'bent'``)
when its preferred map first held an M1g item: the kind had been added to
``asp/misperception.lp`` without a description in ``TopoMap``'s
``Misperceived.describe``. This reads the kinds off the encodings
themselves, so a kind added later without one fails here."""
from __future__ import annotations

import re
from pathlib import Path

import pytest

from bridge.abduce.topomap import Misperceived

ASP = Path(__file__).resolve().parents[1] / "asp"
#: A kind is the functor of the second argument of an ``mp/2`` rule head.
HEAD = re.compile(r"^mp\(\s*[A-Z]\w*\s*,\s*([a-z]\w*)", re.MULTILINE)


def encoded_kinds() -> list[str]:
    """The kinds of every ``mp(T,kind...)`` rule head in ``asp/``."""
    return sorted({m.group(1) for lp in ASP.glob("*.lp") for m in HEAD.finditer(lp.read_text())})


def test_the_encodings_have_the_known_kinds() -> None:
    kinds = encoded_kinds()
    assert {"law", "unseen", "phantom", "passed", "bent", "misread"} <= set(kinds)


@pytest.mark.parametrize("kind", encoded_kinds())
def test_every_kind_is_described(kind: str) -> None:
    line = Misperceived(7, kind, 1).describe()
    assert line.startswith("visit 7 ") and len(line) > len("visit 7 ") + 10
    assert Misperceived(7, kind, 1).to_json()["kind"] == kind
