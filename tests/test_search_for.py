"""Which search a solve gets (bridge.abduce.search.search_for).

P7's tie-break (``pos_tiebreak=1`` with ``position=1``) made core-guided
search hang on replayed real logs (docs/results/real-logs.md, "Issue 11,
session 12"), so every solve with it on descends model-guided, whatever
path asks: replay, ``bridge solve`` and ``solve --online`` on its facts."""
from __future__ import annotations

from bridge.abduce.abducer import IncrementalAbducer
from bridge.abduce.search import MODEL_GUIDED, SEARCH, search_for
from bridge.replay.replay import replay_consts


def test_core_guided_unless_the_tiebreak_is_on() -> None:
    assert search_for(None) == SEARCH
    assert search_for({"position": 1}) == SEARCH
    assert search_for({"pos_tiebreak": 1}) == SEARCH      # P7 needs the positions on
    assert search_for({"position": 1, "pos_tiebreak": 1}) == MODEL_GUIDED


def test_replay_constants_get_model_guided_search() -> None:
    assert search_for(replay_consts(True, True)) == MODEL_GUIDED
    assert search_for(replay_consts(True, False)) == SEARCH


def test_the_online_abducer_takes_it_unless_told() -> None:
    assert IncrementalAbducer({"position": 1, "pos_tiebreak": 1}).search == MODEL_GUIDED
    assert IncrementalAbducer().search == SEARCH
    assert IncrementalAbducer(search=("--opt-strategy=usc",)).search == ("--opt-strategy=usc",)
