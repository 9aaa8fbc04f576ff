"""The live panel's computations: what the circuit being drawn does to each mode.

Two passes run on every edit, each in a worker process of its own so that the page never
waits on them:

- :func:`quick_check` (numbers only, a few tens of milliseconds): the circuit through the
  loader, the strut-space stiffness ``K_s = K_springs + K_bars + G^T diag(k_v) G`` evaluated
  at the working point, the four mode stiffnesses in the thesis's definitions (eqs 3.1-3.4),
  the off-diagonal terms of the certificate ``Phi^T K_i Phi`` with a numerical verdict
  (a term below :data:`NUMERIC_ZERO` of its diagonal), the static pressure of every fluid
  volume and the first modes of the 7-DOF vehicle;
- :func:`exact_check` (``hydronet check`` itself, the symbolic certificate): which pairs are
  decoupled structurally or given the file's equalities, the verdict and the ``[expect]``
  claims. It replaces the quick verdict when it arrives.

Both return plain dictionaries (they cross a process boundary). A circuit the loader
refuses gives ``{"ok": False, "problems": [...]}``, each problem naming its key.

Stage: editor; may import the stages below.
"""
from __future__ import annotations

import time
import warnings
from concurrent.futures import Future, ProcessPoolExecutor
from pathlib import Path

import numpy as np

from hydronet.circuit.modes import MODES, UNITS, axle_roll_vectors, bounce_vectors, \
    pitch_vectors, roll_vectors
from hydronet.errors import CircuitFileError, HydronetError

NUMERIC_ZERO = 1e-9
"""The quick pass calls an off-diagonal term of ``Phi^T K_i Phi`` zero below this fraction of
``sqrt(|T_ii T_jj|)``, ``T = Phi^T K_s Phi`` the whole suspension's, and a mode value zero
below this fraction of the largest (the exact pass decides both symbolically)."""

ROUNDOFF = 1e-12
"""... or below this fraction of the largest diagonal term of ``T`` (a mode with no stiffness
of its own, the warp of a zero-warp circuit, has nothing to compare with)."""

MODES_SHOWN = 6
"""How many of the lowest modes the live panel lists."""


def _circuit(text: str, where: str):
    from hydronet.circuit.loader import parse_circuit
    folder = Path(where).parent if where and not where.startswith("<") else None
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        circuit = parse_circuit(text, where, folder=folder)
    return circuit, [str(w.message) for w in caught]


def _refused(exc: Exception) -> dict:
    if isinstance(exc, CircuitFileError):
        return {"ok": False, "problems": exc.lines()}
    if isinstance(exc, HydronetError):
        return {"ok": False, "problems": [str(exc)]}
    return {"ok": False, "problems": [f"internal error (a bug, please report it): "
                                      f"{type(exc).__name__}: {exc}"]}


def mode_values(k: np.ndarray, geometry: dict[str, float]) -> dict[str, float]:
    """The thesis's four mode values of a numeric strut-space matrix (eqs 3.1-3.4).

    Parameters
    ----------
    k : ndarray (4, 4)
        Strut-space stiffness (N/m).
    geometry : dict
        ``w_f``, ``w_r`` (track widths, m), ``l_f``, ``l_r`` (CG to axles, m).

    Returns
    -------
    dict
        Bounce (N/m), roll, pitch and warp (N m/rad); warp is 0 without roll stiffness.
    """
    out = {}
    for mode, (u, w) in (("bounce", bounce_vectors()),
                         ("roll", roll_vectors(geometry["w_f"], geometry["w_r"])),
                         ("pitch", pitch_vectors(geometry["l_f"], geometry["l_r"]))):
        out[mode] = float(np.asarray(w, float) @ k @ np.asarray(u, float))
    u2 = np.array(axle_roll_vectors(geometry["w_f"], geometry["w_r"]), float).T
    k2 = u2.T @ k @ u2
    total = float(k2.sum())
    scale = max(abs(out["roll"]), abs(out["bounce"]), 1.0)
    out["warp"] = float(np.linalg.det(k2)) / total if abs(total) > 1e-12 * scale else 0.0
    scale = max(abs(v) for v in out.values())
    return {m: 0.0 if abs(v) <= NUMERIC_ZERO * scale else v for m, v in out.items()}


def quick_check(text: str, where: str = "<memory>") -> dict:
    """The numeric pass of the live panel (see the module docstring).

    Parameters
    ----------
    text : str
        Circuit file text.
    where : str
        Its file name, for messages and relative vehicle paths.

    Returns
    -------
    dict
        ``ok``, ``name``, ``stiffness`` and ``springs`` (mode -> value, ``units``),
        ``pairs`` (``modes``, ``value`` N/m, ``decoupled`` by :data:`NUMERIC_ZERO`),
        ``pressures`` (volume -> Pa, with its nets and whether the load set it), ``modes``
        (name, Hz, damping ratio), ``warnings`` and ``seconds``; or ``ok`` False and
        ``problems``.
    """
    from hydronet.statics.model import SuspensionModel
    from hydronet.statics.numeric import evaluate

    start = time.perf_counter()
    try:
        circuit, warned = _circuit(text, where)
        model = SuspensionModel(circuit)
        der, values = model.derivation, model.values
        k_springs = np.asarray(evaluate(der.K_springs, der, values), float)
        k_mech = k_springs + np.asarray(evaluate(der.K_bars, der, values), float)
        k_hyd = np.zeros((4, 4))
        if der.volume_names:
            g = np.asarray(evaluate(der.G, der, values), float)
            kv = np.array([values[s.name] for s in der.k_volume], float)
            k_hyd = g.T @ (kv[:, None] * g)
        geometry = {name: float(values[name]) for name in ("w_f", "w_r", "l_f", "l_r")}
        total = mode_values(k_mech + k_hyd, geometry)
        springs = mode_values(k_springs, geometry)
        phi = np.array(der.Phi.tolist(), float)
        modal = phi.T @ (k_mech - k_springs + k_hyd) @ phi
        whole = np.abs(np.diag(phi.T @ (k_mech + k_hyd) @ phi))
        pairs = []
        for i in range(4):
            for j in range(i + 1, 4):
                small = max(NUMERIC_ZERO * np.sqrt(whole[i] * whole[j]),
                            ROUNDOFF * float(whole.max()))
                pairs.append({"modes": [MODES[i], MODES[j]], "value": float(modal[i, j]),
                              "decoupled": bool(abs(modal[i, j]) <= small)})
        pressures = [{"volume": name, "pressure": float(s.pressure),
                      "nets": list(s.volume.nets), "load_bearing": bool(s.load_bearing)}
                     for name, s in model.states.items()]
        modes, modal_note = _modes(model)
    except Exception as exc:  # noqa: BLE001 - every failure is shown in the panel
        out = _refused(exc)
        out["seconds"] = time.perf_counter() - start
        return out
    return {"ok": True, "name": circuit.name, "stiffness": total, "springs": springs,
            "units": dict(UNITS), "pairs": pairs, "pressures": pressures, "modes": modes,
            "modal_note": modal_note, "warnings": warned,
            "seconds": time.perf_counter() - start}


def _modes(model) -> tuple[list[dict], str]:
    """The lowest modes of the 7-DOF vehicle, or why there are none."""
    from hydronet.linear.coupler import couple
    from hydronet.linear.modal import modal_analysis
    try:
        result = modal_analysis(couple(model, "7dof"))
    except HydronetError as exc:
        return [], str(exc)
    return [{"name": m.name, "frequency_hz": float(m.frequency_hz),
             "damping_ratio": float(m.damping_ratio)}
            for m in result.modes[:MODES_SHOWN]], ""


def exact_check(text: str, where: str = "<memory>") -> dict:
    """The exact pass: ``hydronet check`` of the circuit (see the module docstring).

    Parameters
    ----------
    text : str
        Circuit file text.
    where : str
        Its file name.

    Returns
    -------
    dict
        ``ok``, ``stiffness`` (mode -> value, as ``hydronet check`` prints it), ``pairs``
        (``modes``, ``status``: structural, relations or coupled, ``value``, ``relations``),
        ``verdict``, ``decoupled``, ``claims`` (``claim``, ``holds``, ``reason``),
        ``passed`` and ``seconds``; or ``ok`` False and ``problems``.
    """
    from hydronet.statics.check import check

    from hydronet.statics.certificate import said

    start = time.perf_counter()
    try:
        circuit, _ = _circuit(text, where)
        data = check(circuit).to_dict()
        for pair in data["pairs"]:
            pair["given"] = said(pair["relations"]) if pair["relations"] else ""
        out = {"ok": True, "stiffness": data["mode_stiffness"]["total"],
               "springs": data["mode_stiffness"]["springs"], "pairs": data["pairs"],
               "verdict": data["verdict"], "decoupled": data["decoupled"],
               "claims": data["claims"], "passed": data["passed"]}
    except Exception as exc:  # noqa: BLE001 - every failure is shown in the panel
        out = _refused(exc)
    out["seconds"] = time.perf_counter() - start
    return out


def _watch_parent(parent: int) -> None:
    """Worker initializer: end this worker when the editor that started it is gone (killed,
    say, with no chance to stop its workers)."""
    import os
    import threading

    def watch():
        while True:
            time.sleep(1.0)
            if os.getppid() != parent:
                os._exit(0)
    threading.Thread(target=watch, daemon=True, name="hydronet-parent-watch").start()


class Workers:
    """Two worker processes, one for each pass, started at once and kept warm.

    The processes are spawned (not forked: the editor's server has threads), import
    hydronet once, and run one pass at a time each; a result that a newer edit has made
    stale is dropped by the caller. They end with :meth:`close`, or by themselves within a
    second of the editor's process ending any other way.
    """

    def __init__(self):
        import multiprocessing
        import os
        context = multiprocessing.get_context("spawn")
        self.quick, self.exact = (
            ProcessPoolExecutor(max_workers=1, mp_context=context, initializer=_watch_parent,
                                initargs=(os.getpid(),)) for _ in range(2))

    def restart(self, kind: str) -> ProcessPoolExecutor:
        """A new process for one pass, after its old one died.

        Parameters
        ----------
        kind : {"quick", "exact"}

        Returns
        -------
        ProcessPoolExecutor
        """
        import multiprocessing
        import os
        old = getattr(self, kind)
        old.shutdown(wait=False, cancel_futures=True)
        pool = ProcessPoolExecutor(max_workers=1, mp_context=multiprocessing.get_context("spawn"),
                                   initializer=_watch_parent, initargs=(os.getpid(),))
        setattr(self, kind, pool)
        return pool

    def warm(self, text: str, where: str) -> list[Future]:
        """Start both passes once, so that the first edit does not wait for imports.

        Parameters
        ----------
        text, where : str
            A circuit to check.

        Returns
        -------
        list of Future
        """
        return [self.quick.submit(quick_check, text, where),
                self.exact.submit(exact_check, text, where)]

    def close(self) -> None:
        """Stop both processes, a pass still running included."""
        for pool in (self.quick, self.exact):
            processes = list(getattr(pool, "_processes", {}).values())
            pool.shutdown(wait=False, cancel_futures=True)
            for process in processes:
                process.terminate()
