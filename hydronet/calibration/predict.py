"""What the model predicts for a measurement, with its exact derivatives.

Each rig of :data:`~hydronet.calibration.data.RIGS` has a predictor
``(model, measurement, names) -> Prediction``: the model's value of every measured sample
and its derivative to each parameter of ``names`` (SI units). The derivatives are exact
(to rounding), never differences of the model's outputs:

- ``static``: the strut forces and net pressures with the struts held at the measured
  deflections, every fluid volume's gas polytropic and its oil compressible
  (:func:`quasi_static_pressure`). The complex step: each parameter carries ``+ i h``
  through the working point and the gas law (:func:`hydronet.statics.sensitivity.
  tangent_circuits`), and ``Im / h`` is the derivative.
- ``frf``: ``H(j w) = c (j w I - A)^-1 b + d`` of the coupled linear model for the named
  transfer. ``dA, db, dc, dd`` come from the complex step through the coupler
  (:func:`hydronet.linear.coupler.couple` is analytic); ``dH = y^T dA x + y^T db + dc^T x + dd``
  with ``x = (j w I - A)^-1 b`` and ``y^T = c (j w I - A)^-1``; the log-magnitude's
  derivative is ``Re(dH / H)`` and the phase's ``Im(dH / H)``.
- ``step``: the step response of the named transfer from rest, ``x' = A x + b u``,
  ``y = c x + d u``, with its sensitivity equations ``x_j' = A x_j + dA_j x + db_j u``
  integrated exactly by one matrix exponential of the augmented system per sample interval.
- ``steady``: a road test's steady body roll and pitch against lateral and longitudinal
  acceleration: the 7dof model at rest (with the sprung weight's moment as the body rolls
  and pitches) under the roll moment ``m_s h_roll a_y`` and the pitch moment
  ``-m_s h_cg a_x``, by the complex step as ``static``.
- ``time``: the strut-rig record, integrated with its forward sensitivities
  (:mod:`hydronet.calibration.rig`).

Stage: calibration; may import hydronet.export and the stages below.
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from hydronet.calibration.data import Measurement
from hydronet.circuit.components import CORNERS
from hydronet.errors import NumericalError
from hydronet.statics.model import SuspensionModel
from hydronet.statics.sensitivity import tangent_circuits

NEWTON_STEPS = 200
"""Most Newton steps of the quasi-static gas-law solve."""
MAX_STEP = 0.5
"""Largest Newton step in ``ln p`` (dimensionless): a factor 1.65 in pressure."""
MAX_INTERVALS = 64
"""The most different sample intervals a step record may have."""


@dataclass
class Prediction:
    """The model's values of one measurement's channels and their derivatives.

    Attributes
    ----------
    values : dict
        Channel -> model values (SI; an ``frf``'s ``magnitude`` in the transfer's unit and
        ``phase`` in rad).
    derivatives : dict
        Channel -> array ``(len(names), samples)``: derivative per unit of each parameter.
    """

    values: dict
    derivatives: dict


def predict(model: SuspensionModel, meas: Measurement, names: Sequence[str],
            derivatives: bool = True) -> Prediction:
    """The model's prediction of a measurement, with exact derivatives to ``names``.

    Parameters
    ----------
    model : SuspensionModel
        One design.
    meas : Measurement
        What was measured and how.
    names : sequence of str
        Parameters (``component.param``, ``vehicle.field``).
    derivatives : bool
        Also compute the derivatives (else they are empty).

    Returns
    -------
    Prediction

    Raises
    ------
    HydronetError
        When the circuit cannot run the measurement's rig (a channel of a net it does not
        have, a transfer it has not, a network the time domain cannot integrate).
    """
    names = list(names) if derivatives else []
    return PREDICTORS[meas.rig](model, meas, names)


def quasi_static_pressure(state, pushed_in):
    """Absolute pressure (Pa) of a fluid volume after ``pushed_in`` (m^3) of oil entered it.

    Every accumulator follows ``p V^gamma = const`` above its precharge (below it, it is
    empty and keeps its precharge volume); the oil adds ``V_oil (p - p0) / beta``. Newton's
    method in ``ln p`` on arrays, complex-step safe (branches on real parts only, so a
    tangent ``+ i h`` rides through to the exact derivative).

    Parameters
    ----------
    state : VolumeState
        The volume at its working point; its values are numbers or arrays of the batch shape
        (complex when they carry a tangent).
    pushed_in : ndarray, shape (*batch, samples)
        Oil pushed in from the working point (m^3; negative: taken out).

    Returns
    -------
    ndarray, shape (*batch, samples)
        Pressure (Pa).

    Raises
    ------
    NumericalError
        Where no pressure takes the oil in: the gas compressed to nothing, or the volume
        emptied with nothing left to expand.
    """
    def per_sample(value):
        return np.asarray(value)[..., None]

    p0 = per_sample(state.pressure)
    oil = per_sample(state.volume.fluid_volume / state.bulk_modulus if state.bulk_modulus
                     else 0.0)
    gases = [tuple(per_sample(v) for v in (g.precharge, g.precharge_volume, g.gamma, g.volume))
             for g in state.gases]
    dv = np.asarray(pushed_in)
    dtype = complex if any(np.iscomplexobj(v) for v in (p0, dv, oil, *sum(gases, ()))) \
        else float
    s = np.zeros(np.broadcast_shapes(p0.shape, dv.shape), dtype)  # ln(p / p0)
    for _ in range(NEWTON_STEPS):
        p = p0 * np.exp(s)
        room, slope = oil * (p - p0), oil * p  # volume taken in since the working point, d/ds
        for pre, v_pre, gamma, v_work in gases:
            full = np.real(p) > np.real(pre)
            gas = np.where(full, v_pre * (pre / p) ** (1 / gamma), v_pre)
            room = room + v_work - gas
            slope = slope + np.where(full, gas / gamma, 0.0)
        flat = ~(np.real(slope) > 0)  # every accumulator empty, no oil: room is at its least
        if np.any(flat & (np.real(room) > np.real(dv))):
            raise NumericalError(f"volume {state.name}: every accumulator is empty and the "
                                 "oil incompressible, so it cannot give the oil the "
                                 "deflection takes out", component=state.name)
        step = np.where(flat, -MAX_STEP, (room - dv) / np.where(flat, 1.0, slope))
        big = np.abs(np.real(step)) > MAX_STEP  # far away: a bounded step in ln p
        step = np.where(big, MAX_STEP * np.sign(np.real(step)), step)
        s = s - step
        if not np.any(big | flat) and np.all(np.abs(step) < 1e-13):
            break
    else:
        raise NumericalError(f"volume {state.name}: no pressure takes the oil pushed in (the "
                             "gas is compressed to nothing)", component=state.name)
    if np.any(np.real(s) > np.log(1e3)):
        raise NumericalError(f"volume {state.name}: the pressure would pass 1000 times its "
                             "static value (the gas compressed to nothing)",
                             component=state.name)
    return p0 * np.exp(s)


def _static_one(model: SuspensionModel, meas: Measurement) -> dict:
    """Strut forces (N, change from static) and net pressures (Pa) at the measured
    deflections; arrays ``(*batch, samples)``."""
    from hydronet.statics.working_point import volume_incidence
    from hydronet.timedomain.network import network_parts

    x = meas.inputs["displacement"]                     # (n, 4)
    k_bars = np.asarray(network_parts(model.derivation)(model.values)["k_bars"])
    k_bars = k_bars.reshape(k_bars.shape[:-2] + (4, 4)) if k_bars.ndim >= 2 else \
        k_bars.reshape(4, 4)
    force = np.einsum("...ij,nj->...ni", k_bars, x)     # (*batch, n, 4)
    for comp in model.circuit.components.values():      # springs and stops (not dampers)
        if hasattr(comp, "force") and "corners" in comp.values and \
                getattr(comp, "quantity", "") != "damping":
            idx = [CORNERS.index(c) for c in comp.values["corners"]]
            numbers = {spec.name for spec in comp.params if spec.kind == "number"}
            values = {k: np.asarray(v)[..., None, None] if k in numbers else v
                      for k, v in comp.values.items()}  # a batch's values per sample, corner
            element = type(comp)(comp.name, values).force(x[:, idx])
            force = force + np.einsum("...nk,kj->...nj", element, np.eye(4)[idx])
    g = np.asarray(volume_incidence(model.circuit.network))  # (*batch, V, 4)
    pressure = {}
    for v, state in enumerate(model.states.values()):
        p = quasi_static_pressure(state, np.einsum("...j,nj->...n", g[..., v, :], x))
        pressure[state.name] = p
        force = force + g[..., v, None, :] * (p - np.asarray(state.pressure)[..., None])[..., None]
    network = model.circuit.network
    out = {}
    for name in meas.channels:
        owner, _, quantity = name.rpartition(".")
        if quantity == "force":
            out[name] = force[..., CORNERS.index(owner)]
        else:
            out[name] = pressure[network.volume_of_net(owner).name]
    return out


def _check_nets(model: SuspensionModel, meas: Measurement) -> None:
    nets = list(model.circuit.network.nets)
    for name in meas.channels:
        owner, _, quantity = name.rpartition(".")
        if quantity == "pressure" and owner not in nets:
            from hydronet.textutil import closest
            hint = closest(owner, nets)
            raise meas.error(name, f"the circuit {model.circuit.name} has no net {owner}"
                             + (f"; did you mean {hint}.pressure?" if hint else
                                f"; its nets are {', '.join(nets)}" if nets else
                                " (it has no hydraulic net)"), meas.lines.get(name))


def _tangents(model: SuspensionModel, names: Sequence[str]):
    """``(directions, tangent model, steps)`` of the complex step, as
    :func:`~hydronet.statics.sensitivity.tangent_circuits` yields them."""
    for dirs, circuit, steps in tangent_circuits(model.circuit, names):
        yield dirs, SuspensionModel(circuit, model.linearisation, model.derivation), steps


def _complex_step(one, model: SuspensionModel, meas: Measurement,
                  names: Sequence[str]) -> Prediction:
    """``one(model, meas)`` (channel -> values) and its derivatives: ``Im / h`` of ``one`` at
    each complex-step copy of the model."""
    values = {k: np.real(v) for k, v in one(model, meas).items()}
    derivs = {k: np.zeros((len(names), v.size)) for k, v in values.items()}
    for dirs, tangent, steps in _tangents(model, names):
        for k, v in one(tangent, meas).items():
            derivs[k][dirs] = np.imag(np.broadcast_to(v, (len(dirs), v.shape[-1]))) \
                / steps[:, None]
    return Prediction(values, derivs)


def _static(model: SuspensionModel, meas: Measurement, names: Sequence[str]) -> Prediction:
    _check_nets(model, meas)
    return _complex_step(_static_one, model, meas, names)


def transfer(model: SuspensionModel, meas: Measurement):
    """``(A, b, c, d, unit)`` of the measured transfer of the coupled linear model.

    Parameters
    ----------
    model : SuspensionModel
    meas : Measurement
        An ``frf`` measurement.

    Returns
    -------
    tuple
        State matrix ``(*batch, n, n)``, input column ``(*batch, n)``, output row
        ``(*batch, n)``, feedthrough ``(*batch,)``, and the output's and the input's units.

    Raises
    ------
    HydronetError
        For an output or input the model does not have, or a magnitude unit that is not the
        transfer's.
    """
    from hydronet.linear.coupler import couple
    from hydronet.textutil import closest

    system = couple(model, meas.body)
    for key, name, have in (("output", meas.output, system.outputs),
                            ("input", meas.input, system.inputs)):
        if name not in have:
            other = "7dof" if meas.body == "fixed-body" else "fixed-body"
            theirs = couple(model, other, outputs=True)
            if name in (theirs.outputs if key == "output" else theirs.inputs):
                raise meas.error(key, f"{name}: the {meas.body} model has no such {key}, the "
                                 f"{other} model has; give '# body: {other}'")
            hint = closest(name, have)
            raise meas.error(key, f"{name}: the {meas.body} model of {model.circuit.name} has "
                             f"no such {key}" + (f"; did you mean {hint}?" if hint else
                                                 f" (it has {', '.join(have)})"))
    i, o = system.inputs.index(meas.input), system.outputs.index(meas.output)
    return (system.A, system.B[..., :, i], system.C[..., o, :], system.D[..., o, i],
            system.output_units[meas.output], system.input_units[meas.input])


def _frf(model: SuspensionModel, meas: Measurement, names: Sequence[str]) -> Prediction:
    a, b, c, d, out_unit, in_unit = transfer(model, meas)
    unit = f"{out_unit}/{in_unit}"
    given = meas.units.get("magnitude", "")
    if given.replace(" ", "") != unit.replace(" ", ""):
        raise meas.error("magnitude", f"unit [{given}] is not the unit of {meas.output} per "
                         f"{meas.input}, [{unit}]; give the magnitude in {unit}",
                         meas.lines.get("magnitude"))
    w = 2j * np.pi * meas.inputs["frequency"]
    eye = np.eye(a.shape[-1])
    m = w[:, None, None] * eye - a                          # (F, n, n)
    x = np.linalg.solve(m, np.broadcast_to(b, (len(w), b.size))[..., None])[..., 0]
    y = np.linalg.solve(np.swapaxes(m, -1, -2),
                        np.broadcast_to(c, (len(w), c.size))[..., None])[..., 0]
    h = x @ c + d
    if np.any(h == 0) or not np.all(np.isfinite(h)):
        raise meas.error("magnitude", f"the model's {meas.output}/{meas.input} is zero or "
                         "undefined at a measured frequency; measure a transfer the circuit "
                         "passes")
    values = {"magnitude": np.abs(h), "phase": np.angle(h)}
    derivs = {k: np.zeros((len(names), len(w))) for k in values}
    for dirs, tangent, steps in _tangents(model, names):
        da, db, dc, dd = _transfer_derivatives(tangent, meas, a, b, c, steps)
        dh = (np.einsum("fi,kij,fj->kf", y, da, x) + np.einsum("fi,ki->kf", y, db)
              + np.einsum("ki,fi->kf", dc, x) + dd[:, None])
        rel = dh / h
        derivs["magnitude"][dirs] = rel.real * values["magnitude"]
        derivs["phase"][dirs] = rel.imag
    return Prediction(values, derivs)


def _time(model: SuspensionModel, meas: Measurement, names: Sequence[str]) -> Prediction:
    from hydronet.calibration.rig import rig_prediction
    _check_nets(model, meas)
    return Prediction(*rig_prediction(model, meas, names))


def _transfer_derivatives(tangent: SuspensionModel, meas: Measurement, a, b, c, steps):
    """``dA, db, dc, dd`` of the measured transfer, one row per direction of ``tangent``."""
    ta, tb, tc, td, _, _ = transfer(tangent, meas)
    k = len(steps)
    return (np.imag(np.broadcast_to(ta, (k,) + a.shape)) / steps[:, None, None],
            np.imag(np.broadcast_to(tb, (k,) + b.shape)) / steps[:, None],
            np.imag(np.broadcast_to(tc, (k,) + c.shape)) / steps[:, None],
            np.imag(np.broadcast_to(td, (k,))) / steps)


def _step(model: SuspensionModel, meas: Measurement, names: Sequence[str]) -> Prediction:
    """The step response from rest and its derivatives, exactly: one matrix exponential of
    the system augmented with its sensitivity equations, ``x_j' = A x_j + dA_j x + db_j u``
    (Van Loan), per distinct sample interval."""
    from scipy.linalg import expm

    a, b, c, d, out_unit, in_unit = transfer(model, meas)
    for key, want in (("response", out_unit), ("amplitude", in_unit)):
        given = meas.units.get(key, "")
        if given.replace(" ", "") != want.replace(" ", ""):
            what = meas.output if key == "response" else meas.input
            shown = meas.units.get(f"given {key}", given)
            raise meas.error(key, f"unit [{shown}] is not the unit of {what}, [{want}]; give "
                             f"it in {want}", meas.lines.get(key))
    n, m = a.shape[-1], len(names)
    da = np.zeros((m, n, n))
    db, dc, dd = np.zeros((m, n)), np.zeros((m, n)), np.zeros(m)
    for dirs, tangent, steps in _tangents(model, names):
        da[dirs], db[dirs], dc[dirs], dd[dirs] = _transfer_derivatives(tangent, meas, a, b, c,
                                                                       steps)
    u = meas.amplitude
    size = n * (m + 1) + 1
    big = np.zeros((size, size))
    big[:n, :n], big[:n, -1] = a, b * u
    for j in range(m):
        rows = slice(n * (j + 1), n * (j + 2))
        big[rows, :n], big[rows, rows], big[rows, -1] = da[j], a, db[j] * u
    t = meas.inputs["time"]
    z = np.zeros((t.size, size))
    start = np.zeros(size)
    start[-1] = 1.0
    z[0] = expm(big * t[0]) @ start if t[0] > 0 else start
    cache: dict = {}
    if np.unique(np.round(np.diff(t) / np.median(np.diff(t)), 9)).size > MAX_INTERVALS:
        raise meas.error("time", f"more than {MAX_INTERVALS} different sample intervals (each "
                         "costs a matrix exponential); resample the record to even steps")
    for k in range(1, t.size):
        h = float(t[k] - t[k - 1])
        key = round(h, 12)
        if key not in cache:
            cache[key] = expm(big * h)
        z[k] = cache[key] @ z[k - 1]
    x = z[:, :n]
    values = {"response": x @ c + d * u}
    derivs = {"response": np.stack([x @ dc[j] + z[:, n * (j + 1):n * (j + 2)] @ c + dd[j] * u
                                    for j in range(m)]) if m else np.zeros((0, t.size))}
    return Prediction(values, derivs)


def _road_loads(model: SuspensionModel, meas: Measurement):
    """Roll and pitch moments (N m) per sample: ``m_s h_roll a_y`` and ``-m_s h_cg a_x``."""
    veh = model.circuit.vehicle
    arm = veh.roll_axis_arm
    if np.any(meas.inputs["lateral_acceleration"]) and arm is None:
        raise meas.error("lateral_acceleration", f"the vehicle of {model.circuit.name} has no "
                         "roll axis (cg_to_roll_axis or roll-centre heights): give it one")
    if np.any(meas.inputs["longitudinal_acceleration"]) and veh.cg_height is None:
        raise meas.error("longitudinal_acceleration", f"the vehicle of {model.circuit.name} "
                         "has no cg_height: give it one")
    roll = veh.sprung_mass * (arm if arm is not None else 0.0) * \
        meas.inputs["lateral_acceleration"]
    # braking (a_x < 0) pitches the nose down, a positive pitch_moment (ISO 8855, as the
    # 14-DOF body's m_s h_g u' term)
    pitch = -veh.sprung_mass * (veh.cg_height if veh.cg_height is not None else 0.0) * \
        meas.inputs["longitudinal_acceleration"]
    return np.stack([roll, pitch], axis=-1)   # (samples, 2)


def _steady_one(model: SuspensionModel, meas: Measurement) -> dict:
    """Steady roll and pitch (rad) per sample, ``(*batch, samples)``: the 7dof model at
    rest, ``K q = f``, with ``K = L^T (K_mech + G^T diag(k_v) G) L`` plus the tyres (every
    fluid volume at its linearised stiffness ``k_v``: valves pass no flow at rest, so nets
    joined by them act as one), less the sprung weight's moment arms ``m_s g h_roll`` in
    roll and ``m_s g h_cg`` in pitch (as the 14-DOF body's equations have them), and ``f``
    the roll and pitch moments."""
    from hydronet.linear.bodies import body_model
    from hydronet.linear.hydraulics import primitives
    from hydronet.statics.working_point import volume_incidence

    body = body_model("7dof", model.circuit.vehicle)
    k_s = np.asarray(primitives(model)(model.values)["K_mech"])
    states = list(model.states.values())
    if states:
        g = np.asarray(volume_incidence(model.circuit.network))
        kv = np.stack([np.asarray(st.stiffness(model.linearisation)) for st in states],
                      axis=-1)
        if not np.all(np.isfinite(kv)):
            raise meas.error("rig", f"{model.circuit.name} has a fluid volume without "
                             "compliance (no gas, incompressible oil): it is locked at rest")
        k_s = k_s + np.einsum("...vi,...v,...vj->...ij", g, kv, g)
    lk = body.corner_kinematics
    k7 = np.einsum("ia,...ij,jb->...ab", lk, k_s, lk)
    k7 = k7 + np.zeros(k7.shape, complex if np.iscomplexobj(body.tyre_rate) else k7.dtype)
    for i, dof in enumerate(body.wheel_dofs):
        k7[..., dof, dof] = k7[..., dof, dof] + body.tyre_rate[i]
    veh = model.circuit.vehicle  # the sprung weight's moment as the body rolls and pitches
    phi, theta = body.body_outputs["roll"][0], body.body_outputs["pitch"][0]
    arm = veh.roll_axis_arm
    if arm is not None:
        k7[..., phi, phi] = k7[..., phi, phi] - veh.sprung_mass * veh.gravity * arm
    if veh.cg_height is not None:
        k7[..., theta, theta] = k7[..., theta, theta] - veh.sprung_mass * veh.gravity * \
            veh.cg_height
    loads = _road_loads(model, meas)                                  # (..., samples, 2)
    f = np.einsum("...sk,kn->...ns", loads, np.stack([body.loads["roll_moment"],
                                                      body.loads["pitch_moment"]]))
    batch = np.broadcast_shapes(k7.shape[:-2], f.shape[:-2])
    try:
        q = np.linalg.solve(np.broadcast_to(k7, batch + k7.shape[-2:]),
                            np.broadcast_to(f, batch + f.shape[-2:]))
    except np.linalg.LinAlgError:
        raise meas.error("rig", f"the 7dof model of {model.circuit.name} has no steady "
                         "response (a mode without stiffness)") from None
    return {ch: q[..., body.body_outputs[ch][0], :] for ch in meas.channels}


def _steady(model: SuspensionModel, meas: Measurement, names: Sequence[str]) -> Prediction:
    """Steady body roll and pitch under steady accelerations (the roll moment
    ``m_s h_roll a_y``, the pitch moment ``-m_s h_cg a_x``), with the complex step's exact
    derivatives."""
    return _complex_step(_steady_one, model, meas, names)


PREDICTORS = {"static": _static, "frf": _frf, "step": _step, "steady": _steady, "time": _time}
"""Rig -> predictor."""

