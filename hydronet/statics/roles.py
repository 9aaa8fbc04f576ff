"""What each hydraulic circuit does: the modes its oil volume is pushed by.

A circuit is one fluid volume (nets joined by valves or pipes share a static pressure). The
oil pushed into volume ``v`` per unit of corner pattern ``m`` is ``r[v, m] = (G Phi)[v, m]``
(m^2, :attr:`hydronet.statics.symbolic.Derivation.volume_response`), and the volume's
stiffness in the corner-pattern basis is ``k_v r_v r_v^T``: its diagonal share per mode,
``r[v, m]^2 / sum_m r[v, m]^2``, says which modes the circuit stiffens and how much of its
stiffness goes to each. The shares are in the unit-corner-pattern basis (every pattern a
unit strut deflection at each corner), the only basis in which bounce, roll, pitch and warp
share one unit; they do not depend on the gas stiffness ``k_v``.

Stage: statics; may import hydronet.circuit and the foundation modules.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hydronet.circuit.modes import MODES
from hydronet.statics.model import SuspensionModel
from hydronet.statics.numeric import evaluate

SHARE_SHOWN = 0.005   # modes below half a percent of a circuit's stiffness are not named


@dataclass(frozen=True)
class CircuitRole:
    """One circuit (fluid volume) and the modes it stiffens.

    Attributes
    ----------
    volume : str
        Fluid volume name (as ``hydronet check`` prints it).
    nets : tuple of str
        Its nets, in file order.
    response : dict
        Mode -> oil pushed into the volume per unit corner pattern (m^2).
    """

    volume: str
    nets: tuple[str, ...]
    response: dict[str, float]

    @property
    def shares(self) -> dict[str, float]:
        """Mode -> share of the circuit's stiffness (dimensionless, sums to 1; all zero
        when no chamber moves the volume)."""
        total = sum(r * r for r in self.response.values())
        return {m: (r * r / total if total > 0 else 0.0) for m, r in self.response.items()}

    @property
    def modes(self) -> tuple[str, ...]:
        """The modes the circuit stiffens (share at least :data:`SHARE_SHOWN`), largest
        share first."""
        shares = self.shares
        return tuple(sorted((m for m in shares if shares[m] >= SHARE_SHOWN),
                            key=lambda m: -shares[m]))

    def words(self) -> str:
        """``"stiffens roll 94 %, warp 6 %"``, or what it does when no mode moves it."""
        if not self.modes:
            return "moved by no mode (no chamber strokes it)"
        shares = self.shares
        return "stiffens " + ", ".join(f"{m} {100 * shares[m]:.0f} %" for m in self.modes)


def circuit_roles(model: SuspensionModel) -> list[CircuitRole]:
    """The role of every circuit of ``model``, in the order of its fluid volumes.

    Parameters
    ----------
    model : SuspensionModel
        The model (its derivation and parameter values).

    Returns
    -------
    list of CircuitRole
        Empty for a circuit with no hydraulics.
    """
    volumes = model.circuit.network.volumes
    if not volumes:
        return []
    der = model.derivation
    r = np.atleast_2d(np.asarray(evaluate(der.volume_response, der, model.values), float))
    order = list(model.circuit.network.nets)
    return [CircuitRole(v.name, tuple(sorted(v.nets, key=order.index)),
                        {m: float(r[k, j]) for j, m in enumerate(MODES)})
            for k, v in enumerate(volumes)]
