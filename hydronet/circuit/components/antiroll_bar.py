"""Anti-roll bar: a torsion spring between the two corners of one axle.

Stage: circuit; may import the foundation modules.
"""
from __future__ import annotations

from .base import LEFT_RIGHT_PAIRS, Component, CornerCoupling, Param, register


@register
class AntirollBar(Component):
    """Torsion bar of ``rate`` (N m/rad) across a left-right pair.

    The bar twists by ``(X_left - X_right) / length``; ``length`` defaults to
    the vehicle's track on that axle, so ``rate`` is then the bar's
    contribution to the axle roll stiffness. Strut-space stiffness:
    ``rate / length**2 * [[1, -1], [-1, 1]]``.
    """

    type_name = "antiroll_bar"
    params = (
        Param("corners", "", "the left and right corner of one axle", kind="corners"),
        Param("rate", "N m/rad", "torsional rate of the bar", limits="bar_rate"),
        Param("length", "m", "distance between the bar's links (default: the track)",
              required=False, limits="bar_length"),
    )

    def check(self):
        """Problems with the bar's values.

        Returns
        -------
        list of (str, str)
            ``(key, message)`` for each problem.
        """
        corners = self.values.get("corners")
        if isinstance(corners, list) and frozenset(corners) not in LEFT_RIGHT_PAIRS:
            return [("corners", f"an anti-roll bar joins the two corners of one axle, "
                     f"not {corners}; use [\"FL\", \"FR\"] or [\"RL\", \"RR\"]")]
        return []

    def axle(self) -> str:
        """The axle the bar joins: ``"front"`` or ``"rear"``."""
        return LEFT_RIGHT_PAIRS[frozenset(self.values["corners"])]

    def couplings(self, tracks):
        """The bar's stiffness between its two corners, in strut space.

        Parameters
        ----------
        tracks : dict
            ``"front"``/``"rear"`` -> track width (m); the bar's rate (N m/rad) acts over it.

        Returns
        -------
        list of CornerCoupling
            One coupling of the left and right strut deflections (N/m).
        """
        axle = self.axle()
        left, right = sorted(self.values["corners"], key=lambda c: c[1] != "L")
        if "length" in self.values:
            length_name, length = f"{self.name}.length", self.values["length"]
        else:
            length_name, length = f"w_{axle[0]}", tracks[axle]
        return [CornerCoupling(self.name, "stiffness", (left, right), ((1, -1), (-1, 1)),
                               "rate", self.values["rate"], length_name, length)]
