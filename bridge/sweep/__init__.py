"""Sweeps: many simulated explorations (world x seed x noise level x robots x
mode) as independent Dask tasks, one results table, plots against each
noise level (``python -m bridge sweep``, :mod:`bridge.cli.sweep`).

In the layout it sits above ``agents`` (it runs their explorations and
scores them with ``report``) and below ``cli``: ``tasks`` (what to run),
``run`` (one task: explore, score, a table row), ``engine`` (Dask: a local
cluster or a scheduler address), ``table`` (the CSV and its rates),
``plots`` (the noise pictures).
"""
