"""Gas-charged accumulator: the compliance of a fluid volume.

Stage: circuit; may import the foundation modules.
"""
from __future__ import annotations

import numpy as np

from .base import Component, Param, register


@register
class Accumulator(Component):
    """Diaphragm accumulator with polytropic gas, ``p V**gamma = const``.

    Port: ``port``. ``volume`` is the gas volume at ``precharge`` (the
    accumulator empty of oil). ``working_pressure`` is the static pressure of
    its fluid volume; omit it where the static load sets it (load-bearing
    struts).
    """

    type_name = "accumulator"
    ports = ("port",)
    hydraulic = True
    params = (
        Param("volume", "m^3", "gas volume at precharge", limits="gas_volume"),
        Param("precharge", "Pa", "gas pressure with no oil in the accumulator",
              limits="pressure"),
        Param("working_pressure", "Pa", "static pressure of the fluid volume", required=False,
              limits="pressure"),
        Param("gamma", "1", "polytropic exponent of the gas", limits="gamma"),
    )

    def check(self) -> list[tuple[str, str]]:
        """Problems with the accumulator's values.

        Returns
        -------
        list of (str, str)
            ``(key, message)`` for each problem (precharge above the working pressure, ...).
        """
        problems = []
        gamma = self.values.get("gamma")
        if gamma is not None:
            g = np.asarray(gamma)
            bad = ~((g > 1.0) & (g <= 1.67))
            if np.any(bad):
                problems.append(("gamma", f"gamma {np.broadcast_to(g, bad.shape)[bad].flat[0]:g}"
                                 " is outside (1, 1.67]; use 1.4 for adiabatic nitrogen or a "
                                 "value just above 1 for near-isothermal"))
        pw, pre = self.values.get("working_pressure"), self.values.get("precharge")
        if pw is not None and pre is not None:
            low = np.asarray(pw) < np.asarray(pre)
            if np.any(low):
                p, q = np.broadcast_arrays(pw, pre)
                problems.append(("working_pressure", f"working pressure {p[low].flat[0]:g} Pa "
                                 f"is below the precharge {q[low].flat[0]:g} Pa (the "
                                 "accumulator would be empty); raise working_pressure or lower "
                                 "precharge"))
        return problems
