"""FMU export benchmark (issue 24).

Run: ``python benchmarks/bench_export.py``. Prints figures; the aims are every shipped circuit
exported in <= 10 s (each export in a fresh process, imports, derivation and compilation
included) and the RPITIS-half FMU running a 10 s rig input at >= 1,000x real time inside
FMPy. FMPy's own overhead is measured beside it: the same calls on the ARB circuit's FMU,
which has no states (its model is a few multiplications), cost what FMPy and ctypes cost.
"""
from __future__ import annotations

import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

DURATION = 10.0


def export_times(folder: Path) -> dict[str, float]:
    """Wall time of ``hydronet export NAME --fmu`` per shipped circuit, fresh processes."""
    out = {}
    for path in sorted((ROOT / "circuits").glob("*.toml")):
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "hydronet", "export", str(path), "--fmu",
                        str(folder / f"{path.stem}.fmu")], check=True, capture_output=True)
        out[path.stem] = time.perf_counter() - t0
    return out


def rig_inputs(motion, step: float):
    """FMPy's input table: time and the eight strut inputs at every step."""
    from hydronet.circuit.components import CORNERS
    t = np.arange(0.0, DURATION + step / 2, step)
    x, v = motion.displacement(t), motion.velocity(t)
    names = [f"{c}.displacement" for c in CORNERS] + [f"{c}.velocity" for c in CORNERS]
    table = np.zeros(t.size, dtype=[("time", float)] + [(n, float) for n in names])
    table["time"] = t
    for k, n in enumerate(names):
        table[n] = (x if k < 4 else v)[:, k % 4]
    return table


def simulate_seconds(path: Path, table, step: float, repeat: int = 5) -> float:
    """Best wall time of ``fmpy.simulate_fmu`` over the 10 s input (co-simulation, the
    communication step ``step``; the FMU extrapolates the inputs over a step)."""
    import fmpy
    best = np.inf
    unzipped = fmpy.extract(str(path))
    md = fmpy.read_model_description(str(path))
    for _ in range(repeat):
        t0 = time.perf_counter()
        fmpy.simulate_fmu(unzipped, model_description=md, stop_time=DURATION, step_size=step,
                          output_interval=step, input=table,
                          output=["FL.force", "nets.A_gas.pressure"] if "RPITIS" in md.modelName
                          else ["FL.force"])
        best = min(best, time.perf_counter() - t0)
    return best


def loop_seconds(path: Path, motion, step: float, repeat: int = 5) -> float:
    """Best wall time of a bare loop over FMPy's FMU2Slave (set inputs, doStep, get one
    output): the least a Python master can spend."""
    from hydronet.export.drive import FmuRunner
    best = np.inf
    t = np.arange(0.0, DURATION, step)
    u = np.hstack([motion.displacement(t), motion.velocity(t)])
    for _ in range(repeat):
        runner = FmuRunner(path)
        runner.start()
        refs_in = runner.refs([f"{c}.{q}" for q in ("displacement", "velocity")
                               for c in ("FL", "FR", "RL", "RR")])
        ref_out = runner.refs(["FL.force"])
        f = runner.fmu
        t0 = time.perf_counter()
        for k in range(t.size):
            f.setReal(refs_in, list(u[k]))
            f.doStep(currentCommunicationPoint=float(t[k]), communicationStepSize=step)
            f.getReal(ref_out)
        best = min(best, time.perf_counter() - t0)
        runner.close()
    return best


def main() -> None:
    from hydronet.timedomain.rig import strut_motion
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        times = export_times(folder)
        print("export of every shipped circuit (hydronet export NAME --fmu, FMI 2 CS, fresh "
              "process: imports, derivation, C generation and compilation)")
        for name, s in times.items():
            print(f"  {name:20s} {s:5.2f} s")
        print(f"  slowest {max(times.values()):.2f} s, median {statistics.median(times.values()):.2f} "
              "s (aim <= 10 s)")
        motion = strut_motion("roll", 0.03, 1.0)
        rp, arb = folder / "rpitis-half.fmu", folder / "arb.fmu"
        print(f"RPITIS-half FMU, a {DURATION:g} s roll rig input (30 mm at 1 Hz) inside FMPy, "
              "co-simulation (internal ROS34PW2 at rtol 1e-6, inputs extrapolated over a step):")
        for step in (1e-3, 1e-2, 1e-1):
            table = rig_inputs(motion, step)
            s_rp = simulate_seconds(rp, table, step)
            s_arb = simulate_seconds(arb, table, step)
            print(f"  simulate_fmu, communication step {step * 1e3:5.0f} ms: {s_rp * 1e3:7.1f} ms "
                  f"= {DURATION / s_rp:7.0f}x real time; FMPy's own overhead (the same call "
                  f"on the stateless ARB FMU) {s_arb * 1e3:7.1f} ms, so the FMU itself "
                  f"{max(s_rp - s_arb, 1e-9) * 1e3:6.1f} ms = {DURATION / max(s_rp - s_arb, 1e-9):8.0f}x")
        for step in (1e-3, 1e-2):
            s_rp = loop_seconds(rp, motion, step)
            s_arb = loop_seconds(arb, motion, step)
            print(f"  bare FMPy loop (setReal, doStep, getReal), step {step * 1e3:3.0f} ms: "
                  f"{s_rp * 1e3:7.1f} ms = {DURATION / s_rp:7.0f}x real time; the same loop on "
                  f"ARB {s_arb * 1e3:6.1f} ms (FMPy and ctypes), the FMU itself "
                  f"{max(s_rp - s_arb, 1e-9) * 1e3:6.1f} ms = {DURATION / max(s_rp - s_arb, 1e-9):8.0f}x")


if __name__ == "__main__":
    main()
