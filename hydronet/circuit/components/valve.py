"""Damper valve between two nets: linear, quadratic orifice or tabulated p-Q curve.

Stage: circuit; may import the foundation modules.
"""
from __future__ import annotations

import numpy as np

from hydronet.errors import ConnectivityError
from hydronet.numbers import as_number, interp, signed_square

from .base import Component, Param, register

MODELS = ("linear", "orifice", "table")


@register
class Valve(Component):
    """Two-port damper valve; pressure drop ``p_a - p_b`` as a function of flow a -> b.

    Models (key ``model``, default ``linear``):

    - ``linear``: ``dp = resistance * Q`` (Pa s/m^3).
    - ``orifice``: ``dp = coefficient * Q |Q|`` (Pa s^2/m^6), with
      ``coefficient_rebound`` for negative flow if the valve is asymmetric.
      Linear analyses need ``reference_flow`` (m^3/s) to define a secant
      resistance, since the slope at zero flow is zero.
    - ``table``: ``flow`` (m^3/s, increasing, negative = rebound) and
      ``pressure_drop`` (Pa) lists; bump/rebound asymmetry is in the data.
      The linear resistance is the slope at zero flow.
    """

    type_name = "valve"
    ports = ("a", "b")
    hydraulic = True
    params = (
        Param("model", "", "linear, orifice or table", required=False, kind="text"),
        Param("resistance", "Pa s/m^3", "linear resistance", required=False,
              limits="resistance"),
        Param("coefficient", "Pa s^2/m^6", "orifice coefficient in bump (a -> b)", required=False,
              limits="orifice"),
        Param("coefficient_rebound", "Pa s^2/m^6", "orifice coefficient in rebound",
              required=False, limits="orifice"),
        Param("reference_flow", "m^3/s", "flow at which an orifice is linearised",
              required=False, limits="flow"),
        Param("flow", "m^3/s", "tabulated flows, increasing", required=False, kind="numbers"),
        Param("pressure_drop", "Pa", "tabulated pressure drops", required=False, kind="numbers"),
    )

    @property
    def model(self) -> str:
        """The valve's flow model: ``linear``, ``orifice`` or ``table``."""
        return self.values.get("model", "linear")

    def check(self) -> list[tuple[str, str]]:
        """Problems with the valve's values (a model without its parameters, ...).

        Returns
        -------
        list of (str, str)
            ``(key, message)`` for each problem.
        """
        model = self.model
        if model not in MODELS:
            return [("model", f"unknown valve model {model!r}; use one of {', '.join(MODELS)}")]
        need = {"linear": ("resistance",), "orifice": ("coefficient",),
                "table": ("flow", "pressure_drop")}[model]
        problems = [(k, f"a {model} valve needs {k}; add it") for k in need
                    if k not in self.values]
        if model == "table" and not problems:
            q = np.asarray(self.values["flow"], float)
            dp = np.asarray(self.values["pressure_drop"], float)
            if q.size != dp.size or q.size < 3:
                problems.append(("flow", "flow and pressure_drop need the same length, "
                                 "at least 3 points"))
            elif np.any(np.diff(q) <= 0) or not q[0] < 0 < q[-1]:
                problems.append(("flow", "flow must increase strictly and span zero "
                                 "(negative = rebound, positive = bump)"))
            elif np.any(np.diff(dp) < 0):
                problems.append(("pressure_drop", "pressure_drop must not decrease with flow "
                                 "(a valve dissipates energy)"))
        return problems

    def pressure_drop(self, flow: np.ndarray) -> np.ndarray:
        """Pressure drop ``p_a - p_b`` across the valve.

        Parameters
        ----------
        flow : ndarray
            Flow from port a to port b (m^3/s).

        Returns
        -------
        ndarray
            Pressure drop (Pa), of the sign of ``flow``.
        """
        q = as_number(flow)  # complex when it carries a complex-step tangent
        if self.model == "linear":
            return self.values["resistance"] * q
        if self.model == "orifice":
            kb = self.values["coefficient"]
            kr = self.values.get("coefficient_rebound", kb)
            return np.where(np.real(q) >= 0, kb, kr) * signed_square(q)
        qt = np.asarray(self.values["flow"], float)
        dpt = np.asarray(self.values["pressure_drop"], float)
        dp0 = np.interp(0.0, qt, dpt)
        return interp(q, qt, dpt) - dp0

    def linear_resistance(self, fluid=None) -> float:
        """Resistance used by linear analyses.

        Parameters
        ----------
        fluid : Fluid, optional
            Unused (a valve's resistance does not depend on the oil); kept so that valves and pipes
            answer the same call.

        Returns
        -------
        float
            Resistance (Pa s/m^3): the linear value, or the orifice's slope at its
            ``reference_flow``, or the table's slope through zero flow.

        Raises
        ------
        ConnectivityError
            For an orifice without ``reference_flow``.
        """
        if self.model == "linear":
            return as_number(self.values["resistance"])
        if self.model == "orifice":
            qref = self.values.get("reference_flow")
            if qref is None:
                raise ConnectivityError(
                    f"valve {self.name}: a quadratic orifice has no resistance at zero flow; "
                    "set reference_flow (m^3/s) for linear analyses")
            kb = as_number(self.values["coefficient"])
            kr = as_number(self.values.get("coefficient_rebound", kb))
            qref = as_number(qref)
            return 0.5 * (kb + kr) * np.where(np.real(qref) < 0, -qref, qref)  # |q|, analytic
        qt = np.asarray(self.values["flow"], float)
        dpt = np.asarray(self.values["pressure_drop"], float)
        slopes = np.diff(dpt) / np.diff(qt)
        i = int(np.searchsorted(qt, 0.0))
        if qt[i] == 0.0 and 0 < i < qt.size - 1:  # zero is a knot: mean of both sides
            slope = float(0.5 * (slopes[i - 1] + slopes[i]))
        else:
            slope = float(slopes[i - 1])
        if slope <= 0:
            raise ConnectivityError(f"valve {self.name}: its table is flat at zero flow, so it "
                                    "has no linear resistance; give a slope at zero flow")
        return slope
