"""Design sweeps: designs, metrics against the single-design analyses, the Pareto front,
the same results in-process, with workers and on a local Dask cluster, and resuming."""
from __future__ import annotations

import csv
import importlib.util
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from hydronet import HydronetError, SuspensionModel, load_circuit, mode_stiffness
from hydronet.cli.main import main
from hydronet.design.sweep import designs, pareto, parse_axis, run_sweep
from hydronet.linear.coupler import couple
from hydronet.linear.modal import modal_analysis

from .conftest import CIRCUITS

RHIS = CIRCUITS / "rhis.toml"
AXES = {"acc_A.volume": np.linspace(1e-4, 5e-4, 12), "cyl_FL.bore": np.linspace(0.025, 0.04, 10)}
MODAL = ["roll_frequency", "warp_frequency", "roll_stiffness"]


def test_axes_and_designs():
    assert parse_axis("acc_A.volume=1e-4:5e-4:5")[1].tolist() == pytest.approx(
        [1e-4, 2e-4, 3e-4, 4e-4, 5e-4])
    assert parse_axis("cyl_FL.bore=0.02:0.04") == ("cyl_FL.bore", (0.02, 0.04))
    assert parse_axis("acc_A.volume=1e-4,3e-4")[1].tolist() == [1e-4, 3e-4]
    for bad in ("acc_A.volume", "volume=1:2:3", "acc_A.volume=3:1", "acc_A.volume=1:2:0"):
        with pytest.raises(HydronetError, match="--param"):
            parse_axis(bad)
    grid = designs(AXES)
    assert len(grid["acc_A.volume"]) == 120
    lhs = designs({"a.x": (0.0, 1.0), "b.y": (10.0, 20.0)}, samples=50, seed=3)
    for values, (lo, hi) in ((lhs["a.x"], (0, 1)), (lhs["b.y"], (10, 20))):
        strata = np.floor((values - lo) / (hi - lo) * 50).astype(int)
        assert sorted(strata) == list(range(50))  # one sample in each stratum
    with pytest.raises(HydronetError, match="needs --samples"):
        designs({"a.x": (0.0, 1.0)})


@pytest.mark.parametrize("k", [2, 3, 4])
def test_pareto_front_against_brute_force(k):
    """Every algorithm (2: one scan, 3: staircase, 4+: blocks) against the definition, with
    ties (values rounded) and exact duplicates."""
    rng = np.random.default_rng(k)
    for _ in range(3):
        x = rng.normal(size=(700, k)).round(1)
        x[5] = x[6]
        better = ["min", "max", "min", "max"][:k]
        got = pareto(x, better, block=64)
        s = x * np.array([1, -1, 1, -1][:k])
        dominated = [(np.all(s <= s[i], axis=1) & np.any(s < s[i], axis=1)).any()
                     for i in range(len(s))]
        assert np.array_equal(got, ~np.array(dominated))
    x[7, 0] = np.nan
    assert not pareto(x, better)[7]


def test_metrics_equal_the_single_design_analyses():
    res = run_sweep(RHIS, {"acc_A.volume": np.array([1e-4, 4e-4]),
                           "cyl_FL.bore": np.array([0.03])}, MODAL + ["bounce_stiffness"])
    circuit = load_circuit(RHIS)
    from hydronet.circuit.parameters import with_parameters
    for i in range(2):
        one = with_parameters(circuit, {"acc_A.volume": float(res.params["acc_A.volume"][i]),
                                        "cyl_FL.bore": 0.03})
        model = SuspensionModel(one)
        stiff = mode_stiffness(model).stiffness
        assert res.values["roll_stiffness"][i] == pytest.approx(stiff["roll"], rel=1e-10)
        assert res.values["bounce_stiffness"][i] == pytest.approx(stiff["bounce"], rel=1e-10)
        modes = modal_analysis(couple(model))
        roll = next(m for m in modes.modes if m.name == "body roll")
        assert res.values["roll_frequency"][i] == pytest.approx(roll.frequency_hz, rel=1e-9)


def test_ride_metric_matches_seeded_time_domain_runs():
    """The spectral ride RMS of a design against 200 seeded 20 s linear runs (within 4 %:
    the sampling scatter of 200 runs; 0.3 % seen)."""
    from hydronet.ride.spectral import ride_batch
    res = run_sweep(CIRCUITS / "sd-14dof.toml", {"spring_F.rate": np.array([40e3])},
                    ["ride_rms", "tyre_load_rms"], speed=60 / 3.6)
    system = couple(SuspensionModel(load_circuit(CIRCUITS / "sd-14dof.toml")))
    runs = ride_batch(system, "C", 60 / 3.6, runs=200, duration=20.0, dt=0.004)
    assert res.values["ride_rms"][0] == pytest.approx(np.sqrt(np.mean(runs["rms"] ** 2)),
                                                      rel=0.04)
    assert res.values["tyre_load_rms"][0] > 100


def _dask_available() -> bool:
    return importlib.util.find_spec("distributed") is not None


def test_same_results_in_process_with_workers_and_on_dask(tmp_path):
    reference = run_sweep(RHIS, AXES, MODAL, chunk=40)
    pooled = run_sweep(RHIS, AXES, MODAL, chunk=40, workers=2)
    for m in MODAL:
        np.testing.assert_allclose(pooled.values[m], reference.values[m], rtol=1e-12)
    assert np.array_equal(pooled.pareto, reference.pareto)
    if not _dask_available():
        pytest.skip("dask[distributed] (the dask extra) not installed")
    from dask.distributed import LocalCluster
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None) as cluster:
        distributed = run_sweep(RHIS, AXES, MODAL, chunk=40, scheduler=cluster.scheduler_address,
                                out=tmp_path / "dask.csv")
    for m in MODAL:
        np.testing.assert_allclose(distributed.values[m], reference.values[m], rtol=1e-12)
    assert np.array_equal(distributed.pareto, reference.pareto)


def test_interrupted_sweep_resumes_without_recomputing(tmp_path):
    out = tmp_path / "sweep.csv"
    calls = []

    def interrupt(fraction):
        calls.append(fraction)
        if len(calls) == 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_sweep(RHIS, AXES, MODAL, chunk=30, out=out, progress=interrupt)
    assert not out.exists()  # no half-written results
    assert len(list((tmp_path / "sweep.csv.parts").glob("chunk-*.npz"))) == 2
    resumed = run_sweep(RHIS, AXES, MODAL, chunk=30, out=out)
    assert resumed.chunks_reused == 2
    whole = run_sweep(RHIS, AXES, MODAL, chunk=30)
    for m in MODAL:
        np.testing.assert_allclose(resumed.values[m], whole.values[m], rtol=1e-12)
    assert out.exists() and not (tmp_path / "sweep.csv.parts").exists()
    with open(out, newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 120 and set(rows[0]) >= {"design", "acc_A.volume", "pareto", *MODAL}
    # partial results of another sweep are not mixed in
    (tmp_path / "other.csv.parts").mkdir()
    (tmp_path / "other.csv.parts" / "sweep.json").write_text("{}")
    with pytest.raises(HydronetError, match="different sweep"):
        run_sweep(RHIS, AXES, MODAL, out=tmp_path / "other.csv")


def test_damaged_parts_and_stale_temporaries_are_recovered(tmp_path):
    """A truncated part is computed again with a warning, a damaged record restarts the
    sweep, and temporaries of killed writers are removed; results equal a clean sweep."""
    out = tmp_path / "sweep.csv"
    calls = []

    def interrupt(fraction):
        calls.append(fraction)
        if len(calls) == 3:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_sweep(RHIS, AXES, MODAL, chunk=30, out=out, progress=interrupt)
    parts = sorted((tmp_path / "sweep.csv.parts").glob("chunk-*.npz"))
    parts[0].write_bytes(parts[0].read_bytes()[:40])             # truncated
    parts[1].write_bytes(b"not a zip file at all")                 # garbage
    dead = 2 ** 22 + 12345                                          # no such process
    stale = [tmp_path / f".sweep.csv.{dead}.tmp.csv",
             tmp_path / "sweep.csv.parts" / f".chunk-000003.npz.{dead}.tmp.npz"]
    for path in stale:
        path.write_text("half")
    with pytest.warns(UserWarning, match="damaged"):
        resumed = run_sweep(RHIS, AXES, MODAL, chunk=30, out=out)
    assert resumed.chunks_reused == 1
    whole = run_sweep(RHIS, AXES, MODAL, chunk=30)
    for m in MODAL:
        np.testing.assert_allclose(resumed.values[m], whole.values[m], rtol=1e-12)
    assert not any(path.exists() for path in stale)
    # a damaged record of the sweep starts it anew
    with pytest.raises(KeyboardInterrupt):
        calls.clear()
        run_sweep(RHIS, AXES, MODAL, chunk=30, out=out, progress=interrupt)
    (tmp_path / "sweep.csv.parts" / "sweep.json").write_text('{"trunc')
    with pytest.warns(UserWarning, match="damaged"):
        again = run_sweep(RHIS, AXES, MODAL, chunk=30, out=out)
    assert again.chunks_reused == 0


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="PR_SET_PDEATHSIG is Linux's")
def test_workers_die_with_a_killed_sweep(tmp_path):
    """SIGKILL of a --workers sweep leaves no worker process running."""
    script = (f"from hydronet.design.sweep import run_sweep\n"
              f"run_sweep({str(RHIS)!r}, {{'acc_A.volume': __import__('numpy').linspace("
              f"1e-4, 5e-4, 400000)}}, ['roll_frequency'], chunk=20000, workers=2)\n")
    proc = subprocess.Popen([sys.executable, "-c", script])
    children: list[int] = []
    deadline = time.time() + 60
    while time.time() < deadline and len(children) < 2:
        time.sleep(0.2)
        children = [int(p.name) for p in Path("/proc").iterdir() if p.name.isdigit()
                    and _ppid(p) == proc.pid]
    assert len(children) >= 2, "the workers did not start"
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    deadline = time.time() + 20
    while time.time() < deadline and any(_alive(c) for c in children):
        time.sleep(0.2)
    assert not any(_alive(c) for c in children)


def _ppid(proc: Path) -> int | None:
    try:
        return int((proc / "stat").read_text().rsplit(")", 1)[1].split()[1])
    except (OSError, ValueError, IndexError):
        return None


def _alive(pid: int) -> bool:
    try:
        state = (Path("/proc") / str(pid) / "stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


@pytest.mark.skipif(importlib.util.find_spec("pyarrow") is None, reason="pyarrow not installed")
def test_parquet_output(tmp_path):
    import pyarrow.parquet as pq
    out = tmp_path / "sweep.parquet"
    run_sweep(RHIS, AXES, MODAL, out=out)
    table = pq.read_table(out)
    assert table.num_rows == 120 and "roll_frequency" in table.column_names


def test_cli_contract(tmp_path, capsys):
    out = tmp_path / "s.csv"
    rc = main(["sweep", str(RHIS), "--param", "acc_A.volume=1e-4:5e-4:6", "--param",
               "cyl_FL.bore=0.025:0.040:5", "--metric", "roll_frequency", "--metric",
               "warp_frequency", "--csv", str(out), "--plot", str(tmp_path / "p.png"),
               "--json"])
    summary = json.loads(capsys.readouterr().out)
    assert rc == 0 and summary["output"] == str(out) and summary["designs"] == 30
    assert summary["pareto"] and all(r["pareto"] for r in summary["pareto"])
    assert (tmp_path / "p.png").stat().st_size > 10_000


@pytest.mark.parametrize("argv, text", [
    (["--param", "acc_A.volume=1:2:x", "--metric", "roll_frequency"], "--param"),
    (["--param", "acc_A.volume=1e-4:5e-4:3", "--metric", "comfort"], "unknown"),
    (["--param", "acc_Z.volume=1e-4:5e-4:3", "--metric", "roll_frequency"], "acc_Z"),
    (["--param", "acc_A.volume=1e-4:5e-4:3", "--metric", "roll_frequency:best"], "min or max"),
    (["--param", "acc_A.volume=1e-4:5e-4:3", "--metric", "roll_frequency", "--csv", "x.xlsx"],
     "ending in .csv"),
])
def test_cli_bad_input(argv, text, capsys):
    assert main(["sweep", str(RHIS), *argv]) == 2
    err = capsys.readouterr().err
    assert text in err and "Traceback" not in err
