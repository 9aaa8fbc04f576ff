"""``modelDescription.xml`` of an exported model, FMI 2.0 or 3.0, co-simulation or model
exchange: the variables with their units, causality, variability and start values, and the
model structure (outputs and derivatives with what they depend on, the initial unknowns).

Stage: export; may import hydronet.design and the stages below.
"""
from __future__ import annotations

import re
from datetime import datetime, timezone
from xml.sax.saxutils import quoteattr

from hydronet.export.variables import Variable

BASE_UNITS: dict[str, dict[str, int]] = {
    "m": {"m": 1}, "m/s": {"m": 1, "s": -1}, "m^2": {"m": 2}, "m^3": {"m": 3},
    "m^3/s": {"m": 3, "s": -1}, "m^3/s^2": {"m": 3, "s": -2}, "s": {"s": 1},
    "N": {"kg": 1, "m": 1, "s": -2}, "Pa": {"kg": 1, "m": -1, "s": -2},
    "Pa/s": {"kg": 1, "m": -1, "s": -3}, "N/m": {"kg": 1, "s": -2},
    "N s/m": {"kg": 1, "s": -1}, "N m/rad": {"kg": 1, "m": 2, "s": -2, "rad": -1},
    "Pa s/m^3": {"kg": 1, "m": -4, "s": -1}, "Pa s^2/m^6": {"kg": 1, "m": -7},
    "kg/m^3": {"kg": 1, "m": -3}, "Pa s": {"kg": 1, "m": -1, "s": -1},
    "kg/m^4": {"kg": 1, "m": -4}, "m^3/Pa": {"kg": -1, "m": 4, "s": 2},
}
"""SI base-unit exponents of every unit an exported variable uses."""

IDENTIFIER = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*)*$")


def model_description(name: str, identifier: str, guid: str, description: str,
                      variables: list[Variable], fmi: int, kind: str, solver_note: str,
                      version: str) -> str:
    """The XML text.

    Parameters
    ----------
    name : str
        The model's name (the circuit's).
    identifier : str
        ``modelIdentifier``: the binary's file name (a C identifier).
    guid : str
        GUID (FMI 2) or instantiation token (FMI 3).
    description : str
        One line about the model.
    variables : list of Variable
        Numbered (:func:`hydronet.export.variables.number`).
    fmi : {2, 3}
        FMI version.
    kind : {"cs", "me"}
        Co-simulation or model exchange.
    solver_note : str
        What the co-simulation integrator is (in the description of a CS FMU).
    version : str
        hydronet's version (generationTool).

    Returns
    -------
    str
    """
    variables = [v for v in variables if (v.kind != "solver" or kind == "cs")
                 and (v.kind != "time" or fmi == 3)]   # ME: the master integrates
    units = sorted({v.unit for v in variables if v.unit})
    structured = all(IDENTIFIER.match(v.name) or v.kind == "derivative" for v in variables)
    stamp = datetime.now(timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    text = description + (f" {solver_note}" if kind == "cs" else "")
    head = (f'<?xml version="1.0" encoding="UTF-8"?>\n'
            f'<fmiModelDescription fmiVersion="{"2.0" if fmi == 2 else "3.0"}" '
            f'modelName={quoteattr(name)} '
            f'{"guid" if fmi == 2 else "instantiationToken"}={quoteattr(guid)} '
            f'description={quoteattr(text)} generationTool={quoteattr("hydronet " + version)} '
            f'generationDateAndTime="{stamp}" '
            f'variableNamingConvention="{"structured" if structured else "flat"}"'
            + (' numberOfEventIndicators="0"' if fmi == 2 else "") + ">")
    lines = [head]
    if kind == "cs":
        attrs = ('canHandleVariableCommunicationStepSize="true"' + (
            ' canInterpolateInputs="true" maxOutputDerivativeOrder="0"' if fmi == 2 else
            ' providesIntermediateUpdate="false" hasEventMode="false"'))
        lines.append(f'  <CoSimulation modelIdentifier="{identifier}" {attrs}/>')
    else:
        lines.append(f'  <ModelExchange modelIdentifier="{identifier}"'
                     + (' completedIntegratorStepNotNeeded="false"' if fmi == 2 else
                        ' needsCompletedIntegratorStep="true"') + "/>")
    lines.append("  <UnitDefinitions>")
    for u in units:
        exps = " ".join(f'{k}="{e}"' for k, e in BASE_UNITS.get(u, {}).items())
        lines.append(f"    <Unit name={quoteattr(u)}><BaseUnit {exps}/></Unit>" if exps else
                     f"    <Unit name={quoteattr(u)}/>")
    lines.append("  </UnitDefinitions>")
    lines.append("  <LogCategories>")
    lines.append('    <Category name="logStatusError" description="a call refused, bad input, '
                 'or a fault of the run (naming the net or accumulator and the time)"/>')
    lines.append("  </LogCategories>")
    lines.append('  <DefaultExperiment startTime="0" stopTime="10" tolerance="1e-06"'
                 + (' stepSize="0.001"' if kind == "cs" else "") + "/>")
    index = {v.name: k + 1 for k, v in enumerate(variables)}   # FMI 2: 1-based indices
    by_name = {v.name: v for v in variables}
    lines.append("  <ModelVariables>")
    for v in variables:
        lines.append(_variable(v, fmi, index, by_name))
    lines.append("  </ModelVariables>")
    lines.append("  <ModelStructure>")
    lines += _structure(variables, fmi, index, by_name)
    lines.append("  </ModelStructure>")
    lines.append("</fmiModelDescription>")
    return "\n".join(lines) + "\n"


def _attributes(v: Variable) -> tuple[str, str, str | None, bool]:
    """(causality, variability, initial, has start) of a variable."""
    if v.kind in ("parameter", "solver"):
        return "parameter", "fixed", "exact", True
    if v.kind == "time":
        return "independent", "continuous", None, False
    if v.kind == "input":
        return "input", "continuous", None, True
    if v.kind == "state":
        return ("output" if v.output else "local"), "continuous", "calculated", False
    if v.kind == "derivative":
        return "local", "continuous", "calculated", False
    return "output", "continuous", "calculated", False


def _variable(v: Variable, fmi: int, index: dict, by_name: dict) -> str:
    causality, variability, initial, has_start = _attributes(v)
    attrs = [f"name={quoteattr(v.name)}", f'valueReference="{v.vr}"',
             f"description={quoteattr(v.description)}", f'causality="{causality}"',
             f'variability="{variability}"']
    if initial:
        attrs.append(f'initial="{initial}"')
    inner = []
    if v.unit:
        inner.append(f"unit={quoteattr(v.unit)}")
    if v.minimum is not None:
        inner.append(f'min="{float(v.minimum)!r}" max="{float(v.maximum)!r}"')
    if has_start:
        inner.append(f'start="{v.start!r}"')
    if v.kind == "derivative":
        ref = index[v.state_of] if fmi == 2 else by_name[v.state_of].vr
        inner.append(f'derivative="{ref}"')
    if fmi == 2:
        return (f"    <ScalarVariable {' '.join(attrs)}>\n"
                f"      <Real {' '.join(inner)}/>\n    </ScalarVariable>")
    return f"    <Float64 {' '.join(attrs + inner)}/>"


def _structure(variables: list[Variable], fmi: int, index: dict, by_name: dict) -> list[str]:
    outputs = [v for v in variables if v.kind == "output" or (v.kind == "state" and v.output)]
    derivatives = [v for v in variables if v.kind == "derivative"]
    initial = [v for v in variables if _attributes(v)[2] == "calculated"]

    def ref(name):
        return index[name] if fmi == 2 else by_name[name].vr

    def deps(v):
        if v.depends is None:
            return ""
        return f' dependencies="{" ".join(str(ref(d)) for d in sorted(v.depends, key=ref))}"'

    if fmi == 2:  # an empty section is not allowed: leave it out
        lines = []
        for tag, group, extra in (("Outputs", outputs, True), ("Derivatives", derivatives, True),
                                  ("InitialUnknowns",
                                   sorted(initial, key=lambda v: index[v.name]), False)):
            if group:
                lines.append(f"    <{tag}>")
                lines += [f'      <Unknown index="{index[v.name]}"{deps(v) if extra else ""}/>'
                          for v in group]
                lines.append(f"    </{tag}>")
        return lines
    lines = [f'    <Output valueReference="{v.vr}"{deps(v)}/>' for v in outputs]
    lines += [f'    <ContinuousStateDerivative valueReference="{v.vr}"{deps(v)}/>'
              for v in derivatives]
    lines += [f'    <InitialUnknown valueReference="{v.vr}"/>' for v in initial]
    return lines
