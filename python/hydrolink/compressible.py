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
from typing import Optional, Tuple, Union

from . import _core
from ._field_docs import document_fields

#: The accumulator gas models of ``CompressibleHydraulics.gas_model``.
GAS_MODELS = {"polytropic": _core.GasModel.polytropic, "thermal": _core.GasModel.thermal}
#: The model fidelities ``hl.simulate(..., fidelity=...)`` takes: "incompressible" (the
#: thesis' model, the default) and "compressible" (see :class:`CompressibleHydraulics`).
FIDELITIES = {"incompressible": _core.Fidelity.incompressible, "compressible": _core.Fidelity.compressible}


@document_fields
@dataclass(frozen=True)
class CompressibleHydraulics:
    """The compressible fidelity's parameters, one configuration's (``Config.compressible``):
    the oil's effective bulk modulus (with air and wall compliance), the chambers' columns and
    dead volumes, the orifice law's laminar blend, the valves' lag, the pipes' segments,
    inertance and friction, and the gas model of the accumulators. Every number is validated
    finite here and in range by the C++ core (``ValueError`` naming ``compressible.<field>``).
    Equations: docs/model.md, "Compressible hydraulics". The fields mirror the C++
    ``CompressibleParams`` one to one."""

    bulk_modulus: float = 1.5e9  #: Pa, effective bulk modulus of the oil, > 0
    wall_bulk_modulus: float = 0.0  #: Pa, hose/wall compliance in series, >= 0 (0 = rigid)
    air_fraction: float = 0.0  #: -, undissolved air by volume at atmospheric pressure, in [0, 1)
    air_polytropic_index: float = 1.0  #: -, of the air bubbles, in [1, 1.7]
    vapour_pressure: float = 2.0e3  #: Pa abs, cavitation threshold (flagged in res.cavitating), > 0
    head_column: float = 0.15  #: m, fluid column in chamber II at design height, >= 0
    rod_column: float = 0.15  #: m, in chamber I, >= 0
    head_dead_volume: float = 2.0e-4  #: m^3, chamber II's volume beyond the column (ports, fittings), >= 0
    rod_dead_volume: float = 1.0e-4  #: m^3, chamber I's, >= 0
    orifice_transition_pressure: Optional[float] = None  #: Pa, laminar-turbulent blend width of the orifice law, > 0; None (a vehicle file: absent) = each orifice's own from Merritt's laminar law (docs/model.md)
    orifice_laminar_coefficient: float = 0.2  #: -, delta of Merritt's laminar orifice law C_d = delta sqrt(Re) that sets the derived blend width, > 0
    valve_time_constant: float = 0.0  #: s, first-order lag of a multi-stage valve's area, >= 0 (0 = none)
    pipe_segments: int = 1  #: -, lumped segments per pipe, an integer in [1, 100]
    inertance_factor: float = 1.0  #: -, scales the pipes' inertance rho L / A, > 0 (1 = physical)
    turbulent_friction: bool = True  #: -, False: laminar friction at every Reynolds number (eq 2.38)
    laminar_reynolds: float = 2000.0  #: -, upper end of laminar pipe flow, > 0
    turbulent_reynolds: float = 4000.0  #: -, lower end of turbulent (Blasius) pipe flow, > laminar_reynolds
    entry_loss: float = 0.5  #: -, loss coefficient K of the pipe entry, >= 0
    exit_loss: float = 1.0  #: -, loss coefficient K of the pipe exit, >= 0
    gas_model: Union[str, Tuple[str, str]] = "polytropic"  #: -, "polytropic" or "thermal" (:data:`GAS_MODELS`; eqs in docs/model.md), or a (left, right) pair
    heat_capacity_ratio: float = 1.4  #: -, gamma of the gas (thermal model), in (1, 1.7]
    thermal_time_constant: float = 2.0  #: s, heat exchange with the wall (Pourmovahed & Otis 1990), > 0
    gas_temperature: float = 293.15  #: K, wall temperature = gas temperature at rest, > 0

    def __post_init__(self) -> None:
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
            elif f.name == "orifice_transition_pressure" and v is None:
                pass  # derived from each orifice's own laminar flow
            elif f.name == "pipe_segments":
                if isinstance(v, bool) or not isinstance(v, int) or not 1 <= v <= 100:
                    raise ValueError(f"{name}: expected an integer in [1, 100], got {v!r}")
            elif isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise ValueError(f"{name}: expected a finite number, got {v!r}")
            elif f.name in ("orifice_transition_pressure", "orifice_laminar_coefficient") and not v > 0:
                raise ValueError(f"{name}: expected a number > 0" + (" or None (derived from the orifice's own "
                                 "laminar flow)" if f.name == "orifice_transition_pressure" else "") + f", got {v!r}")
            else:
                object.__setattr__(self, f.name, float(v))

    def side(self, name: str) -> tuple[str, str]:
        """``(left, right)`` of a per-side field (``gas_model``)."""
        v = getattr(self, name)
        return v if isinstance(v, tuple) else (v, v)

    def to_core(self) -> "_core.CompressibleParams":
        p = _core.CompressibleParams()
        for f in fields(self):
            if f.name == "gas_model":
                # one model for every accumulator, or (left, right): the roll-plane netlists'
                # circuits 0 and 1 are the left and right struts' accumulators
                v = self.gas_model
                p.gas_model = [GAS_MODELS[v]] if isinstance(v, str) else [GAS_MODELS[x] for x in v]
            elif f.name == "orifice_transition_pressure":
                # C++'s 0 = derived from each orifice's own laminar flow (orifice_flow.hpp)
                p.orifice_transition_pressure = 0.0 if self.orifice_transition_pressure is None else self.orifice_transition_pressure
            else:
                setattr(p, f.name, getattr(self, f.name))
        return p


def normalise(value: object) -> CompressibleHydraulics:
    if value is None:
        return CompressibleHydraulics()
    if isinstance(value, CompressibleHydraulics):
        return value
    if isinstance(value, dict):
        return CompressibleHydraulics(**value)
    raise ValueError(f"compressible: expected a hl.CompressibleHydraulics (or a dict of its fields), got {value!r}")


def fidelity_code(fidelity: str) -> _core.Fidelity:
    if not isinstance(fidelity, str) or fidelity not in FIDELITIES:
        raise ValueError(f"fidelity: expected one of {', '.join(map(repr, FIDELITIES))}, got {fidelity!r}")
    return FIDELITIES[fidelity]
