"""Bump stop: a stiff spring that engages past a clearance in bump (and rebound).

Stage: circuit; may import the foundation modules.
"""
from __future__ import annotations

import numpy as np

from .base import Component, Param, register


@register
class BumpStop(Component):
    """Bump (and rebound) stop at each listed corner.

    Force ``rate (X - bump_clearance)`` beyond ``bump_clearance`` in bump, and
    ``rate (X + rebound_clearance)`` beyond ``rebound_clearance`` in rebound (if given).
    Inactive at the static position, so linear analyses do not see it.
    """

    type_name = "bump_stop"
    params = (
        Param("corners", "", "corners with one stop each", kind="corners"),
        Param("rate", "N/m", "stop rate once engaged", limits="stop_rate"),
        Param("bump_clearance", "m", "travel in bump before the stop engages",
              limits="clearance"),
        Param("rebound_clearance", "m", "travel in rebound before the stop engages",
              required=False, limits="clearance"),
    )

    def force(self, x):
        """Stop force at a strut deflection.

        Parameters
        ----------
        x : float or ndarray
            Strut deflection (m, bump positive).

        Returns
        -------
        float or ndarray
            Force (N), positive resisting bump, zero inside the free travel.
        """
        k, cb = self.values["rate"], self.values["bump_clearance"]
        f = k * np.maximum(x - cb, 0.0)
        if "rebound_clearance" in self.values:
            f = f + k * np.minimum(x + self.values["rebound_clearance"], 0.0)
        return f
