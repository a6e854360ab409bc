"""Fact-file checks of the classic view mode (SPEC section 3): views and acts."""
from __future__ import annotations

from typing import Sequence

from bridge.facts.findings import Found, finding, grouped_by, listed, written
from bridge.facts.schema import ACTIONS, Act, View

# --------------------------------------------------------------------------
# View mode
# --------------------------------------------------------------------------

def view_errors(views: Sequence[View]) -> list[Found]:
    """Steps 0..n without gaps, one view per step."""
    found: list[Found] = []
    by_step = grouped_by(views, 0)
    for (step,), same in sorted(by_step.items()):
        found += [finding("view", extra, f"a second view for step {step} (the first is "
                         f"{written(same[0])}); a step has one view") for extra in same[1:]]
        if step < 0:
            found.append(finding("view", same[0], "steps are numbered from 0"))
    steps = sorted(s for (s,) in by_step if s >= 0)
    previous = -1
    for step in steps:
        if step > previous + 1:
            gap = listed(range(previous + 1, step))
            found.append(finding("view", by_step[(step,)][0],
                                f"there is no view for step {gap}; views must be given "
                                f"for every step 0..{steps[-1]}"))
        previous = step
    return found


def act_errors(acts: Sequence[Act], views: Sequence[View]) -> list[Found]:
    """Known actions, one act per step, acts exactly for steps 0..n-1."""
    view_at = {v.step: v for v in reversed(views)}
    last = max(view_at, default=None)
    found = [finding("act", a, f"unknown action {a.action}; the actions are "
                    + ", ".join(sorted(ACTIONS))) for a in acts if a.action not in ACTIONS]
    by_step = grouped_by(acts, 0)
    for (step,), same in sorted(by_step.items()):
        found += [finding("act", extra, f"a second act for step {step} (the first is "
                         f"{written(same[0])}); the robot does one action between two steps")
                  for extra in same[1:]]
        if step < 0 or last is None or step >= last:
            found.append(finding("act", same[0], _stray_act_problem(step, last)))
    found += [finding("act", view_at[step + 1], f"no act({step},_) says what the robot did "
                     f"between step {step} and step {step + 1}")
              for step in range(0 if last is None else last)
              if (step,) not in by_step and step in view_at and step + 1 in view_at]
    return found


def _stray_act_problem(step: int, last: int | None) -> str:
    """Why an act outside steps 0..n-1 is wrong."""
    if step < 0:
        return "steps are numbered from 0"
    if last is None:
        return "there are no view facts, so no steps for an action to join"
    acts = f"acts are for steps 0..{last - 1}" if last > 0 else "there are no acts"
    return (f"there is no view for step {step + 1} for this action to lead to; the last "
            f"view is at step {last}, so {acts}")
