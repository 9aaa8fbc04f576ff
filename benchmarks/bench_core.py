"""Core benchmark: symbolic derivation time, `hydronet check` wall time, batch throughput.

Run: ``python benchmarks/bench_core.py [circuit]`` (default circuits/rpitis.toml). Prints
figures; the aims (issue 2) are a whole RPITIS derivation under 0.5 s and `hydronet check`
under 2 s including start-up.
"""
from __future__ import annotations

import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from hydronet import load_circuit  # noqa: E402
from hydronet.statics.model import SuspensionModel  # noqa: E402
from hydronet.statics.numeric import compile_stiffness  # noqa: E402
from hydronet.statics.symbolic import derive  # noqa: E402


def derivation_seconds(circuit) -> float:
    """One fresh derivation: D-matrices, K_s, the 4x4 modal matrix, four mode stiffnesses."""
    t = time.perf_counter()
    der = derive(circuit)
    der.L, der.S, der.A, der.D, der.D1, der.G  # noqa: B018
    der.modal(der.K_interconnection)
    der.stiffness  # noqa: B018
    return time.perf_counter() - t


def main() -> None:
    path = Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "circuits" / "rpitis.toml"
    circuit = load_circuit(path)
    cold = derivation_seconds(circuit)  # first in this process: nothing cached
    times = [derivation_seconds(circuit) for _ in range(5)]  # sympy's cache is warm now
    print(f"circuit: {path.name} ({len(circuit.network.chambers)} chambers, "
          f"{len(circuit.network.volumes)} fluid volumes)")
    print(f"symbolic derivation, cold (first in process): {cold:.3f} s (aim < 0.5 s)")
    print(f"symbolic derivation, repeated (sympy cache warm): median "
          f"{statistics.median(times):.3f} s")

    walls = []
    for _ in range(3):
        t = time.perf_counter()
        proc = subprocess.run([sys.executable, "-m", "hydronet", "check", str(path)],
                              check=False, capture_output=True, cwd=ROOT)
        if proc.returncode not in (0, 1):
            raise SystemExit(f"hydronet check failed: {proc.stderr.decode()}")
        walls.append(time.perf_counter() - t)
    print(f"hydronet check wall time incl. start-up: median {statistics.median(walls):.3f} s "
          "(aim < 2 s)")

    model = SuspensionModel(circuit)
    t = time.perf_counter()
    fn = compile_stiffness(model.derivation)
    compile_s = time.perf_counter() - t
    n = 100_000
    values = {k: np.full(n, v) for k, v in model.values.items()}
    rng = np.random.default_rng(0)
    for name in values:
        if name.startswith("k_"):
            values[name] = values[name] * rng.uniform(0.5, 2.0, n)
    t = time.perf_counter()
    out = fn(values)
    eval_s = time.perf_counter() - t
    assert out["roll"].shape == (n,)
    print(f"batch mode stiffness: compile {compile_s:.3f} s, then {n / eval_s:,.0f} designs/s "
          f"({n} designs in {eval_s:.3f} s)")


if __name__ == "__main__":
    main()
