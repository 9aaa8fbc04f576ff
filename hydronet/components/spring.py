"""Corner spring and shock absorber: one linear element on each corner listed."""
from __future__ import annotations

from typing import ClassVar

from .base import Component, CornerCoupling, Param, register


class _PerCorner(Component):
    """One linear element per listed corner, contributing ``value`` on the diagonal."""

    quantity: ClassVar[str] = ""

    def couplings(self, tracks):
        key = self.params[1].name
        return [CornerCoupling(self.name, self.quantity, (c,), ((1,),), key, self.values[key])
                for c in self.values["corners"]]


@register
class Spring(_PerCorner):
    """Linear coil spring, ``F = rate * X`` at each listed corner (X positive in bump)."""

    type_name = "spring"
    quantity = "stiffness"
    params = (
        Param("corners", "", "corners with one spring each", kind="corners"),
        Param("rate", "N/m", "spring rate at the wheel"),
    )


@register
class Damper(_PerCorner):
    """Linear damper, ``F = coefficient * dX/dt`` at each listed corner."""

    type_name = "damper"
    quantity = "damping"
    params = (
        Param("corners", "", "corners with one damper each", kind="corners"),
        Param("coefficient", "N s/m", "damping coefficient at the wheel"),
    )
