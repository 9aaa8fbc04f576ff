"""The closed-loop driver of the 14-DOF vehicle: a path follower on a circle and a speed
controller, as ISO 4138's steady-state circular tests need them.

Path (steer) law, in road-wheel angle at the front axle, for a circle of radius ``R`` about
``(c_x, c_y)`` driven anticlockwise (``s = +1``, a left turn) or clockwise (``s = -1``)::

    delta = s (L / R + K_y e_y + K_chi e_chi),   e_y = rho - R (m, outside positive)
    e_chi = s wrap(theta + s pi / 2 - chi)       (rad, course pointing outward positive)
    K_y = L w^2 / u^2,  K_chi = 2 zeta w L / u   (u >= 1 m/s)

with ``rho`` the distance of the sprung CG from the centre, ``theta`` its bearing from the
centre, ``chi = psi + atan2(v, u)`` the course of the CG, and ``L`` the wheelbase. For a
kinematic car this makes the lateral error a second-order system of natural frequency ``w``
and damping ratio ``zeta`` whatever the speed (``e_y'' + 2 zeta w e_y' + w^2 e_y = 0``); the
feedforward is the kinematic angle, so an understeering car settles a little outside the
circle (``e_y = (delta - L / R) u^2 / (L w^2)``, centimetres at the gains here), which the
metrics see as the radius actually driven (``u / r``).

Speed law: a drive torque ``T = m R_w K_v (u* - u)`` shared between the wheels by
``shares`` (``u*`` the target speed input, m/s), added to the manoeuvre's torques. A
proportional law holds a speed step to ``F_drag / (m K_v)`` (hundredths of a m/s); the
results report the speeds actually held.

The generated kernel reads these settings from the first :data:`SLOTS` entries of its
parameter vector (:func:`parameters`), so one compiled kernel serves runs with and without
a driver.

Stage: timedomain; may import hydronet.ride and the stages below.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

LAYOUT = ("path_on", "centre_x", "centre_y", "radius", "direction", "bandwidth", "damping",
          "torque_per_speed_error", "share_FL", "share_FR", "share_RL", "share_RR")
"""The names of the driver parameters, in order (m, rad/s, N s)."""
SLOTS = len(LAYOUT)
"""Entries of the kernel's parameter vector that hold the driver (:func:`parameters`)."""


@dataclass(frozen=True)
class Driver:
    """Settings of the closed-loop driver (SI units).

    Parameters
    ----------
    radius : float, optional
        Radius of the circle to follow (m, positive: a left turn); None for no path
        following (the manoeuvre's steer is applied open loop).
    centre : (float, float), optional
        Centre of the circle in the earth frame (m); default the circle tangent to the
        entry line (the X axis at the origin), ``(0, radius)``.
    bandwidth : float
        Natural frequency ``w`` of the lateral-error loop (rad/s).
    damping : float
        Damping ratio ``zeta`` of the lateral-error loop (dimensionless).
    speed_control : bool
        Whether a drive torque holds the manoeuvre's target speed.
    speed_gain : float
        ``K_v`` (1/s): the torque per unit speed error is ``m R_w K_v``.
    shares : tuple of 4 float
        Share of the drive torque at FL, FR, RL, RR (sum 1).
    """

    radius: float | None = None
    centre: tuple[float, float] | None = None
    bandwidth: float = 1.2
    damping: float = 1.5
    speed_control: bool = False
    speed_gain: float = 4.0
    shares: tuple[float, float, float, float] = (0.25, 0.25, 0.25, 0.25)

    def __post_init__(self):
        if self.radius is not None and not (math.isfinite(self.radius)
                                            and 5.0 <= abs(self.radius) <= 1e4):
            raise ValueError(f"driver radius {self.radius!r} m: give a finite radius of "
                             "5 m to 10 km (negative for a right turn)")
        for name, value, hi in (("bandwidth", self.bandwidth, 20.0),
                                ("damping", self.damping, 10.0),
                                ("speed_gain", self.speed_gain, 100.0)):
            if not (math.isfinite(value) and 0 < value <= hi):
                raise ValueError(f"driver {name} {value!r}: give a finite value in (0, {hi:g}]")
        shares = np.asarray(self.shares, float)
        if shares.shape != (4,) or not np.all(np.isfinite(shares)) or (shares < 0).any() \
                or abs(shares.sum() - 1) > 1e-9:
            raise ValueError(f"driver shares {self.shares!r}: give four non-negative shares "
                             "(FL, FR, RL, RR) that sum to 1")

    @property
    def centre_xy(self) -> tuple[float, float]:
        """The circle's centre (m, earth frame)."""
        if self.centre is not None:
            return float(self.centre[0]), float(self.centre[1])
        return 0.0, float(self.radius or 0.0)


def parameters(driver: Driver | None, vehicle) -> np.ndarray:
    """The :data:`SLOTS` kernel parameters of ``driver`` on ``vehicle`` (a FourteenDOF), in
    the order of :data:`LAYOUT`.

    Parameters
    ----------
    driver : Driver or None
        None: no driver (every slot zero).
    vehicle : FourteenDOF
        The vehicle (its mass and wheel radius scale the speed gain).

    Returns
    -------
    numpy.ndarray, shape (SLOTS,)
    """
    p = np.zeros(SLOTS)
    if driver is None:
        return p
    if driver.radius is not None:
        cx, cy = driver.centre_xy
        p[0:7] = (1.0, cx, cy, abs(driver.radius), math.copysign(1.0, driver.radius),
                  driver.bandwidth, driver.damping)
    if driver.speed_control:
        p[7] = vehicle.mass * vehicle.vehicle.wheel_radius * driver.speed_gain
        p[8:12] = driver.shares
    return p





def law(p: np.ndarray, y: np.ndarray, target_speed: float, wheelbase: float,
        steer_front: float) -> tuple[float | None, np.ndarray]:
    """The driver's steer input and drive torques at state ``y`` (the numpy reference of the
    kernel's lines, :func:`kernel_lines`).

    Parameters
    ----------
    p : numpy.ndarray, shape (SLOTS,)
        :func:`parameters`.
    y : numpy.ndarray
        The vehicle's state (X, Y in m; psi in rad; u, v in m/s first).
    target_speed : float
        The speed to hold (m/s).
    wheelbase : float
        L (m).
    steer_front : float
        Front road-wheel angle per unit steer input.

    Returns
    -------
    (float or None, numpy.ndarray)
        The steer input (rad at unit gain; None without path following) and the drive
        torques FL..RR to add (N m).
    """
    X, Y, psi, u, v = y[:5]
    steer = None
    if p[0] != 0:
        s, radius = p[4], p[3]
        dx, dy = X - p[1], Y - p[2]
        rho = math.hypot(dx, dy)
        chi = psi + math.atan2(v, u)
        e = math.atan2(dy, dx) + s * math.pi / 2 - chi
        e_chi = s * math.atan2(math.sin(e), math.cos(e))
        uu = max(u, 1.0)
        w, zeta = p[5], p[6]
        delta = s * (wheelbase / radius + wheelbase * w * w / (uu * uu) * (rho - radius)
                     + 2 * zeta * w * wheelbase / uu * e_chi)
        steer = delta / steer_front
    torque = p[8:12] * (p[7] * (target_speed - u)) if p[7] != 0 else np.zeros(4)
    return steer, torque


def kernel_lines(c, wheelbase: float, steer_front: float) -> list[str]:
    """Lines of the generated kernel computing ``steer`` (rad) and the drive torques
    ``dq0``..``dq3`` (N m) from the driver slots ``p[0:SLOTS]`` (:func:`law` in scalar form).

    Parameters
    ----------
    c : callable
        The writer's constant: a number -> its expression (``p[k]``).
    wheelbase : float
        L (m).
    steer_front : float
        Front road-wheel angle per unit steer input.

    Returns
    -------
    list of str
    """
    L = c(wheelbase)
    gain = c(1.0 / steer_front) if steer_front else "0.0"
    return [
        "steer = u[0]",
        "if p[0] != 0.0:",
        "    ex = y[0] - p[1]; ey = y[1] - p[2]",
        "    rho = sqrt(ex * ex + ey * ey)",
        "    e = atan2(ey, ex) + p[4] * 1.5707963267948966 - (y[2] + atan2(y[4], y[3]))",
        "    ec = p[4] * atan2(sin(e), cos(e))",
        "    uu = y[3] if y[3] > 1.0 else 1.0",
        f"    steer = {gain} * p[4] * ({L} / p[3] + {L} * p[5] * p[5] / (uu * uu) * (rho - p[3])"
        f" + 2.0 * p[6] * p[5] * {L} / uu * ec)",
        "dq = p[7] * (u[17] - y[3]) if p[7] != 0.0 else 0.0",
        "dq0 = p[8] * dq; dq1 = p[9] * dq; dq2 = p[10] * dq; dq3 = p[11] * dq",
    ]
