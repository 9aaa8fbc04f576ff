"""The quantities a design is judged by: one list for ``sweep --metric`` and ``tune --target``.

Each quantity belongs to a group, the evaluation that yields it:

- ``static``: mode stiffnesses in the thesis's definitions (eqs 3.1-3.4) and the front axle's
  share of the roll stiffness, from the compiled derivation;
- ``modal``: natural frequency ``|lambda| / 2 pi`` and damping ratio ``-Re lambda / |lambda|``
  of the named modes of the coupled linear model;
- ``frf``: peaks of linear frequency responses (0.3-30 Hz);
- ``ride``: spectral RMS values on an ISO 8608 road;
- ``time``: the nonlinear 14-DOF fishhook (``fishhook 1a``, 6 s).

Static and modal quantities have exact derivatives (:mod:`hydronet.statics.sensitivity`,
:mod:`hydronet.linear.sensitivity`); the others are differentiated by finite differences.

Stage: design; may import hydronet.timedomain and the stages below.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hydronet.linear.modal import MODE_KEYS


@dataclass(frozen=True)
class Metric:
    """How a quantity is computed, its unit and its better direction.

    Attributes
    ----------
    group : str
        ``static``, ``modal``, ``frf``, ``ride`` or ``time``: the evaluation that yields it.
    unit : str
        Its unit (``-`` for a ratio).
    better : str
        ``min`` or ``max``: the default direction for the Pareto front.
    text : str
        A short description.
    """

    group: str
    unit: str
    better: str
    text: str


METRICS: dict[str, Metric] = {
    "bounce_stiffness": Metric("static", "N/m", "min", "bounce mode stiffness"),
    "roll_stiffness": Metric("static", "N m/rad", "max", "roll mode stiffness"),
    "pitch_stiffness": Metric("static", "N m/rad", "max", "pitch mode stiffness"),
    "warp_stiffness": Metric("static", "N m/rad", "min", "warp mode stiffness"),
    "front_roll_share": Metric("static", "-", "max", "front axle's share of the roll "
                               "stiffness (rigid body roll)"),
    "bounce_frequency": Metric("modal", "Hz", "min", "body bounce natural frequency"),
    "roll_frequency": Metric("modal", "Hz", "max", "body roll natural frequency"),
    "pitch_frequency": Metric("modal", "Hz", "max", "body pitch natural frequency"),
    "warp_frequency": Metric("modal", "Hz", "min", "warp natural frequency"),
    "front_hop_frequency": Metric("modal", "Hz", "max", "front wheel hop frequency"),
    "rear_hop_frequency": Metric("modal", "Hz", "max", "rear wheel hop frequency"),
    "bounce_damping": Metric("modal", "-", "max", "body bounce damping ratio"),
    "roll_damping": Metric("modal", "-", "max", "body roll damping ratio"),
    "pitch_damping": Metric("modal", "-", "max", "body pitch damping ratio"),
    "warp_damping": Metric("modal", "-", "max", "warp damping ratio"),
    "front_hop_damping": Metric("modal", "-", "max", "front wheel hop damping ratio"),
    "rear_hop_damping": Metric("modal", "-", "max", "rear wheel hop damping ratio"),
    "roll_frf_peak": Metric("frf", "deg/(kN m)", "min", "peak body roll per unit roll moment, "
                            "0.3-30 Hz"),
    "roll_frf_peak_frequency": Metric("frf", "Hz", "max", "frequency of that roll peak"),
    "heave_frf_peak": Metric("frf", "m/m", "min", "peak body heave per unit bounce road "
                             "input (all four wheels), 0.3-30 Hz"),
    "heave_frf_peak_frequency": Metric("frf", "Hz", "min", "frequency of that heave peak"),
    "ride_rms": Metric("ride", "m/s^2", "min", "RMS heave acceleration on the ISO 8608 road"),
    "tyre_load_rms": Metric("ride", "N", "min", "RMS dynamic tyre load FL on the ISO road"),
    "ride_total": Metric("ride", "m/s^2", "min", "ISO 2631-1 point vibration total value at "
                         "the CG (Wk heave, We roll x 0.63, We pitch x 0.4) on the ISO 8608 "
                         "road with coherent tracks"),
    "fishhook_roll": Metric("time", "deg", "min", "peak roll in the nonlinear fishhook 1a"),
    "fishhook_yaw_rate": Metric("time", "deg/s", "min", "peak yaw rate in the fishhook 1a"),
    "yaw_rate_mismatch": Metric("time", "%", "min", "RMS difference of the fishhook's yaw-rate "
                                "history from a reference circuit's, per cent of the "
                                "reference's RMS"),
}
"""Every quantity, by the name ``sweep --metric`` and ``tune --target`` use."""

FISHHOOK_SECONDS = 6.0
"""Length of the fishhook run of the time quantities (s)."""
FISHHOOK_DT = 0.01
"""Output interval of that run (s)."""
FRF_BAND = (0.3, 30.0)
"""Frequency band of the FRF peaks (Hz)."""


def evaluate_designs(model, metrics, *, body: str = "7dof", road: str = "C",
                     speed: float = 60 / 3.6, stiffness=None,
                     reference_yaw_rate: np.ndarray | None = None) -> dict[str, np.ndarray]:
    """The quantities of a batch of designs.

    Parameters
    ----------
    model : SuspensionModel
        The designs (a batch: parameters as arrays of one length ``n``, or one design).
    metrics : sequence of str
        Names from :data:`METRICS`.
    body : str
        Body model of the modal, FRF and ride quantities.
    road : str
        ISO 8608 road class (``A`` .. ``H``) of the ride quantities.
    speed : float
        Vehicle speed (m/s) of the ride quantities and of the fishhook.
    stiffness : Compiled, optional
        The derivation's :func:`~hydronet.statics.numeric.compile_stiffness` (compiled when
        omitted).
    reference_yaw_rate : ndarray, optional
        The reference circuit's yaw rate (rad/s) on the fishhook's output times, for
        ``yaw_rate_mismatch``.

    Returns
    -------
    dict
        Metric -> array ``(n,)`` in the unit of :data:`METRICS` (NaN where undefined: a mode
        the body model lacks, a run that stopped early).
    """
    from hydronet.circuit.parameters import batch_size

    n = batch_size(model.circuit)
    groups = {METRICS[m].group for m in metrics}
    out: dict[str, np.ndarray] = {}
    if "static" in groups:
        if stiffness is None:
            from hydronet.statics.numeric import compile_stiffness
            stiffness = compile_stiffness(model.derivation)
        values = stiffness({k: np.broadcast_to(v, (n,)) if np.ndim(v) == 0 else v
                            for k, v in model.values.items()})
        for mode in ("bounce", "roll", "pitch", "warp"):
            out[f"{mode}_stiffness"] = np.broadcast_to(values[mode], (n,)).astype(float)
        out["front_roll_share"] = np.broadcast_to(values["front_roll_share"], (n,)).astype(float)
    if groups & {"modal", "frf", "ride"}:
        from hydronet.linear.coupler import couple
        system = couple(model, body, "auto", outputs=groups != {"modal"})
        system = system if system.batch else _one(system)
    if "modal" in groups:
        out.update(_modal(system, n))
    if "frf" in groups:
        out.update(_frf_peaks(system))
    if "ride" in groups:
        if "heave_acc" not in system.outputs:
            from hydronet.errors import HydronetError
            raise HydronetError(f"the ride metrics need the body's accelerations: the {body} "
                                "body model has none; use --body 7dof")
        out.update(_ride(system, road, speed))
    if "time" in groups:
        out.update(_fishhook(model, n, speed, reference_yaw_rate))
    return {m: np.asarray(out[m], float).reshape(n) for m in metrics}


def _one(system):
    """A one-design system as a batch of one."""
    return system.designs(None)


def _modal(system, n: int) -> dict[str, np.ndarray]:
    from hydronet.linear.modal import NAMES, modal_batch
    modes = modal_batch(system)
    out = {}
    for key, name in MODE_KEYS.items():
        hit = modes["name_code"] == NAMES.index(name)
        first = np.argmax(hit, axis=1)
        found = hit.any(axis=1)
        rows = np.arange(n)
        out[f"{key}_frequency"] = np.where(found, modes["frequency_hz"][rows, first], np.nan)
        out[f"{key}_damping"] = np.where(found, modes["damping_ratio"][rows, first], np.nan)
    return out


def _frf_peaks(system) -> dict[str, np.ndarray]:
    """Peaks of roll per roll moment (deg/(kN m)) and heave per bounce road input (m/m)."""
    from hydronet.linear.response import frequency_response
    f = np.geomspace(*FRF_BAND, 600)
    out = {}
    n = system.batch[0]
    for key, inp, outp, scale in (("roll_frf", "roll_moment", "roll", np.degrees(1.0) * 1e3),
                                  ("heave_frf", "bounce", "heave", 1.0)):
        if inp not in system.inputs or outp not in system.outputs:
            out[f"{key}_peak"] = out[f"{key}_peak_frequency"] = np.full(n, np.nan)
            continue
        mag = np.abs(frequency_response(system, f, [inp], [outp]).H[..., 0, 0]) * scale
        k = np.argmax(mag, axis=-1)
        k = np.clip(k, 1, len(f) - 2)  # refine the peak by a parabola in log frequency
        rows = np.arange(n)
        y0, y1, y2 = mag[rows, k - 1], mag[rows, k], mag[rows, k + 1]
        den = y0 - 2 * y1 + y2
        shift = np.where(den < 0, 0.5 * (y0 - y2) / np.where(den < 0, den, -1), 0.0)
        logf = np.log(f)
        step = logf[1] - logf[0]
        out[f"{key}_peak"] = y1 - 0.25 * (y0 - y2) * shift
        out[f"{key}_peak_frequency"] = np.exp(logf[k] + shift * step)
    return out


def _ride(system, road: str, speed: float) -> dict[str, np.ndarray]:
    """RMS heave acceleration and FL dynamic tyre load on an ISO 8608 road (identical
    tracks, rear delayed by wheelbase / speed): ``sqrt(int |H(f)|^2 G(f) df)``."""
    from scipy.integrate import trapezoid

    from hydronet.linear.response import frequency_response
    from hydronet.ride.roads import N0, class_psd

    f = np.geomspace(0.011 * speed, min(2.83 * speed, 60.0), 300)
    h = frequency_response(system, f, ["road_FL", "road_FR", "road_RL", "road_RR"],
                           ["heave_acc", "tyre_load_FL"]).H
    delay = np.exp(-2j * np.pi * f * system.body.vehicle.wheelbase / speed)
    total = h[..., 0] + h[..., 1] + (h[..., 2] + h[..., 3]) * delay[:, None]
    psd = class_psd(road) * (f / speed / N0) ** -2 / speed
    ms = trapezoid(np.abs(total) ** 2 * psd[:, None], f, axis=-2)
    return {"ride_rms": np.sqrt(ms[..., 0]), "tyre_load_rms": np.sqrt(ms[..., 1]),
            "ride_total": _ride_total(system, f, psd, delay, speed)}


def _ride_total(system, f, psd, delay, speed) -> np.ndarray:
    """ISO 2631-1 point vibration total value (m/s^2) of heave, roll and pitch at the CG on
    coherent tracks: each output ``Y = a Z_L + b Z_R`` with ``a = H_FL + H_RL e^{-i w tau}``
    (right alike), so ``S_Y = G (|a|^2 + |b|^2 + 2 rho Re(a conj b))``, ``rho`` the isotropic
    coherence of :func:`hydronet.ride.roads.isotropic_coherence`; then weighted (Wk, We) and
    combined with the comfort multipliers."""
    from scipy.integrate import trapezoid

    from hydronet.linear.response import frequency_response
    from hydronet.ride.comfort import COMFORT_MULTIPLIERS, weighting
    from hydronet.ride.roads import isotropic_coherence

    v = system.body.vehicle
    outputs = [o for o in ("heave_acc", "roll_acc", "pitch_acc") if o in system.outputs]
    h = frequency_response(system, f, ["road_FL", "road_FR", "road_RL", "road_RR"],
                           outputs).H  # (..., f, outputs, inputs)
    rho = isotropic_coherence(f / speed, (v.track_front + v.track_rear) / 2)[:, None]
    a = h[..., 0] + h[..., 2] * delay[:, None]
    b = h[..., 1] + h[..., 3] * delay[:, None]
    s = (np.abs(a) ** 2 + np.abs(b) ** 2 + 2 * rho * np.real(a * np.conj(b))) * psd[:, None]
    total = 0.0
    for k, name in enumerate(outputs):
        axis, kind = {"heave_acc": ("z", "Wk"), "roll_acc": ("roll", "We"),
                      "pitch_acc": ("pitch", "We")}[name]
        w = np.abs(weighting(kind, f)) ** 2
        total = total + COMFORT_MULTIPLIERS[axis] ** 2 * trapezoid(s[..., k] * w, f, axis=-1)
    return np.sqrt(total)


def fishhook_run(model, speed: float):
    """The fishhook 1a run of the time quantities, for one design.

    Parameters
    ----------
    model : SuspensionModel
        One design.
    speed : float
        Vehicle speed (m/s).

    Returns
    -------
    SimulationResult
    """
    from hydronet.timedomain.simulate import fishhook, simulate
    return simulate(model, fishhook(), speed=speed, duration=FISHHOOK_SECONDS, dt=FISHHOOK_DT)


def reference_yaw_rate(reference, linearisation: str, speed: float) -> np.ndarray:
    """The yaw rate (rad/s) of a reference circuit's fishhook, for ``yaw_rate_mismatch``.

    Parameters
    ----------
    reference : Circuit or SuspensionModel, or None
    linearisation : {"polytropic", "thesis"}
    speed : float
        Speed (m/s).

    Returns
    -------
    ndarray

    Raises
    ------
    HydronetError
        Without a reference, when its run hits a fault, or when it does not yaw.
    """
    from hydronet.errors import HydronetError
    from hydronet.statics.model import SuspensionModel
    if reference is None:
        raise HydronetError("yaw_rate_mismatch needs --reference FILE: the circuit whose "
                            "fishhook yaw-rate history is matched")
    run = fishhook_run(SuspensionModel.of(reference, linearisation), speed)
    if run.status != "ok":
        raise HydronetError(f"--reference: its fishhook run hit a fault ({run.status})")
    yaw = run.channel("r")
    if not np.any(yaw):
        raise HydronetError("--reference: its fishhook has no yaw rate to match")
    return yaw


def _fishhook(model, n: int, speed: float, reference: np.ndarray | None) -> dict:
    """The time quantities of every design, by one batch of fishhook runs
    (:func:`hydronet.timedomain.batch.simulate_batch`: the compiled integrator over the
    cores with the fast extra)."""
    from hydronet.timedomain.batch import simulate_batch
    from hydronet.timedomain.simulate import fishhook

    roll, yaw, mismatch = np.full(n, np.nan), np.full(n, np.nan), np.full(n, np.nan)
    runs = simulate_batch(model, fishhook(), speed=speed, duration=FISHHOOK_SECONDS,
                          dt=FISHHOOK_DT)
    for i, res in enumerate(runs):
        if res.status != "ok":  # a fault (an accumulator emptied, ...): no valid value
            continue
        r = res.channel("r")
        roll[i] = res.metrics["max_roll_deg"]
        yaw[i] = float(np.degrees(np.abs(r).max()))
        if reference is not None:
            m = min(len(r), len(reference))
            ref = np.zeros(len(reference))
            ref[:m] = r[:m]  # a run that ended early counts as zero yaw rate after its end
            mismatch[i] = 100 * np.sqrt(np.mean((ref - reference) ** 2)
                                        / np.mean(reference ** 2))
    return {"fishhook_roll": roll, "fishhook_yaw_rate": yaw, "yaw_rate_mismatch": mismatch}
