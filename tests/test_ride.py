"""ISO 8608 ride with the linear model as a batch: against the spectral closed form, and the
thesis's figure 5.9 trend."""
from __future__ import annotations

import numpy as np
import pytest

from hydronet import SuspensionModel, load_circuit
from hydronet.linear.coupler import couple
from hydronet.linear.response import frequency_response
from hydronet.ride.roads import N0, class_psd
from hydronet.ride.spectral import ride_batch

from .conftest import CIRCUITS


def system(name):
    return couple(SuspensionModel(load_circuit(CIRCUITS / f"{name}.toml")))


def test_batch_rms_matches_the_spectral_integral():
    """Mean square over 300 runs = integral of |H_front + H_rear e^(-j w L/v)|^2 G_d(f/v)/v df
    over the synthesis band (within 6 %: sampling scatter of 300 runs and the record's
    finite length)."""
    s = system("sd-14dof")
    v = 60 / 3.6
    res = ride_batch(s, "C", v, runs=300, duration=20.0, dt=0.004)
    f = np.linspace(0.011 * v, 2.83 * v, 4000)
    h = frequency_response(s, f, ["road_FL", "road_FR", "road_RL", "road_RR"], ["heave_acc"]).H
    tau = s.body.vehicle.wheelbase / v
    total = h[:, 0, 0] + h[:, 0, 1] + (h[:, 0, 2] + h[:, 0, 3]) * np.exp(-2j * np.pi * f * tau)
    psd = class_psd("C") * (f / v / N0) ** -2 / v  # m^2/Hz in time
    expected = np.trapezoid(np.abs(total) ** 2 * psd, f)
    assert np.mean(res["rms"] ** 2) == pytest.approx(expected, rel=0.06)


@pytest.mark.parametrize("road", ["B", "C", "D"])
@pytest.mark.parametrize("kmh", [30, 90, 150])
def test_soft_springs_ride_better(road, kmh):
    """Thesis figure 5.9: SD-half and RPITIS give lower RMS vertical acceleration than SD."""
    rms = {n: ride_batch(system(n), road, kmh / 3.6, runs=20, duration=10.0,
                         dt=0.005)["rms"].mean() for n in ("sd-14dof", "sd-half", "rpitis-half")}
    assert rms["sd-half"] < rms["sd-14dof"] and rms["rpitis-half"] < rms["sd-14dof"]
