"""Circuit files: TOML -> validated :class:`Circuit`, every problem reported at once.

The file format (version 1) is documented in ``docs/circuit-format.md``.

Stage: circuit; may import the foundation modules.
"""
from __future__ import annotations

import re
import tomllib
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from hydronet.circuit.components import CORNERS, REGISTRY, Component
from hydronet.circuit.fluid import FLUID_FIELDS, Fluid
from hydronet.circuit.modes import MODES
from hydronet.circuit.network import Network
from hydronet.circuit.ranges import check_number, check_table
from hydronet.circuit.vehicle import Vehicle, load_vehicle
from hydronet.errors import (
    CircuitFileError,
    HydronetError,
    PlausibilityWarning,
    Problem,
)
from hydronet.files import read_text
from hydronet.textutil import closest, find_line

FORMAT_VERSIONS = (1,)
TOP_KEYS = ("format_version", "suspension", "components", "fluid", "nets", "expect")
SUSPENSION_KEYS = ("name", "description", "vehicle", "colour")
EXPECT_KEYS = ("decoupled", "coupled", "stiffens", "unchanged", "adds_nothing",
               "zero_stiffness")


@dataclass
class Circuit:
    """One suspension configuration: a network of components on a vehicle.

    Attributes
    ----------
    name, description : str
        From ``[suspension]``.
    colour : str, optional
        Matplotlib colour of this configuration in every plot (``[suspension] colour``).
    network : Network
        Components and nets.
    vehicle : Vehicle
        The vehicle the suspension is fitted to.
    expect : dict
        Claims from ``[expect]`` that ``hydronet check`` verifies.
    path : str
        File the circuit was read from (``<memory>`` otherwise).
    warnings : tuple of Problem
        Implausible values (likely unit slips), each naming its key; ``hydronet`` prints them
        on stderr and ``--strict`` makes them errors.
    """

    name: str
    description: str
    network: Network
    vehicle: Vehicle
    expect: dict[str, Any] = field(default_factory=dict)
    path: str = "<memory>"
    colour: str | None = None
    warnings: tuple[Problem, ...] = ()
    """Values outside the plausible range for a road vehicle (the file still loads)."""

    @property
    def components(self) -> dict[str, Component]:
        """Component id -> component, in file order."""
        return self.network.components


def load_circuit(path: str | Path, vehicle: str | Vehicle | None = None) -> Circuit:
    """Read and validate a circuit file.

    Parameters
    ----------
    path : str or Path
        The circuit TOML, or the bare name of a shipped circuit file (see
        ``hydronet circuits``).
    vehicle : str or Vehicle, optional
        Overrides ``[suspension] vehicle``: a preset name, a vehicle TOML path
        or a :class:`Vehicle`.

    Returns
    -------
    Circuit
        The validated circuit with its network and vehicle.

    Raises
    ------
    CircuitFileError
        Listing every problem found, each naming its key and the fix.
    """
    from hydronet.circuit.library import resolve
    path = resolve(str(path)) if not isinstance(path, Path) else path
    text = read_text(path)
    return parse_circuit(text, str(path), vehicle=vehicle, folder=path.parent)


def parse_circuit(text: str, where: str = "<memory>", vehicle: str | Vehicle | None = None,
                  folder: Path | None = None) -> Circuit:
    """Parse and validate circuit TOML text.

    Parameters
    ----------
    text : str
        The file's contents.
    where : str
        Name used in error messages (the file name).
    vehicle : str or Vehicle, optional
        Overrides ``[suspension] vehicle`` (a preset name, a vehicle TOML path or a
        :class:`Vehicle`).
    folder : Path, optional
        Folder against which a relative vehicle path is resolved.

    Returns
    -------
    Circuit

    Raises
    ------
    CircuitFileError
        Listing every problem found, each naming its key and the fix.
    """
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise CircuitFileError(where, [_toml_problem(text, exc)]) from None
    root = _root_cause(data)
    if root is not None:
        raise CircuitFileError(where, [root])
    reader = _Reader(text)
    problems = reader.problems
    for key in data:
        if key not in TOP_KEYS:
            reader.unknown(key, None, key, TOP_KEYS)
    for key in TOP_KEYS[1:]:
        if key in data and not isinstance(data[key], dict):
            reader.add(key, f"must be a table ([{key}]), not {type(data[key]).__name__}",
                       find_line(text, None, key))
            data[key] = {}
    susp = data.get("suspension", {})
    for key in susp:
        if key not in SUSPENSION_KEYS:
            reader.unknown(f"suspension.{key}", "suspension", key, SUSPENSION_KEYS)
    if "colour" in susp and not _is_colour(susp["colour"]):
        reader.add("suspension.colour", f"{susp['colour']!r} is not a colour; use a hex "
                   'string such as "#1f77b4"', find_line(text, "suspension", "colour"))
    components = {name: comp for name, comp in
                  ((n, reader.component(n, t)) for n, t in data.get("components", {}).items())
                  if comp is not None}
    fluid = reader.fluid(data.get("fluid", {}))
    nets = reader.nets(data.get("nets", {}), components)
    expect = reader.expect(data.get("expect", {}))
    network = Network(components, nets, fluid)
    if not data.get("components"):
        reader.add("components", "no [components]: a circuit file needs at least one component "
                   "(see docs/circuit-format.md)", None)
    elif "nets" not in data and any(c.hydraulic for c in components.values()):
        problems.insert(0, NO_NETS)
    elif not problems:
        for key, message in network.connectivity_problems():
            table = key if key.startswith("components.") else "nets"
            reader.add(key, message, find_line(text, table, None if table != "nets"
                                               else key.split(".", 1)[1]))
    veh = None
    spec = vehicle if vehicle is not None else susp.get("vehicle")
    if spec is not None and not isinstance(spec, (str, Vehicle)):
        reader.add("suspension.vehicle", "must be text: a preset name or a vehicle TOML path",
                   find_line(text, "suspension", "vehicle"))
    elif isinstance(spec, Vehicle):
        veh = spec
    elif spec is None:
        reader.add("suspension.vehicle", "no vehicle; set [suspension] vehicle to a preset "
                   "(suv-7dof, suv-14dof) or a vehicle TOML path, or pass --vehicle",
                   find_line(text, "suspension"))
    else:
        try:
            veh = load_vehicle(str(spec), folder)
        except CircuitFileError as exc:
            for p in exc.problems:
                reader.add("suspension.vehicle" if p.key == "vehicle" else f"vehicle {spec}: "
                           + p.key, p.message, find_line(text, "suspension", "vehicle"))
    for key in ("name", "description"):
        if key in susp and not isinstance(susp[key], str):
            reader.add(f"suspension.{key}", "must be text", find_line(text, "suspension", key))
    if problems:
        raise CircuitFileError(where, problems)
    reader.relative_warnings(components)
    circuit = Circuit(str(susp.get("name", Path(where).stem)), str(susp.get("description", "")),
                      network, veh, expect, where, susp.get("colour"), tuple(reader.warnings))
    for w in circuit.warnings:
        warnings.warn(PlausibilityWarning(w.format(where)), stacklevel=2)
    return circuit


def _toml_problem(text: str, exc: Exception) -> Problem:
    """A TOML syntax error with its line and the key written there."""
    m = re.search(r"line (\d+)", str(exc))
    line = int(m.group(1)) if m else None
    key = "toml"
    if line and line <= len(text.splitlines()):
        stated = text.splitlines()[line - 1].split("=", 1)[0].strip()
        if stated and "=" in text.splitlines()[line - 1]:
            key = stated
    message = str(exc)
    if "overwrite" in message.lower() or "duplicate" in message.lower():
        message = (f"{key!r} is given twice (or redefines a table); keep one" if key != "toml"
                   else message)
    return Problem(key, f"not valid TOML: {message}", line)


def _root_cause(data: dict) -> Problem | None:
    """The one root cause when a file is not a circuit of this format at all (reported
    alone: nothing else in it can be judged)."""
    if "vehicle" in data and "components" not in data:
        return Problem("vehicle", "this is a vehicle file, not a circuit file: give it with "
                       "--vehicle or as [suspension] vehicle of a circuit")
    version = data.get("format_version", 1)
    if isinstance(version, bool) or version not in FORMAT_VERSIONS:
        return Problem("format_version", f"format_version {version!r} is not supported by "
                       f"this hydronet (supports {', '.join(map(str, FORMAT_VERSIONS))}); "
                       "upgrade hydronet or convert the file")
    return None


NO_NETS = Problem("nets", "no [nets] section: join the ports of the hydraulic components into "
                  'nets, e.g. A = ["cyl_FL.top", "acc_A.port"]')


def relative_warnings(components: dict[str, Component]) -> list[Problem]:
    """Values plausible alone but not together: a precharge under 10 % of the working
    pressure (a likely unit slip).

    Parameters
    ----------
    components : dict
        Component name -> component (values may be arrays of designs).

    Returns
    -------
    list of Problem
    """
    import numpy as np

    out = []
    for name, comp in components.items():
        pre, work = comp.get("precharge"), comp.get("working_pressure")
        if pre is None or work is None:
            continue
        low = np.asarray(pre) < 0.1 * np.asarray(work)
        if np.any(low):
            p = float(np.broadcast_to(pre, low.shape)[low].flat[0])
            w = float(np.broadcast_to(work, low.shape)[low].flat[0])
            out.append(Problem(f"components.{name}.precharge", f"{p:g} Pa is {100 * p / w:.2g} % "
                               f"of the working pressure {w:g} Pa; gas accumulators are "
                               "precharged to about 30-90 % of it (a unit slip?)"))
    return out


class _Reader:
    """Collects problems while reading the tables of one circuit file."""

    def __init__(self, text: str):
        self.text = text
        self.problems: list[Problem] = []
        self.warnings: list[Problem] = []

    def add(self, key: str, message: str, line: int | None) -> None:
        self.problems.append(Problem(key, message, line))

    def relative_warnings(self, components: dict[str, Component]) -> None:
        """Warnings on values that are plausible alone but not together."""
        for w in relative_warnings(components):
            name, key = w.key.split(".")[1:3]
            self.warnings.append(Problem(w.key, w.message,
                                         find_line(self.text, f"components.{name}", key)))

    def unknown(self, key: str, table: str | None, name: str, choices) -> None:
        hint = closest(name, choices)
        self.add(key, "unknown key" + (f"; did you mean {hint!r}?" if hint else
                                       f"; expected one of {', '.join(choices)}"),
                 find_line(self.text, table, name) if table else None)

    def component(self, name: str, table: Any) -> Component | None:
        where = f"components.{name}"
        if not isinstance(table, dict):
            self.add(where, "must be a table ([components.NAME])", None)
            return None
        type_name = table.get("type")
        if not isinstance(type_name, str) or type_name not in REGISTRY:
            hint = closest(str(type_name), REGISTRY)
            self.add(f"{where}.type", (f"unknown component type {type_name!r}" if type_name
                                       else "missing type")
                     + (f"; did you mean {hint!r}?" if hint else
                        f"; use one of {', '.join(sorted(REGISTRY))}"),
                     find_line(self.text, where, "type") or find_line(self.text, where))
            return None
        cls = REGISTRY[type_name]
        values: dict[str, Any] = {}
        before = len(self.problems)
        for key, value in table.items():
            if key == "type":
                continue
            spec = cls.param(key)
            line = find_line(self.text, where, key)
            if spec is None:
                hint = closest(key, [p.name for p in cls.params])
                self.add(f"{where}.{key}", f"unknown field for a {type_name}"
                         + (f"; did you mean {hint!r}?" if hint else
                            f"; fields: {', '.join(p.name for p in cls.params)}"), line)
                continue
            checked, warning = _check_value(spec.kind, spec.limits or key, value)
            if isinstance(checked, _Bad):
                self.add(f"{where}.{key}", f"{checked} ({spec.doc}, {spec.unit or 'no unit'})",
                         line)
            else:
                values[key] = checked
                if warning:
                    self.warnings.append(Problem(f"{where}.{key}", warning, line))
        for spec in cls.params:
            if spec.required and spec.name not in table:
                self.add(f"{where}.{spec.name}", f"missing; add {spec.name} ({spec.doc}"
                         + (f", {spec.unit})" if spec.unit else ")"), find_line(self.text, where))
        comp = cls(name, values)
        if len(self.problems) == before:
            for key, message in comp.check():
                self.add(f"{where}.{key}", message, find_line(self.text, where, key))
        return comp if len(self.problems) == before else None

    def fluid(self, table: dict) -> Fluid:
        values = {}
        for key, value in table.items():
            if key not in FLUID_FIELDS:
                self.unknown(f"fluid.{key}", "fluid", key, tuple(FLUID_FIELDS))
                continue
            checked, warning = _check_value("number", key, value)
            if warning:
                self.warnings.append(Problem(f"fluid.{key}", warning,
                                             find_line(self.text, "fluid", key)))
            if isinstance(checked, _Bad):
                self.add(f"fluid.{key}", f"{checked} ({FLUID_FIELDS[key]})",
                         find_line(self.text, "fluid", key))
            else:
                values[key] = checked
        return Fluid(**values)

    def nets(self, table: dict, components: dict[str, Component]) -> dict[str, list[str]]:
        nets: dict[str, list[str]] = {}
        for net, ports in table.items():
            line = find_line(self.text, "nets", net)
            if not isinstance(ports, list) or not all(isinstance(p, str) for p in ports):
                self.add(f"nets.{net}", 'must be a list of "component.port" strings', line)
                continue
            good = []
            for port in ports:
                name, _, port_name = port.partition(".")
                comp = components.get(name)
                if comp is None:
                    if not any(p.key.startswith(f"components.{name}") for p in self.problems):
                        hint = closest(name, components)
                        self.add(f"nets.{net}", f"{port}: no component {name!r}"
                                 + (f"; did you mean {hint!r}?" if hint else
                                    "; define it under [components]"), line)
                elif port_name not in comp.ports:
                    hint = closest(port_name, comp.ports)
                    valid = ", ".join(comp.ports) or "none (it is mechanical)"
                    self.add(f"nets.{net}", f"{port}: a {comp.type_name} has no port "
                             f"{port_name!r}" + (f"; did you mean {name}.{hint}?" if hint else
                                                 f"; its ports: {valid}"), line)
                else:
                    good.append(port)
            nets[net] = good
        return nets

    def expect(self, table: dict) -> dict[str, Any]:
        out = {}
        for key, value in table.items():
            line = find_line(self.text, "expect", key)
            if key not in EXPECT_KEYS:
                self.unknown(f"expect.{key}", "expect", key, EXPECT_KEYS)
                continue
            if key == "decoupled" and isinstance(value, bool):
                out[key] = value
                continue
            if key == "coupled":
                pairs = [str(v).split("-") for v in value] if isinstance(value, list) else [[]]
                if any(len(p) != 2 or p[0] == p[1] or not set(p) <= set(MODES) for p in pairs):
                    self.add("expect.coupled", 'must be a list of mode pairs such as '
                             '["roll-warp"]', line)
                else:
                    out[key] = ["-".join(p) for p in pairs]
                continue
            if not isinstance(value, list) or (key == "decoupled" and not value) or any(
                    m not in MODES for m in value):
                self.add(f"expect.{key}", f"must be a list of modes from {', '.join(MODES)}"
                         + (" (or true/false)" if key == "decoupled" else ""), line)
                continue
            out[key] = list(value)
        return out


def _is_colour(value: Any) -> bool:
    return isinstance(value, str) and re.fullmatch(r"#[0-9a-fA-F]{6}", value) is not None


class _Bad(str):
    """A message saying why a value was rejected."""


def _check_value(kind: str, limits: str, value: Any) -> tuple[Any, str | None]:
    """``(value converted for kind, plausibility warning)``, or ``(_Bad message, None)``."""
    if kind == "number":
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            return _Bad(f"{value!r} must be a number"), None
        if isinstance(value, int) and abs(value) > 1e300:
            return _Bad(f"a {len(str(abs(value)))}-digit whole number is far too large"), None
        error, warning = check_number(float(value), limits)
        return (_Bad(error), None) if error else (float(value), warning)
    if kind == "numbers":
        if not isinstance(value, list) or not value or not all(
                isinstance(v, (int, float)) and not isinstance(v, bool)
                and not (isinstance(v, int) and abs(v) > 1e300) for v in value):
            return _Bad("must be a non-empty list of numbers (of sensible size)"), None
        error = check_table([float(v) for v in value], limits)
        return (_Bad(error), None) if error else ([float(v) for v in value], None)
    return _check_text(kind, value), None


def _check_text(kind: str, value: Any) -> Any:
    if kind == "corner":
        if value not in CORNERS:
            return _Bad(f"{value!r} is not a corner; use one of {', '.join(CORNERS)}")
        return value
    if kind == "corners":
        if (not isinstance(value, list) or not value or any(v not in CORNERS for v in value)
                or len(set(value)) != len(value)):
            return _Bad(f"{value!r} must be a list of distinct corners from {', '.join(CORNERS)}")
        return list(value)
    if not isinstance(value, str):
        return _Bad(f"{value!r} must be text")
    return value


__all__ = ["Circuit", "load_circuit", "parse_circuit", "HydronetError"]
