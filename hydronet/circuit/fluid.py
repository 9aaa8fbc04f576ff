"""Hydraulic fluid properties (the optional ``[fluid]`` table).

Stage: circuit; may import the foundation modules.
"""
from __future__ import annotations

from dataclasses import dataclass

FLUID_FIELDS = {
    "density": "kg/m^3",
    "bulk_modulus": "Pa",
    "viscosity": "Pa s",
}


@dataclass(frozen=True)
class Fluid:
    """Fluid properties; a missing property is None and is an error only where used.

    Parameters
    ----------
    density : float, optional
        Mass density (kg/m^3), for pipe inertance.
    bulk_modulus : float, optional
        Effective bulk modulus (Pa). None means incompressible.
    viscosity : float, optional
        Dynamic viscosity (Pa s), for pipe resistance.
    """

    density: float | None = None
    bulk_modulus: float | None = None
    viscosity: float | None = None
