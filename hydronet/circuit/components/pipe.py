"""Pipe (line) between two nets: laminar resistance, inertance and volume from the fluid.

Stage: circuit; may import the foundation modules.
"""
from __future__ import annotations

import math

from hydronet.errors import ConnectivityError

from .base import Component, Param, register


@register
class Pipe(Component):
    """Rigid round pipe; Hagen-Poiseuille resistance ``128 mu L / (pi d^4)``.

    Ports: ``a``, ``b``. Needs ``[fluid] viscosity`` (Pa s) for its
    resistance and ``density`` (kg/m^3) for its inertance ``rho L / (pi d^2/4)``.
    """

    type_name = "pipe"
    ports = ("a", "b")
    hydraulic = True
    params = (
        Param("length", "m", "pipe length", limits="pipe_length"),
        Param("diameter", "m", "inner diameter", limits="pipe_diameter"),
    )

    @property
    def volume(self) -> float:
        """Fluid volume (m^3)."""
        return math.pi * self.values["diameter"] ** 2 / 4 * self.values["length"]

    def linear_resistance(self, fluid) -> float:
        """Laminar (Hagen-Poiseuille) resistance of the pipe.

        Parameters
        ----------
        fluid : Fluid
            The oil (its viscosity, Pa s).

        Returns
        -------
        float
            Resistance (Pa s/m^3).
        """
        mu = getattr(fluid, "viscosity", None)
        if mu is None:
            raise ConnectivityError(f"pipe {self.name}: its resistance needs the fluid's "
                                    "viscosity; add [fluid] viscosity (Pa s)")
        return 128.0 * mu * self.values["length"] / (math.pi * self.values["diameter"] ** 4)

    def inertance(self, fluid) -> float:
        """Inertance of the oil column, density x length / area.

        Parameters
        ----------
        fluid : Fluid
            The oil (its density, kg/m^3).

        Returns
        -------
        float
            Inertance (kg/m^4).
        """
        rho = getattr(fluid, "density", None)
        if rho is None:
            raise ConnectivityError(f"pipe {self.name}: its inertance needs the fluid's "
                                    "density; add [fluid] density (kg/m^3)")
        return rho * self.values["length"] / (math.pi * self.values["diameter"] ** 2 / 4)
