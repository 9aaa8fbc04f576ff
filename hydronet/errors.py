"""Exceptions raised by hydronet (foundation: standard library only).

Every error a user can cause carries enough context (file, component or net,
and the fix) to be printed as one line by the command-line interface, which
turns any :class:`HydronetError` into that line and exit status 2.
"""
from __future__ import annotations


class HydronetError(Exception):
    """Base class of every error hydronet raises on purpose."""


class CircuitFileError(HydronetError, ValueError):
    """One or more problems in a circuit or vehicle file.

    Parameters
    ----------
    path : str
        The file the problems were found in.
    problems : list of Problem
        Every problem found, so that a user can fix them all in one go.
    """

    def __init__(self, path: str, problems: list["Problem"]):
        self.path = str(path)
        self.problems = list(problems)
        super().__init__("\n".join(self.lines()))

    def __reduce__(self):  # picklable, so that a worker process can send it back
        return (type(self), (self.path, self.problems))

    def lines(self) -> list[str]:
        """One line per problem, each naming the file, the key and the fix."""
        return [p.format(self.path) for p in self.problems]


class Problem:
    """A single problem in a file: where (key, line) and what to do."""

    def __init__(self, key: str, message: str, line: int | None = None):
        self.key = key
        self.message = message
        self.line = line

    def format(self, path: str) -> str:
        """The problem as one line, ``path:line: key: message``.

        Parameters
        ----------
        path : str
            The file the problem is in.

        Returns
        -------
        str
        """
        where = f"{path}:{self.line}" if self.line else path
        return f"{where}: {self.key}: {self.message}"

    def __repr__(self) -> str:  # pragma: no cover - debugging aid
        return f"Problem({self.key!r}, {self.message!r}, line={self.line})"


class ConnectivityError(HydronetError, ValueError):
    """The hydraulic network cannot be solved as wired (for example a hydraulic lock)."""


class NumericalError(HydronetError, ArithmeticError):
    """A numerical failure, naming the component and where it happened.

    Parameters
    ----------
    message : str
        What failed and how to avoid it.
    component : str, optional
        The component (or fluid volume) that failed.
    at : float, optional
        The time (s) or the mode deflection at which it failed.
    partial : object, optional
        Results computed before the failure, kept for the caller.
    """

    def __init__(self, message: str, component: str | None = None,
                 at: float | None = None, partial: object = None):
        self.component = component
        self.at = at
        self.partial = partial
        super().__init__(message)

    def __reduce__(self):  # picklable (the partial results stay behind)
        return (type(self), (str(self), self.component, self.at))


class PlausibilityWarning(UserWarning):
    """A value outside the plausible range for a road vehicle (a likely unit slip); the file
    still loads (``hydronet --strict`` refuses it)."""


class SamplingWarning(UserWarning):
    """A record sampled too coarsely for what is computed from it (the result is still
    returned; the message says what the sampled band misses)."""
