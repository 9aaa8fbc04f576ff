"""The thesis's time-domain comparisons (figures 4.9, 5.6, 5.8, 5.9, 6.8) with hydronet.

Prints the numbers of docs/validation.md's time-domain section.
"""
from pathlib import Path

import hydronet
from hydronet.linear.coupler import couple
from hydronet.ride.spectral import ride_batch
from hydronet.timedomain.simulate import (
    braking,
    fishhook,
    simulate,
    straight,
    warp_sine,
)

ROOT = Path(__file__).resolve().parent.parent


def model(name, vehicle=None):
    return hydronet.SuspensionModel(hydronet.load_circuit(ROOT / "circuits" / f"{name}.toml",
                                                          vehicle=vehicle))


print("Fishhook 1a at 60 km/h (figure 5.6): peak roll (deg), peak RCF, min tyre load (N)")
for name in ("arb-14dof", "arb-half", "rpitis-half"):
    m = simulate(model(name), fishhook(), speed=60 / 3.6, duration=6.0, dt=0.01).metrics
    print(f"  {name:12s} {m['max_roll_deg']:6.2f} {m['max_rcf']:6.3f} {m['min_tyre_load']:7.0f}")

print("Fishhook speed sweep, ARB (figure 4.9): peak lateral acceleration (m/s^2), min load (N)")
for kmh in (40, 50, 60, 70):
    m = simulate(model("arb-14dof"), fishhook(), speed=kmh / 3.6, duration=6.0, dt=0.01).metrics
    print(f"  {kmh} km/h {m['max_lateral_accel']:6.2f} {m['min_tyre_load']:7.0f} "
          f"lift-off {m['lift_off']}")

print("Hard braking at 60 km/h (figure 5.8): peak pitch (deg)")
for name in ("sd-14dof", "sd-half", "rpitis-half"):
    m = simulate(model(name), braking(), speed=60 / 3.6, duration=4.0, dt=0.01).metrics
    print(f"  {name:12s} {m['max_pitch_deg']:6.3f}")

print("ISO 8608 ride, linear model, 50 runs each (figure 5.9): mean RMS heave acc (m/s^2)")
for road in "BCD":
    for kmh in (30, 90, 150):
        cells = [ride_batch(couple(model(n)), road, kmh / 3.6, runs=50, duration=10.0,
                            dt=0.005)["rms"].mean() for n in ("sd-14dof", "sd-half", "rpitis-half")]
        print(f"  class {road} {kmh:3d} km/h: SD {cells[0]:.3f}  SD-half {cells[1]:.3f}  "
              f"RPITIS {cells[2]:.3f}")

print("0.2 Hz, 0.05 m warp input at 1 m/s (figure 6.8): peak-to-peak tyre load variation (N)")
for name in ("arb", "sd", "zwhpis"):
    m = simulate(model(name, "suv-14dof"), straight(), warp_sine(0.2, 0.05), speed=1.0,
                 duration=7.0, dt=0.01).metrics
    print(f"  {name:8s} {m['max_tyre_load_variation']:8.0f}")
