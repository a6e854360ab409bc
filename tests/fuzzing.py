"""Shared pieces of the fuzz tests (tests/test_fuzz_*.py).

- :func:`fuzz_settings`: hypothesis settings with a fixed seed (derandomized,
  no example database), a bounded number of examples and no deadline of its
  own (each example runs under :func:`limits` instead);
- :func:`limits`: a hard time limit (SIGALRM interrupts a hang) and a bound on
  the memory Python and numpy allocate (tracemalloc peak), for one example;
- :func:`assert_one_line_error`: the message of a rejected input is one line
  that names the file (and the line, when the error has one).
"""
from __future__ import annotations

import contextlib
import re
import signal
import tracemalloc

from hypothesis import HealthCheck, settings

#: Peak allocation one example may make (bytes): far more than any fuzzed
#: input needs, far less than a grid or index sized by a coordinate.
MAX_PEAK_BYTES = 200 * 1024 * 1024


def fuzz_settings(examples: int) -> settings:
    """Fixed-seed settings for ``examples`` examples."""
    return settings(max_examples=examples, derandomize=True, database=None, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                           HealthCheck.function_scoped_fixture],
                    print_blob=False)


class ExampleTooSlow(AssertionError):
    """An example ran past its time limit (a hang)."""


@contextlib.contextmanager
def limits(seconds: float = 5.0, peak_bytes: int = MAX_PEAK_BYTES):
    """Fail an example that runs longer than ``seconds`` or allocates more than
    ``peak_bytes`` at its peak."""
    def alarm(signum, frame):
        raise ExampleTooSlow(f"example ran longer than {seconds} s")

    previous = signal.signal(signal.SIGALRM, alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    tracemalloc.start()
    try:
        yield
        _, peak = tracemalloc.get_traced_memory()
        assert peak <= peak_bytes, f"example allocated {peak / 2**20:.0f} MiB at its peak"
    finally:
        tracemalloc.stop()
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def assert_one_line_error(message: str, path: str, line: bool = False) -> None:
    """``message`` is one non-empty line naming ``path`` (followed by ``:LINE``
    when ``line``), with no traceback in it."""
    text = str(message).strip()
    assert text and "\n" not in text, f"not one line: {text!r}"
    assert "Traceback" not in text
    assert str(path) in text, f"{text!r} does not name {path}"
    if line:
        assert re.search(re.escape(str(path)) + r":\d+", text), f"{text!r} names no line"
