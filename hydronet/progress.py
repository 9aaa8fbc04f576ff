"""The one progress bar of hydronet: a line on stderr, shown only on a terminal (foundation:
standard library only)."""
from __future__ import annotations

import sys
import time


class Bar:
    """A one-line progress bar with rate and estimated time left.

    ``Bar(name, total, unit).update(amount)`` redraws, ``done(note)`` ends the line. It does
    nothing when stderr is not a terminal (pipes, CI logs, tests), unless ``force``.

    Parameters
    ----------
    name : str
        What is running (a file name, a command).
    total : float
        The amount at completion (1.0 for fractions, the duration in s for a simulation).
    unit : str
        Unit of ``amount`` shown beside the count ("s" for simulated time); empty for a
        fraction, which is shown in per cent.
    force : bool
        Draw even when stderr is not a terminal.
    """

    width = 30

    def __init__(self, name: str, total: float = 1.0, unit: str = "", force: bool = False):
        self.name, self.total, self.unit = name, float(total), unit
        self.active = force or sys.stderr.isatty()
        self.start = time.perf_counter()
        self.amount = 0.0

    @property
    def elapsed(self) -> float:
        """Wall-clock seconds since the bar was made."""
        return time.perf_counter() - self.start

    def update(self, amount: float) -> None:
        """Redraw the bar.

        Parameters
        ----------
        amount : float
            Progress so far, in the bar's unit, out of ``total``.
        """
        self.amount = float(amount)
        if not self.active:
            return
        fraction = min(max(self.amount / self.total, 0.0), 1.0) if self.total > 0 else 1.0
        filled = int(self.width * fraction)
        count = (f"{self.amount:7.2f}/{self.total:g} {self.unit}" if self.unit else
                 f"{100 * fraction:5.1f} %")
        elapsed = self.elapsed
        left = elapsed * (1 - fraction) / fraction if fraction > 0 else float("nan")
        eta = f", {left:5.1f} s left" if fraction < 1 and left == left else ""
        print(f"\r{self.name}: [{'#' * filled}{'.' * (self.width - filled)}] {count} "
              f"{elapsed:6.1f} s{eta}   ", end="", file=sys.stderr, flush=True)

    def done(self, note: str = "") -> None:
        """End the line.

        Parameters
        ----------
        note : str
            Shown after the bar (``"42 designs/s"``).
        """
        if self.active:
            print(f"  {note}" if note else "", file=sys.stderr)
