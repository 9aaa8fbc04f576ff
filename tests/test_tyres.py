"""Magic Formula tyre model (thesis eqs 4.25-4.28) with the Bakker-Nyborg-Pacejka 1987 set."""
from __future__ import annotations

import numpy as np
import pytest

from hydronet.timedomain.tyres import BAKKER_1987 as MF

FZ = 4500.0  # N


def test_lateral_force_is_odd_and_its_slope_is_bcd():
    alpha = np.radians(np.linspace(-12, 12, 49))
    fy = MF.pure_fy(alpha, FZ)
    np.testing.assert_allclose(fy, -fy[::-1], atol=1e-9)
    f = FZ / 1000
    bcd = MF.b[3] * np.sin(2 * np.arctan(f / MF.b[4]))  # N per degree
    h = 1e-7
    slope = (MF.pure_fy(h, FZ) - MF.pure_fy(-h, FZ)) / (2 * h)
    assert slope == pytest.approx(np.degrees(1) * bcd, rel=1e-6)


def test_peaks_equal_d_and_scale_with_friction():
    f = FZ / 1000
    alpha = np.radians(np.linspace(0, 30, 3001))
    kappa = np.linspace(0, 1, 3001)
    dy = MF.b[1] * f**2 + MF.b[2] * f
    dx = MF.a[1] * f**2 + MF.a[2] * f
    assert MF.pure_fy(alpha, FZ).max() == pytest.approx(dy, rel=1e-5)
    assert MF.pure_fx(kappa, FZ).max() == pytest.approx(dx, rel=1e-5)
    assert MF.pure_fy(alpha, FZ, mu=0.4).max() == pytest.approx(0.4 * dy, rel=1e-5)


def test_longitudinal_force_saturates_between_10_and_20_percent_slip():
    """Thesis figure 4.4: saturation at a slip ratio of about 10-20 %."""
    kappa = np.linspace(0, 1, 1001)
    peak = kappa[np.argmax(MF.pure_fx(kappa, FZ))]
    assert 0.08 <= peak <= 0.2


def test_no_force_off_the_ground():
    assert MF.pure_fx(0.1, 0.0) == 0.0 and MF.pure_fy(0.1, -50.0) == 0.0
    fx, fy = MF.combined(0.1, 0.1, -1.0)
    assert fx == 0.0 and fy == 0.0


def test_combined_slip_reduces_to_pure_slip():
    kappa, alpha = 0.07, np.radians(5)
    fx, _ = MF.combined(kappa, 0.0, FZ)
    _, fy = MF.combined(0.0, alpha, FZ)
    assert fx == pytest.approx(MF.pure_fx(kappa / (1 + kappa) / (1 - kappa / (1 + kappa)), FZ))
    assert fy == pytest.approx(MF.pure_fy(alpha, FZ), rel=1e-12)


def test_combined_slip_stays_inside_the_friction_envelope():
    k, a = np.meshgrid(np.linspace(-0.5, 0.5, 41), np.radians(np.linspace(-20, 20, 41)))
    fx, fy = MF.combined(k, a, FZ)
    f = FZ / 1000
    dmax = max(MF.a[1] * f**2 + MF.a[2] * f, MF.b[1] * f**2 + MF.b[2] * f)
    assert np.hypot(fx, fy).max() <= dmax * (1 + 1e-9)
    # braking and cornering together: less lateral force than cornering alone
    assert abs(MF.combined(0.1, np.radians(4), FZ)[1]) < abs(MF.pure_fy(np.radians(4), FZ))


def test_coefficient_count_is_checked():
    from hydronet.timedomain.tyres import MagicFormula
    with pytest.raises(ValueError, match="11 longitudinal"):
        MagicFormula(a=(1.0,), b=MF.b)
