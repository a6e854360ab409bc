"""Running a sweep's tasks as independent jobs on Dask (``dask.distributed``).

By default a :class:`distributed.LocalCluster` with one single-threaded
worker process per core (explorations are CPU-bound Python: threads would
share one interpreter lock); ``scheduler="tcp://host:8786"`` uses an existing
cluster instead (its workers must import this project: run them from its
root with ``PYTHONPATH=.``, or with it installed); ``scheduler="inline"``
runs the tasks one after the other in this process (no Dask: for debugging
and to check that distributing changes nothing). A progress bar (tqdm)
counts finished explorations. Results come back keyed by the task index,
so the table's order never depends on which worker finished first.
"""
from __future__ import annotations

import os
import sys
from typing import Callable, Sequence

from distributed import Client, LocalCluster, as_completed
from tqdm import tqdm

from bridge.sweep.tasks import Task

INLINE = "inline"


def local_workers() -> int:
    """Cores this process may use (every core by default)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


def run_tasks(tasks: Sequence[Task], job: Callable[..., dict], *, scheduler: str | None = None,
              workers: int | None = None, progress: bool = True,
              on_row: Callable[[dict], None] | None = None, **options) -> list[dict]:
    """``job(task, **options)`` for every task; the rows in task order.
    ``on_row(row)`` is called as each row arrives (in finishing order), so a
    long sweep can keep what it has when it is stopped."""
    bar = tqdm(total=len(tasks), desc="explorations", unit="run", disable=not progress,
               file=sys.stderr, dynamic_ncols=True)
    rows: dict[int, dict] = {}
    try:
        if scheduler == INLINE:
            for task in tasks:
                rows[task.index] = job(task, **options)
                _arrived(rows[task.index], bar, on_row)
        else:
            _distributed(tasks, job, scheduler, workers, rows, bar, on_row, options)
    finally:
        bar.close()
    return [rows[t.index] for t in tasks]


def _arrived(row: dict, bar, on_row) -> None:
    bar.update(1)
    if on_row is not None:
        on_row(row)


def _distributed(tasks, job, scheduler, workers, rows, bar, on_row, options) -> None:
    """Submit every task to the cluster and collect the rows as they finish."""
    cluster = None
    if scheduler is None:
        cluster = LocalCluster(n_workers=workers or local_workers(), threads_per_worker=1,
                               processes=True, dashboard_address=":0")
    client = Client(cluster if cluster is not None else scheduler)
    try:
        futures = client.map(job, list(tasks), pure=False, **options)
        index = {f.key: t.index for f, t in zip(futures, tasks)}
        for future in as_completed(futures):
            rows[index[future.key]] = future.result()
            _arrived(rows[index[future.key]], bar, on_row)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
