"""Corner spring: one linear spring on each corner listed."""
from __future__ import annotations

from .base import Component, CornerCoupling, Param, register


@register
class Spring(Component):
    """Linear coil spring, ``F = rate * X`` at each listed corner (X positive in bump)."""

    type_name = "spring"
    params = (
        Param("corners", "", "corners with one spring each", kind="corners"),
        Param("rate", "N/m", "spring rate at the wheel"),
    )

    def couplings(self, tracks):
        return [CornerCoupling(self.name, "stiffness", (c,), ((1,),), "rate", self.values["rate"])
                for c in self.values["corners"]]
