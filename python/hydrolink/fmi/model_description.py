"""modelDescription.xml of an FMU, FMI 2.0 or 3.0, co-simulation or model exchange, from
the variable list (variables.py): one writer, the version's differences named where they
occur (element names, where the type's attributes go, how the structure refers to a
variable: by index in 2.0, by value reference in 3.0)."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from .variables import Variable

TOOL = "hydrolink"
_TYPE3 = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean"}


def _num(x: float) -> str:
    return repr(float(x))


def _units(variables: list[Variable]) -> list[str]:
    return sorted({v.unit for v in variables if v.unit})


def _attributes(v: Variable) -> dict[str, str]:
    """name, valueReference, causality, variability, initial: the same in both versions."""
    attrs = {"name": v.name, "valueReference": str(v.vr), "causality": v.causality}
    if v.description:
        attrs["description"] = v.description
    if v.causality == "parameter":
        attrs.update(variability="tunable" if v.tunable else "fixed", initial="exact")
    elif v.kind in ("Integer", "Boolean"):
        attrs["variability"] = "discrete"
    elif v.causality in ("input", "independent"):
        attrs["variability"] = "continuous"
    elif v.start is not None:
        attrs.update(variability="continuous", initial="exact")  # the states: a settable start
    else:
        attrs.update(variability="continuous", initial="calculated")
    return attrs


def _type_attributes(v: Variable, ref: dict[int, str]) -> dict[str, str]:
    """unit, start, min, max, derivative (``ref``: how the version names the state)."""
    t: dict[str, str] = {}
    if v.unit:
        t["unit"] = v.unit
    if v.start is not None:
        t["start"] = _num(v.start)
    if v.minimum is not None and v.kind == "Real":
        t["min"] = _num(v.minimum)
    if v.maximum is not None and v.kind == "Real":
        t["max"] = _num(v.maximum)
    if v.derivative_of is not None:
        t["derivative"] = ref[v.derivative_of]
    return t


def _initial_unknown(v: Variable) -> bool:
    """Outputs, derivatives and the states without a start value (FMI: InitialUnknowns)."""
    return v.causality == "output" or v.derivative_of is not None or (v.causality == "local" and v.start is None
                                                                       and not v.event_indicator)


def write(version: str, variables: list[Variable], *, model_name: str, identifier: str, guid: str, kind: str,
          description: str, stop_time: float, step: float, directional_derivatives: bool = False) -> bytes:
    """The modelDescription.xml of FMI ``version`` ("2.0" or "3.0"). Model exchange declares
    the event indicators, co-simulation and model exchange the FMU state; model exchange
    the directional derivatives where ``directional_derivatives``."""
    v3 = version == "3.0"
    n_events = sum(v.event_indicator for v in variables)
    root = ET.Element("fmiModelDescription", {"fmiVersion": version, "modelName": model_name,
                                              "instantiationToken" if v3 else "guid": guid,
                                              "description": description, "generationTool": TOOL,
                                              "variableNamingConvention": "flat"})
    if not v3:
        root.set("numberOfEventIndicators", str(n_events))
    state = "FMUState" if v3 else "FMUstate"
    common = {"modelIdentifier": identifier, "canBeInstantiatedOnlyOncePerProcess": "false",
              f"canGetAndSet{state}": "true", f"canSerialize{state}": "true"}
    if not v3:
        common["canNotUseMemoryManagementFunctions"] = "true"
    if kind == "co-simulation":
        cs = {**common, "canHandleVariableCommunicationStepSize": "true"}
        cs.update({"providesIntermediateUpdate": "false", "canReturnEarlyAfterIntermediateUpdate": "false",
                   "hasEventMode": "false"} if v3 else {"canInterpolateInputs": "true", "maxOutputDerivativeOrder": "0"})
        ET.SubElement(root, "CoSimulation", cs)
    else:
        me = dict(common)
        if directional_derivatives:
            me["providesDirectionalDerivatives" if v3 else "providesDirectionalDerivative"] = "true"
        ET.SubElement(root, "ModelExchange", me)
    units = ET.SubElement(root, "UnitDefinitions")
    for u in _units(variables):
        ET.SubElement(units, "Unit", name=u)
    experiment = {"startTime": "0.0", "stopTime": _num(stop_time), "tolerance": "1e-08"}
    if kind == "co-simulation":
        experiment["stepSize"] = _num(step)
    ET.SubElement(root, "DefaultExperiment", experiment)
    # FMI 2.0 names a variable in the structure by its index (position + 1), 3.0 by its value reference.
    ref = {i: str(v.vr) if v3 else str(i + 1) for i, v in enumerate(variables)}
    mv = ET.SubElement(root, "ModelVariables")
    for v in variables:
        attrs, types = _attributes(v), _type_attributes(v, ref)
        if v3:
            ET.SubElement(mv, _TYPE3[v.kind], {**attrs, **types})
        else:
            ET.SubElement(ET.SubElement(mv, "ScalarVariable", attrs), v.kind, types)
    ms = ET.SubElement(root, "ModelStructure")
    positions = range(len(variables))
    groups = [("Outputs", "Output", [i for i in positions if variables[i].causality == "output"]),
              ("Derivatives", "ContinuousStateDerivative",
               [i for i in positions if variables[i].derivative_of is not None]),
              ("InitialUnknowns", "InitialUnknown", [i for i in positions if _initial_unknown(variables[i])])]
    if v3:
        groups.append(("", "EventIndicator", [i for i in positions if variables[i].event_indicator]))
    for group, element, members in groups:
        if not members:
            continue
        parent = ms if v3 else ET.SubElement(ms, group)
        for i in members:
            attrs = {"valueReference" if v3 else "index": ref[i]}
            deps = variables[i].depends_on
            if deps is not None and group == "Derivatives":
                attrs.update(dependencies=" ".join(ref[j] for j in deps),
                             dependenciesKind=" ".join("constant" for _ in deps))
            ET.SubElement(parent, element if v3 else "Unknown", attrs)
    ET.indent(root)
    return bytes(ET.tostring(root, encoding="UTF-8", xml_declaration=True))
