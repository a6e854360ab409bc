"""Progress of long runs: a tqdm bar on a terminal, one line per visit elsewhere.

:func:`console` gives the stream the runs print to: the stream itself when it
is not a terminal (a log, a pipe, a test: one line per visit, exactly as
before), or a :class:`Progress` on a terminal, where :func:`step_line` moves a
bar (visits so far, rate, the latest map's size as its postfix) and every
other line (notes, splits) is printed above the bar.
"""
from __future__ import annotations

import shutil
import sys
from typing import TextIO

from tqdm import tqdm


class Progress:
    """A file-like console around a tqdm bar (see the module docstring)."""

    def __init__(self, stream: TextIO, total: int | None, desc: str) -> None:
        self.stream = stream
        size = shutil.get_terminal_size((100, 20))     # a terminal of unknown size (0 x 0): 100 x 20
        self.bar = tqdm(total=total, desc=desc, file=stream, unit="visit", ncols=size.columns,
                        nrows=size.lines, leave=True)
        self._pending = ""

    def write(self, text: str) -> int:
        """Whole lines go above the bar; a partial line waits for its end."""
        self._pending += text
        *lines, self._pending = self._pending.split("\n")
        for line in lines:
            self.bar.write(line, file=self.stream)
        return len(text)

    def flush(self) -> None:
        self.stream.flush()

    def step(self, line: str) -> None:
        """The bar moves on; the visit's line, without its "step N:" head, is the postfix."""
        self.bar.set_postfix_str(line.split(": ", 1)[-1], refresh=False)
        self.bar.update(1)

    def close(self) -> None:
        if self._pending:
            self.bar.write(self._pending, file=self.stream)
            self._pending = ""
        self.bar.close()


def console(total: int | None, desc: str, stream: TextIO = sys.stdout) -> TextIO | Progress:
    """A progress bar on a terminal, else ``stream`` itself."""
    isatty = getattr(stream, "isatty", None)
    return Progress(stream, total, desc) if isatty is not None and isatty() else stream


def step_line(out: TextIO | Progress | None, line: str) -> None:
    """The line of one visit: the bar's postfix on a terminal, else printed."""
    if out is None:
        return
    if isinstance(out, Progress):
        out.step(line)
    else:
        print(line, file=out, flush=True)


def finish(out: TextIO | Progress | None) -> None:
    """Close the bar (nothing to do for a plain stream)."""
    if isinstance(out, Progress):
        out.close()
