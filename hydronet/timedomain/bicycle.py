"""The linear bicycle (single-track) model of a 14-DOF vehicle: whole-vehicle mass at the
whole-vehicle centre of gravity, each axle's cornering stiffness from the tyre at its static
loads. It is the reference the 14-DOF's small-steer steady state equals
(``tests/test_steady_state.py``) and the model that scales NHTSA's manoeuvres.

Stage: timedomain; may import hydronet.ride and the stages below.
"""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Bicycle:
    """Bicycle-model data (SI units).

    Attributes
    ----------
    mass : float
        Whole-vehicle mass (kg).
    a, b : float
        Whole-vehicle CG to the front and rear axle (m).
    front, rear : float
        Axle cornering stiffness (N/rad, both tyres).
    """

    mass: float
    a: float
    b: float
    front: float
    rear: float

    @property
    def understeer_gradient(self) -> float:
        """``K = m (b C_r - a C_f) / (L C_f C_r)`` (rad per m/s^2)."""
        wheelbase = self.a + self.b
        return self.mass * (self.b * self.rear - self.a * self.front) / (
            wheelbase * self.front * self.rear)


def bicycle(vehicle) -> Bicycle:
    """The bicycle model of a FourteenDOF vehicle: unsprung masses at their axles, the tyre's
    cornering stiffness at each wheel's static load.

    Parameters
    ----------
    vehicle : FourteenDOF

    Returns
    -------
    Bicycle
    """
    v = vehicle.vehicle
    g, ms = v.gravity, v.sprung_mass
    muf, mur = v.unsprung_mass_front, v.unsprung_mass_rear
    m, wheelbase = ms + 2 * muf + 2 * mur, v.wheelbase
    a = (ms * v.cg_to_front_axle + 2 * mur * wheelbase) / m
    c_f = 2 * float(vehicle.tyre.cornering_stiffness(ms * g * v.cg_to_rear_axle / wheelbase / 2
                                                     + muf * g))
    c_r = 2 * float(vehicle.tyre.cornering_stiffness(ms * g * v.cg_to_front_axle / wheelbase / 2
                                                     + mur * g))
    return Bicycle(m, a, wheelbase - a, c_f, c_r)


def understeer_gradient(vehicle) -> float:
    """The bicycle model's understeer gradient (rad per m/s^2) of a FourteenDOF vehicle.

    Parameters
    ----------
    vehicle : FourteenDOF

    Returns
    -------
    float
    """
    return bicycle(vehicle).understeer_gradient
