"""Pipe (line) between two nets: lumped, segmented or distributed, rigid or compliant wall.

Stage: circuit; may import the foundation modules.
"""
from __future__ import annotations

import math

import numpy as np

from hydronet.errors import ConnectivityError

from .base import Component, Param, register

MODELS = ("lumped", "segments", "distributed")
"""The pipe's models (key ``model``): one lumped element; ``segments`` lumped pi-sections in
series; the exact transmission line (:mod:`hydronet.linear.lines`)."""

DEFAULT_FREQUENCY = 50.0
"""Hz: the highest frequency of interest when a pipe names none (the top of the ride band)."""


@register
class Pipe(Component):
    """Round line; Hagen-Poiseuille resistance ``128 mu L / (pi d^4)``.

    Ports: ``a``, ``b``. Needs ``[fluid] viscosity`` (Pa s) for its resistance and
    ``density`` (kg/m^3) for its inertance ``rho L / (pi d^2/4)``; the ``segments`` and
    ``distributed`` models also need ``bulk_modulus`` (Pa), for the wave speed. The wall
    adds compliance through ``wall_thickness`` with ``wall_modulus`` (Korteweg), a hose's
    measured ``expansion`` coefficient, or a measured ``wave_speed``; without any of them the
    wall is rigid.
    """

    type_name = "pipe"
    ports = ("a", "b")
    hydraulic = True
    params = (
        Param("length", "m", "pipe length", limits="pipe_length"),
        Param("diameter", "m", "inner diameter", limits="pipe_diameter"),
        Param("model", "", "lumped (default), segments or distributed", required=False,
              kind="text"),
        Param("segments", "", "number of lumped segments of the segments model (default: "
              "from max_frequency)", required=False, limits="segment_count"),
        Param("max_frequency", "Hz", "highest frequency of interest: sets the segments or "
              "modes chosen automatically, and the lumped model's warning (default 50)",
              required=False, limits="frequency_of_interest"),
        Param("wall_thickness", "m", "wall thickness, with wall_modulus (Korteweg)",
              required=False, limits="wall_thickness"),
        Param("wall_modulus", "Pa", "Young's modulus of the wall, with wall_thickness "
              "(steel 2.1e11)", required=False, limits="wall_modulus"),
        Param("expansion", "1/Pa", "a hose's measured volumetric expansion (1/V) dV/dp",
              required=False, limits="expansion"),
        Param("wave_speed", "m/s", "measured wave speed in the filled line (at most the "
              "oil's)", required=False, limits="wave_speed"),
    )

    @property
    def model(self) -> str:
        """The pipe's model: ``lumped``, ``segments`` or ``distributed``."""
        return self.values.get("model", "lumped")

    @property
    def max_frequency(self) -> float:
        """Highest frequency of interest (Hz)."""
        return float(np.max(self.values.get("max_frequency", DEFAULT_FREQUENCY)))

    @property
    def volume(self) -> float:
        """Fluid volume (m^3)."""
        return math.pi * self.values["diameter"] ** 2 / 4 * self.values["length"]

    def check(self) -> list[tuple[str, str]]:
        """Problems with the pipe's keys taken together (model, segments, wall).

        Returns
        -------
        list of (str, str)
            ``(key, message)`` for each problem.
        """
        v = self.values
        if self.model not in MODELS:
            return [("model", f"unknown pipe model {self.model!r}; use one of "
                     f"{', '.join(MODELS)}")]
        problems = []
        for key in ("segments", "max_frequency"):   # they set the model's structure
            if key in v and np.ndim(v[key]) and np.ptp(np.asarray(v[key], float)) > 0:
                problems.append((key, f"{key} sets how the pipe is modelled: give one value "
                                 "for every design of a batch"))
        if self.model != "lumped" and any(np.ndim(v[k]) for k in v if k != "model"):
            problems.append(("model", f"a {self.model} pipe takes one design: sweep its "
                             "values with model = \"lumped\" in the file or --pipes lumped"))
        if problems:
            return problems
        if "segments" in v:
            n = np.asarray(v["segments"], float)
            if self.model != "segments":
                problems.append(("segments", "segments is the number of lumped segments of "
                                 'model = "segments"; set that model or remove segments'))
            elif np.any(n != np.round(n)):
                problems.append(("segments", f"{float(np.max(n)):g} must be a whole number "
                                 "of segments, at least 1"))
        wall = [k for k in ("wall_thickness", "wall_modulus") if k in v]
        if len(wall) == 1:
            other = "wall_modulus" if wall[0] == "wall_thickness" else "wall_thickness"
            problems.append((wall[0], f"{wall[0]} needs {other} (Korteweg's thin wall); "
                             "add it, or give expansion or wave_speed instead"))
        ways = [k for k in ("wall_thickness", "expansion", "wave_speed") if k in v]
        if len(wall) == 2 and "wall_thickness" not in ways:
            ways.append("wall_thickness")
        if len(ways) > 1:
            problems.append((ways[1], f"the wall's compliance is given twice ({' and '.join(ways)}"
                             "); keep one of wall_thickness with wall_modulus, expansion or "
                             "wave_speed"))
        return problems

    def fluid_problems(self, fluid) -> list[tuple[str, str]]:
        """Problems of the pipe with the circuit's oil: missing properties, a wave speed
        above the oil's.

        Parameters
        ----------
        fluid : Fluid
            The circuit's ``[fluid]``.

        Returns
        -------
        list of (str, str)
            ``(key, message with the fix)``, keys ``components.NAME.KEY``.
        """
        key = f"components.{self.name}"
        need = ["viscosity", "density", "bulk_modulus"] if self.model != "lumped" else (
            ["density"] if "wave_speed" in self.values else [])
        if any(k in self.values for k in ("wall_thickness", "expansion", "wave_speed")) \
                and "bulk_modulus" not in need:
            need.append("bulk_modulus")
        missing = [k for k in need if getattr(fluid, k, None) is None]
        if missing:
            why = (f"its {self.model} model" if self.model != "lumped" else "its wall")
            return [(key, f"pipe {self.name}: {why} needs [fluid] "
                     f"{' and '.join(missing)}; add {'them' if missing[1:] else 'it'}")]
        if "wave_speed" in self.values:
            oil = math.sqrt(fluid.bulk_modulus / fluid.density)
            c = np.asarray(self.values["wave_speed"], float)
            if np.any(c > oil * (1 + 1e-12)):
                return [(f"{key}.wave_speed", f"pipe {self.name}: wave_speed "
                         f"{float(np.max(c)):.6g} m/s is above the oil's own "
                         f"{oil:.6g} m/s (sqrt(bulk_modulus / density)); a wall only slows "
                         "the wave: give a lower wave speed or the oil's bulk modulus")]
        return []

    def wall_compliance(self, fluid):
        """The wall's share of the line's compliance, ``1/K_e - 1/K`` (1/Pa).

        Parameters
        ----------
        fluid : Fluid
            The oil (bulk modulus and density, for a given wave speed).

        Returns
        -------
        float or ndarray
            ``d / (E e)`` for a thin wall, the expansion coefficient for a hose,
            ``1 / (rho c^2) - 1 / K`` for a measured wave speed; 0 for a rigid wall.
        """
        v = self.values
        if "wall_thickness" in v and "wall_modulus" in v:
            return v["diameter"] / (v["wall_modulus"] * v["wall_thickness"])
        if "expansion" in v:
            return v["expansion"]
        if "wave_speed" in v:
            self._need(fluid, "bulk_modulus", "its wave speed")
            wall = 1.0 / (fluid.density * v["wave_speed"] ** 2) - 1.0 / fluid.bulk_modulus
            if isinstance(wall, (float, np.ndarray)):   # numbers (not the export's symbols):
                wall = np.maximum(wall, 0.0)   # the loader refuses a speed above the oil's
            return wall
        return 0.0

    def compliance(self, fluid):
        """The line's oil and wall compliance ``V / K_e`` (m^3/Pa); 0 for incompressible oil.

        Parameters
        ----------
        fluid : Fluid
            The oil (bulk modulus, Pa).

        Returns
        -------
        float or ndarray
        """
        if fluid.bulk_modulus is None:
            return 0.0
        return self.volume * (1.0 / fluid.bulk_modulus + self.wall_compliance(fluid))

    def effective_volume(self, fluid):
        """The oil volume that, at the fluid's bulk modulus, has the line's compliance
        (m^3): its volume for a rigid wall, more for a compliant one.

        Parameters
        ----------
        fluid : Fluid
            The oil.

        Returns
        -------
        float or ndarray
        """
        if fluid.bulk_modulus is None:
            return self.volume
        return self.compliance(fluid) * fluid.bulk_modulus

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
        mu = self._need(fluid, "viscosity", "its resistance")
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
        rho = self._need(fluid, "density", "its inertance")
        return rho * self.values["length"] / (math.pi * self.values["diameter"] ** 2 / 4)

    def _need(self, fluid, key: str, why: str) -> float:
        value = getattr(fluid, key, None)
        if value is None:
            unit = {"viscosity": "Pa s", "density": "kg/m^3", "bulk_modulus": "Pa"}[key]
            raise ConnectivityError(f"pipe {self.name}: {why} needs the fluid's {key}; add "
                                    f"[fluid] {key} ({unit})")
        return value
