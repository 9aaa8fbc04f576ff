"""Time-domain benchmark (issue 4): nonlinear 14-DOF fishhook and a batch of linear ride runs.

Run: ``python benchmarks/bench_time_domain.py``. Prints, for a 10 s fishhook of the 14-DOF
vehicle with RPITIS (4 accumulators, table valves) at rtol 1e-6, the real-time factor
(simulated seconds per wall second), the integrator's steps and right-hand-side calls of each
engine: the numpy reference, the generated plain-Python kernel and (with the ``fast`` extra)
the numba kernel, each with its largest deviation from the reference run. Then the runs per
second of 1,000 seeded ISO 8608 ride runs of the linear model as one batch. Aims: 100x real
time without an accelerator, 500x with one, 1,000 ride runs per second. Each timing is the
best of several repeats (the machine's load varies).
"""
from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from hydronet import SuspensionModel, load_circuit  # noqa: E402
from hydronet.linear.coupler import couple  # noqa: E402
from hydronet.ride.spectral import ride_batch  # noqa: E402
from hydronet.timedomain.kernel import Kernel, numba_available  # noqa: E402
from hydronet.timedomain.simulate import fishhook, simulate  # noqa: E402
from hydronet.timedomain.vehicle14 import FourteenDOF  # noqa: E402


def fishhook_run(model, engine):
    # 200 degrees of handwheel: with the default 270 this untuned RPITIS spins out at 5 s
    return simulate(model, fishhook(amplitude_deg=200.0), speed=60 / 3.6, duration=10.0,
                    dt=0.01, rtol=1e-6, engine=engine)


def main() -> None:
    model = SuspensionModel(load_circuit(ROOT / "circuits" / "rpitis-half.toml"))
    engines = ["reference", "python"] + (["numba"] if numba_available() else [])
    if "numba" in engines:
        t = time.perf_counter()
        Kernel(FourteenDOF(model), "numba").jacobian(np.zeros(28), np.zeros(13))
        print(f"numba kernel for this topology: {time.perf_counter() - t:.2f} s to compile "
              "or load from the cache (once per topology, not per design)")
    runs = {}
    for engine in engines:
        best = np.inf
        for _ in range(2 if engine == "reference" else 5):
            t = time.perf_counter()
            res = fishhook_run(model, engine)
            best = min(best, time.perf_counter() - t)
        runs[engine] = res
        ref = runs["reference"]
        deviation = np.degrees(np.abs(res.channel("phi") - ref.channel("phi")).max())
        aim = {"reference": "", "python": "; aim 100x", "numba": "; aim 500x"}[engine]
        w = res.work
        print(f"14-DOF + RPITIS fishhook, {res.time[-1]:.0f} s at rtol 1e-6, engine {engine}: "
              f"{res.status}, {best:.3f} s wall, {res.time[-1] / best:.0f}x real time{aim}; "
              f"{w['steps']} steps, {w['rhs_calls']} right-hand-side calls by LSODA"
              + (f", {w['jacobian_calls']} Jacobians of {w['jacobian_columns']} stiff columns "
                 f"({'compiled' if engine == 'numba' else 'differenced in Python'})"
                 if w["jacobian_calls"] else " (its Jacobians differenced among them)")
              + f"; roll within {deviation:.1e} deg of the reference")
    if "numba" not in engines:
        print("numba not installed: pip install -e '.[fast]' for the compiled kernel")
    system = couple(model)
    ride_batch(system, "C", 60 / 3.6, runs=10, duration=1.0)
    best = np.inf
    for _ in range(3):
        t = time.perf_counter()
        out = ride_batch(system, "C", 60 / 3.6, runs=1000, duration=10.0, dt=0.005)
        best = min(best, time.perf_counter() - t)
    print(f"linear ISO 8608 class C ride, 1000 seeded 10 s runs as one batch: {best:.2f} s, "
          f"{1000 / best:,.0f} runs per second (aim 1,000); mean RMS vertical acceleration "
          f"{out['rms'].mean():.3f} m/s^2")


if __name__ == "__main__":
    main()
