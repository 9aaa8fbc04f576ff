"""Linear-dynamics benchmark (issue 3): batched modal sweep and a 2,000-point warp FRF.

Run: ``python benchmarks/bench_linear.py``. Prints designs per second of the modal analysis
(frequencies, damping ratios and named shapes) over a 100,000-design RHIS grid (accumulator
volume x cylinder bore), and the FRF time, beside python-control's ``frequency_response`` on
the same exported system when python-control is installed (``pip install -e .[bench]``).
Aims: >= 20,000 modal analyses per second; the FRF of all outputs and inputs in < 5 ms.
"""
from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from hydronet import SuspensionModel, load_circuit  # noqa: E402
from hydronet.circuit.parameters import grid, with_parameters  # noqa: E402
from hydronet.linear.coupler import couple  # noqa: E402
from hydronet.linear.modal import modal_batch, modal_sweep  # noqa: E402
from hydronet.linear.response import frequency_response  # noqa: E402


def main(n_side: int = 317) -> None:
    circuit = load_circuit(ROOT / "circuits" / "rhis.toml")
    volumes = np.linspace(1e-4, 5e-4, n_side)
    bores = np.linspace(0.025, 0.040, n_side)
    axes = grid(**{"acc_A.volume": volumes, "cyl_FL.bore": bores})
    axes["acc_B.volume"] = axes["acc_A.volume"]
    for c in ("FR", "RL", "RR"):
        axes[f"cyl_{c}.bore"] = axes["cyl_FL.bore"]
    n = axes["acc_A.volume"].size
    SuspensionModel(circuit).derivation  # noqa: B018 - symbolic derivation once
    t0 = time.perf_counter()
    model = SuspensionModel(with_parameters(circuit, axes))
    system = couple(model, outputs=False)
    t1 = time.perf_counter()
    out = modal_batch(system)
    t2 = time.perf_counter()
    assert out["frequency_hz"].shape == (n, 7)
    print(f"modal sweep: {n} RHIS designs ({system.A.shape[-1]} states each)")
    print(f"  assemble (statics, compiled matrices, coupler): {t1 - t0:.2f} s")
    print(f"  modal analysis (eigen, sort, damping, names):   {t2 - t1:.2f} s")
    print(f"  designs per second, all included: {n / (t2 - t0):,.0f} (aim >= 20,000)")
    roll = out["frequency_hz"][out["name_code"] == 1]
    print(f"  body roll frequency over the grid: {roll.min():.3f} to {roll.max():.3f} Hz")
    t0 = time.perf_counter()
    swept = modal_sweep(circuit, axes)
    t1 = time.perf_counter()
    assert np.allclose(swept["frequency_hz"], out["frequency_hz"], equal_nan=True)
    print(f"  chunked end to end (modal_sweep, {n} designs): {n / (t1 - t0):,.0f} designs/s")
    t0 = time.perf_counter()
    out16 = modal_sweep(circuit, axes, hydraulics="states")
    t1 = time.perf_counter()
    print(f"  the thesis's 16-state form (pressure states), chunked: {n / (t1 - t0):,.0f} "
          f"designs/s ({np.isfinite(out16['frequency_hz']).sum(axis=1).min()} modes each)")

    one = couple(SuspensionModel(circuit))
    f = np.logspace(-1, 2, 2000)
    frequency_response(one, f)
    times = []
    for _ in range(20):
        t = time.perf_counter()
        frequency_response(one, f)
        times.append(time.perf_counter() - t)
    nout, nin = len(one.outputs), len(one.inputs)
    print(f"FRF, 2000 frequencies x {nout} outputs x {nin} inputs: "
          f"median {1e3 * np.median(times):.2f} ms (aim < 5 ms)")
    try:
        import control
    except ImportError:
        print("python-control not installed: pip install -e .[bench] to compare")
        return
    ss = control.ss(one.A, one.B, one.C, one.D)
    control.frequency_response(ss, 2 * np.pi * f)
    ctimes = []
    for _ in range(5):
        t = time.perf_counter()
        control.frequency_response(ss, 2 * np.pi * f)
        ctimes.append(time.perf_counter() - t)
    ref = control.frequency_response(ss, 2 * np.pi * f)
    h = frequency_response(one, f).H
    ref_h = np.moveaxis(np.asarray(ref.fresp), -1, 0)
    err = np.max(np.abs(h - ref_h)) / np.max(np.abs(ref_h))
    print(f"python-control {control.__version__} frequency_response, same system: median "
          f"{1e3 * np.median(ctimes):.2f} ms (largest relative difference {err:.1e})")


if __name__ == "__main__":
    main()
