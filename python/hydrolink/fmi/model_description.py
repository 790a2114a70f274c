"""modelDescription.xml of an FMU, FMI 2.0 or 3.0, co-simulation or model exchange, from
the variable list (variables.py)."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from .variables import Variable

TOOL = "hydrolink"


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
        attrs.update(variability="fixed", initial="exact")
    elif v.kind == "Integer":
        attrs["variability"] = "discrete"
    elif v.causality in ("input", "independent"):
        attrs["variability"] = "continuous"
    elif v.start is not None:
        attrs.update(variability="continuous", initial="exact")  # the states: a settable start
    else:
        attrs.update(variability="continuous", initial="calculated")
    return attrs


def _units_and_experiment(root: ET.Element, variables: list[Variable], kind: str, stop_time: float,
                          step: float) -> None:
    units = ET.SubElement(root, "UnitDefinitions")
    for u in _units(variables):
        ET.SubElement(units, "Unit", name=u)
    experiment = {"startTime": "0.0", "stopTime": _num(stop_time), "tolerance": "1e-08"}
    if kind == "co-simulation":
        experiment["stepSize"] = _num(step)
    ET.SubElement(root, "DefaultExperiment", experiment)


def _initial_unknown(v: Variable) -> bool:
    """Outputs, derivatives and the states without a start value (FMI: InitialUnknowns)."""
    return v.causality == "output" or v.derivative_of is not None or (v.causality == "local" and v.start is None)


def _text(root: ET.Element) -> bytes:
    ET.indent(root)
    return bytes(ET.tostring(root, encoding="UTF-8", xml_declaration=True))


def fmi2(variables: list[Variable], *, model_name: str, identifier: str, guid: str, kind: str,
         description: str, stop_time: float, step: float) -> bytes:
    """FMI 2.0: one <ScalarVariable> per variable (index = position + 1)."""
    root = ET.Element("fmiModelDescription", fmiVersion="2.0", modelName=model_name, guid=guid,
                      description=description, generationTool=TOOL, variableNamingConvention="flat",
                      numberOfEventIndicators="0")
    if kind == "co-simulation":
        ET.SubElement(root, "CoSimulation", modelIdentifier=identifier, canHandleVariableCommunicationStepSize="true",
                      canInterpolateInputs="true", maxOutputDerivativeOrder="0",
                      canBeInstantiatedOnlyOncePerProcess="false", canNotUseMemoryManagementFunctions="true")
    else:
        ET.SubElement(root, "ModelExchange", modelIdentifier=identifier, canBeInstantiatedOnlyOncePerProcess="false",
                      canNotUseMemoryManagementFunctions="true")
    _units_and_experiment(root, variables, kind, stop_time, step)
    mv = ET.SubElement(root, "ModelVariables")
    for v in variables:
        attrs = _attributes(v)
        sv = ET.SubElement(mv, "ScalarVariable", attrs)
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
            t["derivative"] = str(v.derivative_of + 1)
        ET.SubElement(sv, v.kind, t)
    ms = ET.SubElement(root, "ModelStructure")
    index = {v.vr: i + 1 for i, v in enumerate(variables)}
    outs = [v for v in variables if v.causality == "output"]
    ders = [v for v in variables if v.derivative_of is not None]
    if outs:
        el = ET.SubElement(ms, "Outputs")
        for v in outs:
            ET.SubElement(el, "Unknown", index=str(index[v.vr]))
    if ders:
        el = ET.SubElement(ms, "Derivatives")
        for v in ders:
            ET.SubElement(el, "Unknown", index=str(index[v.vr]))
    initial = [v for v in variables if _initial_unknown(v)]
    if initial:
        el = ET.SubElement(ms, "InitialUnknowns")
        for v in sorted(initial, key=lambda v: index[v.vr]):
            ET.SubElement(el, "Unknown", index=str(index[v.vr]))
    return _text(root)


def fmi3(variables: list[Variable], *, model_name: str, identifier: str, guid: str, kind: str,
         description: str, stop_time: float, step: float) -> bytes:
    """FMI 3.0: <Float64>/<Int32> variables; the structure by value reference."""
    root = ET.Element("fmiModelDescription", fmiVersion="3.0", modelName=model_name, instantiationToken=guid,
                      description=description, generationTool=TOOL, variableNamingConvention="flat")
    if kind == "co-simulation":
        ET.SubElement(root, "CoSimulation", modelIdentifier=identifier, canHandleVariableCommunicationStepSize="true",
                      canBeInstantiatedOnlyOncePerProcess="false", providesIntermediateUpdate="false",
                      canReturnEarlyAfterIntermediateUpdate="false", hasEventMode="false")
    else:
        ET.SubElement(root, "ModelExchange", modelIdentifier=identifier, canBeInstantiatedOnlyOncePerProcess="false")
    _units_and_experiment(root, variables, kind, stop_time, step)
    mv = ET.SubElement(root, "ModelVariables")
    for v in variables:
        attrs = _attributes(v)
        if v.unit:
            attrs["unit"] = v.unit
        if v.start is not None:
            attrs["start"] = _num(v.start)
        if v.minimum is not None and v.kind == "Real":
            attrs["min"] = _num(v.minimum)
        if v.maximum is not None and v.kind == "Real":
            attrs["max"] = _num(v.maximum)
        if v.derivative_of is not None:
            attrs["derivative"] = str(variables[v.derivative_of].vr)
        ET.SubElement(mv, "Float64" if v.kind == "Real" else "Int32", attrs)
    ms = ET.SubElement(root, "ModelStructure")
    for v in variables:
        if v.causality == "output":
            ET.SubElement(ms, "Output", valueReference=str(v.vr))
    for v in variables:
        if v.derivative_of is not None:
            ET.SubElement(ms, "ContinuousStateDerivative", valueReference=str(v.vr))
    for v in variables:
        if _initial_unknown(v):
            ET.SubElement(ms, "InitialUnknown", valueReference=str(v.vr))
    return _text(root)
