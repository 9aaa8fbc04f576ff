"""Where every number may lie: the physical range (an error outside it) and the plausible
range for a road vehicle (a warning outside it, with the likely unit slip).

One set of rules for circuit files, ``--set`` overrides and vehicle files: :func:`check_number`
and :func:`check_table` are the only places a number is judged.

Stage: circuit; may import the foundation modules.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Range:
    """Limits of one kind of quantity, in SI units.

    Parameters
    ----------
    unit : str
        SI unit, for messages.
    lo, hi : float
        Physical range: a value outside it is an error (nothing derived from it would be
        finite or meaningful).
    lo_open : bool
        Whether ``lo`` itself is excluded (a bore of 0).
    plausible : (float, float) or None
        Typical values for a road vehicle: outside them is a warning, not an error (a research
        circuit may be unusual).
    hint : str
        What to give instead, added to the error.
    """

    unit: str
    lo: float
    hi: float
    lo_open: bool = True
    plausible: tuple[float, float] | None = None
    hint: str = ""

    def describe(self) -> str:
        """The physical range, ``"(0, 2] m"``."""
        return f"{'(' if self.lo_open else '['}{self.lo:g}, {self.hi:g}] {self.unit}".rstrip()


RANGES: dict[str, Range] = {
    # physical ranges are wide (a unit slip of 1e3-1e6 is a warning, not an error); they stop
    # the values whose derived quantities would overflow, underflow or mean nothing
    "bore": Range("m", 1e-6, 1e3, lo_open=False, plausible=(0.008, 0.2)),
    "rod": Range("m", 1e-6, 1e3, lo_open=False, plausible=(0.004, 0.1)),
    "dead_volume": Range("m^3", 0.0, 1e6, lo_open=False, plausible=(0.0, 0.01)),
    "gas_volume": Range("m^3", 1e-12, 1e6, lo_open=False, plausible=(1e-5, 0.01)),
    "pressure": Range("Pa", 1.0, 1e12, lo_open=False, plausible=(1e5, 3.5e7)),
    "gamma": Range("", 1.0, 1.67, hint="use 1.4 for adiabatic nitrogen or a value just above 1 "
                   "for near-isothermal gas"),
    "spring_rate": Range("N/m", 0.0, 1e12, lo_open=False, plausible=(1e3, 1e6)),
    "stop_rate": Range("N/m", 0.0, 1e13, lo_open=False, plausible=(1e4, 1e8)),
    "bar_rate": Range("N m/rad", 0.0, 1e12, lo_open=False, plausible=(5e2, 5e5)),
    "damping": Range("N s/m", 0.0, 1e10, lo_open=False, plausible=(50.0, 5e4)),
    "clearance": Range("m", 0.0, 1e3, lo_open=False, plausible=(0.002, 0.3)),
    "bar_length": Range("m", 1e-6, 1e3, lo_open=False, plausible=(0.2, 3.0)),
    "resistance": Range("Pa s/m^3", 1.0, 1e20, lo_open=False, plausible=(1e5, 1e12),
                        hint="a valve without resistance is a plain line: put both ports in "
                        "one net"),
    "orifice": Range("Pa s^2/m^6", 1.0, 1e25, lo_open=False, plausible=(1e8, 1e17)),
    "flow": Range("m^3/s", 1e-15, 1e3, lo_open=False, plausible=(1e-7, 0.01)),
    "pipe_length": Range("m", 1e-6, 1e5, lo_open=False, plausible=(0.02, 20.0)),
    "pipe_diameter": Range("m", 1e-6, 1e3, lo_open=False, plausible=(0.002, 0.05)),
    "segment_count": Range("", 1.0, 4096.0, lo_open=False, plausible=(1.0, 256.0),
                           hint="give a whole number of segments, at least 1"),
    "frequency_of_interest": Range("Hz", 1e-3, 1e4, lo_open=False, plausible=(1.0, 1000.0),
                                   hint="a vehicle's band ends well below 10 kHz"),
    "wall_thickness": Range("m", 1e-6, 1.0, lo_open=False, plausible=(2e-4, 0.02)),
    "wall_modulus": Range("Pa", 1e3, 1e13, lo_open=False, plausible=(1e7, 3e11)),
    "expansion": Range("1/Pa", 0.0, 1e-3, lo_open=False, plausible=(0.0, 1e-7)),
    "wave_speed": Range("m/s", 10.0, 1e5, lo_open=False, plausible=(100.0, 1700.0)),
    "density": Range("kg/m^3", 1e-3, 1e6, lo_open=False, plausible=(600.0, 1200.0)),
    "bulk_modulus": Range("Pa", 1.0, 1e13, lo_open=False, plausible=(1e8, 3e9)),
    "viscosity": Range("Pa s", 1e-9, 1e6, lo_open=False, plausible=(1e-4, 1.0)),
    # the vehicle
    "mass": Range("kg", 1e-3, 1e7, lo_open=False, plausible=(100.0, 6000.0)),
    "unsprung_mass": Range("kg", 1e-3, 1e6, lo_open=False, plausible=(5.0, 300.0)),
    "inertia": Range("kg m^2", 1e-6, 1e9, lo_open=False, plausible=(20.0, 3e4)),
    "product_of_inertia": Range("kg m^2", -1e9, 1e9, lo_open=False, plausible=(-3e3, 3e3)),
    "wheel_inertia": Range("kg m^2", 1e-6, 1e6, lo_open=False, plausible=(0.1, 20.0)),
    "vehicle_length": Range("m", 1e-3, 1e4, lo_open=False, plausible=(0.2, 5.0)),
    "height": Range("m", 0.0, 1e4, lo_open=False, plausible=(0.0, 2.0)),
    "tyre_rate": Range("N/m", 1.0, 1e12, lo_open=False, plausible=(2e4, 3e6)),
    "gravity": Range("m/s^2", 1e-3, 1e3, lo_open=False, plausible=(9.7, 9.9)),
    "steer_gain": Range("", -10.0, 10.0, lo_open=False),
    "tyre_damping": Range("N s/m", 0.0, 1e7, lo_open=False, plausible=(0.0, 5000.0)),
    "steering_ratio": Range("", 1.0, 100.0, lo_open=False, plausible=(8.0, 30.0)),
    "relaxation_length": Range("m", 1e-4, 100.0, lo_open=False, plausible=(0.05, 2.0)),
}
"""Every kind of number, by name (the ``limits`` of a :class:`Param`)."""

TABLE_RANGES: dict[str, Range] = {
    "deflection": Range("m", -2.0, 2.0, lo_open=False),
    "velocity": Range("m/s", -100.0, 100.0, lo_open=False),
    "force": Range("N", -1e9, 1e9, lo_open=False),
    "flow": Range("m^3/s", -10.0, 10.0, lo_open=False),
    "pressure_drop": Range("Pa", -1e10, 1e10, lo_open=False),
}
"""Entries of tabulated curves, by the table's field name."""

MAX_TABLE = 10_000
"""The most points a tabulated curve may have."""

UNIT_SLIPS: dict[str, tuple[tuple[float, str], ...]] = {
    "m": ((1e-3, "mm"), (1e-2, "cm")),
    "m^3": ((1e-6, "cm^3"), (1e-3, "litres")),
    "Pa": ((1e5, "bar"), (1e6, "MPa"), (1e3, "kPa"), (6894.76, "psi")),
    "N/m": ((1e3, "N/mm"),),
    "N m/rad": ((180 / math.pi, "N m/deg"),),
    "N s/m": ((1e3, "N s/mm"),),
    "kg m^2": ((1e-6, "kg mm^2"),),
}
"""For a value outside its plausible range: (factor to SI, unit) slips that would explain it."""


def check_number(value, limits: str) -> tuple[str | None, str | None]:
    """Judge a number (or an array of designs) against its range.

    Parameters
    ----------
    value : float or ndarray
        The value in SI units.
    limits : str
        Its kind, a key of :data:`RANGES`.

    Returns
    -------
    (str or None, str or None)
        ``(error, warning)``: why the value is refused (not finite, outside its physical
        range), and why it is implausible for a road vehicle (with the likely unit slip).
    """
    r = RANGES[limits]
    arr = np.asarray(value, dtype=float)
    if not np.all(np.isfinite(arr)):
        return f"{_first(arr, ~np.isfinite(arr))} is not a finite number", None
    low = arr <= r.lo if r.lo_open else arr < r.lo
    bad = low | (arr > r.hi)
    if np.any(bad):
        return (f"{_first(arr, bad):g} is outside the physical range {r.describe()}"
                + (f"; {r.hint}" if r.hint else "")), None
    if r.plausible is None:
        return None, None
    lo, hi = r.plausible
    odd = (arr < lo) | (arr > hi)
    if not np.any(odd):
        return None, None
    x = _first(arr, odd)
    slip = next((name for factor, name in UNIT_SLIPS.get(r.unit, ())
                 if lo <= x * factor <= hi), None)
    hint = (f"; it looks like {slip}: {x:g} {slip} is {x * _factor_of(r.unit, slip):g} {r.unit}"
            if slip else "")
    return None, (f"{x:g} {r.unit} is outside the plausible range [{lo:g}, {hi:g}] {r.unit} "
                  f"for a road vehicle{hint}")


def _factor_of(unit: str, slip: str) -> float:
    """The factor to SI of a unit slip of :data:`UNIT_SLIPS`."""
    return next(f for f, name in UNIT_SLIPS[unit] if name == slip)


def check_table(values: list, field: str) -> str | None:
    """Why a tabulated curve's entries are refused, or None.

    Parameters
    ----------
    values : list of float
        The entries (SI units).
    field : str
        The table's field (``deflection``, ``force``, ``velocity``, ``flow``,
        ``pressure_drop``), a key of :data:`TABLE_RANGES`.

    Returns
    -------
    str or None
    """
    if len(values) > MAX_TABLE:
        return f"has {len(values)} points; at most {MAX_TABLE}"
    r = TABLE_RANGES.get(field)
    arr = np.asarray(values, dtype=float)
    if not np.all(np.isfinite(arr)):
        return f"entry {_first(arr, ~np.isfinite(arr))} is not a finite number"
    if r is not None and np.any((arr < r.lo) | (arr > r.hi)):
        return (f"entry {_first(arr, (arr < r.lo) | (arr > r.hi)):g} is outside the range "
                f"{r.describe()}")
    return None


def _first(arr: np.ndarray, mask: np.ndarray) -> float:
    return float(np.broadcast_to(arr, mask.shape)[mask].flat[0])
