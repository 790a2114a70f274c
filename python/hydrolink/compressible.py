"""Parameters of the compressible hydraulic model (``hl.simulate(..., fidelity="compressible")``).

The thesis' model (the default fidelity) treats the oil as incompressible; this second
level gives every chamber and inner pipe node a pressure state with an effective bulk
modulus, each accumulator a gas-volume state (and optionally a temperature), each pipe
segment a flow state with inertance and laminar-to-turbulent friction, and each
pressure-control valve optional opening dynamics. Set them per configuration:
``cfg.replace(compressible=hl.CompressibleHydraulics(bulk_modulus=1.2e9, pipe_segments=4))``.
Defaults and equations: docs/model.md, "Compressible hydraulics".
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Tuple, Union

from . import _core
from ._field_docs import document_fields

GAS_MODELS = {"polytropic": _core.GasModel.polytropic, "thermal": _core.GasModel.thermal}
FIDELITIES = {"incompressible": _core.Fidelity.incompressible, "compressible": _core.Fidelity.compressible}


@document_fields
@dataclass(frozen=True)
class CompressibleHydraulics:
    """The compressible fidelity's parameters, one configuration's (``Config.compressible``):
    the oil's effective bulk modulus (with air and wall compliance), the chambers' columns and
    dead volumes, the orifice law's laminar blend, the valves' lag, the pipes' segments,
    inertance and friction, and the gas model of the accumulators. Every number is validated
    finite (``ValueError`` naming ``compressible.<field>``); the C++ core checks the ranges.
    Equations: docs/model.md, "Compressible hydraulics". The fields mirror the C++
    ``CompressibleParams`` one to one."""

    bulk_modulus: float = 1.5e9  #: Pa, of the oil
    wall_bulk_modulus: float = 0.0  #: Pa, hose/wall compliance in series; 0 = rigid
    air_fraction: float = 0.0  #: -, undissolved air by volume at atmospheric pressure
    air_polytropic_index: float = 1.0  #: -, of the air bubbles
    vapour_pressure: float = 2.0e3  #: Pa abs, cavitation threshold (flagged in res.cavitating)
    head_column: float = 0.15  #: m, fluid column in chamber II at design height
    rod_column: float = 0.15  #: m, in chamber I
    head_dead_volume: float = 2.0e-4  #: m^3, chamber II's volume beyond the column (ports, fittings)
    rod_dead_volume: float = 1.0e-4  #: m^3, chamber I's
    orifice_transition_pressure: float = 1.0e3  #: Pa, laminar-turbulent blend of the orifice law
    valve_time_constant: float = 0.0  #: s, first-order lag of a multi-stage valve's area; 0 = none
    pipe_segments: int = 1  #: -, lumped segments per pipe (1 to 100)
    inertance_factor: float = 1.0  #: -, scales the pipes' inertance rho L / A (1 = physical)
    turbulent_friction: bool = True  #: -, False: laminar friction at every Reynolds number (eq 2.38)
    laminar_reynolds: float = 2000.0  #: -, upper end of laminar pipe flow
    turbulent_reynolds: float = 4000.0  #: -, lower end of turbulent (Blasius) pipe flow
    entry_loss: float = 0.5  #: -, K of the pipe entry
    exit_loss: float = 1.0  #: -, K of the pipe exit
    gas_model: Union[str, Tuple[str, str]] = "polytropic"  #: -, "polytropic" or "thermal" (eqs in docs/model.md), or a (left, right) pair
    heat_capacity_ratio: float = 1.4  #: -, gamma of the gas
    thermal_time_constant: float = 2.0  #: s, heat exchange with the wall (Pourmovahed & Otis 1990)
    gas_temperature: float = 293.15  #: K, wall temperature = gas temperature at rest

    def __post_init__(self):
        for f in fields(self):
            v = getattr(self, f.name)
            name = f"compressible.{f.name}"
            if f.name == "gas_model":
                pair = v if isinstance(v, (tuple, list)) else (v, v)
                if len(pair) != 2 or any(x not in GAS_MODELS for x in pair):
                    raise ValueError(f"{name}: expected 'polytropic', 'thermal' or a (left, right) pair, got {v!r}")
                object.__setattr__(self, "gas_model", pair[0] if pair[0] == pair[1] else tuple(pair))
            elif f.name == "turbulent_friction":
                if not isinstance(v, bool):
                    raise ValueError(f"{name}: expected True or False, got {v!r}")
            elif f.name == "pipe_segments":
                if isinstance(v, bool) or not isinstance(v, int) or not 1 <= v <= 100:
                    raise ValueError(f"{name}: expected an integer in [1, 100], got {v!r}")
            elif isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise ValueError(f"{name}: expected a finite number, got {v!r}")
            else:
                object.__setattr__(self, f.name, float(v))

    def side(self, name: str):
        v = getattr(self, name)
        return v if isinstance(v, tuple) else (v, v)

    def to_core(self) -> "_core.CompressibleParams":
        p = _core.CompressibleParams()
        for f in fields(self):
            if f.name == "gas_model":
                p.gas_model = [GAS_MODELS[x] for x in self.side("gas_model")]
            else:
                setattr(p, f.name, getattr(self, f.name))
        return p


def normalise(value) -> CompressibleHydraulics:
    if value is None:
        return CompressibleHydraulics()
    if isinstance(value, CompressibleHydraulics):
        return value
    if isinstance(value, dict):
        return CompressibleHydraulics(**value)
    raise ValueError(f"compressible: expected a hl.CompressibleHydraulics (or a dict of its fields), got {value!r}")


def fidelity_code(fidelity: str):
    if not isinstance(fidelity, str) or fidelity not in FIDELITIES:
        raise ValueError(f"fidelity: expected one of {', '.join(map(repr, FIDELITIES))}, got {fidelity!r}")
    return FIDELITIES[fidelity]
