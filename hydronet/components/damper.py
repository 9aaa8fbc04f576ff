"""Corner shock absorber: one linear damper on each corner listed."""
from __future__ import annotations

from .base import Component, CornerCoupling, Param, register


@register
class Damper(Component):
    """Linear damper, ``F = coefficient * dX/dt`` at each listed corner."""

    type_name = "damper"
    params = (
        Param("corners", "", "corners with one damper each", kind="corners"),
        Param("coefficient", "N s/m", "damping coefficient at the wheel"),
    )

    def couplings(self, tracks):
        return [CornerCoupling(self.name, "damping", (c,), ((1,),), "coefficient",
                               self.values["coefficient"]) for c in self.values["corners"]]
