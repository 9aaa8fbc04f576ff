"""Double-acting hydraulic cylinder at one corner.

Stage: circuit; may import the foundation modules.
"""
from __future__ import annotations

import math

import numpy as np

from .base import Chamber, Component, Param, register


@register
class Cylinder(Component):
    """Double-acting cylinder, body on the chassis, rod on the wheel.

    Ports: ``top`` (full bore, squeezed in bump) and ``bottom`` (annulus,
    grows in bump)::

        body  ===========
              |  top    |   A_top = pi bore^2 / 4
              |=========|   <- piston, moves up in bump
              | bottom  |   A_bottom = pi (bore^2 - rod^2) / 4
              ====| |====
                  | |  rod to the wheel
    """

    type_name = "cylinder"
    ports = ("top", "bottom")
    hydraulic = True
    params = (
        Param("corner", "", "corner the cylinder acts on", kind="corner"),
        Param("bore", "m", "piston diameter", limits="bore"),
        Param("rod", "m", "rod diameter", limits="rod"),
        Param("dead_volume", "m^3", "fluid volume of each chamber at the static position",
              required=False, limits="dead_volume"),
    )

    @property
    def area_top(self) -> float:
        """Full-bore area (m^2)."""
        return math.pi * self.values["bore"] ** 2 / 4

    @property
    def area_bottom(self) -> float:
        """Annulus area (m^2)."""
        return math.pi * (self.values["bore"] ** 2 - self.values["rod"] ** 2) / 4

    def check(self) -> list[tuple[str, str]]:
        """Problems with the cylinder's values (a rod at least as wide as the bore, ...).

        Returns
        -------
        list of (str, str)
            ``(key, message)`` for each problem.
        """
        bore, rod = self.values.get("bore"), self.values.get("rod")
        if bore is None or rod is None:
            return []
        bad = np.asarray(rod) >= np.asarray(bore)
        if np.any(bad):
            r, b = np.broadcast_arrays(rod, bore)
            return [("rod", f"rod diameter {r[bad].flat[0]:g} m must be smaller than bore "
                     f"{b[bad].flat[0]:g} m; make rod < bore")]
        return []

    def chambers(self) -> list[Chamber]:
        """The two chambers: ``top`` (bore area, squeezed in bump) and ``bottom`` (the
        annulus, bore minus rod area, grows in bump).

        Returns
        -------
        list of Chamber
        """
        corner = self.values["corner"]
        return [Chamber(self.name, "top", corner, +1, "A_top", self.area_top),
                Chamber(self.name, "bottom", corner, -1, "A_bottom", self.area_bottom)]
