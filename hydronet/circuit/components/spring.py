"""Corner spring and shock absorber: one element on each corner listed, linear or tabulated.

Stage: circuit; may import the foundation modules.
"""
from __future__ import annotations

from typing import ClassVar

import numpy as np

from .base import Component, CornerCoupling, Param, register


class _PerCorner(Component):
    """One element per listed corner: a linear ``rate`` or a table (thesis figure 4.2).

    The table gives force (N) against deflection (m) or velocity (m/s), bump positive,
    through zero; outside it the end slopes continue. Linear analyses use the slope at zero.
    """

    quantity: ClassVar[str] = ""
    rate_key: ClassVar[str] = ""
    table_key: ClassVar[str] = ""

    def check(self):
        has_rate = self.rate_key in self.values
        has_table = self.table_key in self.values or "force" in self.values
        if has_rate == has_table:
            return [(self.rate_key, f"give either {self.rate_key} or a table "
                     f"({self.table_key} and force), not {'both' if has_rate else 'neither'}")]
        if has_table:
            x = np.asarray(self.values.get(self.table_key, []), float)
            f = np.asarray(self.values.get("force", []), float)
            if x.size != f.size or x.size < 3:
                return [("force", f"{self.table_key} and force need the same length, at least "
                         "3 points")]
            if np.any(np.diff(x) <= 0) or not x[0] < 0 < x[-1]:
                return [(self.table_key, f"{self.table_key} must increase and span zero")]
            if np.any(np.diff(f) < 0):
                return [("force", "force must not decrease (the element would supply energy)")]
        return []

    def linear_value(self) -> float:
        """Rate at zero (N/m or N s/m): the given rate or the table's slope there."""
        if self.rate_key in self.values:
            return self.values[self.rate_key]
        x = np.asarray(self.values[self.table_key], float)
        f = np.asarray(self.values["force"], float)
        i = int(np.searchsorted(x, 0.0))
        slopes = np.diff(f) / np.diff(x)
        return float(0.5 * (slopes[i - 1] + slopes[i]) if x[i] == 0 and i < len(slopes)
                     else slopes[i - 1])

    def force(self, value):
        """Force (N) at deflection or velocity ``value`` (bump positive), from the static state."""
        if self.rate_key in self.values:
            return self.values[self.rate_key] * value
        x = np.asarray(self.values[self.table_key], float)
        f = np.asarray(self.values["force"], float)
        f0 = np.interp(0.0, x, f)
        lo = (f[1] - f[0]) / (x[1] - x[0])
        hi = (f[-1] - f[-2]) / (x[-1] - x[-2])
        out = np.interp(value, x, f) - f0
        out = np.where(value < x[0], f[0] - f0 + lo * (value - x[0]), out)
        return np.where(value > x[-1], f[-1] - f0 + hi * (value - x[-1]), out)

    def couplings(self, tracks):
        return [CornerCoupling(self.name, self.quantity, (c,), ((1,),), self.rate_key,
                               self.linear_value()) for c in self.values["corners"]]


@register
class Spring(_PerCorner):
    """Coil spring at each listed corner: ``rate`` (N/m) or a force-deflection table."""

    type_name = "spring"
    quantity = "stiffness"
    rate_key = "rate"
    table_key = "deflection"
    params = (
        Param("corners", "", "corners with one spring each", kind="corners"),
        Param("rate", "N/m", "spring rate at the wheel", required=False,
              limits="spring_rate"),
        Param("deflection", "m", "tabulated deflections, bump positive", required=False,
              kind="numbers"),
        Param("force", "N", "tabulated forces (spring or damper table)", required=False,
              kind="numbers"),
    )


@register
class Damper(_PerCorner):
    """Shock absorber at each listed corner: ``coefficient`` (N s/m) or a force-velocity
    table (bump/rebound asymmetry in the data)."""

    type_name = "damper"
    quantity = "damping"
    rate_key = "coefficient"
    table_key = "velocity"
    params = (
        Param("corners", "", "corners with one damper each", kind="corners"),
        Param("coefficient", "N s/m", "damping coefficient at the wheel", required=False,
              limits="damping"),
        Param("velocity", "m/s", "tabulated velocities, bump positive", required=False,
              kind="numbers"),
        Param("force", "N", "tabulated forces", required=False, kind="numbers"),
    )
