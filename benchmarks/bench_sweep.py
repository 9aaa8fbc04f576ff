"""Sweep benchmark (issue 5): a 100,000-design RHIS modal sweep three ways.

Run: ``python benchmarks/bench_sweep.py``. Prints designs per second in this process, with 2
local worker processes and through a local Dask cluster (2 worker processes on loopback,
when the ``dask`` extra is installed), the Dask overhead per task, and checks that the three
give the same numbers. Tasks are chunks of 5,000 designs (20 tasks). Aim: the distributed
run within 1.5x of the in-process one.
"""
from __future__ import annotations

import importlib.util
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from hydronet.design.sweep import run_sweep  # noqa: E402

CIRCUIT = ROOT / "circuits" / "rhis.toml"
AXES = {"acc_A.volume": np.linspace(1e-4, 5e-4, 400), "cyl_FL.bore": np.linspace(0.025, 0.040, 250)}
METRICS = ["roll_frequency", "warp_frequency", "roll_damping"]
CHUNK = 5000


def timed(**kw):
    t = time.perf_counter()
    res = run_sweep(CIRCUIT, AXES, METRICS, chunk=CHUNK, **kw)
    return res, time.perf_counter() - t


def main() -> None:
    run_sweep(CIRCUIT, {k: v[:2] for k, v in AXES.items()}, METRICS)  # derive once, warm up
    n = 400 * 250
    ref, wall = timed()
    print(f"100,000-design RHIS modal sweep in-process: {wall:.2f} s, {n / wall:,.0f} designs/s")
    pooled, wall_p = timed(workers=2)
    same = all(np.allclose(pooled.values[m], ref.values[m], rtol=1e-12, equal_nan=True)
               for m in METRICS)
    print(f"  with 2 local worker processes: {wall_p:.2f} s, {n / wall_p:,.0f} designs/s "
          f"({wall_p / wall:.2f}x the in-process time; same results: {same})")
    if importlib.util.find_spec("distributed") is None:
        print("  Dask: not installed (pip install -e '.[dask]')")
        return
    from dask.distributed import Client, LocalCluster
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None) as cluster:
        address = cluster.scheduler_address
        res, wall_d = timed(scheduler=address)  # includes each worker's one-off derivation
        res, wall_d = timed(scheduler=address)
        same = all(np.allclose(res.values[m], ref.values[m], rtol=1e-12, equal_nan=True)
                   for m in METRICS)
        with Client(address) as client:  # scheduling cost of tiny tasks
            t = time.perf_counter()
            client.gather(client.map(lambda x: x, range(2000), pure=False))
            per_task = (time.perf_counter() - t) / 2000
    print(f"  through a local Dask cluster (2 workers): {wall_d:.2f} s, {n / wall_d:,.0f} "
          f"designs/s ({wall_d / wall:.2f}x the in-process time, aim <= 1.5x; same results: "
          f"{same}); Dask overhead about {1e3 * per_task:.2f} ms per task against "
          f"{1e3 * wall / (n / CHUNK):.0f} ms of work per {CHUNK:,}-design task")


if __name__ == "__main__":
    main()
