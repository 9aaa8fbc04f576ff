"""Vehicle body and wheel data: shipped presets or a user's vehicle TOML file.

Stage: circuit; may import the foundation modules.
"""
from __future__ import annotations

import tomllib
import warnings
from dataclasses import dataclass, fields
from importlib import resources
from pathlib import Path

from hydronet.circuit.ranges import check_number
from hydronet.errors import CircuitFileError, PlausibilityWarning, Problem
from hydronet.files import read_text
from hydronet.textutil import closest

GRAVITY = 9.81  # m/s^2


@dataclass(frozen=True)
class Vehicle:
    """Rigid body on four wheels. Units SI.

    Axes (ISO 8855): x forward, y left, z up; roll positive lifts the left
    side, pitch positive lowers the nose. Fields marked optional are needed
    only by the 14-DOF handling model.
    """

    name: str
    sprung_mass: float          # kg
    roll_inertia: float         # kg m^2
    pitch_inertia: float        # kg m^2
    cg_to_front_axle: float     # m
    cg_to_rear_axle: float      # m
    track_front: float          # m
    track_rear: float           # m
    unsprung_mass_front: float  # kg
    unsprung_mass_rear: float   # kg
    tyre_rate: float            # N/m
    description: str = ""
    yaw_inertia: float | None = None         # kg m^2
    roll_yaw_product: float | None = None    # kg m^2
    wheel_spin_inertia: float | None = None  # kg m^2
    wheel_radius: float | None = None        # m
    cg_to_roll_axis: float | None = None     # m
    cg_height: float | None = None           # m
    gravity: float = GRAVITY                 # m/s^2
    steer_front: float = 1.0                 # road-wheel angle per unit steer input, front
    steer_rear: float = 0.0                  # ... rear (0: rear wheels not steered)
    tyre: str = "bakker-1987"                # a built-in coefficient set or a .tir file
    roll_centre_height_front: float | None = None  # m above ground; None: no link geometry
    roll_centre_height_rear: float | None = None   # m above ground (both or neither)
    tyre_damping: float = 0.0                # N s/m per tyre (vertical; 0 as the thesis)
    relaxation_length: float | str | None = None  # m, or "tir" (PTY1, PTY2); None: off
    steering_ratio: float | None = None      # handwheel angle per road-wheel angle

    @property
    def roll_axis_arm(self) -> float | None:
        """Height of the sprung CG above the roll axis (m): ``cg_to_roll_axis``, or from the
        roll-centre heights where they are given (the axis through both, at the CG)."""
        if self.roll_centre_height_front is None:
            return self.cg_to_roll_axis
        return self.cg_height - self.roll_centre_height_at_cg

    @property
    def roll_centre_height_at_cg(self) -> float:
        """Height of the roll axis above ground under the sprung CG (m), from the front and
        rear roll-centre heights."""
        hf, hr = self.roll_centre_height_front, self.roll_centre_height_rear
        return (hf * self.cg_to_rear_axle + hr * self.cg_to_front_axle) / self.wheelbase

    def numbers(self) -> list:
        """The values of the numeric fields that are set (SI units).

        Returns
        -------
        list of float
        """
        return [getattr(self, f) for f in VEHICLE_LIMITS
                if getattr(self, f) is not None and not isinstance(getattr(self, f), str)]

    @property
    def wheelbase(self) -> float:
        """Front-to-rear axle distance (m)."""
        return self.cg_to_front_axle + self.cg_to_rear_axle

    @property
    def tracks(self) -> dict[str, float]:
        """Track width per axle (m)."""
        return {"front": self.track_front, "rear": self.track_rear}

    def corner_position(self, corner: str) -> tuple[float, float]:
        """Position of a corner relative to the centre of gravity.

        Parameters
        ----------
        corner : {"FL", "FR", "RL", "RR"}

        Returns
        -------
        (float, float)
            ``(x, y)`` (m), x forward and y to the left (ISO 8855).
        """
        front = corner[0] == "F"
        x = self.cg_to_front_axle if front else -self.cg_to_rear_axle
        w = self.track_front if front else self.track_rear
        return x, (w / 2 if corner[1] == "L" else -w / 2)

    def static_corner_loads(self) -> dict[str, float]:
        """Sprung weight carried by each strut at level ride (N), split evenly left-right."""
        weight = self.sprung_mass * self.gravity
        front = weight * self.cg_to_rear_axle / self.wheelbase / 2
        rear = weight * self.cg_to_front_axle / self.wheelbase / 2
        return {"FL": front, "FR": front, "RL": rear, "RR": rear}


_FIELDS = {f.name for f in fields(Vehicle)}
VEHICLE_LIMITS = {
    "sprung_mass": "mass", "roll_inertia": "inertia", "pitch_inertia": "inertia",
    "yaw_inertia": "inertia", "roll_yaw_product": "product_of_inertia",
    "wheel_spin_inertia": "wheel_inertia", "cg_to_front_axle": "vehicle_length",
    "cg_to_rear_axle": "vehicle_length", "track_front": "vehicle_length",
    "track_rear": "vehicle_length", "wheel_radius": "vehicle_length",
    "unsprung_mass_front": "unsprung_mass", "unsprung_mass_rear": "unsprung_mass",
    "tyre_rate": "tyre_rate", "cg_to_roll_axis": "height", "cg_height": "height",
    "gravity": "gravity", "steer_front": "steer_gain", "steer_rear": "steer_gain",
    "roll_centre_height_front": "height", "roll_centre_height_rear": "height",
    "tyre_damping": "tyre_damping", "relaxation_length": "relaxation_length",
    "steering_ratio": "steering_ratio",
}
"""Each numeric vehicle field's kind of quantity (see :mod:`hydronet.circuit.ranges`)."""
_OPTIONAL = {"description", "tyre", "yaw_inertia", "roll_yaw_product", "wheel_spin_inertia",
             "wheel_radius", "cg_to_roll_axis", "cg_height", "gravity", "steer_front",
             "steer_rear", "roll_centre_height_front", "roll_centre_height_rear",
             "tyre_damping", "relaxation_length", "steering_ratio"}


def preset_names() -> list[str]:
    """Names of the vehicle presets shipped inside the package.

    Returns
    -------
    list of str
    """
    folder = resources.files("hydronet.circuit") / "vehicles"
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml"))


def load_vehicle(spec: str, relative_to: Path | None = None) -> Vehicle:
    """Load a vehicle from a preset name or a path to a vehicle TOML.

    Parameters
    ----------
    spec : str
        A preset name (see :func:`preset_names`) or a file path.
    relative_to : Path, optional
        Folder against which a relative path is resolved (the circuit's folder).

    Returns
    -------
    Vehicle

    Raises
    ------
    CircuitFileError
        If the vehicle cannot be found or its file is invalid.
    """
    if spec in preset_names():
        ref = resources.files("hydronet.circuit") / "vehicles" / f"{spec}.toml"
        return _parse(ref.read_text(), f"preset {spec}")
    path = Path(spec)
    if not path.is_absolute() and relative_to is not None and not path.exists():
        path = relative_to / path
    if not path.is_file():
        hint = closest(spec, preset_names())
        raise CircuitFileError(str(spec), [Problem(
            "vehicle", f"no vehicle preset or file {spec!r}"
            + (f"; did you mean {hint!r}?" if hint else "")
            + f" (presets: {', '.join(preset_names())})")])
    return _parse(read_text(path), str(path))


TYRE_SETS = ("bakker-1987", "thesis-print")
"""The built-in tyre coefficient sets a vehicle may name (``hydronet.timedomain.tyres``)."""


def _tyre_spec(value, where: str) -> tuple[str, str]:
    """(the tyre: a built-in set's name or an absolute .tir path, problem or "")."""
    if not isinstance(value, str):
        return "", "must be text: a built-in set (bakker-1987, thesis-print) or a .tir file"
    if value in TYRE_SETS:
        return value, ""
    if not value.lower().endswith(".tir"):
        hint = closest(value, TYRE_SETS)
        return "", (f"{value!r} is neither a built-in set ({', '.join(TYRE_SETS)})"
                    + (f"; did you mean {hint!r}?" if hint else "") + " nor a .tir file")
    path = Path(value)
    if not path.is_absolute() and not where.startswith("preset "):
        path = Path(where).resolve().parent / path
    elif not path.is_absolute():
        path = Path(str(resources.files("hydronet.circuit") / "vehicles")) / path
    if not path.is_file():
        shipped = Path(str(resources.files("hydronet.circuit") / "vehicles")) / value
        if Path(value).name == value and shipped.is_file():  # a shipped file by its name
            return str(shipped), ""
        return "", f"no tyre file {str(path)!r}; check the path (relative to the vehicle file)"
    return str(path), ""


def geometry_problems(values: dict, body: dict) -> list[Problem]:
    """Problems of the roll-axis geometry: both roll centres or neither, below the CG, and
    ``cg_to_roll_axis`` (if also given) equal to the arm they imply.

    Parameters
    ----------
    values : dict
        The vehicle's fields (SI units).
    body : dict
        The fields given (a vehicle file's ``[vehicle]`` table, or the overrides).

    Returns
    -------
    list of Problem
    """
    hf, hr = (values.get(f"roll_centre_height_{a}") for a in ("front", "rear"))
    given = [k for k in ("roll_centre_height_front", "roll_centre_height_rear") if k in body]
    if len(given) == 1:
        other = ({"roll_centre_height_front", "roll_centre_height_rear"} - set(given)).pop()
        return [Problem(f"vehicle.{other}", f"missing: {given[0]} is given, so give both "
                        "roll-centre heights (m above ground) or neither")]
    if hf is None or hr is None:
        return []
    hg = values.get("cg_height")
    if hg is None:
        return [Problem("vehicle.cg_height", "missing: roll-centre heights need the CG height "
                        "(m above ground)")]
    a, b = values.get("cg_to_front_axle"), values.get("cg_to_rear_axle")
    if a is None or b is None:
        return []
    at_cg = (hf * b + hr * a) / (a + b)
    if not at_cg < hg:
        return [Problem("vehicle.roll_centre_height_front", f"the roll axis under the CG "
                        f"({at_cg:.4g} m) must lie below the CG height ({hg:.4g} m)")]
    arm = values.get("cg_to_roll_axis")
    if arm is not None and abs(arm - (hg - at_cg)) > 1e-3:
        return [Problem("vehicle.cg_to_roll_axis", f"{arm:.4g} m disagrees with the roll "
                        f"centres, which put the roll axis {hg - at_cg:.4g} m below the CG; "
                        "give that value or leave cg_to_roll_axis out")]
    return []


def override_problems(vehicle: Vehicle, changed: dict) -> list[Problem]:
    """Problems of the roll-axis geometry once ``changed`` replace a vehicle's (``--set``),
    judged as for a vehicle file (:func:`geometry_problems`). Roll centres set the roll axis:
    on a vehicle with them ``cg_to_roll_axis`` cannot be set, and setting both of them on one
    without lets them set it (``changed`` then gets ``cg_to_roll_axis = None``).

    Parameters
    ----------
    vehicle : Vehicle
    changed : dict
        Field name -> new value (SI units); may gain ``cg_to_roll_axis``.

    Returns
    -------
    list of Problem
    """
    if vehicle.roll_centre_height_front is not None and "cg_to_roll_axis" in changed:
        return [Problem("vehicle.cg_to_roll_axis", "this vehicle has roll centres, which set "
                        "the roll axis; change the roll-centre heights instead")]
    merged = {f.name: getattr(vehicle, f.name) for f in fields(Vehicle)} | changed
    given = {k: merged[k] for k in ("roll_centre_height_front", "roll_centre_height_rear")
             if merged[k] is not None}
    if len(given) == 2 and "cg_to_roll_axis" not in changed:
        changed["cg_to_roll_axis"] = merged["cg_to_roll_axis"] = None
    return geometry_problems(merged, given) if given else []


def _parse(text: str, where: str) -> Vehicle:
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise CircuitFileError(where, [Problem("toml", f"not valid TOML ({exc})")]) from None
    problems = [Problem(k, "unknown key; expected format_version and [vehicle]")
                for k in data if k not in ("format_version", "vehicle")]
    version = data.get("format_version", 1)
    if isinstance(version, bool) or version != 1:
        problems.append(Problem("format_version", f"format_version {version!r} is not "
                                "supported (supports 1)"))
    body = data.get("vehicle", {})
    if not isinstance(body, dict):
        raise CircuitFileError(where, problems + [Problem("vehicle", "must be a table "
                                                          "([vehicle])")])
    values = {}
    for key, value in body.items():
        if key not in _FIELDS:
            hint = closest(key, sorted(_FIELDS))
            problems.append(Problem(f"vehicle.{key}", "unknown field"
                                    + (f"; did you mean {hint!r}?" if hint else "")))
        elif key in ("name", "description"):
            if not isinstance(value, str):
                problems.append(Problem(f"vehicle.{key}", "must be text"))
            values[key] = str(value)
        elif key == "tyre":
            tyre, problem = _tyre_spec(value, where)
            if problem:
                problems.append(Problem("vehicle.tyre", problem))
            else:
                values[key] = tyre
        elif key == "relaxation_length" and isinstance(value, str):
            if value == "tir":
                values[key] = "tir"
            else:
                problems.append(Problem("vehicle.relaxation_length", f"{value!r} must be a "
                                        "length in m or \"tir\" (the .tir file's PTY1, PTY2)"))
        elif isinstance(value, bool) or not isinstance(value, (int, float)) or (
                isinstance(value, int) and abs(value) > 1e300):
            problems.append(Problem(f"vehicle.{key}", f"{value!r} must be a number"))
        else:
            error, warning = check_number(float(value), VEHICLE_LIMITS[key])
            if error:
                problems.append(Problem(f"vehicle.{key}", error))
            else:
                values[key] = float(value)
                if warning:
                    warnings.warn(PlausibilityWarning(f"{where}: vehicle.{key}: {warning}"),
                                  stacklevel=3)
    for name in sorted(_FIELDS - _OPTIONAL - {"name"}):
        if name not in body:
            problems.append(Problem(f"vehicle.{name}", "missing; add it (SI units)"))
    problems += geometry_problems(values, body)
    if problems:
        raise CircuitFileError(where, problems)
    values.setdefault("name", where)
    return Vehicle(**values)
