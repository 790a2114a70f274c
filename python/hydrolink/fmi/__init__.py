"""FMI 2.0 and 3.0 FMUs of the roll-plane model and the full vehicle: :func:`export_fmu` (docs/fmi.md).

The FMU's binary is the package's ``libhydrolink_fmu.so`` (cpp/fmi/, built with the
package: SUNDIALS linked in, only the fmi2*/fmi3* symbols exported); this module writes
the modelDescription.xml, the parameter file and the zip around it."""

from __future__ import annotations

import os
import uuid
import zipfile
from pathlib import Path
from typing import Union

from ..compressible import FIDELITIES, fidelity_code
from ..config import Config
from ..full_vehicle import FullVehicle
from . import model_description
from .parameter_file import Line, design_lines, full_design_lines, render
from .variables import (COORDINATES, STATIONS, Variable, event_indicators, full_coordinates,
                        independent, inputs, outputs, parameters, states)

FMI_VERSIONS = ("2.0", "3.0")
KINDS = ("co-simulation", "model-exchange")
MODEL_IDENTIFIER = "hydrolink_roll_plane"
#: The full vehicle's FMUs: the same library under its own name.
FULL_MODEL_IDENTIFIER = "hydrolink_full_vehicle"
_PLATFORM = {"2.0": "linux64", "3.0": "x86_64-linux"}


def library_path() -> Path:
    """The FMU library built with the package (HYDROLINK_FMU_LIBRARY overrides it)."""
    env = os.environ.get("HYDROLINK_FMU_LIBRARY")
    path = Path(env) if env else Path(__file__).with_name("libhydrolink_fmu.so")
    if not path.is_file():
        raise FileNotFoundError(f"the FMU library {path} is missing: build the package (pip install .) or set "
                                "HYDROLINK_FMU_LIBRARY to a libhydrolink_fmu.so built with -DHYDROLINK_FMU=ON")
    return path


def model_variables(model: Config | FullVehicle, fidelity: str, kind: str, lines: list[Line]) -> list[Variable]:
    """Inputs, outputs, parameters and (model exchange) the states, their derivatives and the
    event indicators. der(q_i) = qd_i: its one dependency; the other derivatives depend on
    every state and input."""
    coordinates: tuple[tuple[str, str], ...]
    stations: tuple[str, ...]
    if isinstance(model, FullVehicle):
        coordinates, stations = full_coordinates(model.coordinates), model.stations
        io = independent() + inputs(stations) + outputs(coordinates, stations)
    else:
        coordinates, stations, io = COORDINATES, STATIONS, independent() + inputs() + outputs()
    out = io + parameters(lines)
    if kind == "model-exchange":
        nq = len(coordinates)
        ys = states(model.model.state_size(fidelity_code(fidelity)), 2 * nq)
        first = len(out)
        out += ys
        out += [Variable(f"der({y.name})", y.vr + 1000, "local", description=f"d{y.name}/dt",
                         derivative_of=first + i, depends_on=(first + nq + i,) if i < nq else None)
                for i, y in enumerate(ys)]
        out += event_indicators(stations)
    return out


def _levelling(model: Config | FullVehicle) -> bool:
    """Self-levelling: the core has no analytic Jacobian (no directional derivatives)."""
    return float(getattr(model, "levelling_time_constant", 0.0) or 0.0) > 0.0


def export_fmu(model: Config | FullVehicle, path: Union[str, "os.PathLike[str]"], fmi_version: str = "3.0",
               kind: str = "co-simulation", fidelity: str = "incompressible", stop_time: float = 5.0,
               step_size: float = 1e-3) -> Path:
    """Write an FMU of ``model`` (a :class:`hydrolink.Config`, the roll plane, or a
    :class:`hydrolink.FullVehicle`) to ``path`` and return the path. fmi_version: "3.0" or "2.0"; kind: "co-simulation" or
    "model-exchange"; fidelity: "incompressible" or "compressible"; stop_time, step_size:
    the DefaultExperiment. Written atomically: an error leaves no file. Raises ValueError
    for a bad argument (naming it)."""
    if not isinstance(model, (Config, FullVehicle)):
        raise ValueError(f"model: expected a hydrolink.Config (the roll plane) or hydrolink.FullVehicle, "
                         f"got {type(model).__name__}")
    if fmi_version not in FMI_VERSIONS:
        raise ValueError(f"fmi_version: expected one of {FMI_VERSIONS}, got {fmi_version!r}")
    if kind not in KINDS:
        raise ValueError(f"kind: expected one of {KINDS}, got {kind!r}")
    if fidelity not in FIDELITIES:
        raise ValueError(f"fidelity: expected one of {tuple(FIDELITIES)}, got {fidelity!r}")
    for name, value in (("stop_time", stop_time), ("step_size", step_size)):
        if not (isinstance(value, (int, float)) and 0 < value < float("inf")):
            raise ValueError(f"{name}: expected a finite number > 0, got {value!r}")
    from ..output.atomic import atomic_path  # imported when used: `import hydrolink` stays light

    library = library_path()
    def lines_of(guid: str) -> list[Line]:
        if isinstance(model, FullVehicle):
            return full_design_lines(model, fidelity, guid)
        return design_lines(model, fidelity, guid)

    if isinstance(model, FullVehicle):
        identifier, title, what = FULL_MODEL_IDENTIFIER, model.label, "full vehicle"
    else:
        identifier, title, what = MODEL_IDENTIFIER, model.name or "roll plane", "roll-plane model"
    probe = render(lines_of(""))
    guid = "{" + str(uuid.uuid5(uuid.NAMESPACE_URL, f"hydrolink:{fmi_version}:{kind}:{probe}")) + "}"
    lines = lines_of(guid)
    variables = model_variables(model, fidelity, kind, lines)
    xml = model_description.write(fmi_version, variables, model_name=f"hydrolink {title}", identifier=identifier,
                                  guid=guid, kind=kind, description=f"hydrolink {what}, {fidelity}, {title}",
                                  stop_time=float(stop_time), step=float(step_size),
                                  directional_derivatives=kind == "model-exchange" and not _levelling(model))
    target = Path(path)
    with atomic_path(target) as tmp:
        with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
            z.writestr("modelDescription.xml", xml)
            z.write(library, f"binaries/{_PLATFORM[fmi_version]}/{identifier}.so")
            z.writestr("resources/parameters.txt", render(lines))
    return target


__all__ = ["FMI_VERSIONS", "FULL_MODEL_IDENTIFIER", "KINDS", "MODEL_IDENTIFIER", "export_fmu", "library_path"]
