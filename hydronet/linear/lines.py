"""Hydraulic lines as distributed elements: the four-pole (transmission-line) matrix.

A line of length ``L`` and inner diameter ``d`` (area ``A``) carries oil of density ``rho``,
viscosity ``mu`` and bulk modulus ``K``. Its wall adds compliance: the effective bulk modulus
is ``1/K_e = 1/K + d/(E e)`` for a thin wall of Young's modulus ``E`` and thickness ``e``
(Korteweg), or ``1/K_e = 1/K + kappa`` for a hose's measured volumetric expansion
coefficient ``kappa = (1/V) dV/dp``; the wave speed is ``c = sqrt(K_e / rho)``.

Pressures and flows at the two ends, flow ``Q1`` into end 1 and ``Q2`` out of end 2, are
related by (D'Souza and Oldenburger 1964; Stecki and Davis 1986; the model of Zhang, Smith
and Jeyakumaran, Vehicle System Dynamics 48(1), 2010)::

    [P1]   [cosh G        Zc sinh G] [P2]
    [Q1] = [sinh G / Zc   cosh G   ] [Q2]

with ``G(s) = (s L / c) / sqrt(N(s))`` and ``Zc(s) = (rho c / A) / sqrt(N(s))``. Laminar
friction that depends on frequency enters through ``N(s) = 1 - 2 I1(z) / (z I0(z))``,
``z = r sqrt(s / nu)`` (``r = d/2``, ``nu = mu / rho``): at low frequency the line's series
impedance per length tends to the Hagen-Poiseuille ``128 mu / (pi d^4)`` plus the
inertance ``rho / A``; at high frequency ``N -> 1`` and the line is a lossless wave guide.
``friction="steady"`` keeps the Hagen-Poiseuille resistance at every frequency (the limit
the lumped segments of :func:`segments_matrix` converge to). At low frequency the
frequency-dependent model's inertance is ``4/3 rho L / A``, not the lumped pipe's
``rho L / A``: the oil's parabolic velocity profile carries a third more kinetic energy than
plug flow (tested).

A circuit's pipe enters the models through :func:`realise`: as one lumped element, as
lumped segments, or (``distributed``) as the modal expansion of the line in the time domain,
corrected to the exact four-pole matrix in the frequency domain
(:mod:`hydronet.linear.exact`).

Stage: linear; may import hydronet.statics, hydronet.circuit and the foundation modules.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.special import ive

from hydronet.errors import HydronetError


@dataclass(frozen=True)
class Line:
    """One hydraulic line and its oil (SI units).

    Attributes
    ----------
    name : str
        The pipe's name, for messages.
    length, diameter : float
        m.
    density : float
        kg/m^3.
    viscosity : float
        Dynamic viscosity, Pa s.
    bulk_modulus : float
        The oil's, Pa.
    wall_compliance : float
        ``1/K_e - 1/K`` (1/Pa): ``d/(E e)`` for a thin wall, or a hose's expansion
        coefficient; 0 for a rigid wall.
    """

    name: str
    length: float
    diameter: float
    density: float
    viscosity: float
    bulk_modulus: float
    wall_compliance: float = 0.0

    def __post_init__(self):
        for key in ("length", "diameter", "density", "viscosity", "bulk_modulus"):
            value = np.asarray(getattr(self, key))
            if not np.all(np.isfinite(value) & (np.real(value) > 0)):
                raise HydronetError(f"pipe {self.name}: {key} {getattr(self, key)!r} must be "
                                    "a positive finite number")
        wall = np.asarray(self.wall_compliance)
        if not np.all(np.isfinite(wall) & (np.real(wall) >= 0)):
            raise HydronetError(f"pipe {self.name}: the wall compliance "
                                f"{self.wall_compliance!r} 1/Pa must be finite and >= 0")

    @classmethod
    def from_pipe(cls, pipe, fluid) -> "Line":
        """The line of a circuit's pipe component and the circuit's oil.

        Parameters
        ----------
        pipe : Pipe
            A pipe component (length and diameter, m; its wall data).
        fluid : Fluid
            The circuit's ``[fluid]`` (density kg/m^3, viscosity Pa s, bulk modulus Pa).

        Returns
        -------
        Line

        Raises
        ------
        HydronetError
            Naming the pipe, when the fluid lacks a property the line needs.
        """
        missing = [k for k in ("density", "viscosity", "bulk_modulus")
                   if getattr(fluid, k, None) is None]
        if missing:
            raise HydronetError(f"pipe {pipe.name}: its {pipe.model} model needs [fluid] "
                                f"{' and '.join(missing)}; add them to [fluid]")
        return cls(pipe.name, pipe.values["length"], pipe.values["diameter"], fluid.density,
                   fluid.viscosity, fluid.bulk_modulus, pipe.wall_compliance(fluid))

    @property
    def area(self) -> float:
        """Bore area (m^2)."""
        return np.pi * self.diameter ** 2 / 4

    @property
    def effective_bulk_modulus(self) -> float:
        """``K_e`` with the wall's compliance (Pa)."""
        return 1.0 / (1.0 / self.bulk_modulus + self.wall_compliance)

    @property
    def wave_speed(self):
        """``c = sqrt(K_e / rho)`` (m/s)."""
        return np.sqrt(self.effective_bulk_modulus / self.density)

    @property
    def compliance(self):
        """The whole line's compliance ``V / K_e`` (m^3/Pa)."""
        return self.area * self.length / self.effective_bulk_modulus

    @property
    def resistance(self):
        """Hagen-Poiseuille resistance ``128 mu L / (pi d^4)`` (Pa s/m^3)."""
        return 128 * self.viscosity * self.length / (np.pi * self.diameter ** 4)

    @property
    def inertance(self):
        """Plug-flow inertance ``rho L / A`` (kg/m^4)."""
        return self.density * self.length / self.area

    def series_impedance(self, s: np.ndarray) -> np.ndarray:
        """Series impedance per unit length with laminar friction that depends on frequency,
        ``rho s / (A N(s))`` (Pa s/m^4).

        Parameters
        ----------
        s : ndarray of complex
            Laplace variable (1/s), not 0.

        Returns
        -------
        ndarray of complex
        """
        s = np.asarray(s, complex)
        return self.density * s / (self.area * friction_factor(self, s))


def friction_factor(line: Line, s: np.ndarray) -> np.ndarray:
    """``N(s) = 1 - 2 I1(z) / (z I0(z))``, ``z = r sqrt(s / nu)`` (laminar, frequency
    dependent; the scaled Bessel functions keep large ``z`` finite).

    Parameters
    ----------
    line : Line
    s : ndarray of complex
        Laplace variable (1/s), not 0.

    Returns
    -------
    ndarray of complex
    """
    nu = line.viscosity / line.density
    z = (line.diameter / 2) * np.sqrt(np.asarray(s, complex) / nu)
    small = np.abs(z) < 1e-3
    ratio = np.where(small, 0.5 - z ** 2 / 16 + z ** 4 / 96,  # I1/(z I0) near 0
                     ive(1, z) / (np.where(small, 1.0, z) * ive(0, z)))
    return 1 - 2 * ratio


def _propagation(line: Line, s: np.ndarray, friction: str):
    """``(G, Zc)`` of the line at ``s``."""
    s = np.asarray(s, complex)
    if friction == "frequency":
        series = line.series_impedance(s)
    elif friction == "steady":
        series = line.density * s / line.area + 128 * line.viscosity / (np.pi *
                                                                         line.diameter ** 4)
    else:
        raise HydronetError(f"friction {friction!r}: use frequency or steady")
    shunt = line.area * s / line.effective_bulk_modulus
    return line.length * np.sqrt(series * shunt), np.sqrt(series / shunt)


def line_admittance(line: Line, s: np.ndarray, friction: str = "frequency") -> np.ndarray:
    """The line's admittance, computed without overflow however long the line.

    Parameters
    ----------
    line : Line
    s : ndarray of complex
        Laplace variables (1/s), not 0.
    friction : {"frequency", "steady"}
        As :func:`line_matrix`.

    Returns
    -------
    ndarray (..., 2, 2) of complex
        :func:`admittance` of :func:`line_matrix`: ``[[coth G, -csch G], [-csch G, coth G]]
        / Zc`` (m^3/s per Pa), with ``e^-G`` in place of the hyperbolic functions.
    """
    gamma, zc = _propagation(line, s, friction)
    e1 = np.exp(-gamma)
    e2 = e1 * e1
    out = np.empty(np.shape(gamma) + (2, 2), complex)
    out[..., 0, 0] = out[..., 1, 1] = (1 + e2) / ((1 - e2) * zc)
    out[..., 0, 1] = out[..., 1, 0] = -2 * e1 / ((1 - e2) * zc)
    return out


def line_matrix(line: Line, s: np.ndarray, friction: str = "frequency") -> np.ndarray:
    """The line's four-pole matrix at Laplace variables ``s``.

    Parameters
    ----------
    line : Line
    s : ndarray of complex
        ``j omega`` for a frequency response (1/s), not 0.
    friction : {"frequency", "steady"}
        Laminar friction that depends on frequency (the distributed model), or the
        Hagen-Poiseuille resistance at every frequency.

    Returns
    -------
    ndarray (..., 2, 2) of complex
        ``[[A, B], [C, D]]`` with ``[P1, Q1] = M [P2, Q2]`` (Pa, m^3/s); ``A D - B C = 1``.
    """
    s = np.asarray(s, complex)
    gamma, zc = _propagation(line, s, friction)
    out = np.empty(s.shape + (2, 2), complex)
    out[..., 0, 0] = out[..., 1, 1] = np.cosh(gamma)
    out[..., 0, 1] = zc * np.sinh(gamma)
    out[..., 1, 0] = np.sinh(gamma) / zc
    return out


def admittance(matrix: np.ndarray) -> np.ndarray:
    """The two-port's admittance from its four-pole matrix: the flows out of the nets at
    its two ends into the line, per the pressures of those nets.

    Parameters
    ----------
    matrix : ndarray (..., 2, 2) of complex
        ``[[A, B], [C, D]]`` of :func:`line_matrix` or :func:`segments_matrix`.

    Returns
    -------
    ndarray (..., 2, 2) of complex
        ``Y`` with ``[Q_a, Q_b] = Y [P_a, P_b]`` (m^3/s per Pa), ``Q`` the flow out of each
        end's net into the line: ``Y = [[D, -1], [-1, A]] / B`` (symmetric, as
        ``A D - B C = 1``).
    """
    a, b, d = matrix[..., 0, 0], matrix[..., 0, 1], matrix[..., 1, 1]
    out = np.empty(matrix.shape, complex)
    out[..., 0, 0] = d / b
    out[..., 1, 1] = a / b
    out[..., 0, 1] = out[..., 1, 0] = -1 / b
    return out


def segments_matrix(line: Line, s: np.ndarray, count: int) -> np.ndarray:
    """The four-pole matrix of ``count`` lumped pi-sections in series: each half its
    compliance at either end, the Hagen-Poiseuille resistance and the inertance between.

    Parameters
    ----------
    line : Line
    s : ndarray of complex
    count : int
        Number of segments, at least 1.

    Returns
    -------
    ndarray (..., 2, 2) of complex
    """
    if not (isinstance(count, (int, np.integer)) and count >= 1):
        raise HydronetError(f"pipe {line.name}: segments {count!r} must be a whole number "
                            ">= 1")
    s = np.asarray(s, complex)
    piece = line.length / count
    resistance = 128 * line.viscosity * piece / (np.pi * line.diameter ** 4)
    inertance = line.density * piece / line.area
    half = line.area * piece / line.effective_bulk_modulus / 2
    series = resistance + s * inertance
    section = np.empty(s.shape + (2, 2), complex)
    section[..., 0, 0] = section[..., 1, 1] = 1 + series * s * half
    section[..., 0, 1] = series
    section[..., 1, 0] = s * half * (2 + series * s * half)
    out = np.broadcast_to(np.eye(2, dtype=complex), s.shape + (2, 2)).copy()
    for _ in range(count):
        out = out @ section
    return out
