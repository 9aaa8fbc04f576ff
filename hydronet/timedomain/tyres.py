"""Magic Formula tyre forces (thesis eqs 4.25-4.28), vectorised over tyres and time.

Pure slip, normal load ``F_z`` in kN, longitudinal slip in percent and slip angle in degrees,
forces in N::

    Y = D sin(C arctan(B x - E (B x - arctan(B x)))) + S_v,   B = BCD / (C D)

Each coefficient set is evaluated in the equation form it was published for (``form``):

- ``"1987"``, Bakker, Nyborg and Pacejka, SAE 870421 (1987)::

      Fx: C = a0, D = a1 Fz^2 + a2 Fz, BCD = (a3 Fz^2 + a4 Fz) exp(-a5 Fz),
          E = a6 Fz^2 + a7 Fz + a8, x = kappa (+ a9 Fz + a10, zero in the paper's set)
      Fy: C = b0, D = b1 Fz^2 + b2 Fz, BCD = b3 sin(b4 arctan(b5 Fz)),
          E = b6 Fz^2 + b7 Fz + b8, x = alpha

- ``"1989"``, the form the thesis prints (eqs 4.25, after Pacejka and Bakker 1989)::

      Fx: as 1987, with S_h = a9 Fz + a10
      Fy: C = b0, D = b1 Fz^2 + b2 Fz, BCD = b3 sin(2 arctan(Fz / b4)) (1 - b5 |gamma|),
          E = b6 Fz + b7, S_h = b8 gamma + b9 Fz + b10, S_v = b11 Fz gamma + b12 Fz + b13,
          x = alpha + S_h

The thesis prints the 1987 set's numbers in the 1989 form; evaluated so, its cornering
stiffness is about a third low (31-35 %) at the static loads and peaks at 1.82 kN instead of 5.6 kN
(see docs/validation.md). (The thesis also prints ``x = alpha + S_hx`` for Fx and
``x = kappa + S_hy`` for Fy: the slips are swapped in print; each force takes its own slip
here.) The peak ``D`` scales with the road friction coefficient ``mu`` (1 for the dry road the
coefficients were measured on). Combined slip (eqs 4.26-4.28): ``sigma_x = kappa / (1 +
kappa)``, ``sigma_y = tan(alpha) / (1 + kappa)``, ``sigma = |(sigma_x, sigma_y)|``; each pure
curve is evaluated at ``sigma`` and shared in proportion ``sigma_x/sigma``,
``sigma_y/sigma``. A tyre off the ground (``F_z <= 0``) carries no force.

The shipped set :data:`BAKKER_1987` is the passenger-car set of that paper, Table 1 (the
Michelin MXV8 205/60 R15 in many later texts), in its own 1987 form.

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
    form: str = "1989"
    """The equation form the set was published for: ``"1987"`` or ``"1989"``."""
    name: str = ""

    def __post_init__(self):
        sizes = {"1987": 9, "1989": 14}
        if self.form not in sizes:
            raise ValueError(f"Magic Formula form {self.form!r}: use 1987 or 1989")
        if len(self.a) != 11 or len(self.b) != sizes[self.form]:
            raise ValueError(f"a {self.form} Magic Formula set needs 11 longitudinal (a0..a10) "
                             f"and {sizes[self.form]} lateral (b0..b{sizes[self.form] - 1}) "
                             "coefficients")
        if not all(np.isfinite(self.a)) or not all(np.isfinite(self.b)):
            raise ValueError("Magic Formula coefficients must be finite numbers")

    def cornering_stiffness(self, fz) -> np.ndarray:
        """``BCD`` of the lateral force: its slope at zero slip (N/rad) at load ``fz`` (N).

        Parameters
        ----------
        fz : float or array_like
            Tyre normal load (N).

        Returns
        -------
        numpy.ndarray
            Cornering stiffness (N/rad).
        """
        b = self.b
        f = np.maximum(np.asarray(fz, float), 0.0) / 1000.0
        if self.form == "1987":
            bcd = b[3] * np.sin(b[4] * np.arctan(b[5] * f))
        else:
            bcd = b[3] * np.sin(2 * np.arctan(f / b[4]))
        return np.degrees(1.0) * bcd

    def kernel_source(self, numba: bool = False) -> str:
        """The generated kernel's ``tyre(kappa, ta, fz, mu, p, o)`` helper for this set (``ta``
        the tangent of the slip angle).

        Parameters
        ----------
        numba : bool
            Coefficients read from the parameter vector ``p`` (numba); else written in as
            literals (plain Python: an index costs more than the arithmetic).

        Returns
        -------
        str
        """
        import re

        from hydronet.timedomain.kernel_text import TYRE_HELPER
        source = TYRE_HELPER.replace("{LATERAL}", self.kernel_lateral())
        if numba:
            return source
        source = source.replace("    q = o + 11\n", "")
        source = re.sub(r"p\[o(?: \+ (\d+))?\]",
                        lambda m: repr(float(self.a[int(m.group(1) or 0)])), source)
        return re.sub(r"p\[q(?: \+ (\d+))?\]",
                      lambda m: repr(float(self.b[int(m.group(1) or 0)])), source)

    def kernel_parameters(self) -> list[float]:
        """The coefficients the numba helper reads from ``p``: ``a`` then ``b``.

        Returns
        -------
        list of float
        """
        return [float(x) for x in self.a] + [float(x) for x in self.b]

    def kernel_lateral(self) -> str:
        """The lateral part of the generated kernel's ``tyre`` helper, in this set's form
        (:func:`lateral_source`).

        Returns
        -------
        str
        """
        return lateral_source(self.form)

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
        if self.form == "1987":  # camber and shifts: zero in the published set
            bcd = b[3] * np.sin(b[4] * np.arctan(b[5] * f))
            e = b[6] * f**2 + b[7] * f + b[8]
            return _curve(np.degrees(np.asarray(alpha, float)), bcd, c, d, e)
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


def lateral_source(form: str) -> str:
    """The lateral part of the kernels' ``tyre`` helper in the Magic Formula ``form``.

    Parameters
    ----------
    form : {"1987", "1989"}

    Returns
    -------
    str
        Python source lines (indented four spaces) that set ``fy0`` from ``s`` (combined
        slip), ``f``, ``ff`` (load in kN and its square), ``d``, ``c``, ``cd`` and the
        coefficients ``p[q + k]``.
    """
    if form == "1987":
        return ("    bb = p[q + 3] * sin(p[q + 4] * atan(p[q + 5] * f)) / cd if cd != 0 "
                "else 0.0\n"
                "    e = p[q + 6] * ff + p[q + 7] * f + p[q + 8]\n"
                "    bx = bb * (57.29577951308232 * atan(s))\n"
                "    fy0 = d * sin(c * atan(bx - e * (bx - atan(bx))))\n")
    return ("    bb = p[q + 3] * sin(2 * atan(f / p[q + 4])) / cd if cd != 0 else 0.0\n"
            "    e = p[q + 6] * f + p[q + 7]\n"
            "    bx = bb * (57.29577951308232 * atan(s) + p[q + 9] * f + p[q + 10])\n"
            "    fy0 = d * sin(c * atan(bx - e * (bx - atan(bx))))\n"
            "    if f > 0:\n"
            "        fy0 += p[q + 12] * f + p[q + 13]\n")


def _curve(x, bcd, c, d, e):
    with np.errstate(invalid="ignore", divide="ignore"):
        b = np.where(np.abs(c * d) > 0, bcd / (c * d), 0.0)
    bx = b * x
    return d * np.sin(c * np.arctan(bx - e * (bx - np.arctan(bx))))


BAKKER_1987 = MagicFormula(
    a=(1.65, -21.3, 1144.0, 49.6, 226.0, 0.069, -0.006, 0.056, 0.486, 0.0, 0.0),
    b=(1.30, -22.1, 1011.0, 1078.0, 1.82, 0.208, 0.0, -0.354, 0.707),
    source="Bakker, Nyborg and Pacejka, SAE 870421 (1987), Table 1",
    form="1987", name="bakker-1987",
)
"""The published passenger-car set, in its 1987 form (see the module docstring)."""

THESIS_PRINT = MagicFormula(
    a=BAKKER_1987.a,
    b=(1.30, -22.1, 1011.0, 1078.0, 1.82, 0.208, -0.354, 0.707, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    source="the 1987 set's numbers in the 1989 form, as the thesis prints them (eq 4.25); kept "
    "to reproduce the thesis's own runs, not a published tyre",
    form="1989", name="thesis-print",
)
"""The thesis's evaluation of the set (wrong form: documented in docs/validation.md)."""

TYRES = {t.name: t for t in (BAKKER_1987, THESIS_PRINT)}
"""Named coefficient sets a vehicle file may give as ``tyre``."""


def tyre_model(spec: str):
    """The tyre a vehicle names: a built-in set (:data:`TYRES`) or a ``.tir`` file.

    Parameters
    ----------
    spec : str
        ``bakker-1987``, ``thesis-print`` or a path to a ``.tir`` file.

    Returns
    -------
    MagicFormula or TirTyre

    Raises
    ------
    CircuitFileError
        For an unknown name or a ``.tir`` file hydronet cannot read.
    """
    if spec in TYRES:
        return TYRES[spec]
    if str(spec).lower().endswith(".tir"):
        from hydronet.timedomain.tir import TirTyre
        return TirTyre(spec)
    from hydronet.errors import CircuitFileError, Problem
    raise CircuitFileError(str(spec), [Problem("tyre", f"no built-in tyre {spec!r} (built in: "
                                               f"{', '.join(TYRES)}) and not a .tir file")])
