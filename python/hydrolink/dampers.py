"""Dampers, chosen per configuration: ``cfg.replace(damper="fixed")`` (the orifice of
``orifice_area``), ``damper="multistage"`` (Sec. 5.2 with the defaults of the thesis reading notes),
``damper=hl.MultiStageDamper(...)`` or a measured curve ``damper=hl.TableDamper(velocity=..., force=...)``;
a ``(left, right)`` pair gives each strut its own."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Mapping, Optional, Tuple, Union

from . import _core
from ._field_docs import document_fields
from ._typing import PathLike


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


@document_fields
@dataclass(frozen=True)
class TableDamper:
    """A measured damper: its dyno curve, force against strut velocity, interpolated by a
    monotone cubic (Fritsch-Carlson, C^1) and continued linearly beyond the table with the end
    slopes. ``velocity`` is the strut's extension rate (> 0 rebound, < 0 compression: the
    thesis' z is positive in extension), ``force`` the damping force that resists it (> 0 in
    rebound), so both rise together; the table must reach both directions. The curve is the
    strut's as an unconnected strut on the dyno: the valve passes Q_23 = -A_2 v and its drop is
    p_23 = -F/A_2 (A_2 = the strut's ``head_area``), which is the valve's law in any circuit.
    The force at v = 0 (a gas force or friction the dyno recorded) is taken off: the model's
    gas spring carries the static load. Force strictly increasing, because the compressible
    fidelity inverts the curve (flow from pressure drop). Rows of a CSV: :meth:`from_csv`."""

    velocity: Tuple[float, ...]  #: m/s, strut extension rate v, strictly increasing, from < 0 (compression) to > 0 (rebound)
    force: Tuple[float, ...]  #: N, damping force F(v) resisting v (> 0 in rebound), strictly increasing, as many as velocity

    def __post_init__(self) -> None:
        for name in ("velocity", "force"):
            v = getattr(self, name)
            if isinstance(v, (str, bytes)) or not hasattr(v, "__len__"):
                raise ValueError(f"damper.{name}: expected a sequence of numbers, got {v!r}")
            values = []
            for i, x in enumerate(v):
                if isinstance(x, bool) or not isinstance(x, (int, float)) and not hasattr(x, "__float__"):
                    raise ValueError(f"damper.{name}[{i}]: expected a finite number, got {x!r}")
                values.append(float(x))
            object.__setattr__(self, name, tuple(values))
        self._core_params().validate("damper")  # the C++ checks: the field, its value, the range

    def _core_params(self) -> "_core.TableDamperParams":
        p = _core.TableDamperParams()
        p.velocity = list(self.velocity)
        p.force = list(self.force)
        return p

    def to_core(self) -> "_core.DamperSpec":
        spec = _core.DamperSpec()
        spec.kind = _core.DamperKind.table
        spec.table = self._core_params()
        return spec

    @classmethod
    def from_csv(cls, path: PathLike, units: Optional[Mapping[str, str]] = None) -> "TableDamper":
        """A dyno curve from a CSV (hydrolink.measured_csv): a header ``velocity [m/s], force [N]``
        (any velocity unit: m/s, mm/s, cm/s, in/s; force: N, kN, lbf; or ``units={"force": "kN"}``),
        rows in increasing velocity, signs as the class says. Errors name the file and line."""
        from .measured_csv import increasing, read_columns

        cols = read_columns(path, {"velocity": ("velocity",), "force": ("force",)}, units)
        for name in ("velocity", "force"):
            if name not in cols:
                raise ValueError(f"{path}: no column {name!r}; expected a header 'velocity [m/s], force [N]'")
            increasing(path, cols[name])
        try:
            return cls(velocity=tuple(float(x) for x in cols["velocity"].values),
                       force=tuple(float(x) for x in cols["force"].values))
        except ValueError as e:
            raise ValueError(f"{path}: {e}") from None


def open_area_for(head_area: float, rod_side_area: float, velocity: float = 0.28, pressure: float = 156e3,
                  density: float = 797.0, discharge_coefficient: float = 0.7) -> float:
    """a_2 that reaches ``pressure`` at strut ``velocity`` in the roll mode of an
    interconnected pair, abs(Q_23) = (A_1 + A_2) abs(z') (thesis reading notes): (A_1+A_2) v / (C_d sqrt(2 p/rho))."""
    return (head_area + rod_side_area) * velocity / (discharge_coefficient * math.sqrt(2.0 * pressure / density))


#: A damper as a configuration holds it: ``"fixed"``, a :class:`MultiStageDamper` (``"multistage"``
#: is normalised to one) or a :class:`TableDamper`.
Damper = Union[str, "MultiStageDamper", "TableDamper"]


def normalise(value: object) -> Damper:
    """'fixed', 'multistage', a MultiStageDamper or a TableDamper -> 'fixed' or the damper."""
    if isinstance(value, str) and value == "fixed":
        return "fixed"
    if isinstance(value, str) and value == "multistage":
        return MultiStageDamper()
    if isinstance(value, (MultiStageDamper, TableDamper)):
        return value
    raise ValueError(f"damper: expected 'fixed', 'multistage', a hl.MultiStageDamper or a hl.TableDamper, got {value!r}")


def to_core(value: Damper) -> _core.DamperSpec:
    if isinstance(value, str):
        spec = _core.DamperSpec()
        spec.kind = _core.DamperKind.fixed
        return spec
    return value.to_core()
