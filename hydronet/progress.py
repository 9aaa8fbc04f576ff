"""A one-line progress bar on stderr, shown only on a terminal."""
from __future__ import annotations

import sys
import time


class Bar:
    """``Bar(name).update(fraction)`` redraws; ``done(note)`` ends the line.

    Does nothing when stderr is not a terminal (pipes, CI logs, tests)."""

    def __init__(self, name: str, force: bool = False):
        self.name = name
        self.active = force or sys.stderr.isatty()
        self.start = time.perf_counter()

    def update(self, fraction: float) -> None:
        if not self.active:
            return
        done = int(30 * min(max(fraction, 0.0), 1.0))
        elapsed = time.perf_counter() - self.start
        print(f"\r{self.name}: [{'#' * done}{'.' * (30 - done)}] {100 * fraction:5.1f} % "
              f"{elapsed:6.1f} s", end="", file=sys.stderr, flush=True)

    def done(self, note: str = "") -> None:
        if self.active:
            print(f"  {note}" if note else "", file=sys.stderr)
