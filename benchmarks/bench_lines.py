"""Distributed pipes benchmark (issue 27): the RHIS with its lines (circuits/rhis-lines.toml)
in the time domain and the frequency domain, with each pipe model.

Run: ``python benchmarks/bench_lines.py [--fine N]``. Prints, for a 10 s fishhook of the
14-DOF vehicle at rtol 1e-6 on the compiled engine (``numba``, the ``fast`` extra; plain Python
without it):

- for each pipe model (lumped, segments chosen from each pipe's ``max_frequency``, distributed
  in its modal form, the same with a frequency of interest of 10 Hz (the fishhook's band), and
  segments with N = ``--fine`` (default 8) per pipe as the reference) the number of states,
  the real-time factor (best of three) and the largest deviation of the roll angle, yaw rate
  and lateral acceleration from the fine reference, relative to each channel's peak (aim:
  distributed within 1 %, at least 200x real time);
- the time of the exact frequency response of roll moment to roll angle (0.1-50 Hz, 400
  frequencies) with each model, and the largest differences of the models from the exact one.
"""
from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from hydronet import SuspensionModel, load_circuit  # noqa: E402
from hydronet.circuit.parameters import with_parameters, with_pipe_model  # noqa: E402
from hydronet.linear.coupler import couple  # noqa: E402
from hydronet.linear.response import frequency_response  # noqa: E402
from hydronet.timedomain.kernel import numba_available  # noqa: E402
from hydronet.timedomain.network import NonlinearNetwork  # noqa: E402
from hydronet.timedomain.simulate import fishhook, simulate  # noqa: E402

CHANNELS = (("phi", "roll angle"), ("r", "yaw rate"), ("lateral_acc", "lateral acceleration"))


def models(fine: int) -> dict[str, SuspensionModel]:
    """The circuit with every pipe in each model, and the fine segmented reference."""
    circuit = load_circuit(ROOT / "circuits" / "rhis-lines.toml")
    out = {m: SuspensionModel(with_pipe_model(circuit, m))
           for m in ("lumped", "segments", "distributed")}
    pipes = [c.name for c in circuit.components.values() if c.type_name == "pipe"]
    out["distributed, max_frequency 10 Hz"] = SuspensionModel(with_parameters(
        circuit, {f"{p}.max_frequency": 10.0 for p in pipes}))
    seg = with_pipe_model(circuit, "segments")
    out[f"segments N={fine}"] = SuspensionModel(with_parameters(
        seg, {f"{p}.segments": float(fine) for p in pipes}))
    return out


def fishhook_run(model, engine):
    return simulate(model, fishhook(), speed=60 / 3.6, duration=10.0, dt=0.01, rtol=1e-6,
                    engine=engine)


def main() -> None:
    fine = int(sys.argv[sys.argv.index("--fine") + 1]) if "--fine" in sys.argv else 8
    engine = "numba" if numba_available() else "python"
    runs, walls = {}, {}
    cases = models(fine)
    for name, model in cases.items():
        fishhook_run(model, engine)   # loads the compiled kernel
        walls[name] = np.inf
        for _ in range(3 if not name.startswith("segments N") else 1):
            t = time.perf_counter()
            runs[name] = fishhook_run(model, engine)
            walls[name] = min(walls[name], time.perf_counter() - t)
    ref = runs[f"segments N={fine}"]
    for name, res in runs.items():
        states = NonlinearNetwork(cases[name]).size
        dev = []
        for key, label in CHANNELS:
            peak = np.abs(ref.channel(key)).max()
            off = 100 * np.abs(res.channel(key) - ref.channel(key)).max() / peak
            dev.append(f"{label} {off:.3f} %")
        aim = "; aims 200x and 1 %" if name.startswith("distributed") else ""
        print(f"fishhook 10 s, rtol 1e-6, engine {engine}, pipes {name}: {res.status}, "
              f"{states} hydraulic states, {walls[name] * 1e3:.0f} ms wall, "
              f"{res.time[-1] / walls[name]:,.0f}x real time{aim}; largest deviation from "
              f"segments N={fine} (of the channel's peak): {', '.join(dev)}")
    f = np.geomspace(0.1, 50.0, 400)
    responses = {}
    for name, model in cases.items():
        t = time.perf_counter()
        system = couple(model)
        responses[name] = frequency_response(system, f, ["roll_moment"], ["roll"]).H[:, 0, 0]
        wall = time.perf_counter() - t
        print(f"frequency response roll moment -> roll, 0.1-50 Hz, 400 frequencies, pipes "
              f"{name}: {len(system.states)} states, {wall * 1e3:.0f} ms (model and response)")
    exact = responses["distributed"]
    for name, h in responses.items():
        if name.startswith("distributed"):
            continue
        rel = np.abs(h / exact - 1)
        k = int(np.argmax(rel))
        print(f"pipes {name} against the exact distributed response: largest difference "
              f"{100 * rel[k]:.3g} % at {f[k]:.3g} Hz; {100 * rel[f <= 1.0].max():.3g} % below "
              "1 Hz")


if __name__ == "__main__":
    main()
