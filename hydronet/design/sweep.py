"""Design sweeps: grids or Latin hypercubes of parameters, metrics in vectorised chunks.

A sweep evaluates metrics of one circuit over many designs. Designs go in chunks (thousands
each); a chunk is one batched evaluation: the static stiffnesses through the compiled
derivation, the modes through :func:`hydronet.linear.modal.modal_batch`, ride and road holding as
spectral integrals of the batched frequency response on an ISO 8608 road, and (where asked)
the nonlinear fishhook design by design. Chunks run in this process, in local worker
processes (``workers``) or on a Dask cluster (``scheduler``, the optional ``dask`` extra); each
chunk is the same computation wherever it runs.

Every finished chunk is saved at once (written to a temporary file, then renamed) in a
``<out>.parts`` folder beside the results, so an interrupted sweep resumes from its finished
chunks; the results file is written only when every chunk is in, again by renaming a
complete temporary file, so no half-written results file is ever left.

Stage: design; may import hydronet.timedomain and the stages below.
"""
from __future__ import annotations

import hashlib
import json
import os
import shutil
import sys
import warnings
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from hydronet.design.quantities import METRICS, Metric, evaluate_designs  # noqa: F401
from hydronet.errors import HydronetError
from hydronet.files import atomic_path, read_text, remove_stale, write_rows, write_text

CHUNK = 2000
MAX_AXIS = 1_000_000
"""The most values of one grid axis."""
MAX_DESIGNS = 10_000_000
"""The most designs of one sweep."""


def parse_axis(text: str) -> tuple[str, np.ndarray | tuple[float, float]]:
    """``name=lo:hi:n`` (a grid axis), ``name=lo:hi`` (a Latin hypercube range) or
    ``name=v1,v2,...`` (listed values).

    Parameters
    ----------
    text : str
        The ``--param`` text; ``name`` is ``component.parameter`` and the values are in
        that parameter's unit (SI, as in circuit files).

    Returns
    -------
    tuple
        ``(name, values)``: the grid or listed values as an array, or ``(lo, hi)`` for a
        Latin hypercube range.

    Raises
    ------
    HydronetError
        For text of none of these forms (or ``hi <= lo`` in a range).
    """
    name, sep, spec = text.partition("=")
    try:
        if not sep or "." not in name:
            raise ValueError
        if ":" in spec:
            parts = [float(p) for p in spec.split(":")]
            if not all(np.isfinite(parts)):
                raise ValueError
            if len(parts) == 3 and 1 <= parts[2] <= MAX_AXIS and parts[2] == int(parts[2]):
                return name.strip(), np.linspace(parts[0], parts[1], int(parts[2]))
            if len(parts) == 2 and parts[1] > parts[0]:
                return name.strip(), (parts[0], parts[1])
            raise ValueError
        values = np.array([float(v) for v in spec.split(",")])
        if not (np.all(np.isfinite(values)) and 1 <= len(values) <= MAX_AXIS):
            raise ValueError
        return name.strip(), values
    except ValueError:
        raise HydronetError(f"--param {text}: use component.parameter=lo:hi:n (grid, n from 1 "
                            f"to {MAX_AXIS:,}), =lo:hi (Latin hypercube, with --samples) or "
                            "=v1,v2,... with finite numbers") from None


def designs(axes: dict, samples: int | None = None, seed: int = 0) -> dict[str, np.ndarray]:
    """Full factorial grid of the axes, or ``samples`` Latin-hypercube points (seeded) over
    their ranges (a grid axis's range is its end points).

    Parameters
    ----------
    axes : dict
        Parameter name -> values (array) or ``(lo, hi)`` range, as from :func:`parse_axis`,
        in each parameter's unit.
    samples : int, optional
        Number of Latin-hypercube points (dimensionless); ``None`` or 0 for the grid.
    seed : int
        Seed of the Latin hypercube (dimensionless).

    Returns
    -------
    dict of str to numpy.ndarray
        Parameter name -> its value in every design (all of one length).

    Raises
    ------
    HydronetError
        For a ``(lo, hi)`` range without ``samples``.
    """
    if samples:
        from scipy.stats import qmc
        unit = qmc.LatinHypercube(d=len(axes), rng=seed).random(samples)
        out = {}
        for k, (name, axis) in enumerate(axes.items()):
            lo, hi = (axis if isinstance(axis, tuple) else (float(np.min(axis)),
                                                           float(np.max(axis))))
            out[name] = lo + (hi - lo) * unit[:, k]
        return out
    ranges = [n for n, a in axes.items() if isinstance(a, tuple)]
    if ranges:
        raise HydronetError(f"--param {ranges[0]}: a lo:hi range needs --samples N (Latin "
                            "hypercube); give lo:hi:n for a grid")
    total = int(np.prod([len(a) for a in axes.values()], dtype=float))
    if total > MAX_DESIGNS:
        raise HydronetError(f"the grid has {total:,} designs; at most {MAX_DESIGNS:,}: give "
                            "fewer points per axis, or a Latin hypercube (--samples)")
    mesh = np.meshgrid(*axes.values(), indexing="ij")
    return {k: m.ravel() for k, m in zip(axes, mesh, strict=True)}


@dataclass(frozen=True)
class Task:
    """One chunk: everything a worker needs (plain data, so it pickles to any process)."""

    text: str
    where: str
    folder: str
    vehicle: str | None
    linearisation: str
    body: str
    fixed: tuple[tuple[str, float], ...]
    params: dict
    metrics: tuple[str, ...]
    road: str
    speed: float
    index: int
    fingerprint: str = ""
    """A hash of the vehicle's values (and of the reference yaw rate): an edited vehicle file
    or another reference is a different sweep."""
    reference_yaw: tuple[float, ...] = ()
    """The reference circuit's fishhook yaw rate (rad/s) of ``yaw_rate_mismatch``."""
    pipes: str | None = None
    """Every pipe's model (``lumped``, ``segments``, ``distributed``) or the file's."""


_CACHE: dict[str, tuple] = {}


def _circuit(text: str, where: str, vehicle: str | None, folder: Path, pipes: str | None):
    """The circuit of a sweep: its text parsed, every pipe in the model ``pipes`` if given."""
    from hydronet.circuit.loader import parse_circuit
    from hydronet.circuit.parameters import with_pipe_model
    circuit = parse_circuit(text, where, vehicle, folder)
    return with_pipe_model(circuit, pipes) if pipes else circuit


def _derived(task: Task):
    """Circuit and derivation of a task, derived once per process."""
    from hydronet.circuit.parameters import with_parameters
    from hydronet.statics.model import SuspensionModel
    from hydronet.statics.numeric import compile_stiffness

    key = hashlib.sha1(repr((task.text, task.where, task.vehicle, task.fingerprint,
                             task.linearisation, task.fixed,
                             task.pipes)).encode()).hexdigest()
    if key not in _CACHE:
        circuit = _circuit(task.text, task.where, task.vehicle, Path(task.folder), task.pipes)
        if task.fixed:
            circuit = with_parameters(circuit, dict(task.fixed))
        der = SuspensionModel(circuit, task.linearisation).derivation
        _CACHE[key] = (circuit, der, compile_stiffness(der))
    return _CACHE[key]


def evaluate_chunk(task: Task) -> tuple[int, dict[str, np.ndarray]]:
    """The metrics of one chunk of designs: ``(index, {metric: array})``.

    Parameters
    ----------
    task : Task
        The chunk (circuit text, designs and metrics), as plain data.

    Returns
    -------
    tuple
        ``(task.index, values)``: values maps each metric of the task to an array over the
        chunk's designs, in the metric's unit (:data:`METRICS`; NaN where undefined).
    """
    from hydronet.circuit.parameters import with_parameters
    from hydronet.statics.model import SuspensionModel

    circuit, der, stiffness = _derived(task)
    model = SuspensionModel(with_parameters(circuit, task.params), task.linearisation, der)
    reference = np.array(task.reference_yaw) if task.reference_yaw else None
    return task.index, evaluate_designs(model, task.metrics, body=task.body, road=task.road,
                                        speed=task.speed, stiffness=stiffness,
                                        reference_yaw_rate=reference)


def pareto(values: np.ndarray, better: list[str], block: int = 512) -> np.ndarray:
    """Mask of the non-dominated rows of ``values`` (designs x metrics); NaN rows never
    belong to the front.

    Rows go in lexicographic order, where no row is dominated by a later one. Two metrics
    take one scan for records of the second; three keep the staircase of the last two over the
    rows so far (bisection); more go in blocks checked against the front so far and against
    themselves (vectorised).

    Parameters
    ----------
    values : numpy.ndarray, shape (designs, metrics)
        Metric values (each column in its own unit).
    better : list of str
        ``min`` or ``max`` for each column.
    block : int
        Rows per block with four or more metrics (dimensionless).

    Returns
    -------
    numpy.ndarray of bool, shape (designs,)
        True for the designs on the Pareto front (duplicates of a front point included).
    """
    signs = np.array([1.0 if b == "min" else -1.0 for b in better])
    x = values * signs
    idx = np.flatnonzero(np.all(np.isfinite(x), axis=1))
    order = idx[np.lexsort(x[idx].T[::-1])]
    mask = np.zeros(len(values), bool)
    if x.shape[1] == 1:  # one metric: its best value (every design that attains it)
        if len(idx):
            mask[idx[x[idx, 0] == x[idx, 0].min()]] = True
        return mask
    if x.shape[1] == 2:  # sorted by the first metric: keep strict records of the second
        y = x[order, 1]
        prev = np.concatenate([[np.inf], np.minimum.accumulate(y)[:-1]])
        same = np.zeros(len(order), bool)  # exact duplicates of a front point stay
        same[1:] = np.all(x[order[1:]] == x[order[:-1]], axis=1)
        keep = y < prev
        for k in np.flatnonzero(same):
            keep[k] = keep[k] or keep[k - 1]
        mask[order[keep]] = True
        return mask
    if x.shape[1] == 3:
        mask[_staircase(x[order].tolist(), order)] = True
        return mask
    front = np.empty((0, x.shape[1]))
    for start in range(0, len(order), block):
        rows = order[start:start + block]
        cand = x[rows]
        if len(front):
            le = np.all(front[None, :, :] <= cand[:, None, :], axis=2)
            lt = np.any(front[None, :, :] < cand[:, None, :], axis=2)
            alive = ~np.any(le & lt, axis=1)
            rows, cand = rows[alive], cand[alive]
        le = np.all(cand[None, :, :] <= cand[:, None, :], axis=2)
        lt = np.any(cand[None, :, :] < cand[:, None, :], axis=2)
        alive = ~np.any(le & lt, axis=1)
        mask[rows[alive]] = True
        front = np.vstack([front, cand[alive]])
    return mask


def _staircase(rows: list[list[float]], order: np.ndarray) -> list[int]:
    """Front of three metrics over rows in lexicographic order (see :func:`pareto`)."""
    from bisect import bisect_right
    bs: list[float] = []  # staircase of the kept rows' (second, third): b up, c strictly down
    cs: list[float] = []
    kept, seen = [], set()
    for (_, b, c), i in zip(rows, order.tolist(), strict=True):
        key = (_, b, c)
        j = bisect_right(bs, b)
        if j and cs[j - 1] <= c and key not in seen:
            continue  # an earlier row is no worse in all three: dominated
        kept.append(i)
        seen.add(key)
        lo = j - 1 if j and bs[j - 1] == b else j  # an equal-b step is dominated in 2-D
        k = lo
        while k < len(bs) and cs[k] >= c:  # staircase points this one dominates in 2-D
            k += 1
        bs[lo:k], cs[lo:k] = [b], [c]
    return kept


@dataclass
class SweepResult:
    """Designs, metric values and the Pareto mask of a finished sweep."""

    params: dict[str, np.ndarray]
    values: dict[str, np.ndarray]
    pareto: np.ndarray
    better: dict[str, str]
    chunks_reused: int = 0
    name: str = ""
    colour: str | None = None

    def rows(self):
        """Tidy rows for CSV: design index, parameters, metric values and Pareto flag.

        Yields
        ------
        dict
            One row per design, parameters and metrics in their own units.
        """
        names = list(self.params)
        for i in range(len(self.pareto)):
            row = {"design": i}
            row.update({k: float(self.params[k][i]) for k in names})
            row.update({k: float(v[i]) for k, v in self.values.items()})
            row["pareto"] = bool(self.pareto[i])
            yield row

    def pareto_rows(self) -> list[dict]:
        """The rows of :meth:`rows` on the Pareto front."""
        return [r for r in self.rows() if r["pareto"]]


def run_sweep(circuit_path: str | Path, axes: dict, metrics: list[str], *,
              samples: int | None = None, seed: int = 0, vehicle: str | None = None,
              fixed: dict | None = None, linearisation: str = "polytropic",
              body: str = "7dof", road: str = "C", speed: float = 60 / 3.6,
              chunk: int = CHUNK, workers: int = 0, scheduler: str | None = None,
              out: str | Path | None = None, better: dict | None = None,
              progress: Callable[[float], None] | None = None,
              reference=None, pipes: str | None = None) -> SweepResult:
    """Run a sweep (see the module docstring); ``out`` (.csv or .parquet) gets the results.

    Parameters
    ----------
    circuit_path : str or Path
        The circuit file swept.
    axes : dict
        Parameter name (``component.parameter``) -> grid values, or ``(lo, hi)`` for a Latin
        hypercube, in the parameter's unit (SI, as in circuit files).
    metrics : list of str
        Names from :data:`METRICS`.
    samples : int, optional
        Number of Latin-hypercube designs (dimensionless); ``None`` for the full grid.
    seed : int
        Seed of the Latin hypercube (dimensionless).
    vehicle : str, optional
        Overrides the circuit's ``[suspension] vehicle``: a preset name or a vehicle file.
    fixed : dict, optional
        Parameter name -> one value (in its unit) set in every design.
    linearisation : {"polytropic", "thesis"}
        Gas linearisation of the static and linear models.
    body : {"7dof", "fixed-body"}
        Body model of the modal and ride metrics.
    road : str
        ISO 8608 road class (``A`` .. ``H``) of the ride metrics.
    speed : float
        Vehicle speed (m/s) of the ride metrics and of the fishhook.
    chunk : int
        Designs per chunk (dimensionless; at most 500 with ride metrics).
    workers : int
        Local worker processes (0: in this process).
    scheduler : str, optional
        Address of a Dask scheduler (``tcp://host:port``).
    out : str or Path, optional
        Results file (``.csv``, or ``.parquet`` with pyarrow); its finished chunks are kept
        in ``<out>.parts`` until the sweep completes, so a rerun resumes.
    better : dict, optional
        ``min`` or ``max`` per metric for the Pareto front (default: :data:`METRICS`).
    progress : callable, optional
        Called with the fraction of chunks done (dimensionless, 0 to 1) after each chunk.
    reference : Circuit or SuspensionModel, optional
        The circuit whose fishhook yaw rate ``yaw_rate_mismatch`` compares with.
    pipes : {"lumped", "segments", "distributed"}, optional
        Every pipe's model, overriding the file's (a pipe's own values sweep only lumped).

    Returns
    -------
    SweepResult
        The designs, metric values (units of :data:`METRICS`) and the Pareto mask.

    Raises
    ------
    HydronetError
        For an unknown or missing metric, a range without ``samples``, or an ``out`` whose
        ``.parts`` folder belongs to a different sweep.
    """

    unknown = [m for m in metrics if m not in METRICS]
    if unknown or not metrics:
        raise HydronetError(f"--metric {unknown[0] if unknown else ''}: unknown; use one of "
                            f"{', '.join(METRICS)}")
    path = Path(circuit_path)
    text = read_text(path)
    points = designs(axes, samples, seed)
    n = len(next(iter(points.values())))
    if any(METRICS[m].group == "ride" for m in metrics):
        chunk = min(chunk, 500)  # the batched frequency response holds designs x 300 x 4
    starts = list(range(0, n, chunk))
    from hydronet.circuit.parameters import with_parameters
    circuit = _circuit(text, str(path), vehicle, path.parent, pipes)
    # bad values are reported here, before any worker starts (the first design checks them)
    with_parameters(circuit, {**(fixed or {}), **{k: v[:1] for k, v in points.items()}})
    yaw = ()
    if "yaw_rate_mismatch" in metrics:
        from hydronet.design.quantities import reference_yaw_rate
        yaw = tuple(float(r) for r in reference_yaw_rate(reference, linearisation, speed))
    fingerprint = hashlib.sha1(repr((circuit.vehicle, yaw)).encode()).hexdigest()
    tasks = [Task(text, str(path), str(path.parent), vehicle, linearisation, body,
                  tuple(sorted((fixed or {}).items())),
                  {k: v[s:s + chunk] for k, v in points.items()}, tuple(metrics), road,
                  speed, k, fingerprint, yaw, pipes) for k, s in enumerate(starts)]
    parts = _Parts(out, tasks) if out else None
    done: dict[int, dict[str, np.ndarray]] = parts.load() if parts else {}
    reused = len(done)
    todo = [t for t in tasks if t.index not in done]

    def finished(index, values):
        done[index] = values
        if parts:
            parts.save(index, values)
        if progress:
            progress(len(done) / len(tasks))
    _execute(todo, workers, scheduler, finished)
    values = {m: np.concatenate([done[k][m] for k in range(len(tasks))]) for m in metrics}
    directions = {m: (better or {}).get(m, METRICS[m].better) for m in metrics}
    empty = [m for m in metrics if not np.isfinite(values[m]).any()]
    if empty:
        warnings.warn(f"metric {', '.join(empty)} is undefined (NaN) for every design "
                      "(its mode absent from this body model, or every run stopped early); "
                      "the Pareto front is empty", stacklevel=2)
    mask = pareto(np.column_stack([values[m] for m in metrics]),
                  [directions[m] for m in metrics])
    result = SweepResult(points, values, mask, directions, reused, circuit.name, circuit.colour)
    if out:
        write_results(result, out)
        parts.remove()
    return result


def _execute(tasks: list[Task], workers: int, scheduler: str | None, finished) -> None:
    if scheduler:
        try:
            from dask.distributed import Client
            from dask.distributed import as_completed as dask_completed
        except ImportError:
            raise HydronetError("--scheduler needs the optional dask extra: pip install "
                                "'hydronet[dask]'") from None
        with Client(scheduler, timeout=30) as client:
            futures = [client.submit(evaluate_chunk, t, pure=False) for t in tasks]
            for fut in dask_completed(futures):
                finished(*fut.result())
    elif workers and workers > 1 and len(tasks) > 1:
        with ProcessPoolExecutor(max_workers=workers, initializer=_die_with_parent,
                                 initargs=(os.getpid(),)) as pool:
            for fut in as_completed([pool.submit(evaluate_chunk, t) for t in tasks]):
                finished(*fut.result())
    else:
        for t in tasks:
            finished(*evaluate_chunk(t))


def _die_with_parent(parent: int) -> None:
    """Worker initialiser: the worker dies with the sweep that started it, even when that is
    killed outright (Linux: ``PR_SET_PDEATHSIG``; elsewhere only a normal exit)."""
    if sys.platform.startswith("linux"):
        import ctypes
        import signal
        try:
            ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
        except (OSError, AttributeError):
            pass
    try:  # the sweep died before the line above took effect
        os.kill(parent, 0)
    except ProcessLookupError:
        os._exit(1)
    # each worker is one of the cores already: the compiled fishhook batch runs single-
    # threaded in it, so the workers do not oversubscribe the machine
    os.environ["NUMBA_NUM_THREADS"] = "1"


class _Parts:
    """Finished chunks of an unfinished sweep, beside its results file."""

    def __init__(self, out, tasks: list[Task]):
        self.folder = Path(f"{out}.parts")
        t = tasks[0]
        design = hashlib.sha1()
        for task in tasks:
            for k in sorted(task.params):
                design.update(k.encode())
                design.update(np.ascontiguousarray(task.params[k], float).tobytes())
        self.meta = {"circuit": hashlib.sha1(t.text.encode()).hexdigest(), "where": t.where,
                     "vehicle": t.vehicle, "linearisation": t.linearisation, "body": t.body,
                     "fixed": list(map(list, t.fixed)), "metrics": list(t.metrics),
                     "road": t.road, "speed": t.speed, "chunks": len(tasks),
                     "vehicle_values": t.fingerprint, "pipes": t.pipes,
                     "sizes": [len(next(iter(task.params.values()))) for task in tasks],
                     "designs": design.hexdigest()}

    def load(self) -> dict[int, dict[str, np.ndarray]]:
        meta = self.folder / "sweep.json"
        if not meta.exists():
            self.folder.mkdir(parents=True, exist_ok=True)
            write_text(meta, json.dumps(self.meta, indent=1))
            return {}
        try:
            stored = json.loads(meta.read_text())
        except (OSError, ValueError):
            stored = None
        if stored is None:  # a damaged record: start the parts anew
            warnings.warn(f"{meta} is damaged; the sweep starts again", stacklevel=3)
            self.remove()
            return self.load()
        if stored != self.meta:
            raise HydronetError(f"{self.folder} holds the partial results of a different "
                                "sweep; delete it or choose another output file")
        for target in {p.name[1:].split(".npz")[0] + ".npz" for p in self.folder.glob(".chunk-*")}:
            remove_stale(self.folder / target)  # temporaries of writers killed mid-write
        done = {}
        for part in sorted(self.folder.glob("chunk-*.npz")):
            index = int(part.stem.split("-")[1])
            values = self._read(part, index)
            if values is None:
                warnings.warn(f"{part} is damaged; its chunk is computed again", stacklevel=3)
                part.unlink(missing_ok=True)
            else:
                done[index] = values
        return done

    def _read(self, part: Path, index: int) -> dict[str, np.ndarray] | None:
        """A chunk's metrics, or None when the file is damaged or does not match the sweep."""
        if not 0 <= index < self.meta["chunks"]:
            return None
        try:
            with np.load(part) as data:
                values = {k: np.array(data[k]) for k in data.files}
        except Exception:  # noqa: BLE001 - truncated zip, bad header, pickled data: recompute
            return None
        size = self.meta["sizes"][index]
        if set(values) != set(self.meta["metrics"]) or any(len(v) != size
                                                           for v in values.values()):
            return None
        return values

    def save(self, index: int, values: dict[str, np.ndarray]) -> None:
        path = self.folder / f"chunk-{index:06d}.npz"
        with atomic_path(path) as tmp:
            np.savez(tmp, **values)

    def remove(self) -> None:
        shutil.rmtree(self.folder, ignore_errors=True)


def write_results(result: SweepResult, out: str | Path) -> None:
    """CSV, or Parquet (needs pyarrow) for a ``.parquet`` path; written whole or not at all.

    Parameters
    ----------
    result : SweepResult
        The finished sweep.
    out : str or Path
        The results file; a ``.parquet`` suffix selects Parquet, anything else CSV.

    Raises
    ------
    HydronetError
        For a Parquet path without pyarrow installed.
    """
    out = Path(out)
    if out.suffix == ".parquet":
        try:
            import pyarrow as pa
            import pyarrow.parquet as pq
        except ImportError:
            raise HydronetError(f"{out}: Parquet needs pyarrow (pip install "
                                "'hydronet[parquet]'); or write .csv") from None
        columns = {"design": np.arange(len(result.pareto))}
        columns.update(result.params)
        columns.update(result.values)
        columns["pareto"] = result.pareto
        with atomic_path(out) as tmp:
            pq.write_table(pa.table({k: np.asarray(v) for k, v in columns.items()}), tmp)
        return
    write_rows(list(result.rows()), out)
