"""resources/parameters.txt of an FMU: the roll plane's design as ``key = value`` lines,
keys the C++ struct paths (``vehicle.sprung_mass``, ``struts[left].head_area``), read by
cpp/fmi/parameter_file.cpp into the same ``Design`` that ``Config.to_design()`` fills.
The real-valued lines, in file order, are the FMU's parameters."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ..config import Config

_SIDES = ("left", "right")


@dataclass(frozen=True)
class Line:
    """One line of the file: the key, its text, and whether it is an FMU parameter."""
    key: str    #: -, the C++ struct path (``struts[left].head_area``)
    text: str   #: -, the value as written
    real: bool  #: -, a real-valued line: an FMU parameter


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
        damper = d.dampers[s]
        lines.append(Line(f"dampers[{side}].kind", damper.kind.name, False))
        lines += [_real(f"dampers[{side}].multistage.{k}", getattr(damper.multistage, k))
                  for k in _fields(damper.multistage)]
    lines += [_real(f"pipe.{k}", getattr(d.pipe, k)) for k in _fields(d.pipe)]
    c = d.compressible
    for k in _fields(c):
        value = getattr(c, k)
        if k == "gas_model":
            lines.append(Line("compressible.gas_model", ",".join(g.name for g in value), False))
        elif isinstance(value, bool):
            lines.append(Line(f"compressible.{k}", "true" if value else "false", False))
        elif isinstance(value, int):
            lines.append(Line(f"compressible.{k}", str(value), False))
        else:
            lines.append(_real(f"compressible.{k}", value))
    return lines


def render(lines: list[Line]) -> str:
    """The file's text."""
    head = "# hydrolink FMU parameters: key = value (cpp/fmi/parameter_file.hpp)\n"
    return head + "".join(f"{line.key} = {line.text}\n" for line in lines)
