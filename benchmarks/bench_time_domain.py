"""Time-domain benchmark (issue 4): nonlinear 14-DOF fishhook and a batch of linear ride runs.

Run: ``python benchmarks/bench_time_domain.py``. Prints the real-time factor (simulated
seconds per wall second) and right-hand-side calls of a 10 s fishhook of the 14-DOF vehicle
with RPITIS (4 accumulators, valves) at rtol 1e-6, and the runs per second of 1,000 seeded
ISO 8608 ride runs of the linear model as one batch. Aims: 100x real time without an
accelerator, 1,000 ride runs per second.
"""
from __future__ import annotations

import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from hydronet import SuspensionModel, load_circuit  # noqa: E402
from hydronet.coupler import couple  # noqa: E402
from hydronet.ride import ride_batch  # noqa: E402
from hydronet.simulate import fishhook, simulate  # noqa: E402
from hydronet.vehicle14 import FourteenDOF  # noqa: E402


def main() -> None:
    model = SuspensionModel(load_circuit(ROOT / "circuits" / "rpitis-half.toml"))
    calls = [0]
    original = FourteenDOF.evaluate

    def counted(self, *args):
        calls[0] += 1
        return original(self, *args)

    FourteenDOF.evaluate = counted
    t = time.perf_counter()
    # 200 degrees of handwheel: with the default 270 this untuned RPITIS spins out at 5 s
    res = simulate(model, fishhook(amplitude_deg=200.0), speed=60 / 3.6, duration=10.0,
                   dt=0.01, rtol=1e-6)
    wall = time.perf_counter() - t
    FourteenDOF.evaluate = original
    simulated = res.time[-1]
    print(f"14-DOF + RPITIS fishhook (200 deg), {simulated:.1f} s simulated at rtol 1e-6: "
          f"{res.status}, {wall:.2f} s wall, {simulated / wall:.1f}x real time, {calls[0]} "
          f"right-hand-side calls ({1e6 * wall / calls[0]:.0f} us per call; aim 100x real time)")
    system = couple(model)
    ride_batch(system, "C", 60 / 3.6, runs=10, duration=1.0)
    t = time.perf_counter()
    out = ride_batch(system, "C", 60 / 3.6, runs=1000, duration=10.0, dt=0.005)
    wall = time.perf_counter() - t
    print(f"linear ISO 8608 class C ride, 1000 seeded 10 s runs as one batch: {wall:.2f} s, "
          f"{1000 / wall:,.0f} runs per second (aim 1,000); mean RMS vertical acceleration "
          f"{out['rms'].mean():.3f} m/s^2")


if __name__ == "__main__":
    main()
