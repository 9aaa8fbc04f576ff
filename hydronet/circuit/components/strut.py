"""Single-acting hydro-pneumatic strut at one corner.

Stage: circuit; may import the foundation modules.
"""
from __future__ import annotations

import math

from .base import Chamber, Component, Param, register


@register
class Strut(Component):
    """Single-acting strut: one full-bore chamber, squeezed in bump.

    Port: ``chamber``. Area ``A = pi bore^2 / 4``. A strut whose fluid volume
    has no ``working_pressure`` carries its share of the static load, which
    sets that pressure.
    """

    type_name = "strut"
    ports = ("chamber",)
    hydraulic = True
    params = (
        Param("corner", "", "corner the strut acts on", kind="corner"),
        Param("bore", "m", "piston diameter", limits="bore"),
        Param("dead_volume", "m^3", "fluid volume of the chamber at the static position",
              required=False, limits="dead_volume"),
    )

    @property
    def area(self) -> float:
        """Piston area (m^2)."""
        return math.pi * self.values["bore"] ** 2 / 4

    def chambers(self) -> list[Chamber]:
        """The one chamber of the strut (its area, squeezed in bump).

        Returns
        -------
        list of Chamber
        """
        return [Chamber(self.name, "chamber", self.values["corner"], +1, "A", self.area)]
