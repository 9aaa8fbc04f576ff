"""Measurement files: what a rig measured, read and checked where it enters.

A measurement file is plain CSV with a header block of ``# key: value`` lines above the
column names. The block says which rig produced the data and how noisy each channel is;
the column names use the CLI's own vocabulary with their units in brackets::

    # hydronet measurement
    # rig: static
    # noise: 2 %
    FL.displacement [mm],FR.displacement [mm],RL.displacement [mm],RR.displacement [mm],...

Rigs (:data:`RIGS`):

- ``static``: the struts held at deflections (a slow four-post or strut rig, the
  ``stiffness`` rig): columns ``<corner>.displacement`` for all four corners, measured
  ``<corner>.force`` (strut force change from the static state) and ``<net>.pressure``
  (absolute).
- ``frf``: a frequency response of the coupled linear model (the ``frf`` rig), one transfer:
  header keys ``output``, ``input`` and ``body`` (``fixed-body`` or ``7dof``); columns
  ``frequency``, ``magnitude`` (in the transfer's unit) and ``phase`` (deg or rad).
- ``step``: a step response of the coupled linear model (the ``step`` rig): header keys
  ``output``, ``input``, ``body`` and ``amplitude`` (with the input's unit); columns ``time``
  (from the step) and ``response`` (in the output's unit).
- ``steady``: a road test at steady accelerations: columns ``lateral_acceleration`` and/or
  ``longitudinal_acceleration`` and measured body ``roll`` and/or ``pitch``.
- ``time``: a strut-rig record (the ``rig`` of :mod:`hydronet.timedomain.rig` with a measured
  motion): ``time``, the four ``<corner>.displacement`` columns, optionally the four
  ``<corner>.velocity`` columns (else the velocity is the derivative of the displacement's
  cubic spline), and measured ``<corner>.force`` and ``<net>.pressure`` channels.

Noise (the key ``noise``): the standard deviation of each measured channel, ``2 %`` for all
(of each channel's RMS about its mean for ``static`` and ``time``; of the magnitude, point
by point, for ``frf``) or per channel ``FL.force=15 N; front.pressure=0.2 bar``; an ``frf``
also takes ``phase=1 deg`` (default: the magnitude's relative noise as an angle, in rad).
Residuals are divided by it, so data sets of different kinds weigh by their own noise.

Stage: calibration; may import hydronet.export and the stages below.
"""
from __future__ import annotations

import csv
import io
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from hydronet.circuit.components import CORNERS
from hydronet.errors import CircuitFileError, Problem
from hydronet.files import read_text

RIGS = ("static", "frf", "step", "steady", "time")
"""The rigs a measurement file can come from."""
BODIES = ("fixed-body", "7dof")
"""Body models of an ``frf`` measurement."""
MAX_ROWS = 200_000
"""The most data rows one file may have."""
MIN_ROWS = 3
"""The fewest data rows a file may have."""
STEP_RATIO = 2.0
"""Largest ratio of two neighbouring sample intervals of a time record (its integration,
variable-step BDF2, is zero-stable below 1 + sqrt 2)."""
MAX_DURATION = 3600.0
"""The longest time record (s)."""
AT_REST = 0.02
"""A time record's first displacement and velocity, as a share of their largest, below
which it starts at rest at the static position."""
UNITS = {
    "length": {"m": 1.0, "mm": 1e-3, "cm": 1e-2},
    "velocity": {"m/s": 1.0, "mm/s": 1e-3},
    "force": {"N": 1.0, "kN": 1e3},
    "pressure": {"Pa": 1.0, "kPa": 1e3, "bar": 1e5, "MPa": 1e6},
    "time": {"s": 1.0, "ms": 1e-3},
    "frequency": {"Hz": 1.0},
    "angle": {"deg": math.pi / 180, "rad": 1.0},
    "acceleration": {"m/s^2": 1.0, "g": 9.80665},
}
"""Accepted units of each dimension and their factor to SI."""
KEYS = ("rig", "noise", "name", "output", "input", "body", "amplitude")
"""Header keys."""
QUANTITY_DIMENSION = {"displacement": "length", "velocity": "velocity", "force": "force",
                      "pressure": "pressure"}
"""Per-corner and per-net channel quantity -> its dimension."""


@dataclass
class Measurement:
    """One measurement file, in SI units.

    Attributes
    ----------
    path : str
        Where it came from (for messages).
    name : str
        Its label (the header's ``name``, else the file's stem).
    rig : str
        One of :data:`RIGS`.
    inputs : dict
        Prescribed columns: ``time`` (s), ``displacement`` (n, 4) (m), ``velocity`` (n, 4)
        (m/s) or ``frequency`` (Hz).
    channels : dict
        Measured channel name -> values (SI; ``magnitude`` in the transfer's unit, ``phase``
        in rad).
    noise : dict
        Channel name -> standard deviation (SI), or the per-point relative noise of an
        ``frf``'s ``magnitude`` (dimensionless).
    output, input, body : str
        The transfer and body model of an ``frf`` or ``step`` (empty otherwise).
    amplitude : float
        A ``step``'s size, in the input's unit (``units["amplitude"]``).
    units : dict
        Column name -> the unit the file gave.
    lines : dict
        Column name -> the file's line of its header, and ``"data"`` -> line of the first row.
    """

    path: str
    name: str
    rig: str
    inputs: dict
    channels: dict
    noise: dict
    output: str = ""
    input: str = ""
    body: str = ""
    amplitude: float = 0.0
    units: dict = field(default_factory=dict)
    lines: dict = field(default_factory=dict)

    def error(self, key: str, message: str, line: int | None = None) -> CircuitFileError:
        """A one-line error naming this file, the key (or column) and the line.

        Parameters
        ----------
        key : str
        message : str
        line : int, optional

        Returns
        -------
        CircuitFileError
        """
        return CircuitFileError(self.path, [Problem(key, message, line)])


def read_measurement(path: str | Path) -> Measurement:
    """Read and check a measurement file.

    Parameters
    ----------
    path : str or Path
        The CSV file.

    Returns
    -------
    Measurement

    Raises
    ------
    CircuitFileError
        Naming the file, line and column: an unknown rig or header key, a missing or unknown
        column, a unit that is not one of the column's (:data:`UNITS`), a row with a missing,
        non-numeric or non-finite value, time or frequency not increasing, too few or too many
        rows, noise missing or not positive.
    """
    where = str(path)
    text = read_text(path)

    def fail(key, message, line=None):
        return CircuitFileError(where, [Problem(key, message, line)])

    header, body_start = {}, 0
    lines = text.splitlines()
    for i, line in enumerate(lines):
        stripped = line.strip()
        if not stripped:
            continue
        if not stripped.startswith("#"):
            body_start = i
            break
        m = re.match(r"#\s*([A-Za-z_]+)\s*:\s*(.*?)\s*$", stripped)
        if m:
            key = m.group(1).lower()
            if key not in KEYS:
                from hydronet.textutil import closest
                hint = closest(key, KEYS)
                raise fail(key, "unknown header key; use "
                           + (f"{hint}" if hint else ", ".join(KEYS)), i + 1)
            if key in header:
                raise fail(key, f"given twice (lines {header[key][1]} and {i + 1}); give it "
                           "once", i + 1)
            header[key] = (m.group(2), i + 1)
    else:
        raise fail("columns", "no column header and no data rows; give a header line of "
                   "column names with units, then the rows")
    rig = header.get("rig", ("", None))[0].lower()
    if rig not in RIGS:
        raise fail("rig", f"{rig or 'missing'}: say which rig produced the data with a header "
                   f"line '# rig: {' | '.join(RIGS)}'", header.get("rig", ("", None))[1])
    for key, (_, line) in header.items():
        if key not in ("rig", "noise", "name") + RIG_KEYS[rig]:
            raise fail(key, f"a {rig} measurement has no {key}; remove the line", line)
    rows = list(csv.reader(io.StringIO("\n".join(lines[body_start:]))))
    columns = [c.strip() for c in rows[0]]
    head_line = body_start + 1
    if len(columns) == 1:
        sep = next((c for c in (";", "\t", "|") if c in columns[0]), None)
        if sep:
            raise fail("columns", f"the columns are separated by {sep!r}; separate them by "
                       "commas", head_line)
    names, units = {}, {}
    for col in columns:
        m = re.match(r"^([A-Za-z0-9_.\-]+)\s*\[\s*([^\]]*?)\s*\]$", col)
        if not m:
            raise fail((col[:40] + "...") if len(col) > 40 else (col or "columns"),
                       "a column name needs its unit in brackets, for example "
                       "'FL.force [N]' or 'time [s]'", head_line)
        if m.group(1) in names:
            raise fail(m.group(1), "column given twice", head_line)
        names[m.group(1)] = len(names)
        units[m.group(1)] = m.group(2)
    data_rows = [(head_line + k + 1, r) for k, r in enumerate(rows[1:])
                 if any(c.strip() for c in r)]
    if len(data_rows) < MIN_ROWS:
        raise fail("rows", f"{len(data_rows)} data rows; give at least {MIN_ROWS}", head_line)
    if len(data_rows) > MAX_ROWS:
        raise fail("rows", f"{len(data_rows)} data rows, more than the {MAX_ROWS} hydronet "
                   "reads from one file; decimate the record", head_line)
    values = np.empty((len(data_rows), len(names)))
    for k, (line, row) in enumerate(data_rows):
        if len(row) != len(names):
            raise fail("row", f"{len(row)} values for {len(names)} columns; give one value per "
                       "column", line)
        for j, cell in enumerate(row):
            try:
                v = float(cell)
            except ValueError:
                v = math.nan
            if not math.isfinite(v):
                raise fail(list(names)[j], f"{cell.strip() or 'empty'!s} is not a finite "
                           "number; remove or repair the row", line)
            values[k, j] = v
    meas = Measurement(where, header.get("name", (Path(where).stem, None))[0], rig, {}, {},
                       {}, units=units, lines={**{n: head_line for n in names},
                                                "data": data_rows[0][0]})
    column = {n: values[:, j] for n, j in names.items()}
    _assign(meas, column, header, [r[0] for r in data_rows])
    return meas


def _si(meas: Measurement, name: str, dimension: str, data: np.ndarray) -> np.ndarray:
    unit = meas.units[name]
    factors = UNITS[dimension]
    if unit not in factors:
        raise meas.error(name, f"unit [{unit}] is not a {dimension}; use one of "
                         f"{', '.join(factors)}", meas.lines[name])
    return data * factors[unit]


def _increasing(meas: Measurement, name: str, data: np.ndarray, rows: list[int]) -> None:
    bad = np.flatnonzero(np.diff(data) <= 0)
    if bad.size:
        line = rows[bad[0] + 1]
        raise meas.error(name, f"{name} must increase from row to row "
                         f"({data[bad[0]]:g} then {data[bad[0] + 1]:g}); sort the rows and "
                         "remove repeats", line)


def _assign(meas: Measurement, column: dict, header: dict, rows: list[int]) -> None:
    """Sort the columns into inputs and measured channels, in SI units."""
    rig = meas.rig
    known = set()
    if rig in ("frf", "step"):
        for key in ("output", "input"):
            if not header.get(key, ("",))[0]:
                raise meas.error(key, f"an {rig} measurement names its transfer: add "
                                 f"'# {key}: NAME' (the names of hydronet {rig} "
                                 "--output/--input)")
        meas.output, meas.input = header["output"][0], header["input"][0]
        meas.body = header.get("body", ("fixed-body",))[0]
        if meas.body not in BODIES:
            raise meas.error("body", f"{meas.body}: use one of {', '.join(BODIES)}",
                             header["body"][1])
    if rig == "steady":
        _steady_columns(meas, column, header)
    elif rig == "step":
        _step_columns(meas, column, header, rows)
    elif rig == "frf":
        for name in ("frequency", "magnitude", "phase"):
            if name not in column:
                raise meas.error(name, f"missing column '{name} [...]'; an frf measurement "
                                 "has frequency [Hz], magnitude [unit of the transfer] and "
                                 "phase [deg]")
        freq = _si(meas, "frequency", "frequency", column["frequency"])
        _increasing(meas, "frequency", freq, rows)
        if freq[0] <= 0:
            raise meas.error("frequency", "frequencies must be positive (Hz)", rows[0])
        if np.any(column["magnitude"] <= 0):
            line = rows[int(np.flatnonzero(column["magnitude"] <= 0)[0])]
            raise meas.error("magnitude", "a magnitude must be positive", line)
        meas.inputs["frequency"] = freq
        meas.channels["magnitude"] = column["magnitude"]
        meas.channels["phase"] = _si(meas, "phase", "angle", column["phase"])
        known = {"frequency", "magnitude", "phase"}
        extra = [n for n in column if n not in known]
        if extra:
            raise meas.error(extra[0], "unknown column; an frf measurement has frequency, "
                             "magnitude and phase (one transfer per file)",
                             meas.lines[extra[0]])
    else:
        if rig == "time":
            if "time" not in column:
                raise meas.error("time", "missing column 'time [s]'")
            t = _si(meas, "time", "time", column["time"])
            _increasing(meas, "time", t, rows)
            _even(meas, t, rows)
            meas.inputs["time"] = t
            known.add("time")
        disp = [f"{c}.displacement" for c in CORNERS]
        missing = [d for d in disp if d not in column]
        if missing:
            raise meas.error(missing[0], f"missing column '{missing[0]} [m]'; a {rig} rig "
                             "gives the displacement of all four struts (0 where one is held)")
        meas.inputs["displacement"] = np.stack(
            [_si(meas, d, "length", column[d]) for d in disp], axis=1)
        known |= set(disp)
        if rig == "time":
            x = meas.inputs["displacement"]
            reach = float(np.max(np.abs(x)))
            first = int(np.argmax(np.abs(x[0])))
            if abs(x[0, first]) > AT_REST * reach:
                raise meas.error(disp[first], f"the record starts {1e3 * x[0, first]:.4g} mm "
                                 "from the static position; a rig record starts at rest at "
                                 "the static position (subtract the static deflection, or "
                                 "start the record before the motion)", rows[0])
        vel = [f"{c}.velocity" for c in CORNERS]
        if rig == "time" and any(v in column for v in vel):
            missing = [v for v in vel if v not in column]
            if missing:
                raise meas.error(missing[0], "give the velocity of all four struts or none "
                                 "(then it is the derivative of the displacement)")
            meas.inputs["velocity"] = np.stack(
                [_si(meas, v, "velocity", column[v]) for v in vel], axis=1)
            known |= set(vel)
            v0 = meas.inputs["velocity"]
            first = int(np.argmax(np.abs(v0[0])))
            if abs(v0[0, first]) > AT_REST * float(np.max(np.abs(v0))):
                raise meas.error(vel[first], "the record starts in motion; a rig record "
                                 "starts at rest at the static position", rows[0])
        for name, data in column.items():
            if name in known:
                continue
            owner, _, quantity = name.rpartition(".")
            if quantity not in ("force", "pressure") or not owner or \
                    (quantity == "force") != (owner in CORNERS):
                raise meas.error(name, "unknown column; measured channels are "
                                 "<corner>.force [N] (FL, FR, RL, RR) and <net>.pressure [Pa]"
                                 + (", inputs time, <corner>.displacement and "
                                    "<corner>.velocity" if rig == "time" else
                                    ", inputs <corner>.displacement"), meas.lines[name])
            meas.channels[name] = _si(meas, name, QUANTITY_DIMENSION[quantity], data)
    if not meas.channels:
        what = "a roll or pitch column" if meas.rig == "steady" else \
            "one <corner>.force or <net>.pressure column"
        raise meas.error("columns", f"no measured channel; give at least {what}")
    _noise(meas, header.get("noise"))


STEADY_INPUTS = ("lateral_acceleration", "longitudinal_acceleration")
"""A steady road test's inputs (m/s^2)."""
STEADY_OUTPUTS = ("roll", "pitch")
"""A steady road test's measured body angles (rad)."""


def _even(meas: Measurement, t: np.ndarray, rows: list[int]) -> None:
    """A record's samples near-uniform (neighbouring intervals within :data:`STEP_RATIO`)
    and its length at most :data:`MAX_DURATION`."""
    dt = np.diff(t)
    uneven = np.flatnonzero((dt[1:] > STEP_RATIO * dt[:-1]) | (dt[:-1] > STEP_RATIO * dt[1:]))
    if uneven.size:
        line = rows[uneven[0] + 2]
        raise meas.error("time", f"the interval ending here ({dt[uneven[0] + 1]:.6g} s) and "
                         f"the one before ({dt[uneven[0]]:.6g} s) differ by more than a "
                         f"factor {STEP_RATIO:g}; resample the record to near-uniform steps",
                         line)
    if t[-1] - t[0] > MAX_DURATION:
        raise meas.error("time", f"the record lasts {t[-1] - t[0]:.6g} s; give at most "
                         f"{MAX_DURATION:g} s")


RIG_KEYS = {"static": (), "time": (), "frf": ("output", "input", "body"),
            "step": ("output", "input", "body", "amplitude"), "steady": ("body",)}
"""The header keys each rig takes beyond rig, noise and name."""


def _steady_columns(meas: Measurement, column: dict, header: dict) -> None:
    """A steady road test: body roll and pitch against lateral and longitudinal
    acceleration."""
    meas.body = header.get("body", ("7dof",))[0]
    if meas.body != "7dof":
        raise meas.error("body", f"{meas.body}: a road test's roll and pitch are the 7dof "
                         "body's; use '# body: 7dof' (the default)", header["body"][1])
    given = [n for n in STEADY_INPUTS if n in column]
    if not given:
        raise meas.error("columns", "missing column 'lateral_acceleration [m/s^2]' or "
                         "'longitudinal_acceleration [m/s^2]'; a steady road test gives at "
                         "least one of them")
    for name in STEADY_INPUTS:
        meas.inputs[name] = _si(meas, name, "acceleration", column[name]) if name in column \
            else np.zeros(len(next(iter(column.values()))))
    for name in column:
        if name in STEADY_INPUTS:
            continue
        if name not in STEADY_OUTPUTS:
            raise meas.error(name, "unknown column; a steady road test has lateral_acceleration "
                             "and longitudinal_acceleration [m/s^2 or g] and measured roll and "
                             "pitch [deg or rad]", meas.lines[name])
        meas.channels[name] = _si(meas, name, "angle", column[name])
        meas.units[name] = "rad"


def _step_columns(meas: Measurement, column: dict, header: dict, rows: list[int]) -> None:
    """A step response: ``time`` from the step and the output's ``response``."""
    text, line = header.get("amplitude", ("", None))
    m = re.match(r"^([0-9.eE+\-]+)\s*(.*?)\s*$", text or "")
    try:
        value = float(m.group(1)) if m else math.nan
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and value != 0 and m.group(2)):
        raise meas.error("amplitude", "a step measurement says its step size with the input's "
                         "unit, for example '# amplitude: 1000 N m' or '# amplitude: 0.01 m'",
                         line)
    meas.amplitude = value
    meas.units["amplitude"] = m.group(2)
    for name in ("time", "response"):
        if name not in column:
            raise meas.error(name, f"missing column '{name} [...]'; a step measurement has "
                             "time [s] (from the step) and response [unit of the output]")
    extra = [n for n in column if n not in ("time", "response")]
    if extra:
        raise meas.error(extra[0], "unknown column; a step measurement has time and response "
                         "(one output per file)", meas.lines[extra[0]])
    t = _si(meas, "time", "time", column["time"])
    _increasing(meas, "time", t, rows)
    _even(meas, t, rows)
    if t[0] < 0:
        raise meas.error("time", "times start at the step, t = 0, or after it", rows[0])
    meas.inputs["time"] = t
    response = column["response"]
    if meas.units["response"] in UNITS["angle"]:  # angles in rad, as the model gives them
        response = _si(meas, "response", "angle", response)
        meas.units["given response"] = meas.units["response"]
        meas.units["response"] = "rad"
    meas.channels["response"] = response


def _noise(meas: Measurement, given) -> None:
    """Each channel's standard deviation from the header's ``noise``."""
    if not given or not given[0].strip():
        raise meas.error("noise", "missing; state the measurement noise, for example "
                         "'# noise: 2 %' or '# noise: FL.force=15 N; front.pressure=0.2 bar'")
    text, line = given
    relative, absolute = None, {}
    for part in (p.strip() for p in text.split(";") if p.strip()):
        name, sep, spec = part.partition("=")
        spec = spec if sep else name
        m = re.match(r"^([0-9.eE+\-]+)\s*(%|\S.*?)?$", spec.strip())
        try:
            value = float(m.group(1)) if m else math.nan
        except ValueError:
            value = math.nan
        if not (math.isfinite(value) and value > 0):
            raise meas.error("noise", f"{part}: give a positive number with its unit, for "
                             "example '2 %' or 'FL.force=15 N'", line)
        unit = (m.group(2) or "") if m else ""
        if not sep:
            if unit != "%":
                raise meas.error("noise", f"{part}: a noise for every channel is relative: "
                                 "give it in %", line)
            relative = value / 100
            continue
        name = name.strip()
        if name not in meas.channels:
            raise meas.error("noise", f"{name}: no such measured channel in this file "
                             f"({', '.join(meas.channels)})", line)
        if unit == "%":
            if meas.rig == "frf" and name == "phase":
                raise meas.error("noise", f"{part}: a phase noise is an angle: give it in deg "
                                 "or rad", line)
            absolute[name] = ("%", value / 100)
            continue
        if meas.rig == "frf" and name == "phase":
            dimension = "angle"
        elif meas.rig == "steady":
            dimension = "angle"
        elif meas.rig == "step":
            if unit in UNITS["angle"] and meas.units["response"] == "rad":
                absolute[name] = ("abs", value * UNITS["angle"][unit])
                continue
            if unit.replace(" ", "") != meas.units["response"].replace(" ", ""):
                raise meas.error("noise", f"{part}: give the response's noise in its own "
                                 f"unit, [{meas.units['response']}], or in %", line)
            absolute[name] = ("abs", value)
            continue
        elif name in meas.channels:
            dimension = QUANTITY_DIMENSION.get(name.rpartition(".")[2], "")
        else:
            raise meas.error("noise", f"{name}: no such measured channel in this file "
                             f"({', '.join(meas.channels)})", line)
        if not dimension or unit not in UNITS[dimension]:
            raise meas.error("noise", f"{part}: unit [{unit}] is not a "
                             f"{dimension or 'known unit'}; use one of "
                             f"{', '.join(UNITS.get(dimension, {}))} or %", line)
        absolute[name] = ("abs", value * UNITS[dimension][unit])
    for name, data in meas.channels.items():
        spec = absolute.get(name)
        if meas.rig == "frf":
            if name == "magnitude":
                if spec and spec[0] != "%":
                    raise meas.error("noise", "the magnitude's noise is relative: give it "
                                     "in %", line)
                sd = spec[1] if spec else relative
            else:
                sd = spec[1] if spec and spec[0] == "abs" else (relative if spec is None
                                                                 else spec[1])
        elif spec and spec[0] == "abs":
            sd = spec[1]
        else:
            share = spec[1] if spec else relative
            spread = float(np.sqrt(np.mean((data - data.mean()) ** 2)))
            if share is not None and spread <= 0:
                raise meas.error("noise", f"{name} is constant, so a relative noise is zero; "
                                 f"give it as {name}=VALUE UNIT", line)
            sd = None if share is None else share * spread
        if sd is None:
            raise meas.error("noise", f"{name}: no noise given for it; add '{name}=VALUE "
                             "UNIT' or one relative noise for all", line)
        meas.noise[name] = float(sd)


def write_measurement(path: str | Path, rig: str, columns: dict[str, tuple[np.ndarray, str]],
                      noise: str, header: dict[str, str] | None = None) -> None:
    """Write a measurement file (atomically) in the format :func:`read_measurement` reads.

    Parameters
    ----------
    path : str or Path
        The CSV file.
    rig : str
        One of :data:`RIGS`.
    columns : dict
        Column name -> (values in SI units, the unit to write them in).
    noise : str
        The header's noise statement (``"2 %"``, ``"FL.force=15 N"``).
    header : dict, optional
        More header keys (``name``, ``output``, ``input``, ``body``).
    """
    from hydronet.files import write_text

    lines = ["# hydronet measurement", f"# rig: {rig}", f"# noise: {noise}"]
    lines += [f"# {k}: {v}" for k, v in (header or {}).items()]
    names = list(columns)
    lines.append(",".join(f"{n} [{columns[n][1]}]" for n in names))
    data = []
    for n in names:
        values, unit = columns[n]
        angle = n in ("phase",) + STEADY_OUTPUTS
        factor = 1.0 if n in ("magnitude", "response") else next(
            u[unit] for d, u in UNITS.items() if unit in u and (d == "angle") == angle)
        data.append(np.asarray(values, float) / factor)
    for row in np.stack(data, axis=1):
        lines.append(",".join(f"{v:.12g}" for v in row))
    write_text(path, "\n".join(lines) + "\n")
