"""The transmission-line (four-pole) model of a hydraulic line, hydronet/linear/lines.py:
its limits, invariants, resonances and the convergence of lumped segments to it (issue 27;
the pipe models of circuit files are tested in tests/test_pipe_models.py)."""
from __future__ import annotations

import numpy as np
import pytest

from hydronet.errors import HydronetError
from hydronet.circuit.components.pipe import Pipe
from hydronet.circuit.fluid import Fluid
from hydronet.linear.lines import Line, friction_factor, line_matrix, segments_matrix


def wall_compliance(diameter, **wall) -> float:
    """The wall's compliance (1/Pa) of a pipe component with these wall keys."""
    return Pipe("p", {"length": 1.0, "diameter": diameter, **wall}).wall_compliance(
        Fluid(OIL["density"], OIL["bulk_modulus"], OIL["viscosity"]))

OIL = {"density": 870.0, "viscosity": 0.0261, "bulk_modulus": 1.5e9}
"""ISO VG 32-like oil at 40 C (kg/m^3, Pa s, Pa)."""


def hose(length=3.0, diameter=0.008, **kw) -> Line:
    return Line("line", length, diameter, **{**OIL, **kw})


def test_low_frequency_limits_are_hagen_poiseuille_and_the_oil_volume():
    line = hose()
    s = np.array([1e-4j])
    m = line_matrix(line, s)[0]
    resistance = 128 * OIL["viscosity"] * line.length / (np.pi * line.diameter ** 4)
    assert m[0, 1].real == pytest.approx(resistance, rel=1e-6)
    assert (m[1, 0] / s[0]).real == pytest.approx(line.area * line.length / OIL["bulk_modulus"],
                                                  rel=1e-6)
    # laminar oscillating flow: the inertance tends to 4/3 rho L / A (the parabolic profile)
    inertance = (m[0, 1].imag - 0) / s[0].imag
    assert inertance == pytest.approx(4 / 3 * OIL["density"] * line.length / line.area,
                                      rel=1e-3)


def test_friction_factor_limits():
    line = hose()
    low = friction_factor(line, np.array([1e-6j]))[0]
    z2 = (line.diameter / 2) ** 2 * 1e-6j / (OIL["viscosity"] / OIL["density"])
    assert low == pytest.approx(z2 / 8, rel=1e-3)
    high = friction_factor(line, np.array([1e9j]))[0]
    assert abs(high - 1) < 1e-2  # a thin boundary layer: nearly lossless
    assert np.all(np.isfinite(friction_factor(line, 1j * np.logspace(-3, 12, 50))))


@pytest.mark.parametrize("friction", ["frequency", "steady"])
def test_reciprocal_and_passive(friction):
    line = hose(wall_compliance=2e-10)
    s = 2j * np.pi * np.logspace(-1, 3, 200)
    m = line_matrix(line, s, friction)
    det = m[:, 0, 0] * m[:, 1, 1] - m[:, 0, 1] * m[:, 1, 0]
    assert np.allclose(det, 1, atol=1e-9)
    closed = m[:, 0, 0] / m[:, 1, 0]  # input impedance, far end closed (Q2 = 0)
    assert np.all(closed.real >= -1e-9 * np.abs(closed))
    seg = segments_matrix(line, s, 8)
    det = seg[:, 0, 0] * seg[:, 1, 1] - seg[:, 0, 1] * seg[:, 1, 0]
    assert np.allclose(det, 1, atol=1e-9)


def _peak(f, response):
    k = int(np.argmax(response))
    a, b, c = np.log(response[k - 1:k + 2])  # parabola through the top three points
    return f[k] + (f[1] - f[0]) * 0.5 * (a - c) / (a - 2 * b + c)


@pytest.mark.parametrize("mode", [1, 2, 3])
def test_nearly_lossless_resonances_are_the_quarter_and_half_waves(mode):
    line = Line("line", 3.0, 0.02, density=870.0, viscosity=1e-9, bulk_modulus=1.5e9)
    c, length = line.wave_speed, line.length
    quarter = (2 * mode - 1) * c / (4 * length)
    f = np.linspace(quarter * 0.97, quarter * 1.03, 3001)
    m = line_matrix(line, 2j * np.pi * f, "steady")
    # far end closed, pressure driven: the flow in peaks where cosh G = 0
    assert _peak(f, np.abs(m[:, 1, 0] / m[:, 0, 0])) == pytest.approx(quarter, rel=5e-3)
    half = mode * c / (2 * length)
    f = np.linspace(half * 0.97, half * 1.03, 3001)
    m = line_matrix(line, 2j * np.pi * f, "steady")
    # both ends closed, flow driven at one: the pressure there peaks where sinh G = 0
    assert _peak(f, np.abs(m[:, 0, 0] / m[:, 1, 0])) == pytest.approx(half, rel=5e-3)


def test_segments_converge_to_the_line_at_second_order():
    line = hose(wall_compliance=1e-10)
    f = np.linspace(0.5, 50, 100)
    s = 2j * np.pi * f
    exact = line_matrix(line, s, "steady")
    closed = lambda m: m[:, 1, 0] / m[:, 0, 0]  # noqa: E731 - admittance, far end closed
    errors = []
    for n in (1, 2, 4, 8, 16, 32, 64):
        errors.append(np.max(np.abs(closed(segments_matrix(line, s, n)) - closed(exact)))
                      / np.max(np.abs(closed(exact))))
    ratios = np.array(errors[2:-1]) / np.array(errors[3:])
    assert errors[-1] < 1e-3
    assert np.all((ratios > 3.0) & (ratios < 5.0)), ratios  # error ~ 1/N^2


def test_the_wall_lowers_the_wave_speed_as_korteweg_says():
    steel = wall_compliance(0.008, wall_thickness=0.001, wall_modulus=2.1e11)
    line = hose(wall_compliance=steel)
    expected = np.sqrt(1 / (1 / OIL["bulk_modulus"] + 0.008 / (2.1e11 * 0.001)) /
                       OIL["density"])
    assert line.wave_speed == pytest.approx(expected, rel=1e-12)
    assert line.wave_speed < hose().wave_speed
    rubber = hose(wall_compliance=wall_compliance(0.008, expansion=2e-9))
    assert rubber.wave_speed < line.wave_speed
    measured = hose(wall_compliance=wall_compliance(0.008, wave_speed=1000.0))
    assert measured.wave_speed == pytest.approx(1000.0, rel=1e-12)


@pytest.mark.parametrize("make, message", [
    (lambda: hose(length=0.0), "length"),
    (lambda: hose(length=-1.0), "length"),
    (lambda: hose(diameter=float("nan")), "diameter"),
    (lambda: hose(wall_compliance=-1e-9), "wall compliance"),
    (lambda: segments_matrix(hose(), np.array([1j]), 0), "segments"),
    (lambda: line_matrix(hose(), np.array([1j]), "turbulent"), "friction"),
])
def test_bad_values_are_refused_naming_the_pipe(make, message):
    with pytest.raises(HydronetError, match=message):
        make()


def _natural(line: Line, n: float) -> complex:
    """The root of G(s) = j n pi by Newton's method from the lossless root: sinh G = 0 for
    whole n (both ends closed), cosh G = 0 for n - 1/2 (closed at one end, an accumulator
    holding the other end's pressure)."""
    from hydronet.linear.lines import friction_factor as nf

    def g(s):
        return s * line.length / (line.wave_speed * np.sqrt(nf(line, np.array([s]))[0])) \
            - 1j * n * np.pi
    s = 1j * n * np.pi * line.wave_speed / line.length
    for _ in range(50):
        h = 1e-6 * abs(s)
        step = g(s) / ((g(s + h) - g(s - h)) / (2 * h))
        s -= step
        if abs(step) < 1e-13 * abs(s):
            break
    return s


@pytest.mark.parametrize("ends", ["closed", "accumulator"])
@pytest.mark.parametrize("n", [1, 2, 4])
@pytest.mark.parametrize("diameter", [0.008, 0.02])
def test_friction_damps_and_lowers_each_resonance_as_the_boundary_layer_says(n, diameter,
                                                                             ends):
    """Closed at both ends, a line rings at s_n with G(s_n) = j n pi (half waves); closed at
    one end with an accumulator holding the other's pressure, at G = j (n - 1/2) pi (quarter
    waves). For a thin viscous boundary layer (N ~ 1 - 2/z) this gives, to first order in
    delta = sqrt(nu / (2 omega_n)) / r, omega_n = G c / (j L): frequency omega_n (1 - delta)
    and damping ratio delta; the line driven by flow at its closed end peaks there."""
    line = hose(diameter=diameter)
    k = n if ends == "closed" else n - 0.5
    omega = k * np.pi * line.wave_speed / line.length
    delta = np.sqrt(OIL["viscosity"] / OIL["density"] / (2 * omega)) / (diameter / 2)
    assert delta < 0.11  # the thin-layer regime the formula is for
    s = _natural(line, k)
    assert abs(s.imag) == pytest.approx(omega * (1 - delta), rel=5e-3)
    assert -s.real / abs(s) == pytest.approx(delta, rel=0.15)  # second-order terms ~ delta
    f = np.linspace(0.9, 1.05, 6001) * omega / (2 * np.pi)
    m = line_matrix(line, 2j * np.pi * f)
    # driving pressure per flow at end a: Zc coth G (b closed) or Zc tanh G (b held)
    impedance = m[:, 0, 0] / m[:, 1, 0] if ends == "closed" else m[:, 0, 1] / m[:, 1, 1]
    assert _peak(f, np.abs(impedance)) == pytest.approx(s.imag / (2 * np.pi), rel=5e-3)
