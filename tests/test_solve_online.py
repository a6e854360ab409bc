"""``ssh-abducer solve FACTS --online``: a run's facts added visit by visit on
one Control, as explore and replay abduce them, so that a replay's map comes
back from its facts.lp where the single-shot search is slow (docs/own-data.md)."""
from __future__ import annotations

from pathlib import Path

from bridge.cli.main import main

EXAMPLES = Path(__file__).resolve().parents[1] / "asp" / "examples"


def _solve(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(["solve", *argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_online_gives_the_single_shot_map_where_the_facts_have_one_trace(capsys) -> None:
    code, online, _ = _solve(capsys, str(EXAMPLES / "aces_route.lp"), "--online")
    assert code == 0 and online.startswith("preferred map: 9 places, 6 paths, 12 segments")  # the paper's map
    for name in ("aces_route.lp", "tmaze.lp", "around_block.lp"):
        code_1, single, _ = _solve(capsys, str(EXAMPLES / name), "--count")
        code_2, online, _ = _solve(capsys, str(EXAMPLES / name), "--count", "--online")
        assert code_1 == code_2 == 0
        assert single.splitlines()[0] == online.splitlines()[0]       # "preferred map: P places, ..."
        assert [ln for ln in single.splitlines() if ln.startswith(("unique", "candidate"))] == \
            [ln for ln in online.splitlines() if ln.startswith(("unique", "candidate"))]


def test_online_is_an_input_error_for_view_facts(capsys) -> None:
    code, _, err = _solve(capsys, str(EXAMPLES / "views_aces.lp"), "--online")
    assert code == 2 and len(err.strip().splitlines()) == 1 and "views_aces.lp" in err
