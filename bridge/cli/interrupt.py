"""Stopping a long run cleanly on SIGINT (Ctrl-C) or SIGTERM.

A run installs :class:`StopRequest` around its loop and asks
``stop.reason()`` at each visit boundary: the first signal only sets the
flag (the visit being made, the solve running and any output being written
finish), so the run then writes what it explored, marked interrupted, and
exits :data:`EXIT_INTERRUPTED`. A second signal stops at once
(KeyboardInterrupt, as without the handler).
"""
from __future__ import annotations

import signal
import sys
from types import FrameType

#: Exit status of a run stopped by a signal (128 + SIGINT, the shell's convention).
EXIT_INTERRUPTED = 130


class StopRequest:
    """A context manager catching SIGINT and SIGTERM as a request to stop."""

    SIGNALS = (signal.SIGINT, signal.SIGTERM)

    def __init__(self, message: str = "stopping after this visit") -> None:
        self.message = message
        self.signal_name: str | None = None
        self._previous: dict[int, object] = {}

    @property
    def requested(self) -> bool:
        """Whether a signal asked the run to stop."""
        return self.signal_name is not None

    def reason(self) -> str:
        """The signal that asked the run to stop ("SIGINT"), or "" (a run's ``stop``)."""
        return self.signal_name or ""

    def _handle(self, signum: int, frame: FrameType | None) -> None:
        if self.requested:
            raise KeyboardInterrupt
        self.signal_name = signal.Signals(signum).name
        print(f"\n{self.signal_name}: {self.message} (again to stop at once)",
              file=sys.stderr, flush=True)

    def __enter__(self) -> "StopRequest":
        for sig in self.SIGNALS:
            self._previous[sig] = signal.signal(sig, self._handle)
        return self

    def __exit__(self, *exc) -> None:
        for sig, handler in self._previous.items():
            signal.signal(sig, handler)
