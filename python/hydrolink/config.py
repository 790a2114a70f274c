"""Suspension configurations: validated, immutable, flat SI fields (Tables 3.1, 3.2).

A field the thesis gives per side (areas, orifices, gas charges, tyres, half-tracks)
accepts one number (both sides) or a ``(left, right)`` pair. ``gas_volume`` and
``static_pressure`` are the gas state at design ride height; they fix the charge
``p_c v_c^n`` (eqs 2.8, 2.35) and the static equilibrium under the actual loads is solved
from them (``hl.static_equilibrium``).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from numbers import Real
from typing import Any, Optional, Tuple, Union

from . import _core, compressible as _compressible, dampers, plausibility
from ._field_docs import document_fields, field_comments
from .compressible import CompressibleHydraulics
from .constants import G as G  # re-exported: hl.G, config.G
from .dampers import Damper, MultiStageDamper

#: A per-side field: one number for both sides or a ``(left, right)`` pair.
PerSide = Union[float, Tuple[float, float]]
#: A damper choice: ``"fixed"``, ``"multistage"``, a :class:`MultiStageDamper`, a :class:`TableDamper` or a ``(left, right)`` pair.
DamperChoice = Union[Damper, Tuple[Damper, Damper]]

#: Fields that may differ between the left and right side.
PER_SIDE_FIELDS = (
    "tyre_stiffness",
    "tyre_damping",
    "strut_half_track",
    "tyre_half_track",
    "gas_volume",
    "static_pressure",
    "head_area",
    "rod_side_area",
    "orifice_area",
    "bump_travel",
    "rebound_travel",
    "stop_stiffness",
    "stop_cubic_stiffness",
    "stop_damping",
)

#: Hydraulic layouts (netlists) the roll-plane vehicle can be built with; "roll" joins the
#: left and right struts (Fig 2.6), the name hl.FullVehicle gives the same netlist per axle.
LAYOUTS = ("auto", "unconnected", "roll")
#: The layout names of the C++ core (cpp/), where they differ; used at the binding only.
_CORE_LAYOUT = {"roll": "roll-interconnected"}


@document_fields
@dataclass(frozen=True)
class Config:
    """One roll-plane vehicle with its suspension. Build with :func:`preset`, change with
    :meth:`replace`; every construction is validated (``ValueError`` naming the field)."""

    name: str = "custom"  #: -, a label for tables, plots and recordings
    #: -, one of :data:`LAYOUTS`: "unconnected", "roll" (interconnected, Fig 2.6) or "auto":
    #: "roll" if ``rod_side_area > 0`` on both sides, else "unconnected"
    layout: str = "auto"
    # vehicle (Table 3.1)
    sprung_mass: float = 14110.0  #: kg, m_s, > 0
    unsprung_mass: float = 3616.0  #: kg, m_u, > 0
    sprung_inertia: float = 19300.0  #: kg m^2, I_s, > 0
    unsprung_inertia: float = 3819.9  #: kg m^2, I_u, > 0
    tyre_stiffness: PerSide = 3574.8e3  #: N/m per side, k_t, > 0
    tyre_damping: PerSide = 9500.0  #: N s/m per side, c_t, >= 0
    strut_half_track: PerSide = 0.7  #: m, l_l, l_r (strut to sprung c.g.), > 0
    tyre_half_track: PerSide = 1.03  #: m, l_wl, l_wr (tyre to sprung c.g.), > 0
    roll_centre_height: float = 0.62  #: m, h_2 (sprung c.g. above the roll centre), >= 0
    struts_per_side: int = 4  #: -, N_u, struts per side that the one modelled strut stands for, an integer in [1, 1000]
    gravity: float = G  #: m/s^2, > 0
    gravity_roll_moment: bool = True  #: -, include m_s g h_2 theta_s in the roll moment (eq 4.3)
    #: -, the tyre can only push (static load + increment >= 0, off the ground it carries nothing);
    #: False: the thesis' linear tyre that can pull (the reproduction's reading)
    tyre_lift_off: bool = True
    #: -, the width w of the tyre contact law's rounding as a share of the static tyre load, in [0, 1]
    #: (0: the exact kink; docs/model.md)
    tyre_contact_smoothing: float = 0.01
    # fluid and gas
    density: float = 797.0  #: kg/m^3, of the oil, > 0
    viscosity: float = 0.6  #: Pa s, dynamic, of the oil, > 0
    discharge_coefficient: float = 0.7  #: -, C_d of the orifices, in (0, 1]
    polytropic_index: float = 1.38  #: -, n of the gas, in [1, 1.7] (isothermal to beyond adiabatic)
    atmospheric_pressure: float = 101300.0  #: Pa abs, > 0
    # strut (Table 3.2)
    gas_volume: PerSide = 0.00672  #: m^3, v_0, gas volume at design height, > 0
    static_pressure: PerSide = 7.0e5  #: Pa abs, p_0, gas pressure at design height, > 0
    head_area: PerSide = 0.0289  #: m^2, A_2, piston head area, > 0
    rod_side_area: PerSide = 0.0  #: m^2, A_1, annulus area, in [0, head_area) (0 = unconnected, single-acting)
    orifice_area: PerSide = 3.0e-4  #: m^2, a, the fixed damper orifice, > 0
    # end stops (docs/model.md): an elastomer beyond the travel, F = k d + k3 d^3 + c d', never pulling
    bump_travel: PerSide = 0.07  #: m, compression from the static position to the bump stop, > 0 (inf: none)
    rebound_travel: PerSide = 0.10  #: m, extension from the static position to the rebound stop, > 0 (inf: none)
    stop_stiffness: PerSide = 3.0e5  #: N/m per side, k of each strut's stops, >= 0
    stop_cubic_stiffness: PerSide = 1.2e9  #: N/m^3 per side, k3 of each strut's stops, >= 0
    stop_damping: PerSide = 3.0e3  #: N s/m per side, c of each strut's stops, >= 0
    # pipes (interconnected layouts)
    pipe_length: float = 1.5  #: m, L of each interconnecting pipe, > 0
    pipe_diameter: float = 0.03  #: m, inner D of each interconnecting pipe, > 0
    # anti-roll bar
    anti_roll_stiffness: float = 0.0  #: N m/rad, k_g, >= 0 (from a bar's geometry: :func:`anti_roll_bar_stiffness`)
    #: -, "fixed" (the orifice of ``orifice_area``), "multistage" (a :class:`MultiStageDamper`
    #: with its defaults), a :class:`MultiStageDamper`, a measured :class:`TableDamper`, or a
    #: (left, right) pair of those
    damper: DamperChoice = "fixed"
    #: -, the compressible fidelity's parameters (used by ``hl.simulate(...,
    #: fidelity="compressible")``); a dict of :class:`CompressibleHydraulics` fields is accepted too
    compressible: CompressibleHydraulics = CompressibleHydraulics()

    _model: Optional[_core.VehicleModel] = field(default=None, init=False, repr=False, compare=False)
    #: the preset this configuration was made from (preset(), then replace()), or None
    _preset: Optional[str] = field(default=None, init=False, repr=False, compare=False)
    #: the vehicle file this configuration was read from, (file, text), kept by replace(): what
    #: save_vehicle edits, keeping its comments, units and layout
    _source: Optional[Tuple[str, str]] = field(default=None, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            if f.name.startswith("_") or f.name in ("name", "layout"):
                continue
            if f.name == "compressible":
                object.__setattr__(self, "compressible", _compressible.normalise(self.compressible))
                continue
            if f.name == "damper":
                v = self.damper
                if isinstance(v, (tuple, list)):
                    if len(v) != 2:
                        raise ValueError(f"damper: expected one damper or a (left, right) pair, got {v!r}")
                    left, right = dampers.normalise(v[0]), dampers.normalise(v[1])
                    object.__setattr__(self, "damper", left if left == right else (left, right))
                else:
                    object.__setattr__(self, "damper", dampers.normalise(v))
                continue
            value = getattr(self, f.name)
            if f.name in PER_SIDE_FIELDS:
                object.__setattr__(self, f.name, _per_side(f.name, value))
            elif f.name == "struts_per_side":
                # Finite first (int(nan) and int(inf) raise their own, unnamed errors) and
                # bounded as in C++ (a C int: 10**30 would fail in the binding as a TypeError).
                if (isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value)
                        or value != int(value) or not 1 <= value <= 1000):
                    raise ValueError(f"struts_per_side: expected an integer in [1, 1000], got {value!r}")
                object.__setattr__(self, f.name, int(value))
            elif f.name in ("gravity_roll_moment", "tyre_lift_off"):
                if not isinstance(value, bool):
                    raise ValueError(f"{f.name}: expected True or False, got {value!r}")
            else:
                object.__setattr__(self, f.name, _number(f.name, value))
        if not isinstance(self.name, str):
            raise ValueError(f"name: expected a string, got {self.name!r}")
        if self.layout not in LAYOUTS:
            raise ValueError(f"layout: expected one of {', '.join(map(repr, LAYOUTS))}, got {self.layout!r}")
        # Builds the C++ model: every range check and the static equilibrium happen there.
        try:
            model = _core.RollPlaneModel(self.to_design())
        except ValueError as e:  # the core's messages use its layout names: give ours
            message = str(e)
            for ours, core in _CORE_LAYOUT.items():
                message = message.replace(f"'{core}'", f"'{ours}'")
            raise ValueError(message) from None
        object.__setattr__(self, "_model", model)
        # Consistent but unusual values (a wrong unit, most likely): a warning, not a refusal.
        plausibility.check_fields("Config", ((f.name, getattr(self, f.name)) for f in dataclasses.fields(self)))
        plausibility.check_chambers(self)

    # -- views -------------------------------------------------------------------------
    def chamber_travel(self) -> list[tuple[str, str]]:
        """(key, message) for each chamber of the compressible model that empties before
        its strut reaches its end stop (:func:`hydrolink.plausibility.chamber_travel`)."""
        return plausibility.chamber_travel(self.model, ("left", "right"), self.side("bump_travel"),
                                           self.side("rebound_travel"), self.compressible.head_column,
                                           self.compressible.rod_column)

    def side(self, name: str) -> Tuple[float, float]:
        """``(left, right)`` value of a per-side field."""
        v = getattr(self, name)
        return (v, v) if not isinstance(v, tuple) else v

    @property
    def hydraulic_layout(self) -> str:
        """The netlist this configuration builds: "unconnected" or "roll"."""
        if self.layout != "auto":
            return self.layout
        return "roll" if min(self.side("rod_side_area")) > 0.0 else "unconnected"

    @property
    def model(self) -> _core.VehicleModel:
        """The compiled model (validated, static equilibrium solved)."""
        assert self._model is not None  # built by __post_init__, which every construction runs
        return self._model

    @property
    def coordinates(self) -> Tuple[str, ...]:
        """The names of the columns of ``Result.q`` (x_s, theta_s, x_u, theta_u), as the core
        names them (``FullVehicle.coordinates`` on more axles)."""
        return tuple(_core.coordinate_names(1))

    def get(self, path: str) -> object:
        """The value at a key path of the configuration's vehicle file (SI):
        ``cfg.get("strut.orifice_area")``, ``cfg.get("vehicle.sprung_mass")``."""
        assert _path_get is not None, "hydrolink.vehicle_file registers the path access on import"
        return _path_get(self, path)

    def replace(self, paths: Optional[Mapping[str, object]] = None, /, **changes: object) -> Config:
        """A validated copy with some fields changed: ``cfg.replace(orifice_area=2e-4)``, or
        values at key paths of its vehicle file, checked as the file would be:
        ``cfg.replace({"strut.orifice_area": "200 mm^2", "vehicle.sprung_mass": 12e3})``."""
        if paths is not None:
            if changes:
                raise ValueError("replace: expected a mapping of key paths or field=value arguments, not both")
            assert _path_replace is not None, "hydrolink.vehicle_file registers the path access on import"
            new_cfg = _path_replace(self, paths)
            assert isinstance(new_cfg, Config)
            return new_cfg
        names = {f.name for f in dataclasses.fields(self) if not f.name.startswith("_")}
        unknown = sorted(set(changes) - names)
        if unknown:
            raise ValueError(f"unknown config field(s): {', '.join(unknown)}; known fields: {', '.join(sorted(names))}")
        # The names are checked above and the values by __post_init__, at run time: what a
        # caller passes is not known statically.
        new = dataclasses.replace(self, **changes)  # type: ignore[arg-type]
        object.__setattr__(new, "_preset", self._preset)
        object.__setattr__(new, "_source", self._source)
        return new

    @property
    def preset_name(self) -> Optional[str]:
        """The preset this configuration was made from (by :func:`preset`, then
        :meth:`replace`), or None."""
        return self._preset

    def changes(self, base: Union[Config, str, None] = None) -> dict[str, tuple[object, object]]:
        """{field: (value here, value in ``base``)} for every field that differs (``name``
        aside); ``base``: a Config or a preset name, default the preset this one came from."""
        if base is None:
            if self._preset is None:
                raise ValueError("base: expected a Config or a preset name (this configuration was not made from a preset)")
            base = self._preset
        ref = preset(base) if isinstance(base, str) else base
        if not isinstance(ref, Config):
            raise ValueError(f"base: expected a Config or a preset name, got {base!r}")
        return {k: (v, getattr(ref, k)) for k, v in self.as_dict().items() if k != "name" and v != getattr(ref, k)}

    def describe_changes(self, base: Union[Config, str, None] = None) -> str:
        """One line for a run's log: what this configuration changes in its preset (or in
        ``base``), with units: "IC-3 fixed: preset IC-3 with orifice_area = 0.0002 m^2
        (preset: 0.0003)"."""
        name = base if isinstance(base, str) else (self._preset if base is None else (base.name or "base"))
        diff = self.changes(base)
        if not diff:
            return f"{self.name}: preset {name} as it is"
        units = field_comments(Config)
        parts = []
        for k, (v, ref) in diff.items():
            unit = units.get(k, "").split(",")[0].strip()
            unit = "" if unit in ("", "-") else f" {unit}"
            parts.append(f"{k} = {_short(v)}{unit} (preset: {_short(ref)})")
        return f"{self.name}: preset {name} with " + ", ".join(parts)

    def to_design(self) -> "_core.Design":
        d = _core.Design()
        d.name = self.name
        d.layout = _CORE_LAYOUT.get(self.hydraulic_layout, self.hydraulic_layout)
        v = _core.VehicleParams()
        for k in ("sprung_mass", "unsprung_mass", "sprung_inertia", "unsprung_inertia", "roll_centre_height",
                  "struts_per_side", "gravity", "anti_roll_stiffness", "gravity_roll_moment", "tyre_lift_off",
                  "tyre_contact_smoothing"):
            setattr(v, k, getattr(self, k))
        for k in ("tyre_stiffness", "tyre_damping", "strut_half_track", "tyre_half_track"):
            setattr(v, k, list(self.side(k)))
        d.vehicle = v
        fl = _core.FluidParams()
        for k in ("density", "viscosity", "discharge_coefficient", "polytropic_index", "atmospheric_pressure"):
            setattr(fl, k, getattr(self, k))
        d.fluid = fl
        struts = []
        for s in (0, 1):
            sp = _core.StrutParams()
            for k in ("head_area", "rod_side_area", "gas_volume", "static_pressure", "orifice_area", "bump_travel",
                      "rebound_travel", "stop_stiffness", "stop_cubic_stiffness", "stop_damping"):
                setattr(sp, k, self.side(k)[s])
            struts.append(sp)
        d.struts = struts
        pair = self.damper if isinstance(self.damper, tuple) else (self.damper, self.damper)
        d.dampers = [dampers.to_core(x) for x in pair]
        pipe = _core.PipeParams()
        pipe.length = self.pipe_length
        pipe.diameter = self.pipe_diameter
        d.pipe = pipe
        d.compressible = self.compressible.to_core()
        return d

    def __reduce__(self) -> tuple[Callable[[dict[str, object], Optional[str]], Config],
                                  tuple[dict[str, object], Optional[str]]]:
        # The compiled model does not pickle; rebuild it from the fields (Dask workers).
        return (_rebuild_config, (self.as_dict(), self._preset))

    def as_dict(self) -> dict[str, object]:
        """The fields by name (what ``Config(**cfg.as_dict())`` rebuilds)."""
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self) if not f.name.startswith("_")}


def field_default(name: str) -> Any:
    """The default of one of Config's fields: the thesis' bus (Tables 3.1, 3.2), which the
    per-axle classes (hl.Strut, hl.FullVehicle) take their shared fields' defaults from."""
    return Config.__dataclass_fields__[name].default


def _rebuild_config(fields: dict[str, object], preset_name: Optional[str] = None) -> Config:
    # The fields of a Config by name (as_dict()), validated again by __post_init__.
    cfg = Config(**fields)  # type: ignore[arg-type]
    object.__setattr__(cfg, "_preset", preset_name)
    return cfg


def _short(value: object) -> str:
    """A field's value for one log line: numbers in %g, a damper or compressible struct by
    its class and the fields that differ from its defaults."""
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, tuple):
        if len(value) > 4 and all(isinstance(v, float) for v in value):  # a table's column
            return f"({len(value)} values, {value[0]:g} .. {value[-1]:g})"
        return "(" + ", ".join(_short(v) for v in value) + ")"
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        try:
            default: object = type(value)()
        except TypeError:  # no defaults (a TableDamper): every field
            default = None
        changed = [f"{f.name}={_short(getattr(value, f.name))}" for f in dataclasses.fields(value)
                   if default is None or getattr(value, f.name) != getattr(default, f.name)]
        return f"{type(value).__name__}({', '.join(changed)})"
    return repr(value) if isinstance(value, str) else str(value)


def _number(name: str, value: object, inf_ok: bool = False) -> float:
    """``value`` as a finite float (or +inf where ``inf_ok``: an end stop's travel, no stop),
    or a ValueError naming ``name`` (also hardware.py's)."""
    if isinstance(value, bool) or not isinstance(value, Real):
        raise ValueError(f"{name}: expected a number, got {value!r}")
    try:
        number = float(value)
    except OverflowError:  # an int beyond a float's range
        number = math.inf
    if not math.isfinite(number) and not (inf_ok and number > 0):
        raise ValueError(f"{name}: expected a finite number{' or inf (no stop)' if inf_ok else ''}, got {value!r}")
    return number


#: Fields where +inf is a value: an end stop's travel (inf: no stop).
_INF_OK = ("bump_travel", "rebound_travel")


def _per_side(name: str, value: object) -> PerSide:
    inf_ok = name in _INF_OK
    if isinstance(value, (tuple, list)):
        if len(value) != 2:
            raise ValueError(f"{name}: expected a number or a (left, right) pair, got {value!r}")
        left, right = (_number(f"{name}[left]", value[0], inf_ok), _number(f"{name}[right]", value[1], inf_ok))
        return left if left == right else (left, right)
    return _number(name, value, inf_ok)


#: The thesis' names of the five suspensions (Table 3.2), for plots and tables.
DISPLAY_NAMES = {
    "unconnected": "Unconnected",
    "anti-roll-bar": "Unconnected with anti-roll bar",
    "IC-1": "Interconnected IC-1",
    "IC-2": "Interconnected IC-2",
    "IC-3": "Interconnected IC-3",
}

#: The preset names :func:`preset` takes (Table 3.2): the files
#: python/hydrolink/vehicles/<name>.toml, from which the build also generates the C++ core's
#: presets (cpp/tools/generate_presets.py), which the C++ tests use.
PRESETS = tuple(DISPLAY_NAMES)


#: A vehicle's value at a key path, and a vehicle with values at key paths changed:
#: hydrolink.vehicle_file registers them (the file's document resolves the paths).
_path_get: Optional[Callable[[Any, str], Any]] = None  # (Config | FullVehicle, path) -> value
_path_replace: Optional[Callable[[Any, Mapping[str, Any]], Any]] = None  # -> the vehicle changed

#: Reads a preset's file: hydrolink.vehicle_file registers it when the package is imported
#: (the file format builds Configs, so this module cannot import it).
_preset_reader: Optional[Callable[[str], Config]] = None


def preset(name: str) -> Config:
    """One of the five configurations of Table 3.2 on the bus of Table 3.1:
    "unconnected", "anti-roll-bar", "IC-1", "IC-2", "IC-3", read from the vehicle file
    shipped with the package (python/hydrolink/vehicles/<name>.toml)."""
    if not isinstance(name, str) or name not in PRESETS:
        raise ValueError(f"preset: expected one of {', '.join(map(repr, PRESETS))}, got {name!r}")
    assert _preset_reader is not None, "hydrolink.vehicle_file registers the preset reader on import"
    cfg = _preset_reader(name)
    object.__setattr__(cfg, "_preset", name)
    return cfg


def anti_roll_bar_stiffness(shear_modulus: float, diameter: float, length: float, lever: float) -> float:
    """Roll stiffness k_g [N m/rad] of an anti-roll bar from its geometry, eq (2.24):
    k_g = pi G d^4 l_b / (32 r^2), with G [Pa], d [m], bar length l_b [m], lever r [m]."""
    for n, v in (("shear_modulus", shear_modulus), ("diameter", diameter), ("length", length), ("lever", lever)):
        if _number(n, v) <= 0.0:
            raise ValueError(f"{n}: expected > 0, got {v!r}")
    return math.pi * shear_modulus * diameter**4 * length / (32.0 * lever**2)
