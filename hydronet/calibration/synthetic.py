"""Synthetic measurements: what a rig would record from a model, with Gaussian noise.

Known-truth data for trying a calibration (the worked example, the tests, the benchmark):
the model's prediction of a measurement's channels (:func:`~hydronet.calibration.predict.
predict`) plus noise of the standard deviation the file states (:mod:`hydronet.calibration.
data`: a fraction of each channel's RMS about its mean for ``static`` and ``time``; of the
magnitude point by point, and an angle in rad, for ``frf``).

Stage: calibration; may import hydronet.export and the stages below.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from hydronet.calibration.data import Measurement
from hydronet.calibration.predict import predict
from hydronet.circuit.components import CORNERS
from hydronet.statics.model import SuspensionModel


def static_rig(channels: list[str], amplitude: float = 0.04, points: int = 41,
               pattern=(1.0, -1.0, 1.0, -1.0), name: str = "static") -> Measurement:
    """An empty ``static`` measurement: struts held at deflections ``a s pattern``,
    ``s`` from -1 to 1.

    Parameters
    ----------
    channels : list of str
        Measured channels (``FL.force``, ``<net>.pressure``).
    amplitude : float
        Largest deflection (m).
    points : int
        Deflections.
    pattern : sequence of 4 float
        Corner pattern FL, FR, RL, RR (dimensionless).
    name : str

    Returns
    -------
    Measurement
        With zero channels and no noise (fill them with :func:`measure`).
    """
    s = np.linspace(-1.0, 1.0, points)[:, None]
    disp = amplitude * s * np.asarray(pattern, float)[None, :]
    return Measurement(f"{name}.csv", name, "static", {"displacement": disp},
                       {c: np.zeros(points) for c in channels}, {},
                       units={**{f"{c}.displacement": "m" for c in CORNERS},
                              **{c: ("N" if c.endswith(".force") else "Pa")
                                 for c in channels}})


def frf_rig(output: str, input: str, unit: str, body: str = "fixed-body",
            frequency_hz=None, name: str = "frf") -> Measurement:
    """An empty ``frf`` measurement of one transfer.

    Parameters
    ----------
    output, input : str
        The transfer (names of ``hydronet frf``).
    unit : str
        Its unit (``m/m``).
    body : str
        ``fixed-body`` or ``7dof``.
    frequency_hz : array_like, optional
        Frequencies (Hz); default 60 from 0.3 to 30 Hz, logarithmic.
    name : str

    Returns
    -------
    Measurement
    """
    f = np.geomspace(0.3, 30.0, 60) if frequency_hz is None else np.asarray(frequency_hz, float)
    return Measurement(f"{name}.csv", name, "frf", {"frequency": f},
                       {"magnitude": np.ones(f.size), "phase": np.zeros(f.size)}, {},
                       output=output, input=input, body=body,
                       units={"frequency": "Hz", "magnitude": unit, "phase": "rad"})


def step_rig(output: str, input: str, amplitude: float, output_unit: str, input_unit: str,
             body: str = "fixed-body", duration: float = 3.0, dt: float = 0.01,
             name: str = "step") -> Measurement:
    """An empty ``step`` measurement: the response of one output to a step of one input.

    Parameters
    ----------
    output, input : str
        The transfer (names of ``hydronet step``).
    amplitude : float
        Step size, in the input's unit.
    output_unit, input_unit : str
        Their units (``rad``, ``N m``).
    body : str
        ``fixed-body`` or ``7dof``.
    duration, dt : float
        Length and sample interval of the record (s).
    name : str

    Returns
    -------
    Measurement
    """
    t = np.arange(0.0, duration + 0.5 * dt, dt)
    return Measurement(f"{name}.csv", name, "step", {"time": t}, {"response": np.zeros(t.size)},
                       {}, output=output, input=input, body=body, amplitude=amplitude,
                       units={"time": "s", "response": output_unit, "amplitude": input_unit})


def steady_rig(lateral=None, longitudinal=None, channels=("roll", "pitch"),
               name: str = "road") -> Measurement:
    """An empty ``steady`` road test: body roll and pitch at steady accelerations.

    Parameters
    ----------
    lateral, longitudinal : array_like, optional
        Accelerations (m/s^2), one per sample; zero where not given.
    channels : sequence of str
        Measured angles (``roll``, ``pitch``).
    name : str

    Returns
    -------
    Measurement
    """
    n = len(lateral if lateral is not None else longitudinal)
    zero = np.zeros(n)
    return Measurement(f"{name}.csv", name, "steady",
                       {"lateral_acceleration": zero if lateral is None else
                        np.asarray(lateral, float),
                        "longitudinal_acceleration": zero if longitudinal is None else
                        np.asarray(longitudinal, float)},
                       {c: zero for c in channels}, {}, body="7dof",
                       units={c: "rad" for c in channels})


def measure(model: SuspensionModel, meas: Measurement, noise: float = 0.02,
            phase_noise: float | None = None, seed: int = 0) -> Measurement:
    """``meas`` with its channels as the model predicts them plus Gaussian noise.

    Parameters
    ----------
    model : SuspensionModel
        The truth.
    meas : Measurement
        Inputs and channel names.
    noise : float
        Relative standard deviation (dimensionless, 0.02 for 2 %), as the file format
        defines it.
    phase_noise : float, optional
        An ``frf``'s phase noise (rad); default ``noise`` as an angle.
    seed : int
        Seed of the noise.

    Returns
    -------
    Measurement
        A copy, its ``noise`` set to the standard deviations used.
    """
    rng = np.random.default_rng(seed)
    true = predict(model, meas, [], derivatives=False).values
    channels, sds = {}, {}
    for name in meas.channels:
        value = np.asarray(true[name], float)
        if meas.rig == "frf" and name == "magnitude":
            sds[name] = noise
            channels[name] = value * np.exp(noise * rng.standard_normal(value.size))
        elif meas.rig == "frf":
            sds[name] = noise if phase_noise is None else phase_noise
            channels[name] = value + sds[name] * rng.standard_normal(value.size)
        else:
            sds[name] = noise * float(np.sqrt(np.mean((value - value.mean()) ** 2)))
            channels[name] = value + sds[name] * rng.standard_normal(value.size)
    return dataclasses.replace(meas, channels=channels, noise=sds)


def save(meas: Measurement, path) -> None:
    """Write a measurement as a measurement file (atomically): displacements in mm, forces
    in N, pressures in bar, phase in deg.

    Parameters
    ----------
    meas : Measurement
    path : str or Path
    """
    from hydronet.calibration.data import write_measurement

    columns, noise = {}, []
    if meas.rig == "frf":
        columns["frequency"] = (meas.inputs["frequency"], "Hz")
        columns["magnitude"] = (meas.channels["magnitude"], meas.units["magnitude"])
        columns["phase"] = (meas.channels["phase"], "deg")
        noise = [f"magnitude={100 * meas.noise['magnitude']:.6g} %",
                 f"phase={np.degrees(meas.noise['phase']):.6g} deg"]
        header = {"output": meas.output, "input": meas.input, "body": meas.body}
    elif meas.rig == "steady":
        for name in ("lateral_acceleration", "longitudinal_acceleration"):
            columns[name] = (meas.inputs[name], "m/s^2")
        for name, data in meas.channels.items():
            columns[name] = (data, "deg")
        noise = [f"{n}={np.degrees(meas.noise[n]):.6g} deg" for n in meas.channels]
        header = {"body": "7dof"}
    elif meas.rig == "step":
        columns["time"] = (meas.inputs["time"], "s")
        columns["response"] = (meas.channels["response"], meas.units["response"])
        noise = [f"response={meas.noise['response']:.6g} {meas.units['response']}"]
        header = {"output": meas.output, "input": meas.input, "body": meas.body,
                  "amplitude": f"{meas.amplitude:.12g} {meas.units['amplitude']}"}
    else:
        header = {}
        if meas.rig == "time":
            columns["time"] = (meas.inputs["time"], "s")
        for k, c in enumerate(CORNERS):
            columns[f"{c}.displacement"] = (meas.inputs["displacement"][:, k], "mm")
        if "velocity" in meas.inputs:
            for k, c in enumerate(CORNERS):
                columns[f"{c}.velocity"] = (meas.inputs["velocity"][:, k], "mm/s")
        for name, data in meas.channels.items():
            unit = "N" if name.endswith(".force") else "bar"
            columns[name] = (data, unit)
            sd = meas.noise[name] / (1.0 if unit == "N" else 1e5)
            noise.append(f"{name}={sd:.6g} {unit}")
    write_measurement(path, meas.rig, columns, "; ".join(noise),
                      {"name": meas.name, **header})
