"""The metrics of a 14-DOF run: the thesis's (peak roll and pitch, RMS accelerations, the
rollover critical factor of eq 5.14, tyre loads), the lateral load-transfer ratio, ISO
2631-1 comfort, and those a standard's manoeuvre calls for (FMVSS 126's yaw-rate ratios and
lateral displacement; the steady state of a constant-radius run).

Stage: timedomain; may import hydronet.ride and the stages below.
"""
from __future__ import annotations

import numpy as np

from hydronet.ride.comfort import weighted_rms


SINE_DWELL_LIMITS = {"yaw_rate_ratio_1s": 0.35, "yaw_rate_ratio_1_75s": 0.20,
                     "lateral_displacement_m": 1.83}
"""FMVSS 126's limits: yaw-rate ratios at most 35 % and 20 % at 1.0 s and 1.75 s after the
completion of steer; lateral displacement at least 1.83 m at 1.07 s after the beginning of
steer (vehicles up to 3,500 kg, amplitudes of 5 A and above)."""


def _standard_metrics(res) -> dict:
    """Metrics a manoeuvre's marks call for: the sine with dwell's (FMVSS 126) and the
    constant radius's understeer gradient."""
    t, marks, out = res.time, res.marks, {}
    if "end_steer" in marks:
        r = res.channel("r")
        end, begin, reverse = marks["end_steer"], marks["begin_steer"], marks["reverse"]
        window = (t >= reverse) & (t <= end + 1.0)
        if window.any() and t[-1] >= end + 1.75:
            # FMVSS 126: the first local peak of yaw rate after the steering wheel angle
            # changes sign (a peak of the held steer's sign)
            lobe = np.sign(np.interp(marks["hold"], t, res.outputs["steer"])) * r[window]
            inner = np.flatnonzero((lobe[1:-1] > 0) & (lobe[1:-1] >= lobe[:-2])
                                   & (lobe[1:-1] > lobe[2:])) + 1
            k = inner[0] if len(inner) else int(np.argmax(lobe))
            peak = r[window][k]
            at = lambda s: float(np.interp(end + s, t, r))  # noqa: E731
            out["yaw_rate_ratio_1s"] = at(1.0) / peak if peak else float("nan")
            out["yaw_rate_ratio_1_75s"] = at(1.75) / peak if peak else float("nan")
        bos = beginning_of_steer(t, res.outputs["steer"] * marks.get("ratio", 1.0), begin)
        if t[-1] >= bos + 1.07:
            out["lateral_displacement_m"] = lateral_displacement(
                t, res.outputs["lateral_acc"], bos, bos + 1.07)
    if "radius" in marks and "holds" not in marks and t[-1] >= 2.0:
        v = res.model.vehicle
        late = t >= t[-1] - min(1.0, t[-1] / 4)  # the last second: steady state
        r, u = res.channel("r")[late], res.channel("u")[late]
        out["steady_lateral_acc_g"] = float(np.mean(res.outputs["lateral_acc"][late])
                                            / v.gravity)
        out["steady_road_wheel_steer_deg"] = float(np.degrees(np.mean(
            res.outputs["steer"][late]) * v.steer_front))
        out["steady_radius_m"] = float(np.mean(u / np.maximum(np.abs(r), 1e-9)))
        out["steady_speed_kmh"] = float(3.6 * np.mean(u))
    return out


BOS_HANDWHEEL_DEG = 5.0
"""FMVSS 126's beginning of steer: the handwheel angle first reaches 5 degrees (S7.11)."""


def beginning_of_steer(t: np.ndarray, handwheel: np.ndarray, start: float) -> float:
    """FMVSS 126's beginning of steer (s): the first time after ``start`` that the handwheel
    angle reaches :data:`BOS_HANDWHEEL_DEG` in size, interpolated between samples (``start``
    when it never does).

    Parameters
    ----------
    t : numpy.ndarray
        Sample times (s).
    handwheel : numpy.ndarray
        Handwheel angle (rad).
    start : float
        The steer's commanded start (s).

    Returns
    -------
    float
    """
    level = np.radians(BOS_HANDWHEEL_DEG)
    size = np.abs(handwheel)
    k = np.flatnonzero((t >= start) & (size >= level))
    if not len(k) or k[0] == 0:
        return float(start)
    k = k[0]
    a, b = size[k - 1], size[k]
    return float(t[k - 1] + (t[k] - t[k - 1]) * (level - a) / (b - a)) if b > a else float(t[k])


def lateral_displacement(t: np.ndarray, lateral_acc: np.ndarray, begin: float,
                         at: float) -> float:
    """FMVSS 126 S7.11's lateral displacement (m): the double time integral of the lateral
    acceleration at the centre of gravity (body axes, m/s^2), both integrals starting at zero
    at the beginning of steer ``begin`` (s), evaluated at ``at`` (s); its magnitude. The
    integrals are trapezoidal on the samples, the ends interpolated.

    Parameters
    ----------
    t : numpy.ndarray
        Sample times (s).
    lateral_acc : numpy.ndarray
        Lateral acceleration at the CG (m/s^2).
    begin, at : float
        Beginning of steer and the evaluation time (s).

    Returns
    -------
    float
        ``|integral integral a_y dt dt|`` (m).
    """
    inside = (t > begin) & (t < at)
    tt = np.concatenate([[begin], t[inside], [at]])
    aa = np.interp(tt, t, lateral_acc)
    velocity = np.concatenate([[0.0], np.cumsum(np.diff(tt) * (aa[1:] + aa[:-1]) / 2)])
    return float(abs(np.sum(np.diff(tt) * (velocity[1:] + velocity[:-1]) / 2)))


def _comfort(res, dt: float) -> dict:
    """ISO 2631-1 comfort at the body's CG: the rotations' We-weighted RMS, the vertical
    vibration dose value and the point vibration total value of x, y, z, roll and pitch."""
    from hydronet.ride.comfort import point_vibration_total, vibration_dose_value
    if len(res.time) <= 8:
        return {"weighted_rms_roll_accel": 0.0, "weighted_rms_pitch_accel": 0.0,
                "vdv_vertical": 0.0, "vibration_total_value": 0.0}
    out = res.outputs
    axes = {"x": (out["longitudinal_acc"], "Wd"), "y": (out["lateral_acc"], "Wd"),
            "z": (out["heave_acc"], "Wk"), "roll": (out["roll_acc"], "We"),
            "pitch": (out["pitch_acc"], "We")}
    weighted = {axis: weighted_rms(a, dt, kind) for axis, (a, kind) in axes.items()}
    return {"weighted_rms_roll_accel": weighted["roll"],
            "weighted_rms_pitch_accel": weighted["pitch"],
            "vdv_vertical": vibration_dose_value(out["heave_acc"], dt, "Wk"),
            "vibration_total_value": float(point_vibration_total(weighted))}


def _max_sideslip(res) -> float:
    """Largest body sideslip ``atan(v / u)`` (degrees) while the car moves (over 1 m/s: at a
    standstill rig run there is none)."""
    u, v = res.channel("u"), res.channel("v")
    moving = np.hypot(u, v) > 1.0
    if not moving.any():
        return 0.0
    return float(np.degrees(np.abs(np.arctan2(v[moving], np.abs(u[moving]))).max()))


def run_metrics(res) -> dict:
    """The thesis's metrics of one run (angles in degrees, accelerations m/s^2, loads N).

    Parameters
    ----------
    res : SimulationResult
        A finished run.

    Returns
    -------
    dict
        ``max_roll_deg``, ``max_pitch_deg`` (degrees); ``rms_vertical_accel``,
        ``weighted_rms_vertical_accel`` (ISO 2631 Wk), ``weighted_rms_lateral_accel`` (Wd)
        and ``max_lateral_accel`` (m/s^2); ``max_rcf`` (the rollover critical factor of thesis
        eq 5.14, after its ref. [51]: 0 upright at rest, 1 where the rigid-body static
        rollover threshold ``a_y h = g T / 2`` is reached with the roll terms added; not a
        lift-off indicator) and ``max_ltr`` (lateral load-transfer ratio
        ``|F_L - F_R| / (F_L + F_R)`` of the tyre loads: 1 when one side's wheels are off
        the ground), dimensionless; ISO 2631-1 comfort at the
        CG: ``weighted_rms_roll_accel``, ``weighted_rms_pitch_accel`` (We, rad/s^2),
        ``vdv_vertical`` (Wk vibration dose value, m/s^1.75) and ``vibration_total_value``
        (point vibration total value of x, y, z, roll and pitch with the comfort
        multipliers, m/s^2); ``min_tyre_load`` and
        ``max_tyre_load_variation`` (N, the largest peak-to-peak of a tyre's load after the
        first second, or the first half of a shorter run); ``lift_off`` (bool, some tyre
        load reached zero); ``max_yaw_rate_deg_s`` (deg/s), ``max_sideslip_deg`` (body
        sideslip ``atan(v / u)``, degrees), ``max_lateral_displacement_m`` (the largest
        distance of the CG from the line it entered on, m); ``duration_s`` (s). After a sine
        with dwell also ``yaw_rate_ratio_1s``, ``yaw_rate_ratio_1_75s`` (dimensionless) and
        ``lateral_displacement_m`` (m, S7.11's double integral of the CG's lateral acceleration
        from the beginning of steer, where the handwheel reaches 5 degrees
        (:func:`beginning_of_steer`), to 1.07 s after it: :func:`lateral_displacement`),
        FMVSS 126's (limits :data:`SINE_DWELL_LIMITS`); after a constant-radius run the
        steady state held: ``steady_lateral_acc_g`` (g), ``steady_road_wheel_steer_deg``
        (degrees), ``steady_radius_m`` (m, ``u / r``) and ``steady_speed_kmh`` (km/h)
        (ISO 4138's understeer gradient needs its speed steps:
        :func:`hydronet.timedomain.iso4138.understeer`).
    """
    v = res.model.vehicle
    t = res.time
    dt = t[1] - t[0] if len(t) > 1 else 1.0
    phi, theta = res.channel("phi"), res.channel("theta")
    loads = res.outputs["tyre_load"]
    ay = res.outputs["lateral_acc"]
    half = v.track_front / 2 + v.track_rear / 2  # t_f + t_r (half tracks)
    base = v.gravity / 2 * half
    rcf = 1 - (base - v.roll_axis_arm * v.gravity * np.abs(phi)
               - np.abs(ay) * (v.cg_height - res.channel("z"))
               - np.abs(res.outputs["roll_acc"]) * v.roll_inertia / v.sprung_mass) / base
    left, right = loads[:, [0, 2]].sum(axis=1), loads[:, [1, 3]].sum(axis=1)
    ltr = np.abs(left - right) / np.maximum(left + right, 1e-9)
    late = t >= min(1.0, t[-1] / 2)
    variation = (loads[late].max(axis=0) - loads[late].min(axis=0)).max() if late.any() else 0.0
    return {"max_roll_deg": float(np.degrees(np.abs(phi).max())),
            "max_pitch_deg": float(np.degrees(np.abs(theta).max())),
            "rms_vertical_accel": float(np.sqrt(np.mean(res.outputs["heave_acc"] ** 2))),
            "weighted_rms_vertical_accel": weighted_rms(res.outputs["heave_acc"], dt, "Wk")
            if len(t) > 8 else 0.0,
            "weighted_rms_lateral_accel": weighted_rms(ay, dt, "Wd") if len(t) > 8 else 0.0,
            **_comfort(res, dt),
            "max_lateral_accel": float(np.abs(ay).max()),
            "max_rcf": float(rcf.max()), "max_ltr": float(ltr.max()),
            "min_tyre_load": float(loads.min()),
            "max_tyre_load_variation": float(variation),
            "lift_off": bool((loads <= 0).any()),
            "max_yaw_rate_deg_s": float(np.degrees(np.abs(res.channel("r")).max())),
            "max_sideslip_deg": _max_sideslip(res),
            "max_lateral_displacement_m": float(np.abs(res.channel("Y")).max()),
            "duration_s": float(t[-1]), **_standard_metrics(res)}
