"""Magic Formula tyre forces (thesis eqs 4.25-4.28), vectorised over tyres and time.

Pure slip with the thesis's coefficient structure (Pacejka 1989): longitudinal ``a0..a10``
and lateral ``b0..b13`` with the normal load ``F_z`` in kN, longitudinal slip in percent and
slip angle in degrees, forces in N::

    Y = D sin(C arctan(B x - E (B x - arctan(B x)))) + S_v
    Fx: C = a0, D = a1 Fz^2 + a2 Fz, BCD = (a3 Fz^2 + a4 Fz) exp(-a5 Fz),
        E = a6 Fz^2 + a7 Fz + a8, S_h = a9 Fz + a10, S_v = 0, x = kappa + S_h
    Fy: C = b0, D = b1 Fz^2 + b2 Fz, BCD = b3 sin(2 arctan(Fz / b4)) (1 - b5 |gamma|),
        E = b6 Fz + b7, S_h = b8 gamma + b9 Fz + b10, S_v = b11 Fz gamma + b12 Fz + b13,
        x = alpha + S_h

(The thesis prints ``x = alpha + S_hx`` for Fx and ``x = kappa + S_hy`` for Fy: the slips are
swapped in print; each force takes its own slip here.) The peak ``D`` scales with the road
friction coefficient ``mu`` (1 for the dry road the coefficients were measured on).
Combined slip (eqs 4.26-4.28): ``sigma_x = kappa / (1 + kappa)``,
``sigma_y = tan(alpha) / (1 + kappa)``, ``sigma = |(sigma_x, sigma_y)|``; each pure curve is
evaluated at ``sigma`` and shared in proportion ``sigma_x/sigma``, ``sigma_y/sigma``. A tyre
off the ground (``F_z <= 0``) carries no force.

The shipped set :data:`BAKKER_1987` is the passenger-car set of E. Bakker, L. Nyborg and
H. B. Pacejka, "Tyre modelling for use in vehicle dynamics studies", SAE paper 870421
(1987), Table 1 (camber and shift terms zero), in the thesis's notation.

Stage: timedomain; may import hydronet.ride and the stages below.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class MagicFormula:
    """Coefficients ``a`` (11, longitudinal) and ``b`` (14, lateral) of the Magic Formula."""

    a: tuple[float, ...]
    b: tuple[float, ...]
    source: str = ""

    def __post_init__(self):
        if len(self.a) != 11 or len(self.b) != 14:
            raise ValueError("a Magic Formula set needs 11 longitudinal (a0..a10) and 14 "
                             "lateral (b0..b13) coefficients")

    def pure_fx(self, kappa, fz, mu=1.0):
        """Longitudinal force (N) at slip ratio ``kappa`` (-) and load ``fz`` (N).

        Parameters
        ----------
        kappa : float or array_like
            Longitudinal slip ratio (dimensionless; 0.1 is 10 %).
        fz : float or array_like
            Tyre normal load (N); no force at or below zero.
        mu : float
            Road friction coefficient (dimensionless), scaling the peak ``D``.

        Returns
        -------
        float or numpy.ndarray
            Pure-slip longitudinal force (N), broadcast over the inputs.
        """
        a = self.a
        f = np.maximum(np.asarray(fz, float), 0.0) / 1000.0
        c = a[0]
        d = mu * (a[1] * f**2 + a[2] * f)
        bcd = (a[3] * f**2 + a[4] * f) * np.exp(-a[5] * f)
        e = a[6] * f**2 + a[7] * f + a[8]
        x = 100.0 * np.asarray(kappa, float) + a[9] * f + a[10]
        return _curve(x, bcd, c, d, e)

    def pure_fy(self, alpha, fz, mu=1.0, camber=0.0):
        """Lateral force (N) at slip angle ``alpha`` (rad) and load ``fz`` (N).

        Parameters
        ----------
        alpha : float or array_like
            Slip angle (rad).
        fz : float or array_like
            Tyre normal load (N); no force at or below zero.
        mu : float
            Road friction coefficient (dimensionless), scaling the peak ``D``.
        camber : float or array_like
            Camber angle (rad).

        Returns
        -------
        float or numpy.ndarray
            Pure-slip lateral force (N), broadcast over the inputs.
        """
        b = self.b
        f = np.maximum(np.asarray(fz, float), 0.0) / 1000.0
        g = np.degrees(camber)
        c = b[0]
        d = mu * (b[1] * f**2 + b[2] * f)
        bcd = b[3] * np.sin(2 * np.arctan(f / b[4])) * (1 - b[5] * np.abs(g))
        e = b[6] * f + b[7]
        x = np.degrees(np.asarray(alpha, float)) + b[8] * g + b[9] * f + b[10]
        return _curve(x, bcd, c, d, e) + (b[11] * f * g + b[12] * f + b[13]) * (f > 0)

    def combined(self, kappa, alpha, fz, mu=1.0):
        """``(Fx, Fy)`` (N) under combined slip (thesis eqs 4.26-4.28).

        Parameters
        ----------
        kappa : float or array_like
            Longitudinal slip ratio (dimensionless), limited to -0.999 (a locked wheel).
        alpha : float or array_like
            Slip angle (rad).
        fz : float or array_like
            Tyre normal load (N); no force at or below zero.
        mu : float
            Road friction coefficient (dimensionless).

        Returns
        -------
        tuple of numpy.ndarray
            Longitudinal and lateral force (N) in the wheel's axes, broadcast over the inputs.
        """
        kappa = np.maximum(np.asarray(kappa, float), -0.999)  # a locked wheel: kappa = -1
        alpha = np.asarray(alpha, float)
        sx = kappa / (1 + kappa)
        sy = np.tan(alpha) / (1 + kappa)
        s = np.hypot(sx, sy)
        safe = np.where(s > 1e-12, s, 1.0)
        fx0 = self.pure_fx(s / (1 - np.minimum(s, 0.999)), fz, mu)  # at kappa with sigma_x = s
        fy0 = self.pure_fy(np.arctan(s), fz, mu)
        fx = np.where(s > 1e-12, sx / safe * fx0, 0.0)
        fy = np.where(s > 1e-12, sy / safe * fy0, 0.0)
        return fx, fy


def _curve(x, bcd, c, d, e):
    with np.errstate(invalid="ignore", divide="ignore"):
        b = np.where(np.abs(c * d) > 0, bcd / (c * d), 0.0)
    bx = b * x
    return d * np.sin(c * np.arctan(bx - e * (bx - np.arctan(bx))))


BAKKER_1987 = MagicFormula(
    a=(1.65, -21.3, 1144.0, 49.6, 226.0, 0.069, -0.006, 0.056, 0.486, 0.0, 0.0),
    b=(1.30, -22.1, 1011.0, 1078.0, 1.82, 0.208, -0.354, 0.707, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    source="Bakker, Nyborg and Pacejka, SAE 870421 (1987), Table 1",
)
"""A published passenger-car coefficient set (see the module docstring)."""
