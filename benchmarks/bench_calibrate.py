"""Calibration benchmark (issue 25).

Run: ``python benchmarks/bench_calibrate.py [--quick]``. Prints figures; the aims are a
quasi-static force-deflection fit of four parameters in <= 5 s and a time-domain fit of six
parameters to a 10 s strut-rig record in <= 60 s on the 2-core machine. Both fit synthetic
data of RHIS with known parameters and 2 % noise (seeded), from the circuit file's values
(15-35 % away), with the exact Jacobian; each figure is the whole call to ``calibrate``
(reading nothing, fitting, statistics) in a process that has loaded the circuit once. Also
printed: the time of one evaluation with and without the Jacobian, and how far each fitted
value is from the truth in standard errors.
"""
from __future__ import annotations

import sys
import time
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

TRUTH = {"acc_A.volume": 2.4e-4, "acc_A.gamma": 1.1, "acc_B.volume": 4.6e-4,
         "acc_B.gamma": 1.2, "damper_all.coefficient": 3600.0, "spring_F.rate": 31000.0}
"""The RHIS parameters to recover (SI); the circuit file's start 15-35 % away."""
FORCES = ["FL.force", "FR.force", "RL.force", "RR.force"]
GAMMA = (1.0, 1.67)


def load(name: str, values=None):
    from hydronet.circuit.library import resolve
    from hydronet.circuit.loader import load_circuit
    from hydronet.circuit.parameters import with_parameters
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        circuit = load_circuit(resolve(name))
    return with_parameters(circuit, values) if values else circuit


def report(title: str, fit, seconds: float, aim: float) -> None:
    print(f"{title}: {seconds:.2f} s (aim <= {aim:g} s), {fit.evaluations} model evaluations, "
          f"{'converged' if fit.converged else 'NOT converged'}, reduced chi-square "
          f"{fit.statistics.reduced_chi_square:.3f}")
    for i, name in enumerate(fit.names):
        z = (fit.value[name] - TRUTH[name]) / fit.statistics.standard_error[i]
        print(f"  {name}: fitted {fit.value[name]:.6g}, truth {TRUTH[name]:.6g} "
              f"({z:+.2f} standard errors)")


def static_fit() -> None:
    from hydronet.calibration.fit import calibrate
    from hydronet.calibration.synthetic import measure, static_rig
    from hydronet.statics.model import SuspensionModel

    names = ["acc_A.volume", "acc_A.gamma", "acc_B.volume", "spring_F.rate"]
    truth = SuspensionModel(load("rhis", {n: TRUTH[n] for n in names}))
    data = [measure(truth, static_rig(FORCES + ["A.pressure", "B.pressure"], 0.02, 41,
                                      name="roll"), 0.02, seed=1),
            measure(truth, static_rig(FORCES, 0.02, 41, (1, 1, 1, 1), name="bounce"), 0.02,
                    seed=2)]
    start = load("rhis")
    t0 = time.perf_counter()
    fit = calibrate(start, data, names, {"acc_A.gamma": GAMMA})
    report("quasi-static force-deflection fit, 4 parameters, 2 static rigs of 41 points",
           fit, time.perf_counter() - t0, 5.0)


def record(duration: float, dt: float = 0.002):
    from hydronet.calibration.data import Measurement
    t = np.arange(0.0, duration + 1e-9, dt)
    ramp = np.minimum(t / 0.5, 1.0)[:, None]
    x = ramp * (0.02 * np.sin(2 * np.pi * 0.8 * t)[:, None] * [1, -1, 1, -1]
                + 0.012 * np.sin(2 * np.pi * 2.3 * t)[:, None] * [1, 1, 1, 1]
                + 0.008 * np.sin(2 * np.pi * 3.7 * t)[:, None] * [1, 1, -1, -1])
    return Measurement("rig.csv", "rig", "time", {"time": t, "displacement": x},
                       {c: None for c in FORCES + ["A.pressure", "B.pressure"]}, {})


def time_fit(duration: float) -> None:
    from hydronet.calibration.fit import calibrate
    from hydronet.calibration.predict import predict
    from hydronet.calibration.synthetic import measure
    from hydronet.statics.model import SuspensionModel

    names = list(TRUTH)
    truth = SuspensionModel(load("rhis", TRUTH))
    data = measure(truth, record(duration), 0.02, seed=3)
    start = load("rhis")
    model = SuspensionModel(start)
    t0 = time.perf_counter()
    predict(model, data, [], derivatives=False)
    plain = time.perf_counter() - t0
    t0 = time.perf_counter()
    predict(model, data, names)
    full = time.perf_counter() - t0
    samples = data.inputs["time"].size
    print(f"one evaluation of the {duration:g} s record ({samples} samples, 6 channels): "
          f"{plain:.2f} s alone, {full:.2f} s with the exact Jacobian of 6 parameters "
          "(forward sensitivities)")
    t0 = time.perf_counter()
    fit = calibrate(start, [data], names, {"acc_A.gamma": GAMMA, "acc_B.gamma": GAMMA})
    report(f"time-domain fit, 6 parameters, {duration:g} s strut-rig record", fit,
           time.perf_counter() - t0, 60.0)


if __name__ == "__main__":
    quick = "--quick" in sys.argv
    static_fit()
    time_fit(2.0 if quick else 10.0)
