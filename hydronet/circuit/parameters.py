"""Parameter overrides and batches of designs.

An override names a component parameter, ``acc_A.volume=2e-4``, or a vehicle field,
``vehicle.sprung_mass=1500``. A batch gives arrays instead of numbers: every analysis built
on :class:`~hydronet.statics.model.SuspensionModel` then evaluates all designs at once (numpy
broadcasting, batched linear algebra), with no Python loop over designs.

Stage: circuit; may import the foundation modules.
"""
from __future__ import annotations

import dataclasses
from collections.abc import Mapping

import numpy as np

from hydronet.circuit.components import REGISTRY
from hydronet.circuit.loader import Circuit
from hydronet.circuit.network import Network
from hydronet.circuit.ranges import check_number
from hydronet.circuit.vehicle import VEHICLE_LIMITS
from hydronet.errors import CircuitFileError, Problem
from hydronet.textutil import closest

MAX_DESIGNS = 10_000_000
"""The most designs one batch may hold."""


def parse_override(text: str) -> tuple[str, float]:
    """Parse a ``--set`` override.

    Parameters
    ----------
    text : str
        ``"component.parameter=value"`` in SI units, e.g. ``"acc_A.volume=2e-4"``.

    Returns
    -------
    (str, float)
        ``("acc_A.volume", 2e-4)``.

    Raises
    ------
    ValueError
        With the expected form, for text that is not ``name.param=number``.
    """
    key, sep, value = text.partition("=")
    try:
        if not sep or "." not in key:
            raise ValueError
        return key.strip(), float(value)
    except ValueError:
        raise ValueError(f"override {text!r} must look like component.parameter=number, "
                         "for example acc_A.volume=2e-4") from None


def with_parameters(circuit: Circuit, values: Mapping[str, float | np.ndarray]) -> Circuit:
    """A copy of a circuit with some parameters replaced.

    Parameters
    ----------
    circuit : Circuit
        The circuit to copy.
    values : mapping
        ``"component.parameter"`` (or ``"vehicle.field"``, ``"fluid.property"``) -> value in
        SI units: a number, or for a component parameter an array of designs (a batch; all
        arrays broadcast together).

    Returns
    -------
    Circuit
        The new circuit, validated like a file.

    Raises
    ------
    CircuitFileError
        For an unknown component or parameter (closest name suggested), a value out of its
        range, or parameters that fail the component's own checks for some design.
    """
    problems: list[Problem] = []
    warned: list[Problem] = []
    comps = {name: type(c)(name, dict(c.values)) for name, c in circuit.components.items()}
    scalars: dict[str, dict] = {"vehicle": {}, "fluid": {}}
    shapes = []
    for key, value in values.items():
        name, _, param = key.partition(".")
        arr = np.asarray(value, float)
        if arr.ndim:
            shapes.append(arr.shape)
        value = arr if arr.ndim else float(arr)
        if arr.size > MAX_DESIGNS:
            problems.append(Problem(key, f"{arr.size} designs; at most {MAX_DESIGNS:,} in one "
                                    "batch (sweep larger spaces in chunks)"))
            continue
        if name in ("vehicle", "fluid"):  # tables of single numbers: their ranges by field
            from hydronet.circuit.fluid import FLUID_FIELDS
            limits = VEHICLE_LIMITS if name == "vehicle" else {f: f for f in FLUID_FIELDS}
            what = "vehicle field" if name == "vehicle" else "fluid property"
            if param not in limits:
                hint = closest(param, limits)
                problems.append(Problem(key, f"unknown {what}"
                                        + (f"; did you mean {name}.{hint}?" if hint else "")))
            elif arr.ndim:
                problems.append(Problem(key, f"{what} values take one number, not an array"))
            else:
                error, warning = check_number(value, limits[param])
                if error:
                    problems.append(Problem(key, error))
                else:
                    scalars[name][param] = value
                    if warning:
                        warned.append(Problem(key, warning))
            continue
        comp = comps.get(name)
        if comp is None:
            hint = closest(name, comps)
            problems.append(Problem(key, f"no component {name!r}"
                                    + (f"; did you mean {hint!r}?" if hint else "")))
            continue
        spec = REGISTRY[comp.type_name].param(param)
        if spec is None or spec.kind != "number":
            hint = closest(param, [p.name for p in comp.params if p.kind == "number"])
            problems.append(Problem(key, f"a {comp.type_name} has no numeric parameter "
                                    f"{param!r}" + (f"; did you mean {name}.{hint}?" if hint
                                                     else "")))
            continue
        error, warning = check_number(value, spec.limits)
        if error:
            problems.append(Problem(key, f"{error} ({spec.doc})"))
            continue
        if warning:
            warned.append(Problem(key, warning))
        comp.values[param] = value
    try:
        np.broadcast_shapes(*shapes)
    except ValueError:
        problems.append(Problem("parameters", f"array shapes {shapes} do not broadcast"))
    for comp in comps.values():
        for key, message in comp.check():
            problems.append(Problem(f"{comp.name}.{key}", message))
    if scalars["vehicle"] and not problems:   # the geometry as a whole, as for a vehicle file
        from hydronet.circuit.vehicle import override_problems
        problems += override_problems(circuit.vehicle, scalars["vehicle"])
    if problems:
        raise CircuitFileError(circuit.path, problems)
    from hydronet.circuit.loader import relative_warnings
    changed = {name: comp for name, comp in comps.items()
               if any(k.partition(".")[0] == name for k in values)}
    warned += relative_warnings(changed)
    network = Network(comps, circuit.network.nets,
                      dataclasses.replace(circuit.network.fluid, **scalars["fluid"]))
    problems += [Problem(key, message) for key, message in network.fluid_problems()]
    if problems:
        raise CircuitFileError(circuit.path, problems)
    vehicle = dataclasses.replace(circuit.vehicle, **scalars["vehicle"])
    return dataclasses.replace(circuit, network=network, vehicle=vehicle,
                               warnings=circuit.warnings + tuple(warned))


def with_pipe_model(circuit: Circuit, model: str) -> Circuit:
    """A copy of a circuit with every pipe in one model.

    Parameters
    ----------
    circuit : Circuit
    model : str
        ``lumped``, ``segments`` (their count from each pipe's ``max_frequency``) or
        ``distributed``.

    Returns
    -------
    Circuit
        Validated like a file (the model's needs of ``[fluid]`` included).

    Raises
    ------
    CircuitFileError
        For an unknown model, or a fluid the model cannot use.
    """
    from hydronet.circuit.components.pipe import MODELS

    if model not in MODELS:
        raise CircuitFileError(circuit.path, [Problem(
            "pipes", f"unknown pipe model {model!r}; use one of {', '.join(MODELS)}")])
    comps = {}
    for name, c in circuit.components.items():
        values = dict(c.values)
        if c.type_name == "pipe":
            values["model"] = model
            if model != "segments":
                values.pop("segments", None)
        comps[name] = type(c)(name, values)
    network = Network(comps, circuit.network.nets, circuit.network.fluid)
    problems = [Problem(key, message) for key, message in network.fluid_problems()]
    if problems:
        raise CircuitFileError(circuit.path, problems)
    return dataclasses.replace(circuit, network=network)


def batch_size(circuit: Circuit) -> int:
    """Number of designs a circuit holds: 1, or the length of its parameter arrays.

    Parameters
    ----------
    circuit : Circuit

    Returns
    -------
    int
        Dimensionless count.

    Raises
    ------
    ValueError
        For parameter arrays of more than one axis.
    """
    shape = np.broadcast_shapes(*[np.shape(v) for c in circuit.components.values()
                                  for k, v in c.values.items() if _is_batch(c, k)])
    if len(shape) > 1:
        raise ValueError(f"designs of shape {shape}: give one axis of designs")
    return shape[0] if shape else 1


def design(circuit: Circuit, i: int) -> Circuit:
    """Design ``i`` of a batch, as a circuit of one design.

    Parameters
    ----------
    circuit : Circuit
        A batch (parameter arrays of one axis) or one design.
    i : int
        Index of the design (dimensionless).

    Returns
    -------
    Circuit
    """
    return next(designs(circuit, start=i, stop=i + 1))


def designs(circuit: Circuit, start: int = 0, stop: int | None = None):
    """The designs ``start`` to ``stop`` of a batch one after another, as :func:`design`
    gives each: the batch's arrays are found once, and the components without one are shared.

    Parameters
    ----------
    circuit : Circuit
        A batch or one design.
    start, stop : int
        The designs' range (dimensionless; ``stop`` default the batch's size).

    Yields
    ------
    Circuit
    """
    n = batch_size(circuit)
    stop = n if stop is None else stop
    varying = {name: [k for k in c.values if _is_batch(c, k)]
               for name, c in circuit.components.items()}
    arrays = {name: {k: np.broadcast_to(c.values[k], (n,)) for k in varying[name]}
              for name, c in circuit.components.items()}
    # the nets that form each fluid volume depend on the topology alone: the batch's
    groups = [list(v.nets) for v in circuit.network.volumes]
    for i in range(start, stop):
        comps = {}
        for name, c in circuit.components.items():
            if not varying[name]:   # the same part in every design
                comps[name] = c
                continue
            values = dict(c.values)
            for k, a in arrays[name].items():
                values[k] = a[i].item()
            comps[name] = type(c)(name, values)
        network = Network(comps, circuit.network.nets, circuit.network.fluid)
        network.__dict__["_groups"] = groups
        yield dataclasses.replace(circuit, network=network)


def _is_batch(comp, key: str) -> bool:
    """True when a numeric parameter holds an array of designs (not a table's points)."""
    spec = REGISTRY[comp.type_name].param(key)
    return spec is not None and spec.kind == "number" and np.ndim(comp.values[key]) > 0


def grid(**axes: np.ndarray) -> dict[str, np.ndarray]:
    """Full factorial grid of parameter axes, flattened.

    Parameters
    ----------
    **axes : ndarray
        ``"component.parameter"`` -> values of that axis (SI units).

    Returns
    -------
    dict
        Name -> array of length ``prod(len(axis))``, for :func:`with_parameters`.
    """
    mesh = np.meshgrid(*[np.asarray(a, float) for a in axes.values()], indexing="ij")
    return {k: m.ravel() for k, m in zip(axes, mesh)}
