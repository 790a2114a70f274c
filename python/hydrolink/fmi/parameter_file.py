"""resources/parameters.txt of an FMU: the roll plane's or the full vehicle's design as
``key = value`` lines, keys the C++ struct paths (``vehicle.sprung_mass``,
``struts[left].head_area``; ``vehicle.axles[front].tyre_stiffness[left]``,
``vehicle.struts[RL].head_area``, ``circuits[0].nodes[1].link.pipe.length``), read by
cpp/fmi/parameter_file.cpp into the same ``Design`` / ``FullDesign`` that
``Config.to_design()`` / ``FullVehicle.to_design()`` fill. The real-valued lines, in file
order, are the FMU's parameters; the ``tunable`` line lists those that may change during a
run (:data:`TUNABLE`)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ..config import Config
    from ..full_vehicle import FullVehicle

_SIDES = ("left", "right")
#: The fields (by their last name) an FMU may change during a run: the dissipative ones and
#: the end stops', which leave the static equilibrium and so the state's meaning as they
#: are (the FMU checks the rest state and refuses a change that moves it). Not tunable: the
#: masses, the springs and the gas charges (they move the equilibrium the state is about),
#: the geometry, the fluid's stiffness and volumes (they change the hydraulic rest state).
TUNABLE = ("orifice_area", "tyre_damping", "stop_stiffness", "stop_cubic_stiffness", "stop_damping",
           "crack_pressure", "open_pressure", "rebound_crack_pressure", "rebound_open_pressure", "stage1_area",
           "open_area", "tuning", "smoothing", "discharge_coefficient")


@dataclass(frozen=True)
class Line:
    """One line of the file: the key, its text, and whether it is an FMU parameter."""
    key: str    #: -, the C++ struct path (``struts[left].head_area``)
    text: str   #: -, the value as written
    real: bool  #: -, a real-valued line: an FMU parameter

    @property
    def tunable(self) -> bool:
        """A real-valued line of a :data:`TUNABLE` field."""
        return self.real and self.key.rsplit(".", 1)[-1].split("[")[0] in TUNABLE


def _real(key: str, value: float) -> Line:
    return Line(key, repr(float(value)), True)


def _fields(obj: object) -> list[str]:
    """The bound struct's fields (pybind11 properties), in name order."""
    return sorted(n for n in dir(obj) if not n.startswith("_") and not callable(getattr(obj, n)))


def design_lines(cfg: Config, fidelity: str, guid: str) -> list[Line]:
    """Every line of the file for ``cfg`` at ``fidelity``, the FMU identified by ``guid``."""
    d = cfg.to_design()
    lines = [Line("model", "roll-plane", False), Line("fidelity", fidelity, False), Line("guid", guid, False),
             Line("name", d.name or "unnamed", False), Line("layout", d.layout, False)]
    v = d.vehicle
    for k in _fields(v):
        value = getattr(v, k)
        if isinstance(value, bool):
            lines.append(Line(f"vehicle.{k}", "true" if value else "false", False))
        elif isinstance(value, int):
            lines.append(Line(f"vehicle.{k}", str(value), False))
        elif isinstance(value, (list, tuple)):
            lines += [_real(f"vehicle.{k}[{side}]", value[s]) for s, side in enumerate(_SIDES)]
        else:
            lines.append(_real(f"vehicle.{k}", value))
    lines += [_real(f"fluid.{k}", getattr(d.fluid, k)) for k in _fields(d.fluid)]
    for s, side in enumerate(_SIDES):
        lines += [_real(f"struts[{side}].{k}", getattr(d.struts[s], k)) for k in _fields(d.struts[s])]
        lines += _damper_lines(f"dampers[{side}].", d.dampers[s])
    lines += [_real(f"pipe.{k}", getattr(d.pipe, k)) for k in _fields(d.pipe)]
    lines += _compressible_lines("compressible.", d.compressible)
    return lines


def _scalar(key: str, value: object) -> Line:
    """A bool, int, enum (by its name) or real field."""
    if isinstance(value, bool):
        return Line(key, "true" if value else "false", False)
    if isinstance(value, int):
        return Line(key, str(value), False)
    if hasattr(value, "name") and not isinstance(value, float):  # a bound enum
        return Line(key, str(getattr(value, "name")), False)
    return _real(key, float(value))  # type: ignore[arg-type]  # a bound struct's float


def _struct_lines(prefix: str, obj: object) -> list[Line]:
    """A bound struct of scalars and per-side pairs (``[left]``, ``[right]``)."""
    lines = []
    for k in _fields(obj):
        value = getattr(obj, k)
        if isinstance(value, (list, tuple)):
            lines += [_real(f"{prefix}{k}[{side}]", value[s]) for s, side in enumerate(_SIDES)]
        else:
            lines.append(_scalar(prefix + k, value))
    return lines


def _compressible_lines(prefix: str, c: object) -> list[Line]:
    lines = []
    for k in _fields(c):
        value = getattr(c, k)
        if k == "gas_model":
            lines.append(Line(f"{prefix}gas_model", ",".join(g.name for g in value), False))
        else:
            lines.append(_scalar(prefix + k, value))
    return lines


def _damper_lines(prefix: str, damper: object) -> list[Line]:
    kind = getattr(damper, "kind")
    table = getattr(damper, "table")
    return [Line(f"{prefix}kind", kind.name, False)] + [
        _real(f"{prefix}multistage.{k}", getattr(getattr(damper, "multistage"), k))
        for k in _fields(getattr(damper, "multistage"))] + [
        # a measured curve is data, not parameters: one line of comma-separated samples each
        Line(f"{prefix}table.{k}", ",".join(repr(float(x)) for x in getattr(table, k)), False)
        for k in ("velocity", "force")]


def full_design_lines(vehicle: FullVehicle, fidelity: str, guid: str) -> list[Line]:
    """Every line of the file for the full vehicle ``vehicle`` (its ``FullDesign``): the
    body, the axles' names, per axle, per station (FL, FR, RL, RR on two axles) struts and dampers, and the netlist of
    layout "custom" (``circuits.size`` and each circuit's ``nodes.size`` first)."""
    d = vehicle.to_design()
    lines = [Line("model", "full-vehicle", False), Line("fidelity", fidelity, False), Line("guid", guid, False),
             Line("name", d.name or "unnamed", False), Line("layout", d.layout, False)]
    v = d.vehicle
    axles, stations = list(v.axle_names), vehicle.stations
    lines.append(Line("vehicle.axle_names", ",".join(axles), False))  # read first: it names the keys below
    for k in _fields(v):
        value = getattr(v, k)
        if k == "axle_names":
            continue
        if k == "axle_distance":
            lines += [_real(f"vehicle.axle_distance[{axle}]", x) for axle, x in zip(axles[1:-1], value)]
        elif k == "axles":
            for axle, ax in zip(axles, value):
                lines += _struct_lines(f"vehicle.axles[{axle}].", ax)
        elif k == "struts":
            for station, st in zip(stations, value):
                lines += _struct_lines(f"vehicle.struts[{station}].", st)
        elif k == "fluid":
            lines += _struct_lines("vehicle.fluid.", value)
        elif k == "compressible":
            lines += _compressible_lines("vehicle.compressible.", value)
        else:
            lines.append(_scalar(f"vehicle.{k}", value))
    lines += _struct_lines("pipe.", d.pipe)
    for station, damper in zip(stations, d.dampers):
        lines += _damper_lines(f"dampers[{station}].", damper)
    lines.append(Line("circuits.size", str(len(d.circuits)), False))
    for i, c in enumerate(d.circuits):
        pre = f"circuits[{i}]."
        lines += [_real(pre + "gas_volume", c.gas_volume), _real(pre + "gas_pressure", c.gas_pressure),
                  Line(pre + "nodes.size", str(len(c.nodes)), False)]
        for j, n in enumerate(c.nodes):
            np_ = f"{pre}nodes[{j}]."
            lines += [Line(np_ + "chamber.strut", str(n.chamber.strut), False), _scalar(np_ + "chamber.kind", n.chamber.kind),
                      Line(np_ + "parent", str(n.parent), False), _scalar(np_ + "link.kind", n.link.kind),
                      Line(np_ + "link.damper", str(n.link.damper), False)]
            lines += _struct_lines(np_ + "link.pipe.", n.link.pipe)
    return lines


def render(lines: list[Line]) -> str:
    """The file's text."""
    head = "# hydrolink FMU parameters: key = value (cpp/fmi/parameter_file.hpp)\n"
    tunable = Line("tunable", ",".join(line.key for line in lines if line.tunable), False)
    return head + "".join(f"{line.key} = {line.text}\n" for line in [*lines, tunable])
