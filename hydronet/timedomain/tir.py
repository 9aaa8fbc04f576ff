"""Magic Formula tyres from ``.tir`` property files (MF-Tyre 5.2 and 6.1 families).

Steady-state forces at zero camber and nominal inflation pressure (the 14-DOF vehicle has no
camber and no pressure state), with the file's scaling factors (``L*``), after Pacejka, *Tire
and Vehicle Dynamics* (2012), section 4.3.2, in the ISO-W axes of the file (slip angle
``alpha_ISO = -alpha`` of hydronet's convention; with the files' negative ``PKY1`` a positive
hydronet slip angle then gives a positive (leftward) side force, as the built-in sets do; the
longitudinal slip ratio is the same)::

    dfz = (Fz - FNOMIN LFZO) / (FNOMIN LFZO),  alpha* = tan(alpha_ISO)
    Fx0 = Dx sin(Cx atan(Bx kx - Ex (Bx kx - atan(Bx kx)))) + SVx,  kx = kappa + SHx
        Cx = PCX1 LCX, Dx = (PDX1 + PDX2 dfz) LMUX mu Fz,
        Ex = (PEX1 + PEX2 dfz + PEX3 dfz^2)(1 - PEX4 sgn kx) LEX,
        Kx = Fz (PKX1 + PKX2 dfz) exp(PKX3 dfz) LKX, Bx = Kx / (Cx Dx)
        SHx = (PHX1 + PHX2 dfz) LHX, SVx = Fz (PVX1 + PVX2 dfz) LVX LMUX
    Fy0 = Dy sin(Cy atan(By ay - Ey (By ay - atan(By ay)))) + SVy,  ay = alpha* + SHy
        Cy = PCY1 LCY, Dy = (PDY1 + PDY2 dfz) LMUY mu Fz,
        Ey = (PEY1 + PEY2 dfz)(1 - PEY3 sgn ay) LEY,
        Ky = PKY1 FNOMIN LFZO sin(q atan(Fz / (PKY2 FNOMIN LFZO))) LKY   (q = PKY4 in 6.1, 2 in 5.2)
        By = Ky / (Cy Dy), SHy = (PHY1 + PHY2 dfz) LHY, SVy = Fz (PVY1 + PVY2 dfz) LVY LMUY
    combined: Fx = Gxa Fx0, Fy = Gyk Fy0 + SVyk with the cosine weighting functions
        Gxa = cos(RCX1 atan(Bxa as - REX (Bxa as - atan(Bxa as)))) / (same at as = RHX1),
        Bxa = RBX1 cos(atan(RBX2 kappa)) LXAL, as = alpha* + RHX1, REX = REX1 + REX2 dfz
        Gyk likewise with RBY1 cos(atan(RBY2 (alpha* - RBY3))) LYKA, RCY1, REY1 + REY2 dfz,
        ks = kappa + RHY1 + RHY2 dfz,
        SVyk = (Dy / LMUY...) = mu_y Fz (RVY1 + RVY2 dfz) cos(atan(RVY4 alpha*))
               sin(RVY5 atan(RVY6 kappa)) LVYKA
    (without any R coefficient the file has no combined-slip reduction: Fx = Fx0, Fy = Fy0)

The formula is written once, as the scalar source of the generated kernel's ``tyre`` helper
(:meth:`TirTyre.kernel_source`); the numpy reference evaluates the same function.

Stage: timedomain; may import hydronet.ride and the stages below.
"""
from __future__ import annotations

import math
import re
from functools import cached_property
from pathlib import Path

import numpy as np

from hydronet.errors import CircuitFileError, Problem

FITTYPS = {6: "5.2", 21: "5.2", 61: "6.1", 62: "6.2"}
"""FITTYP values read, and the Magic Formula version each names (5.2 family: PAC2002 files
write 6 or 21; 6.1 and 6.2 share their steady-state force equations)."""
REQUIRED = ("FNOMIN", "PCX1", "PDX1", "PKX1", "PCY1", "PDY1", "PKY1", "PKY2")
"""Keys a file must give."""
SCALING = ("LFZO", "LCX", "LMUX", "LEX", "LKX", "LHX", "LVX", "LCY", "LMUY", "LEY", "LKY",
           "LHY", "LVY", "LXAL", "LYKA", "LVYKA")
"""Scaling factors (1 when absent)."""
COEFFICIENTS = ("PDX2", "PEX1", "PEX2", "PEX3", "PEX4", "PKX2", "PKX3", "PHX1", "PHX2", "PVX1",
                "PVX2", "PDY2", "PEY1", "PEY2", "PEY3", "PHY1", "PHY2", "PVY1", "PVY2",
                "RBX1", "RBX2", "RCX1", "REX1", "REX2", "RHX1", "RBY1", "RBY2", "RBY3",
                "RCY1", "REY1", "REY2", "RHY1", "RHY2", "RVY1", "RVY2", "RVY4", "RVY5", "RVY6")
"""Coefficients read (0 when absent; ``PKY4`` is 2 when absent)."""
DATA_FIELDS = SCALING + COEFFICIENTS + REQUIRED + ("KY4", "COMBINED")
"""The data kernel's order of a file's coefficients (``KY4``: the exponent of the cornering
stiffness's load curve; ``COMBINED``: 1 with the combined-slip reduction, else 0)."""
MAX_TIR_BYTES = 1 << 20
"""The largest .tir file read (1 MiB)."""

SOURCE = '''
def tyre(kappa, ta, fz, mu, p, o):
    """MF-Tyre {version} from {name} (steady state, zero camber): (Fx, Fy) in N; ta is the
    tangent of the slip angle (hydronet's sign)."""
    if fz <= 0.0:
        return 0.0, 0.0
    if kappa < -0.999:
        kappa = -0.999
    fz0 = {FNOMIN} * {LFZO}
    dfz = (fz - fz0) / fz0
    a = -ta  # tan of the ISO slip angle
    kx = kappa + ({PHX1} + {PHX2} * dfz) * {LHX}
    cx = {PCX1} * {LCX}
    dx = ({PDX1} + {PDX2} * dfz) * {LMUX} * mu * fz
    ex = ({PEX1} + {PEX2} * dfz + {PEX3} * dfz * dfz) * (1.0 - {PEX4} * copysign(1.0, kx)) * {LEX}
    if ex > 1.0:
        ex = 1.0
    kxk = fz * ({PKX1} + {PKX2} * dfz) * exp({PKX3} * dfz) * {LKX}
    bx = kxk / (cx * dx) if cx * dx != 0.0 else 0.0
    fx0 = dx * sin(cx * atan(bx * kx - ex * (bx * kx - atan(bx * kx)))) \\
        + fz * ({PVX1} + {PVX2} * dfz) * {LVX} * {LMUX}
    ay = a + ({PHY1} + {PHY2} * dfz) * {LHY}
    cy = {PCY1} * {LCY}
    dy = ({PDY1} + {PDY2} * dfz) * {LMUY} * mu * fz
    ey = ({PEY1} + {PEY2} * dfz) * (1.0 - {PEY3} * copysign(1.0, ay)) * {LEY}
    if ey > 1.0:
        ey = 1.0
    kya = {PKY1} * fz0 * sin({KY4} * atan(fz / ({PKY2} * fz0))) * {LKY}
    by = kya / (cy * dy) if cy * dy != 0.0 else 0.0
    fy0 = dy * sin(cy * atan(by * ay - ey * (by * ay - atan(by * ay)))) \\
        + fz * ({PVY1} + {PVY2} * dfz) * {LVY} * {LMUY}
    if {COMBINED}:
        bxa = {RBX1} * cos(atan({RBX2} * kappa)) * {LXAL}
        exa = {REX1} + {REX2} * dfz
        s0 = {RHX1}
        g0 = cos({RCX1} * atan(bxa * s0 - exa * (bxa * s0 - atan(bxa * s0))))
        s1 = a + {RHX1}
        gx = cos({RCX1} * atan(bxa * s1 - exa * (bxa * s1 - atan(bxa * s1)))) / g0
        byk = {RBY1} * cos(atan({RBY2} * (a - {RBY3}))) * {LYKA}
        eyk = {REY1} + {REY2} * dfz
        h = {RHY1} + {RHY2} * dfz
        g0 = cos({RCY1} * atan(byk * h - eyk * (byk * h - atan(byk * h))))
        k1 = kappa + h
        gy = cos({RCY1} * atan(byk * k1 - eyk * (byk * k1 - atan(byk * k1)))) / g0
        svyk = ({PDY1} + {PDY2} * dfz) * {LMUY} * mu * fz * ({RVY1} + {RVY2} * dfz) \\
            * cos(atan({RVY4} * a)) * sin({RVY5} * atan({RVY6} * kappa)) * {LVYKA}
        return gx * fx0, gy * fy0 + svyk
    return fx0, fy0
'''


def data_source(name: str = "tir_tyre") -> str:
    """The formula as the data kernel's helper ``name(kappa, ta, fz, mu, p, o)``, reading the
    coefficients from ``p[o:]`` in :data:`DATA_FIELDS` order (the same text as
    :meth:`TirTyre.kernel_source`, with indices for literals).

    Parameters
    ----------
    name : str
        The helper's name.

    Returns
    -------
    str
    """
    fields = {k: f"p[o + {i}]" for i, k in enumerate(DATA_FIELDS)}
    fields["COMBINED"] = f"p[o + {DATA_FIELDS.index('COMBINED')}] != 0.0"
    fields["version"], fields["name"] = "5.2/6.1", "the data vector"
    return SOURCE.format(**fields).replace("def tyre(", f"def {name}(", 1)


def read_tir(path: str | Path) -> dict[str, float]:
    """The numeric entries of a ``.tir`` file: ``KEY = value $ comment`` lines, upper-cased.

    Parameters
    ----------
    path : str or Path

    Returns
    -------
    dict
        Key -> float (strings are left out, except ``FITTYP``, read as a number).

    Raises
    ------
    CircuitFileError
        For a file that cannot be read, is over :data:`MAX_TIR_BYTES`, or gives a key twice.
    """
    from hydronet.files import read_text
    path = Path(path)
    try:
        if path.stat().st_size > MAX_TIR_BYTES:
            raise CircuitFileError(str(path), [Problem("file", f"over {MAX_TIR_BYTES:,} bytes; a "
                                                       ".tir file is a few kB")])
        text = read_text(path)
    except OSError as exc:
        raise CircuitFileError(str(path), [Problem("file", f"cannot read it ({exc.strerror or exc})"
                                                   "; check the path")]) from None
    values: dict[str, float] = {}
    problems = []
    for number, line in enumerate(text.splitlines(), 1):
        body = line.split("$", 1)[0].strip()
        m = re.fullmatch(r"([A-Za-z_][A-Za-z0-9_]*)\s*=\s*(\S+)", body)
        if not m:
            continue
        key, raw = m.group(1).upper(), m.group(2).strip("'\"")
        try:
            value = float(raw)
        except ValueError:
            continue  # text entries (units, file names)
        if key in values:
            problems.append(Problem(f"line {number}", f"{key} is given twice"))
        values[key] = value
    if problems:
        raise CircuitFileError(str(path), problems)
    return values


class TirTyre:
    """A Magic Formula tyre read from a ``.tir`` file (see the module docstring).

    Parameters
    ----------
    path : str or Path
        The property file.

    Raises
    ------
    CircuitFileError
        For an unsupported ``FITTYP``, a missing required coefficient, a value that is not
        finite, or a zero nominal load.
    """

    form = "tir"

    def __init__(self, path: str | Path):
        self.path = Path(path)
        values = read_tir(self.path)
        problems = []
        fittyp = values.get("FITTYP")
        if fittyp is None or not math.isfinite(fittyp) or int(fittyp) != fittyp \
                or int(fittyp) not in FITTYPS:
            problems.append(Problem("FITTYP", f"{fittyp!r} is not a Magic Formula version hydronet "
                                    "reads; it reads MF-Tyre 5.2 (FITTYP 6 or 21) and 6.1/6.2 "
                                    "(61, 62)"))
        for key in REQUIRED:
            if key not in values:
                problems.append(Problem(key, "missing: a .tir file gives it"))
        for key, value in values.items():
            if not math.isfinite(value):
                problems.append(Problem(key, f"{value!r} is not a finite number"))
        if not 1.0 <= values.get("FNOMIN", 1.0) <= 1e6:
            problems.append(Problem("FNOMIN", "the nominal load must lie in 1 N .. 1000 kN"))
        for key, lo, hi, what in (("LFZO", 1e-3, 1e3, "a scaling factor"),
                                  ("PKY2", 1e-3, 1e3, "the load of peak cornering stiffness "
                                   "over FNOMIN"),
                                  ("PCX1", 1e-3, 10.0, "a shape factor"),
                                  ("PCY1", 1e-3, 10.0, "a shape factor")):
            value = values.get(key, 1.0)
            if math.isfinite(value) and not lo <= abs(value) <= hi:
                problems.append(Problem(key, f"{value!r}: {what} must lie in {lo:g} .. {hi:g} "
                                        "in size"))
        if problems:
            raise CircuitFileError(str(self.path), problems)
        self.fittyp = int(fittyp)
        self.version = FITTYPS[self.fittyp]
        self.values = values
        self.name = self.path.stem
        self.source = f"{self.path.name} (MF-Tyre {self.version})"

    @property
    def vertical_stiffness(self) -> float | None:
        """The file's ``VERTICAL_STIFFNESS`` (N/m), if it gives one."""
        return self.values.get("VERTICAL_STIFFNESS")

    @property
    def vertical_damping(self) -> float | None:
        """The file's ``VERTICAL_DAMPING`` (N s/m), if it gives one."""
        return self.values.get("VERTICAL_DAMPING")

    def relaxation_coefficients(self) -> tuple[float, float, float] | None:
        """``(a, b, R0)`` of the MF-Tyre 5.2 lateral relaxation length
        ``sigma = a sin(2 atan(Fz / b)) R0`` (m), with ``a = PTY1 LSGAL`` and
        ``b = PTY2 FNOMIN LFZO`` (N), or None when the file gives no ``PTY1``/``PTY2``.

        Returns
        -------
        tuple of float, or None
        """
        v = self.values
        if "PTY1" not in v or "PTY2" not in v:
            return None
        r0 = v.get("UNLOADED_RADIUS")
        b = v["PTY2"] * v["FNOMIN"] * v.get("LFZO", 1.0)
        if r0 is None or not (0 < r0 < 10 and 0 < b and 0 < v["PTY1"] * v.get("LSGAL", 1.0)):
            raise CircuitFileError(str(self.path), [Problem(
                "PTY1", "the relaxation length needs positive PTY1, PTY2 and UNLOADED_RADIUS "
                "(m, under 10 m)")])
        return v["PTY1"] * v.get("LSGAL", 1.0), b, r0

    def kernel_source(self, numba: bool = False) -> str:
        """The ``tyre(kappa, ta, fz, mu, p, o)`` helper (``ta`` the tangent of the slip angle)
        with the coefficients as literals.

        Parameters
        ----------
        numba : bool
            Unused (literals suit both targets); kept to answer as the Magic Formula sets do.

        Returns
        -------
        str
        """
        fields = {k: repr(value) for k, value in self._fields().items()}
        fields["COMBINED"] = "True" if self._fields()["COMBINED"] else "False"
        fields["version"], fields["name"] = self.version, self.path.name
        return SOURCE.format(**fields)

    def kernel_parameters(self) -> list[float]:
        """Entries for the kernel's parameter vector: none (literals in the source)."""
        return []

    def data_coefficients(self) -> list[float]:
        """The file's coefficients in :data:`DATA_FIELDS` order, for the data kernel (which
        reads them from its vector: one compiled tyre for every file).

        Returns
        -------
        list of float
        """
        fields = self._fields()
        return [float(fields[k]) for k in DATA_FIELDS]

    def _fields(self) -> dict[str, float]:
        """Every coefficient the formula reads, with the file's defaults applied."""
        v = self.values
        fields = {k: float(v.get(k, 1.0)) for k in SCALING}
        fields.update({k: float(v.get(k, 0.0)) for k in COEFFICIENTS + REQUIRED})
        fields["KY4"] = float(v.get("PKY4", 2.0)) if self.version != "5.2" else 2.0
        fields["COMBINED"] = 1.0 if v.get("RBX1", 0.0) or v.get("RBY1", 0.0) else 0.0
        return fields

    @cached_property
    def _scalar(self):
        scope = {name: getattr(math, name) for name in
                 ("sin", "cos", "tan", "atan", "exp", "copysign", "sqrt")}
        exec(self.kernel_source(), scope)  # noqa: S102 - our own generated source
        return scope["tyre"]

    def combined(self, kappa, alpha, fz, mu=1.0):
        """``(Fx, Fy)`` (N) under combined slip, in hydronet's wheel axes.

        Parameters
        ----------
        kappa : float or array_like
            Longitudinal slip ratio (dimensionless).
        alpha : float or array_like
            Slip angle (rad, hydronet's sign).
        fz : float or array_like
            Normal load (N).
        mu : float
            Road friction coefficient (dimensionless).

        Returns
        -------
        tuple of numpy.ndarray
        """
        k, a, f = np.broadcast_arrays(np.asarray(kappa, float),
                                      np.tan(np.asarray(alpha, float)), np.asarray(fz, float))
        out = [self._scalar(x, y, z, mu, None, 0) for x, y, z in zip(k.ravel(), a.ravel(),
                                                                      f.ravel())]
        fx = np.array([o[0] for o in out]).reshape(k.shape)
        fy = np.array([o[1] for o in out]).reshape(k.shape)
        return fx, fy

    def pure_fx(self, kappa, fz, mu=1.0):
        """Longitudinal force (N) at slip ratio ``kappa`` alone.

        Parameters
        ----------
        kappa, fz : float or array_like
            Slip ratio (dimensionless), load (N).
        mu : float

        Returns
        -------
        numpy.ndarray
        """
        return self.combined(kappa, 0.0, fz, mu)[0]

    def pure_fy(self, alpha, fz, mu=1.0, camber=0.0):
        """Lateral force (N) at slip angle ``alpha`` (rad) alone (camber must be zero).

        Parameters
        ----------
        alpha, fz : float or array_like
            Slip angle (rad), load (N).
        mu : float
        camber : float
            Zero: the file's camber terms are not evaluated.

        Returns
        -------
        numpy.ndarray
        """
        return self.combined(0.0, alpha, fz, mu)[1]

    def cornering_stiffness(self, fz) -> np.ndarray:
        """Slope of the lateral force at zero slip (N/rad) at load ``fz`` (N).

        Parameters
        ----------
        fz : float or array_like

        Returns
        -------
        numpy.ndarray
        """
        h = 1e-6
        return (self.pure_fy(h, fz) - self.pure_fy(-h, fz)) / (2 * h)
