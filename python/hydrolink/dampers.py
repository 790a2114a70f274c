"""Dampers, chosen per configuration: ``cfg.replace(damper="fixed")`` (the orifice of
``orifice_area``), ``damper="multistage"`` (Sec. 5.2 with the defaults of the thesis reading notes) or
``damper=hl.MultiStageDamper(...)``; a ``(left, right)`` pair gives each strut its own."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Optional, Union

from . import _core
from ._field_docs import document_fields


@document_fields
@dataclass(frozen=True)
class MultiStageDamper:
    """Pressure-control-valve damper (Sec. 5.2, Figs 5.1-5.6): the fixed orifice
    ``stage1_area`` alone while abs(p_23) <= crack pressure (stage I); the valve opens, the
    total area growing linearly with abs(p_23) to ``open_area`` at the open pressure (stage II);
    fully open beyond (stage III). ``tuning`` is delta of eq (5.6), scaling both presets;
    ``rebound_*`` presets apply to flow out of the accumulator (None: as compression);
    ``smoothing`` [Pa] rounds the valve's opening over about that width (0: sharp)."""

    stage1_area: float = 2e-4  #: m^2, a_1, the stage-I orifice (Sec. 5.2.2), > 0
    open_area: float = 6.1e-4  #: m^2, a_2, fully open, > stage1_area (thesis reading notes: 0.28 m/s at p_02 in IC-3's roll mode)
    crack_pressure: float = 150e3  #: Pa, p_01, the valve cracks, > 0
    open_pressure: float = 156e3  #: Pa, p_02, the valve is fully open, > crack_pressure
    rebound_crack_pressure: Optional[float] = None  #: Pa, p_01 for flow out of the accumulator, >= 0 (None or 0: crack_pressure)
    rebound_open_pressure: Optional[float] = None  #: Pa, p_02 for flow out of the accumulator, > its crack pressure (None or 0: open_pressure)
    tuning: float = 1.0  #: -, delta (eq 5.6), scales both pressures, > 0
    smoothing: float = 0.0  #: Pa, width over which the valve's opening is rounded, >= 0 (0: sharp)

    def __post_init__(self) -> None:
        for f in fields(self):
            v = getattr(self, f.name)
            if v is None and f.name.startswith("rebound_"):
                continue
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise ValueError(f"damper.{f.name}: expected a finite number, got {v!r}")

    def to_core(self) -> "_core.DamperSpec":
        spec = _core.DamperSpec()
        spec.kind = _core.DamperKind.multistage
        p = _core.MultiStageParams()
        for f in fields(self):
            v = getattr(self, f.name)
            setattr(p, f.name, 0.0 if v is None else float(v))
        spec.multistage = p
        return spec


def open_area_for(head_area: float, rod_side_area: float, velocity: float = 0.28, pressure: float = 156e3,
                  density: float = 797.0, discharge_coefficient: float = 0.7) -> float:
    """a_2 that reaches ``pressure`` at strut ``velocity`` in the roll mode of an
    interconnected pair, abs(Q_23) = (A_1 + A_2) abs(z') (thesis reading notes): (A_1+A_2) v / (C_d sqrt(2 p/rho))."""
    return (head_area + rod_side_area) * velocity / (discharge_coefficient * math.sqrt(2.0 * pressure / density))


#: A damper as a configuration holds it: ``"fixed"`` or a :class:`MultiStageDamper`
#: (``"multistage"`` is normalised to the latter).
Damper = Union[str, "MultiStageDamper"]


def normalise(value: object) -> Damper:
    """'fixed', 'multistage' or a MultiStageDamper -> 'fixed' or a MultiStageDamper."""
    if value == "fixed":
        return "fixed"
    if value == "multistage":
        return MultiStageDamper()
    if isinstance(value, MultiStageDamper):
        return value
    raise ValueError(f"damper: expected 'fixed', 'multistage' or a hl.MultiStageDamper, got {value!r}")


def to_core(value: Damper) -> _core.DamperSpec:
    if isinstance(value, str):
        spec = _core.DamperSpec()
        spec.kind = _core.DamperKind.fixed
        return spec
    return value.to_core()
