"""Time-domain benchmark (issues 4, 16 and 23): the nonlinear 14-DOF fishhook by every engine,
new topologies on the one compiled kernel, batches of fishhooks, and linear ride runs.

Run: ``python benchmarks/bench_time_domain.py [--batch N] [--cold]``. Prints, for a 10 s
fishhook of the 14-DOF vehicle with RPITIS-half at rtol 1e-6, the real-time factor (simulated
seconds per wall second) of each engine beside the numpy reference measured in the same run,
with its integrator effort and its largest roll deviation from the reference: the reference
and the plain-Python kernel under LSODA, and with the ``fast`` extra the data kernel
(``numba``: one compiled kernel for every topology) and the topology's generated kernel
(``generated``: compiled once per topology) side by side, each with the compiled call alone.
Then (issue 23) the first fishhook of topologies never run before, each in a fresh process
with the installation's compiled engine (wall time including start-up, aim 3 s);
``hydronet synthesize ... --limit 20 --simulate fishhook`` as one command (aim 30 s); and
with ``--cold`` the build of the compiled engine in an empty cache (``hydronet compile``,
aim 60 s). Then a batch of N (default 1,000) fishhooks of RPITIS-half with random
roll-cylinder bores and accumulator volumes on both kernels, in runs per second and against
the same runs one at a time. Then 1,000 seeded ISO 8608 ride runs of the linear model.
Aims: compiled 1,000x real time, the batch 150 runs per second, plain Python 100x.
Each timing is the best of several repeats (the machine's load varies).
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
from hydronet.timedomain.kernel import numba_available  # noqa: E402
from hydronet.timedomain.simulate import fishhook, simulate  # noqa: E402


def fishhook_run(model, engine):
    return simulate(model, fishhook(), speed=60 / 3.6, duration=10.0, dt=0.01, rtol=1e-6,
                    engine=engine)


def best_of(repeats, f):
    best, out = np.inf, None
    for _ in range(repeats):
        t = time.perf_counter()
        out = f()
        best = min(best, time.perf_counter() - t)
    return best, out


def main() -> None:
    batch = int(sys.argv[sys.argv.index("--batch") + 1]) if "--batch" in sys.argv else 1000
    model = SuspensionModel(load_circuit(ROOT / "circuits" / "rpitis-half.toml"))
    engines = ["reference", "python"] + (["numba", "generated"] if numba_available() else [])
    if "numba" in engines:
        if "--cold" in sys.argv:
            cold_build()
        for engine, what in (("numba", "the data kernel (once per installation, for every "
                              "topology)"), ("generated", "this topology's generated kernel "
                                             "(once per topology)")):
            t = time.perf_counter()
            fishhook_run(model, engine)
            print(f"{what}: {time.perf_counter() - t:.2f} s to compile or load from the cache")
    runs, walls = {}, {}
    for engine in engines:
        walls[engine], runs[engine] = best_of(2 if engine == "reference" else 5,
                                              lambda: fishhook_run(model, engine))
    ref = runs["reference"]
    for engine in engines:
        res, best = runs[engine], walls[engine]
        deviation = np.degrees(np.abs(res.channel("phi") - ref.channel("phi")).max())
        aim = {"reference": "", "python": "; aim 100x", "numba": "; aim 1,000x",
               "generated": ""}[engine]
        w = res.work
        effort = (f"{w['steps']} steps, {w['rhs_calls']} right-hand sides, "
                  f"{w.get('integrator', 'LSODA')}")
        print(f"fishhook 10 s, rtol 1e-6, engine {engine}: {res.status}, {best * 1e3:.1f} ms "
              f"wall, {res.time[-1] / best:,.0f}x real time{aim} ({walls['reference'] / best:.0f} "
              f"times the reference); {effort}; roll within {deviation:.1e} deg of the "
              "reference")
    if "numba" not in engines:
        print("numba not installed: pip install -e '.[fast]' for the compiled integrator")
    else:
        for engine in ("numba", "generated"):
            compiled_call(model, engine)
        new_topologies()
        for engine in ("numba", "generated"):
            batch_runs(batch, engine)
    system = couple(model)
    ride_batch(system, "C", 60 / 3.6, runs=10, duration=1.0)
    best, out = best_of(3, lambda: ride_batch(system, "C", 60 / 3.6, runs=1000, duration=10.0,
                                              dt=0.005))
    print(f"linear ISO 8608 class C ride, 1000 seeded 10 s runs as one batch: {best:.2f} s, "
          f"{1000 / best:,.0f} runs per second (aim 1,000); mean RMS vertical acceleration "
          f"{out['rms'].mean():.3f} m/s^2")


def compiled_call(model, engine):
    """The compiled integrator's call alone (no setup, outputs or metrics)."""
    from hydronet.timedomain import integrator
    from hydronet.timedomain.simulate import _kernel, prepare
    run = prepare(model, fishhook(), None, 60 / 3.6, 10.0, 0.01, 1e-6, 1.0, None, engine)
    kernel = _kernel(run.vehicle, engine)
    tu, table, kinks = integrator.input_table(run.inputs, run.manoeuvre, run.road, run.speed,
                                              run.wheelbase, 10.0)
    y0 = run.vehicle.initial_state(run.speed)
    best, _ = best_of(7, lambda: integrator.run(kernel, run.vehicle, y0, tu, table, kinks,
                                                run.times, 1e-6, run.atol, run.rest, 1.0))
    print(f"the compiled integrator's call alone, engine {engine}: {best * 1e3:.1f} ms, "
          f"{10.0 / best:,.0f}x real time")


def batch_runs(n: int, engine: str):
    """n fishhooks of random designs as one batch, against a sample run one at a time."""
    from hydronet.circuit.parameters import design, with_parameters
    from hydronet.timedomain.batch import simulate_batch
    rng = np.random.default_rng(0)
    base = load_circuit(ROOT / "circuits" / "rpitis-half.toml")
    front, rear = rng.uniform(0.036, 0.048, n), rng.uniform(0.030, 0.040, n)
    volume = rng.uniform(6e-4, 9e-4, n)
    circuit = with_parameters(base, {"roll_FL.bore": front, "roll_FR.bore": front,
                                     "roll_RL.bore": rear, "roll_RR.bore": rear,
                                     "acc_A.volume": volume, "acc_B.volume": volume})
    model = SuspensionModel(circuit)
    simulate_batch(SuspensionModel(with_parameters(base, {"acc_A.volume": volume[:2]})),
                   fishhook(), speed=60 / 3.6, duration=10.0, dt=0.01,
                   engine=engine)  # compile the batch
    wall, runs = best_of(2, lambda: simulate_batch(model, fishhook(), speed=60 / 3.6,
                                                   duration=10.0, dt=0.01, engine=engine))
    sample = min(n, 20)
    t = time.perf_counter()
    for i in range(sample):
        simulate(SuspensionModel(design(circuit, i)), fishhook(), speed=60 / 3.6,
                 duration=10.0, dt=0.01, engine=engine)
    single = (time.perf_counter() - t) / sample
    ok = sum(r.status == "ok" for r in runs)
    rolls = [r.metrics["max_roll_deg"] for r in runs if r.status == "ok"]
    print(f"batch of {n} fishhooks (10 s each, random roll bores and accumulators), engine "
          f"{engine}: "
          f"{wall:.2f} s, {n / wall:,.0f} runs per second (aim 150) on "
          f"{numba_threads()} threads, {single * n / wall:.1f} times the runs one at a time "
          f"({1 / single:,.0f} per second); {ok} completed, peak roll "
          f"{min(rolls):.2f} to {max(rolls):.2f} deg")


def new_topologies():
    """First fishhooks of topologies never run before, each in a fresh process on the built
    compiled engine, and 20 synthesized topologies simulated by one command."""
    import subprocess
    import tempfile
    folder = Path(tempfile.mkdtemp())
    hydronet = [sys.executable, "-m", "hydronet"]
    subprocess.run(hydronet + ["synthesize", "--cylinders", "double:FL,FR,RL,RR",
                               "--cylinders", "double:FL,FR,RL,RR", "--circuits", "3",
                               "--want", "roll=stiff,warp=unchanged", "--limit", "40", "--write",
                               str(folder)], check=True, capture_output=True, cwd=ROOT)
    files = sorted(folder.glob("synth-*.toml"))[-3:]   # not run by anything before
    walls = []
    for path in files:
        t = time.perf_counter()
        out = subprocess.run(hydronet + ["simulate", str(path), "--vehicle", "suv-14dof",
                                         "--manoeuvre", "fishhook", "--engine", "numba"],
                             capture_output=True, text=True, cwd=ROOT)
        walls.append(time.perf_counter() - t)
        status = out.stdout.split("status ")[1].split(";")[0] if out.returncode == 0 else \
            f"failed: {out.stderr.strip()[-200:]}"
        print(f"first fishhook of a new topology ({path.name}, 8 cylinders, 3 circuits) in a "
              f"fresh process, compiled engine built: {walls[-1]:.2f} s wall including "
              f"start-up (aim 3 s); status {status}")
    t = time.perf_counter()
    out = subprocess.run(hydronet + ["synthesize", "--cylinders", "double:FL,FR,RL,RR",
                                     "--circuits", "2", "--want", "roll=stiff", "--limit", "20",
                                     "--simulate", "fishhook", "--engine", "numba", "--json"],
                         capture_output=True, text=True, cwd=ROOT)
    wall = time.perf_counter() - t
    import json
    matches = json.loads(out.stdout)["matches"] if out.returncode == 0 else []
    done = sum("status" in m.get("simulation", {}) for m in matches)
    print(f"hydronet synthesize ... --limit 20 --simulate fishhook: {len(matches)} topologies, "
          f"{done} simulated (10 s fishhook each), {wall:.1f} s wall for the whole command "
          "(aim 30 s)")


def cold_build():
    """The compiled engine built in an empty cache: ``hydronet compile`` in a fresh process."""
    import os
    import subprocess
    import tempfile
    env = dict(os.environ, HYDRONET_CACHE=tempfile.mkdtemp())
    t = time.perf_counter()
    subprocess.run([sys.executable, "-m", "hydronet", "compile"], check=True, env=env,
                   capture_output=True, cwd=ROOT)
    wall = time.perf_counter() - t
    t = time.perf_counter()
    subprocess.run([sys.executable, "-m", "hydronet", "simulate", "rhis", "--manoeuvre",
                    "fishhook", "--engine", "numba"], check=True, env=env, capture_output=True,
                   cwd=ROOT)
    print(f"the compiled engine built in an empty cache (hydronet compile, every path including "
          f"the batch): {wall:.1f} s (aim 60 s, once for all topologies); then a first "
          f"fishhook: {time.perf_counter() - t:.2f} s")


def numba_threads() -> int:
    import numba
    return numba.get_num_threads()


if __name__ == "__main__":
    main()
