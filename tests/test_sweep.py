"""python -m bridge sweep: tasks, the table, the Dask engine (same seeds, same table)."""
from __future__ import annotations

import pytest

from bridge.sweep.engine import INLINE, run_tasks
from bridge.sweep.run import run_task
from bridge.sweep.table import breaking_levels, rates, read_csv, to_csv
from bridge.sweep.tasks import expand, expand_worlds, parse_ints, parse_levels


def test_tasks_expand_every_combination_in_a_fixed_order() -> None:
    assert expand_worlds("random-office:3-4:7-8,tmaze") == [
        "random-office:3:7", "random-office:3:8", "random-office:4:7", "random-office:4:8", "tmaze"]
    assert parse_ints("0,2,5-6", "--seeds") == [0, 2, 5, 6]
    levels = parse_levels(["range-noise=0.05,0.1", "stop_error=0.2"])
    assert levels == [("default", 0.0), ("range_noise", 0.05), ("range_noise", 0.1), ("stop_error", 0.2)]
    tasks = expand(["tmaze", "aces"], [0, 1], levels, [1, 2], ["lpm", "views"])
    # views runs one robot only: per (world, seed, level) 2 lpm tasks + 1 views task
    assert len(tasks) == 2 * 2 * 4 * 3
    assert [t.index for t in tasks] == list(range(len(tasks)))
    assert tasks[0].noise.label() == "default"
    assert {t.noise.label() for t in tasks} == {"default", "range_noise=0.05", "range_noise=0.1",
                                                "stop_error=0.2"}


@pytest.mark.parametrize("spec, message", [
    (["loud=1"], "KNOB=V1"), (["range_noise=a"], "not a number"), (["drop_scans=1.5"], "probability"),
])
def test_bad_noise_levels_are_named(spec, message) -> None:
    with pytest.raises(ValueError, match=message):
        parse_levels(spec)


def _row(knob, level, correct, unique, done=True, splits=0):
    return {"knob": knob, "level": str(level), "mode": "lpm", "robots": "1",
            "correct": "1" if correct else "0", "unique_wrong": "1" if unique and not correct else "0",
            "silent_wrong": "1" if unique and not correct and done else "0", "splits": str(splits),
            "unreachable": "0", "sim_time_s": "100"}


def test_rates_and_the_level_where_true_maps_fall_below_90_percent() -> None:
    rows = ([_row("default", 0, True, True)] * 10
            + [_row("range_noise", 0.05, True, True)] * 10
            + [_row("range_noise", 0.1, True, True)] * 8 + [_row("range_noise", 0.1, False, True)] * 2
            + [_row("stop_error", 0.5, False, True, done=False, splits=1)] * 1
            + [_row("stop_error", 0.5, True, True)] * 9)
    by_level = {(r["knob"], r["level"]): r for r in rates(rows, ("knob", "level"))}
    assert by_level[("range_noise", "0.1")]["correct"] == 0.8
    assert by_level[("range_noise", "0.1")]["silent_wrong"] == 0.2
    assert by_level[("stop_error", "0.5")]["split"] == 0.1
    breaks = breaking_levels(rows)
    assert breaks["range_noise"] == {"breaks_at": 0.1, "runs_below": 20, "silent_wrong_below": 0}
    assert breaks["stop_error"]["breaks_at"] is None


def test_a_tiny_sweep_on_dask_gives_the_inline_table(tmp_path) -> None:
    # Short explorations (3 travels) keep the test fast: what is checked is
    # that the same tasks give the same table, on a local cluster and inline.
    tasks = expand(["tmaze"], [0], parse_levels(["stop_error=0.3"]), [1], ["lpm"])
    on_dask = run_tasks(tasks, run_task, workers=1, progress=False, max_travels=3)
    inline = run_tasks(tasks, run_task, scheduler=INLINE, progress=False, max_travels=3)
    assert to_csv(on_dask) == to_csv(inline)
    default, noisy = on_dask
    assert default["knob"] == "default" and noisy["knob"] == "stop_error"
    assert default["status"].startswith("stopped after 3 travels: the travel budget") and not default["done"]
    assert default["true_places"] == 4 and default["visits"] == 4
    assert not default["silent_wrong"]          # an unfinished run says so
    path = tmp_path / "results.csv"
    path.write_text(to_csv(on_dask))
    assert [r["knob"] for r in read_csv(str(path))] == ["default", "stop_error"]


def test_a_failed_exploration_counts_as_no_true_map() -> None:
    rows = [_row("default", 0, True, True), {"knob": "default", "level": "0", "mode": "lpm", "robots": "1",
                                             "status": "error: ExploreError: ..."}]
    (only,) = rates(rows, ("knob",))
    assert only["runs"] == 2 and only["correct"] == 0.5 and only["sim_time_s"] == 100.0
