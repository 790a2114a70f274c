"""Vehicle files: a documented, versioned TOML format for a roll-plane ``Config`` or a
``FullVehicle`` with per-axle hardware and any circuit (docs/vehicles.md).

    cfg = hl.load_vehicle("my_bus.toml")          # a Config or a FullVehicle, as the file says
    hl.save_vehicle(cfg, "copy.toml")             # load_vehicle("copy.toml") == cfg
    hl.load_vehicle("truck")                      # a vehicle shipped with the package (VEHICLES)

Numbers are SI; a string with a unit ("1.2 bar", "4.27 L", "250 mm", "2.5 deg") is converted
by pint and checked for its dimension (pressures are absolute). Every error is a
:class:`VehicleFileError` (a ``ValueError``) naming the file, the key path, the value, what
was expected and the line.
"""

from __future__ import annotations

import dataclasses
import difflib
import functools
import math
import os
import re
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

from . import config as _config, dampers as _dampers
from .compressible import CompressibleHydraulics
from .config import Config
from .dampers import MultiStageDamper, TableDamper
from .full_vehicle import CUSTOM, LAYOUTS as FULL_LAYOUTS, FullVehicle
from .hardware import Axle, Circuit, Node, Strut, STATIONS

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.9/3.10 read with the tomli backport
    import tomli as tomllib

#: The ``format`` every vehicle file names, and the versions this reader takes.
FORMAT = "hydrolink-vehicle"
VERSION = 1
#: The vehicles shipped with the package (``python/hydrolink/vehicles/*.toml``), by name.
VEHICLE_DIR = Path(__file__).parent / "vehicles"

PathLike = Union[str, "os.PathLike[str]"]
Vehicle = Union[Config, FullVehicle]


class VehicleFileError(ValueError):
    """A bad vehicle file: ``file``, ``key`` (the dotted key path), ``line`` (1-based, or None)."""

    def __init__(self, file: str, key: str, message: str, line: Optional[int] = None):
        self.file, self.key, self.line = file, key, line
        where = f"{file}:{line}" if line else file
        super().__init__(f"{where}: {key}: {message}" if key else f"{where}: {message}")


# -- the schema: every key with its unit and default ------------------------------------------

_REQUIRED = object()


@dataclass(frozen=True)
class Key:
    """One key of the format: ``unit`` (pint, "" for dimensionless; None: not a number),
    ``kind`` "number", "pair" (a number or [left, right]), "array" (a list of numbers), "int",
    "bool", "str"."""

    unit: Optional[str]
    kind: str = "number"
    default: Any = _REQUIRED
    doc: str = ""


def _config_default(name: str) -> Any:
    return {f.name: f.default for f in dataclasses.fields(Config)}[name]


def _k(unit: Optional[str], kind: str, field: str, doc: str, required: bool = False) -> Key:
    return Key(unit, kind, _REQUIRED if required else _config_default(field), doc)


#: Roll-plane files: section -> {key: Key}; each key is the Config field of its name.
ROLL_PLANE: Dict[str, Dict[str, Key]] = {
    "vehicle": {
        "sprung_mass": _k("kg", "number", "sprung_mass", "m_s, the sprung (body) mass, > 0", True),
        "sprung_inertia": _k("kg m^2", "number", "sprung_inertia", "I_s, body roll inertia, > 0", True),
        "unsprung_mass": _k("kg", "number", "unsprung_mass", "m_u, the axle's mass, > 0", True),
        "unsprung_inertia": _k("kg m^2", "number", "unsprung_inertia", "I_u, axle roll inertia, > 0", True),
        "tyre_stiffness": _k("N/m", "pair", "tyre_stiffness", "k_t per side, > 0"),
        "tyre_damping": _k("N s/m", "pair", "tyre_damping", "c_t per side, >= 0"),
        "strut_half_track": _k("m", "pair", "strut_half_track", "l_l, l_r: strut to the c.g., > 0"),
        "tyre_half_track": _k("m", "pair", "tyre_half_track", "l_wl, l_wr: tyre to the c.g., > 0"),
        "roll_centre_height": _k("m", "number", "roll_centre_height", "h_2: c.g. above the roll centre, >= 0"),
        "struts_per_side": _k("", "int", "struts_per_side", "N_u, identical struts per side, in [1, 1000]"),
        "anti_roll_stiffness": _k("N m/rad", "number", "anti_roll_stiffness", "k_g of the anti-roll bar, >= 0"),
        "gravity": _k("m/s^2", "number", "gravity", "g, > 0"),
        "gravity_roll_moment": _k(None, "bool", "gravity_roll_moment", "include m_s g h_2 theta_s (eq 4.3)"),
        "tyre_lift_off": _k(None, "bool", "tyre_lift_off", "the tyre can only push (false: the thesis' linear tyre that can pull)"),
        "tyre_contact_smoothing": _k("", "number", "tyre_contact_smoothing",
                                     "width of the contact law's rounding, a share of the static tyre load, in [0, 1]"),
    },
    "fluid": {
        "density": _k("kg/m^3", "number", "density", "of the oil, > 0"),
        "viscosity": _k("Pa s", "number", "viscosity", "dynamic, of the oil, > 0"),
        "discharge_coefficient": _k("", "number", "discharge_coefficient", "C_d of the orifices, in (0, 1]"),
        "polytropic_index": _k("", "number", "polytropic_index", "n of the gas, in [1, 1.7]"),
        "atmospheric_pressure": _k("Pa", "number", "atmospheric_pressure", "absolute, > 0"),
    },
    "strut": {
        "gas_volume": _k("m^3", "pair", "gas_volume", "v_0 at design height, > 0", True),
        "static_pressure": _k("Pa", "pair", "static_pressure", "p_0 (absolute) at design height, > 0", True),
        "head_area": _k("m^2", "pair", "head_area", "A_2, > 0", True),
        "rod_side_area": _k("m^2", "pair", "rod_side_area", "A_1, in [0, head_area) (0: single-acting)"),
        "orifice_area": _k("m^2", "pair", "orifice_area", "a, the fixed orifice, > 0", True),
        "bump_travel": _k("m", "pair", "bump_travel", "compression from the static position to the bump stop, > 0"),
        "rebound_travel": _k("m", "pair", "rebound_travel", "extension from the static position to the rebound stop, > 0"),
        "stop_stiffness": _k("N/m", "pair", "stop_stiffness", "k of the stops (F = k d + k3 d^3 + c d'), >= 0"),
        "stop_cubic_stiffness": _k("N/m^3", "pair", "stop_cubic_stiffness", "k3 of the stops, >= 0"),
        "stop_damping": _k("N s/m", "pair", "stop_damping", "c of the stops, >= 0"),
    },
    "pipe": {
        "pipe_length": _k("m", "number", "pipe_length", "L of each interconnecting pipe, > 0"),
        "pipe_diameter": _k("m", "number", "pipe_diameter", "inner D of each pipe, > 0"),
    },
}

#: Full-vehicle files: the sections that are not per axle, strut or circuit.
FULL_BODY: Dict[str, Key] = {
    "mass": Key("kg", "number", _REQUIRED, "the body (sprung) mass, > 0"),
    "roll_inertia": Key("kg m^2", "number", _REQUIRED, "body roll inertia about its c.g., > 0"),
    "pitch_inertia": Key("kg m^2", "number", None, "body pitch inertia, > 0 (absent: m L^2 / 12 of body_length)"),
    "body_length": Key("m", "number", 11.0, "for the default pitch inertia, > 0"),
    "wheelbase": Key("m", "number", _REQUIRED, "front to rear axle, > 0"),
    "cg_to_front": Key("m", "number", None, "a: c.g. behind the front axle, in (0, wheelbase) (absent: wheelbase / 2)"),
    "roll_centre_height": Key("m", "number", _REQUIRED, "c.g. above the roll axis, >= 0"),
    "pitch_centre_height": Key("m", "number", None, "c.g. above the pitch axis, >= 0 (absent: roll_centre_height)"),
}
FULL_ENVIRONMENT: Dict[str, Key] = {
    "gravity": Key("m/s^2", "number", 9.81, "g, > 0"),
    "gravity_moments": Key(None, "bool", True, "include the m g h theta and m g h phi moments"),
    "tyre_lift_off": Key(None, "bool", True, "the tyres can only push (false: linear tyres that can pull)"),
    "tyre_contact_smoothing": Key("", "number", 0.01, "width of the contact law's rounding, a share of the static tyre load, in [0, 1]"),
}
FULL_HYDRAULICS: Dict[str, Key] = {
    "layout": Key(None, "str", "unconnected", "'unconnected', 'roll', 'pitch', 'x' or 'custom' (the [[circuit]]s)"),
    "pipe_length": Key("m", "number", 1.5, "of each pipe of a named layout, > 0"),
    "pipe_diameter": Key("m", "number", 0.03, "inner, of each pipe of a named layout, > 0"),
    "levelling_time_constant": Key("s", "number", 0.0, "self-levelling valves' time constant, >= 0 (0: none)"),
}
AXLE: Dict[str, Key] = {
    "mass": Key("kg", "number", _REQUIRED, "unsprung mass of the axle, > 0"),
    "roll_inertia": Key("kg m^2", "number", _REQUIRED, "axle roll inertia, > 0"),
    "tyre_stiffness": Key("N/m", "pair", _REQUIRED, "per wheel, > 0"),
    "tyre_damping": Key("N s/m", "pair", 0.0, "per wheel, >= 0"),
    "strut_half_track": Key("m", "pair", _REQUIRED, "strut to the body's centre plane, > 0"),
    "tyre_half_track": Key("m", "pair", _REQUIRED, "tyre to the axle's centre, > 0"),
    "struts_per_station": Key("", "int", 1, "identical struts at each wheel station, in [1, 1000]"),
    "anti_roll_stiffness": Key("N m/rad", "number", 0.0, "the axle's anti-roll bar, >= 0"),
    "strut": Key(None, "strut", _REQUIRED, "the name of a [strut.<name>] type, or [left, right] names"),
}
STRUT: Dict[str, Key] = {
    "head_area": Key("m^2", "number", _REQUIRED, "A_2, > 0"),
    "rod_side_area": Key("m^2", "number", 0.0, "A_1, in [0, head_area) (0: single-acting)"),
    "gas_volume": Key("m^3", "number", _REQUIRED, "v_0, the strut's accumulator at design height, > 0"),
    "static_pressure": Key("Pa", "number", _REQUIRED, "p_0 (absolute) at design height, > 0"),
    "orifice_area": Key("m^2", "number", _REQUIRED, "a, the fixed orifice (also the 'fixed' damper), > 0"),
    **{k: dataclasses.replace(ROLL_PLANE["strut"][k], kind="number") for k in
       ("bump_travel", "rebound_travel", "stop_stiffness", "stop_cubic_stiffness", "stop_damping")},
}
#: [..damper] tables: type = "fixed" or "multistage" with the MultiStageDamper fields.
MULTISTAGE: Dict[str, Key] = {
    "stage1_area": Key("m^2", "number", 2e-4, "a_1, the stage-I orifice, > 0"),
    "open_area": Key("m^2", "number", 6.1e-4, "a_2, fully open, > stage1_area"),
    "crack_pressure": Key("Pa", "number", 150e3, "p_01, > 0"),
    "open_pressure": Key("Pa", "number", 156e3, "p_02, > crack_pressure"),
    "rebound_crack_pressure": Key("Pa", "number", None, ">= 0 (absent: crack_pressure)"),
    "rebound_open_pressure": Key("Pa", "number", None, "> its crack pressure (absent: open_pressure)"),
    "tuning": Key("", "number", 1.0, "delta (eq 5.6), > 0"),
    "smoothing": Key("Pa", "number", 0.0, "width of the valve's rounding, >= 0"),
}
#: [..damper] tables with type = "table": a measured force-velocity curve (hl.TableDamper).
TABLE: Dict[str, Key] = {
    "velocity": Key("m/s", "array", _REQUIRED, "strut extension rate v (> 0 rebound), >= 2 values, strictly increasing, "
                    "first < 0 < last"),
    "force": Key("N", "array", _REQUIRED, "damping force F(v) resisting v (> 0 in rebound), strictly increasing, as many "
                 "as velocity; F(0) is taken off"),
}
CIRCUIT: Dict[str, Key] = {
    "gas_volume": Key("m^3", "number", None, "the accumulator at design height, > 0 (absent: the first chamber's strut's)"),
    "gas_pressure": Key("Pa", "number", None, "absolute, at design height, > 0 (absent: the first chamber's strut's)"),
    "nodes": Key(None, "nodes", _REQUIRED, "the chambers, parents first: {chamber, parent, link, pipe_length, pipe_diameter}"),
}
NODE: Dict[str, Key] = {
    "chamber": Key(None, "str", _REQUIRED, "'<station>.<head|rod>', station FL, FR, RL or RR"),
    "parent": Key(None, "str", "accumulator", "'accumulator' or an earlier node's chamber"),
    "link": Key(None, "str", "orifice", "'orifice' (the station's damper) or 'pipe'"),
    "pipe_length": Key("m", "number", 1.5, "of a pipe link, > 0"),
    "pipe_diameter": Key("m", "number", 0.03, "inner, of a pipe link, > 0"),
}
_COMPRESSIBLE_UNITS = {"bulk_modulus": "Pa", "wall_bulk_modulus": "Pa", "vapour_pressure": "Pa", "head_column": "m",
                       "rod_column": "m", "head_dead_volume": "m^3", "rod_dead_volume": "m^3",
                       "orifice_transition_pressure": "Pa", "valve_time_constant": "s", "thermal_time_constant": "s",
                       "gas_temperature": "K"}


def _compressible_keys() -> Dict[str, Key]:
    from ._field_docs import field_comments
    docs = {k: v.split(",", 1)[1].strip() if "," in v else v for k, v in field_comments(CompressibleHydraulics).items()}
    out = {}
    for f in dataclasses.fields(CompressibleHydraulics):
        if f.name == "gas_model":
            out[f.name] = Key(None, "gas_model", f.default, "'polytropic', 'thermal' or [left, right]")
        elif f.name == "turbulent_friction":
            out[f.name] = Key(None, "bool", f.default, "False: laminar pipe friction at every Reynolds number")
        elif f.name == "pipe_segments":
            out[f.name] = Key("", "int", f.default, "lumped segments per pipe, in [1, 100]")
        else:
            out[f.name] = Key(_COMPRESSIBLE_UNITS.get(f.name, ""), "number", f.default, docs.get(f.name, ""))
    return out


COMPRESSIBLE = _compressible_keys()
_TOP = {"format": Key(None, "str", _REQUIRED, f"'{FORMAT}'"), "version": Key("", "int", _REQUIRED, f"{VERSION}"),
        "type": Key(None, "str", _REQUIRED, "'roll-plane' or 'full'"), "name": Key(None, "str", "custom", "a label"),
        "description": Key(None, "str", "", "free text (read, not kept)")}
_TOP_ROLL = dict(_TOP, layout=Key(None, "str", "auto", "'auto', 'unconnected' or 'roll'"))


# -- units ----------------------------------------------------------------------------------

_UREG: Any = None


def _units() -> Any:
    global _UREG
    if _UREG is None:  # pint is imported on the first string with a unit (its registry takes ~0.3 s)
        import pint
        _UREG = pint.UnitRegistry()
    return _UREG


def _to_si(value: str, unit: str) -> float:
    """"1.2 bar" in ``unit`` (raises ValueError with what was expected)."""
    ureg = _units()
    import pint
    try:
        q = ureg.Quantity(value)
        target = ureg.Quantity(1.0, unit or "dimensionless")
        return float(q.to(target.units).magnitude) if hasattr(q, "to") else float(q)
    except pint.DimensionalityError:
        raise ValueError(f"got {value!r}: expected a quantity in {unit or 'no unit (dimensionless)'}, "
                         f"{value!r} has the dimension {ureg.Quantity(value).dimensionality}") from None
    except Exception as e:  # pint's parser raises several kinds (UndefinedUnitError, SyntaxError, ...)
        raise ValueError(f"got {value!r}: expected a number or a quantity with a unit of {unit or 'no unit'} "
                         f"(e.g. '1.2 bar'); pint: {type(e).__name__}: {e}") from None


# -- reading --------------------------------------------------------------------------------

class _Reader:
    """Reads one parsed file, naming the file, key path and line in every error."""

    def __init__(self, file: str, text: str):
        self.file, self.text = file, text
        self.lines = _key_lines(text)

    def error(self, key: str, message: str) -> VehicleFileError:
        return VehicleFileError(self.file, key, message, self.line(key))

    def line(self, key: str) -> Optional[int]:
        parts = key.split(".")
        while parts:
            n = self.lines.get(".".join(parts))
            if n:
                return n
            parts.pop()
        return None

    def table(self, data: object, path: str) -> Dict[str, Any]:
        if not isinstance(data, dict):
            raise self.error(path, f"expected a table, got {data!r}")
        return data

    def check_keys(self, data: Mapping[str, Any], known: Sequence[str], path: str) -> None:
        for k in data:
            if k not in known:
                near = difflib.get_close_matches(k, list(known), n=1, cutoff=0.6)
                hint = f"; did you mean {near[0]!r}?" if near else ""
                raise self.error(_join(path, k), f"unknown key{hint} (known here: {', '.join(known)})")

    def values(self, data: Mapping[str, Any], keys: Mapping[str, Key], path: str) -> Dict[str, Any]:
        """{key: value in SI} of one table, with the defaults filled in."""
        self.check_keys(data, list(keys), path)
        out = {}
        for k, spec in keys.items():
            kp = _join(path, k)
            if k not in data:
                if spec.default is _REQUIRED:
                    raise self.error(kp, f"missing (expected {spec.doc or spec.kind})")
                out[k] = spec.default
                continue
            out[k] = self.value(data[k], spec, kp)
        return out

    def value(self, v: Any, spec: Key, kp: str) -> Any:
        if spec.kind == "number":
            return self.number(v, spec.unit or "", kp)
        if spec.kind == "pair":
            if isinstance(v, list):
                if len(v) != 2:
                    raise self.error(kp, f"got {v!r}: expected a number or a [left, right] pair")
                return (self.number(v[0], spec.unit or "", kp + "[left]"),
                        self.number(v[1], spec.unit or "", kp + "[right]"))
            return self.number(v, spec.unit or "", kp)
        if spec.kind == "array":
            if not isinstance(v, list):
                raise self.error(kp, f"got {v!r}: expected a list of numbers in {spec.unit} (or strings with a unit)")
            return tuple(self.number(x, spec.unit or "", f"{kp}[{i}]") for i, x in enumerate(v))
        if spec.kind == "int":
            if isinstance(v, bool) or not isinstance(v, int):
                raise self.error(kp, f"got {v!r}: expected an integer ({spec.doc})")
            return v
        if spec.kind == "bool":
            if not isinstance(v, bool):
                raise self.error(kp, f"got {v!r}: expected true or false")
            return v
        if spec.kind == "str":
            if not isinstance(v, str):
                raise self.error(kp, f"got {v!r}: expected a string ({spec.doc})")
            return v
        if spec.kind == "gas_model":
            if isinstance(v, list) and len(v) == 2 and all(isinstance(x, str) for x in v):
                return tuple(v)
            if isinstance(v, str):
                return v
            raise self.error(kp, f"got {v!r}: expected {spec.doc}")
        return v  # "strut", "nodes": read by the caller

    def number(self, v: Any, unit: str, kp: str) -> float:
        if isinstance(v, str):
            try:
                x = _to_si(v, unit)
            except ValueError as e:
                raise self.error(kp, str(e)) from None
        elif isinstance(v, (int, float)) and not isinstance(v, bool):
            try:
                x = float(v)
            except OverflowError:
                x = math.inf
        else:
            raise self.error(kp, f"got {v!r}: expected a number in {unit or 'no unit'} or a string with a unit")
        if not math.isfinite(x):
            raise self.error(kp, f"got {v!r}: expected a finite number")
        return x

    def damper(self, v: Any, kp: str) -> _dampers.Damper:
        if v in ("fixed", "multistage"):
            return _dampers.normalise(v)
        t = self.table(v, kp)
        kind = t.get("type", _REQUIRED)
        if kind == "fixed":
            self.check_keys(t, ["type"], kp)
            return "fixed"
        if kind not in ("multistage", "table"):
            raise self.error(_join(kp, "type"), "missing (expected 'fixed', 'multistage' or 'table')" if kind is _REQUIRED
                             else f"got {kind!r}: expected 'fixed', 'multistage' or 'table'")
        vals = self.values({k: x for k, x in t.items() if k != "type"}, MULTISTAGE if kind == "multistage" else TABLE, kp)
        try:
            return MultiStageDamper(**vals) if kind == "multistage" else TableDamper(**vals)
        except ValueError as e:
            msg = str(e)
            if kind == "table" and msg.startswith("damper."):  # "damper.force[2]: ..." -> <kp>.force[2]
                field, _, rest = msg[len("damper."):].partition(": ")
                raise self.error(_join(kp, field), rest) from None
            raise self.error(kp, msg) from None

    def compressible(self, data: Mapping[str, Any]) -> CompressibleHydraulics:
        vals = self.values(self.table(data.get("compressible", {}), "compressible"), COMPRESSIBLE, "compressible")
        try:
            return CompressibleHydraulics(**vals)
        except ValueError as e:
            raise self.error(_field_key(str(e), "compressible"), str(e)) from None


def _join(path: str, key: str) -> str:
    return f"{path}.{key}" if path else key


def _field_key(message: str, default: str) -> str:
    m = re.match(r"([A-Za-z_][\w.]*)", message)
    return m.group(1) if m else default


_HEADER = re.compile(r"^\s*(\[\[?)\s*([^\]]+?)\s*\]\]?")
_KEY = re.compile(r"^\s*([A-Za-z0-9_\-\"'.]+)\s*=")


def _key_lines(text: str) -> Dict[str, int]:
    """{dotted key path: its line} from a plain scan of the file (tables, arrays of tables,
    keys; keys inside inline tables take the line of the key that holds them)."""
    out: Dict[str, int] = {}
    table = ""
    counts: Dict[str, int] = {}
    for n, line in enumerate(text.splitlines(), 1):
        h = _HEADER.match(line)
        if h:
            name = h.group(2).replace('"', "").replace("'", "").replace(" ", "")
            if h.group(1) == "[[":
                i = counts.get(name, 0)
                counts[name] = i + 1
                table = f"{name}[{i}]"
                out.setdefault(name, n)
            else:
                table = name
            out.setdefault(table, n)
            continue
        k = _KEY.match(line)
        if k:
            key = k.group(1).replace('"', "").replace("'", "")
            out.setdefault(_join(table, key), n)
    return out


def _resolve(path: PathLike) -> Path:
    p = Path(path)
    if not p.exists() and isinstance(path, str) and os.sep not in path and not path.endswith(".toml"):
        shipped = VEHICLE_DIR / f"{path}.toml"
        if shipped.exists():
            return shipped
        raise VehicleFileError(str(path), "", f"no such file, and not a shipped vehicle (expected a path or one of "
                               f"{', '.join(vehicle_names())})")
    return p


def vehicle_names() -> List[str]:
    """The vehicles shipped with the package (``load_vehicle(name)``, ``hydrolink info NAME``)."""
    return sorted(p.stem for p in VEHICLE_DIR.glob("*.toml"))


def load_vehicle(path: PathLike) -> Vehicle:
    """The vehicle a file describes: a :class:`Config` (``type = "roll-plane"``) or a
    :class:`FullVehicle` (``type = "full"``). ``path``: a file, or the name of a shipped
    vehicle (:func:`vehicle_names`). Raises :class:`VehicleFileError` (a ValueError)."""
    p = _resolve(path)
    try:
        raw = p.read_bytes()
    except OSError as e:
        raise VehicleFileError(str(p), "", f"cannot read the file: {e.strerror or e}") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as e:
        raise VehicleFileError(str(p), "", f"expected UTF-8 text (TOML), byte {e.start} is not") from None
    return loads_vehicle(text, str(p))


def loads_vehicle(text: str, file: str = "<string>") -> Vehicle:
    """:func:`load_vehicle` of the file's text; ``file`` names it in errors."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        m = re.search(r"line (\d+)", str(e))
        raise VehicleFileError(file, "", f"not valid TOML: {e}", int(m.group(1)) if m else None) from None
    r = _Reader(file, text)
    kind = data.get("type")
    known = {"roll-plane": list(_TOP_ROLL) + list(ROLL_PLANE) + ["damper", "compressible"],
             "full": list(_TOP) + _FULL_SECTIONS}.get(kind if isinstance(kind, str) else "",
                                                      list(_TOP_ROLL) + list(ROLL_PLANE) + ["damper"] + _FULL_SECTIONS)
    r.check_keys(data, known, "")  # first: a misspelt "format" is an unknown key, not a missing one
    top = data.get("format", _REQUIRED)
    if top != FORMAT:
        raise r.error("format", "missing" if top is _REQUIRED else f"got {top!r}: expected {FORMAT!r}")
    version = data.get("version", _REQUIRED)
    if version is _REQUIRED:
        raise r.error("version", f"missing (expected {VERSION})")
    if isinstance(version, bool) or not isinstance(version, int) or version != VERSION:
        raise r.error("version", f"got {version!r}: expected {VERSION} (this hydrolink reads version {VERSION})")
    kind = data.get("type", _REQUIRED)
    if kind == "roll-plane":
        return _read_roll_plane(r, data)
    if kind == "full":
        return _read_full(r, data)
    raise r.error("type", "missing (expected 'roll-plane' or 'full')" if kind is _REQUIRED
                  else f"got {kind!r}: expected 'roll-plane' or 'full'")


def _top(r: _Reader, data: Mapping[str, Any], keys: Mapping[str, Key], sections: Sequence[str]) -> Dict[str, Any]:
    r.check_keys(data, list(keys) + list(sections), "")
    return r.values({k: v for k, v in data.items() if k in keys}, keys, "")


def _read_roll_plane(r: _Reader, data: Mapping[str, Any]) -> Config:
    top = _top(r, data, _TOP_ROLL, list(ROLL_PLANE) + ["damper", "compressible"])
    fields: Dict[str, Any] = {"name": top["name"], "layout": top["layout"]}
    where: Dict[str, str] = {"name": "name", "layout": "layout"}
    for section, keys in ROLL_PLANE.items():
        fields.update(r.values(r.table(data.get(section, {}), section), keys, section))
        where.update({k: f"{section}.{k}" for k in keys})
    d = data.get("damper", "fixed")
    if isinstance(d, list):
        if len(d) != 2:
            raise r.error("damper", f"got {d!r}: expected a damper or a [left, right] pair")
        fields["damper"] = (r.damper(d[0], "damper[left]"), r.damper(d[1], "damper[right]"))
    else:
        fields["damper"] = r.damper(d, "damper")
    fields["compressible"] = r.compressible(data)
    where.update(damper="damper", compressible="compressible")
    try:
        return Config(**fields)
    except ValueError as e:
        field = _field_key(str(e), "")
        base = field.split("[")[0].split(".")[0]
        key = where.get(base, "")
        raise r.error(key + field[len(base):] if key else "", str(e)) from None


_FULL_SECTIONS = ["body", "environment", "fluid", "hydraulics", "strut", "axle", "circuit", "compressible"]


def _read_full(r: _Reader, data: Mapping[str, Any]) -> FullVehicle:
    top = _top(r, data, _TOP, _FULL_SECTIONS)
    body = r.values(r.table(data.get("body", {}), "body"), FULL_BODY, "body")
    env = r.values(r.table(data.get("environment", {}), "environment"), FULL_ENVIRONMENT, "environment")
    fluid = r.values(r.table(data.get("fluid", {}), "fluid"), ROLL_PLANE["fluid"], "fluid")
    hyd = r.values(r.table(data.get("hydraulics", {}), "hydraulics"), FULL_HYDRAULICS, "hydraulics")
    struts_data = r.table(_need(r, data, "strut"), "strut")
    struts: Dict[str, Strut] = {}
    for name, sd in struts_data.items():
        kp = f"strut.{name}"
        t = r.table(sd, kp)
        vals = r.values({k: v for k, v in t.items() if k != "damper"}, dict(STRUT, damper=Key(None, "damper", "fixed")), kp)
        vals["damper"] = r.damper(t.get("damper", "fixed"), f"{kp}.damper")
        try:
            struts[name] = Strut(**vals)
        except ValueError as e:
            raise r.error(f"{kp}.{_field_key(str(e), '')}", str(e)) from None
    axles_data = r.table(_need(r, data, "axle"), "axle")
    r.check_keys(axles_data, ["front", "rear"], "axle")
    axles = []
    station_struts: List[str] = []  # the strut type's name at FL, FR, RL, RR
    for pos in ("front", "rear"):
        kp = f"axle.{pos}"
        if pos not in axles_data:
            raise r.error(kp, "missing (expected the [axle.front] and [axle.rear] tables)")
        vals = r.values(r.table(axles_data[pos], kp), AXLE, kp)
        choice = vals["strut"]
        station_struts.extend(choice if isinstance(choice, list) else [choice, choice])
        vals["strut"] = _strut_choice(r, choice, struts, f"{kp}.strut")
        try:
            axles.append(Axle(**vals))
        except ValueError as e:
            raise r.error(f"{kp}.{_field_key(str(e), '')}", str(e)) from None
    layout = hyd["layout"]
    circuits: Optional[Tuple[Circuit, ...]] = None
    if layout == CUSTOM:
        circuits = tuple(_read_circuits(r, _need(r, data, "circuit"), axles))
    elif layout not in FULL_LAYOUTS:
        raise r.error("hydraulics.layout", f"got {layout!r}: expected one of {', '.join(map(repr, FULL_LAYOUTS + (CUSTOM,)))}")
    elif "circuit" in data:
        raise r.error("circuit", f"given with hydraulics.layout = {layout!r}: expected layout = 'custom' with circuits")
    config = _roll_plane_equivalent(top["name"], body, env, fluid, hyd, axles, r.compressible(data))
    try:
        config_obj = Config(**config)
    except ValueError as e:
        raise r.error("axle.front", f"the roll-plane equivalent (the body on all struts of the front axle's type, "
                      f"see docs/vehicles.md) is invalid: {e}") from None
    try:
        return FullVehicle(config_obj, layout=layout, wheelbase=body["wheelbase"], cg_to_front=body["cg_to_front"],
                           body_length=body["body_length"], pitch_inertia=body["pitch_inertia"],
                           pitch_centre_height=body["pitch_centre_height"], body_mass=body["mass"],
                           levelling_time_constant=hyd["levelling_time_constant"], name=top["name"],
                           axles=(axles[0], axles[1]), circuits=circuits)
    except ValueError as e:
        raise r.error(_full_key(str(e), station_struts), str(e)) from None


def _need(r: _Reader, data: Mapping[str, Any], key: str) -> Any:
    if key not in data:
        raise r.error(key, "missing")
    return data[key]


def _strut_choice(r: _Reader, v: Any, struts: Mapping[str, Strut], kp: str) -> Union[Strut, Tuple[Strut, Strut]]:
    def one(name: Any, k: str) -> Strut:
        if not isinstance(name, str) or name not in struts:
            near = difflib.get_close_matches(str(name), list(struts), n=1, cutoff=0.6)
            hint = f"; did you mean {near[0]!r}?" if near else ""
            raise r.error(k, f"got {name!r}: expected the name of a [strut.<name>] table ({', '.join(struts) or 'none given'}){hint}")
        return struts[name]
    if isinstance(v, list):
        if len(v) != 2:
            raise r.error(kp, f"got {v!r}: expected a strut name or a [left, right] pair of names")
        return (one(v[0], kp + "[left]"), one(v[1], kp + "[right]"))
    return one(v, kp)


def _read_circuits(r: _Reader, data: Any, axles: Sequence[Axle]) -> List[Circuit]:
    if not isinstance(data, list) or not data:
        raise r.error("circuit", f"got {data!r}: expected one or more [[circuit]] tables")
    station_strut = [s for a in axles for s in a.struts()]
    out = []
    for i, c in enumerate(data):
        kp = f"circuit[{i}]"
        vals = r.values(r.table(c, kp), CIRCUIT, kp)
        nodes_data = vals["nodes"]
        if not isinstance(nodes_data, list) or not nodes_data:
            raise r.error(f"{kp}.nodes", f"got {nodes_data!r}: expected a list of chamber tables")
        nodes = []
        for j, nd in enumerate(nodes_data):
            nkp = f"{kp}.nodes[{j}]"
            nv = r.values(r.table(nd, nkp), NODE, nkp)
            try:
                nodes.append(Node(**nv))
            except ValueError as e:
                raise r.error(f"{nkp}.{_field_key(str(e), '')}", str(e)) from None
        first = station_strut[STATIONS.index(nodes[0].chamber.split(".")[0])]
        gv = first.gas_volume if vals["gas_volume"] is None else vals["gas_volume"]
        gp = first.static_pressure if vals["gas_pressure"] is None else vals["gas_pressure"]
        try:
            out.append(Circuit(gas_volume=gv, gas_pressure=gp, nodes=tuple(nodes)))
        except ValueError as e:
            raise r.error(f"{kp}.{_field_key(str(e), '')}", str(e)) from None
    return out


def _roll_plane_equivalent(name: str, body: Mapping[str, Any], env: Mapping[str, Any], fluid: Mapping[str, Any],
                           hyd: Mapping[str, Any], axles: Sequence[Axle], comp: CompressibleHydraulics) -> Dict[str, Any]:
    """The Config a full vehicle with its own axles carries: the body, fluid, gravity, pipe
    and compressible parameters of the file, and, for its own validity only (FullVehicle
    uses none of them when it has axles), the axle fields of the two axles summed onto one
    with the front axle's strut type."""
    f, rear = axles
    left = f.struts()[0]

    def both(k: str) -> Tuple[float, float]:
        return (f.side(k)[0] + rear.side(k)[0], f.side(k)[1] + rear.side(k)[1])

    return dict(name=name, layout="unconnected", sprung_mass=body["mass"], sprung_inertia=body["roll_inertia"],
                unsprung_mass=f.mass + rear.mass, unsprung_inertia=f.roll_inertia + rear.roll_inertia,
                tyre_stiffness=both("tyre_stiffness"), tyre_damping=both("tyre_damping"),
                strut_half_track=f.strut_half_track, tyre_half_track=f.tyre_half_track,
                roll_centre_height=body["roll_centre_height"],
                struts_per_side=f.struts_per_station + rear.struts_per_station, gravity=env["gravity"],
                gravity_roll_moment=env["gravity_moments"], tyre_lift_off=env["tyre_lift_off"],
                tyre_contact_smoothing=env["tyre_contact_smoothing"], anti_roll_stiffness=f.anti_roll_stiffness + rear.anti_roll_stiffness,
                gas_volume=left.gas_volume, static_pressure=left.static_pressure, head_area=left.head_area,
                rod_side_area=0.0, orifice_area=left.orifice_area, pipe_length=hyd["pipe_length"],
                pipe_diameter=hyd["pipe_diameter"], damper="fixed", compressible=comp, **fluid)


def _full_key(message: str, station_struts: Sequence[str]) -> str:
    """The key path of a full-vehicle error from the core's field name: "head_area[FL]" is
    the strut type's at FL, "rear.mass" the rear axle's."""
    m = re.match(r"(\w+)\[(FL|FR|RL|RR)\]", message)
    if m:
        return f"strut.{station_struts[STATIONS.index(m.group(2))]}.{m.group(1)}"
    m = re.match(r"(front|rear)\.(\w+)", message)
    if m:
        return f"axle.{m.group(1)}.{m.group(2)}"
    if message.startswith("netlist") or message.startswith("circuit"):
        return "circuit"
    field = _field_key(message, "")
    for section, keys in (("body", FULL_BODY), ("hydraulics", FULL_HYDRAULICS), ("environment", FULL_ENVIRONMENT),
                          ("fluid", ROLL_PLANE["fluid"])):
        if field in keys:
            return f"{section}.{field}"
    if field == "body_mass":
        return "body.mass"
    return ""


# -- writing --------------------------------------------------------------------------------

def vehicle_document(vehicle: Vehicle) -> Dict[str, Any]:
    """The vehicle as the TOML document :func:`save_vehicle` writes (SI numbers)."""
    if isinstance(vehicle, Config):
        return _roll_plane_document(vehicle)
    if isinstance(vehicle, FullVehicle):
        return _full_document(vehicle)
    raise ValueError(f"vehicle: expected a hl.Config or a hl.FullVehicle, got {type(vehicle).__name__}")


def _pair_value(v: Any) -> Any:
    return list(v) if isinstance(v, tuple) else v


def _damper_doc(d: _dampers.Damper) -> Any:
    if isinstance(d, str):
        return d
    if isinstance(d, TableDamper):
        return {"type": "table", "velocity": list(d.velocity), "force": list(d.force)}
    out: Dict[str, Any] = {"type": "multistage"}
    for f in dataclasses.fields(d):
        v = getattr(d, f.name)
        if v is not None:
            out[f.name] = v
    return out


def _compressible_doc(c: CompressibleHydraulics) -> Dict[str, Any]:
    # None (orifice_transition_pressure derived from each orifice's own flow): TOML has no
    # null, the absent key means it
    return {f.name: _pair_value(getattr(c, f.name)) for f in dataclasses.fields(c) if getattr(c, f.name) is not None}


def _roll_plane_document(c: Config) -> Dict[str, Any]:
    doc: Dict[str, Any] = {"format": FORMAT, "version": VERSION, "type": "roll-plane", "name": c.name, "layout": c.layout}
    for section, keys in ROLL_PLANE.items():
        doc[section] = {k: _pair_value(getattr(c, k)) for k in keys}
    d = c.damper
    doc["damper"] = [_damper_doc(d[0]), _damper_doc(d[1])] if isinstance(d, tuple) else _damper_doc(d)
    doc["compressible"] = _compressible_doc(c.compressible)
    return doc


def _full_document(v: FullVehicle) -> Dict[str, Any]:
    c = v.config
    axles = v.axles if v.axles is not None else (Axle.from_config(c), Axle.from_config(c))
    d = v.to_design().vehicle
    body: Dict[str, Any] = {"mass": d.body_mass, "roll_inertia": c.sprung_inertia}
    if v.pitch_inertia is not None:
        body["pitch_inertia"] = v.pitch_inertia
    body["body_length"] = v.body_length
    body["wheelbase"] = v.wheelbase
    if v.cg_to_front is not None:
        body["cg_to_front"] = v.cg_to_front
    body["roll_centre_height"] = c.roll_centre_height
    if v.pitch_centre_height is not None:
        body["pitch_centre_height"] = v.pitch_centre_height
    doc: Dict[str, Any] = {"format": FORMAT, "version": VERSION, "type": "full", "name": v.name or v.label, "body": body,
                           "environment": {"gravity": c.gravity, "gravity_moments": c.gravity_roll_moment,
                                           "tyre_lift_off": c.tyre_lift_off,
                                           "tyre_contact_smoothing": c.tyre_contact_smoothing},
                           "fluid": {k: getattr(c, k) for k in ROLL_PLANE["fluid"]},
                           "hydraulics": {"layout": v.hydraulic_layout, "pipe_length": c.pipe_length,
                                          "pipe_diameter": c.pipe_diameter,
                                          "levelling_time_constant": v.levelling_time_constant}}
    # strut types by station: one table per distinct strut, named for where it first sits
    names: Dict[Strut, str] = {}
    station = iter(STATIONS)
    for a in axles:
        for s in a.struts():
            st = next(station)
            if s not in names:
                names[s] = st
    doc["strut"] = {n: dict({k: getattr(s, k) for k in STRUT}, damper=_damper_doc(s.damper)) for s, n in names.items()}
    doc["axle"] = {}
    for pos, a in zip(("front", "rear"), axles):
        left, right = a.struts()
        doc["axle"][pos] = {"mass": a.mass, "roll_inertia": a.roll_inertia,
                            **{k: _pair_value(getattr(a, k)) for k in ("tyre_stiffness", "tyre_damping",
                                                                       "strut_half_track", "tyre_half_track")},
                            "struts_per_station": a.struts_per_station, "anti_roll_stiffness": a.anti_roll_stiffness,
                            "strut": names[left] if left == right else [names[left], names[right]]}
    if v.circuits is not None:
        doc["circuit"] = [{"gas_volume": ci.gas_volume, "gas_pressure": ci.gas_pressure,
                           "nodes": [_node_doc(n) for n in ci.nodes]} for ci in v.circuits]
    doc["compressible"] = _compressible_doc(c.compressible)
    return doc


def _node_doc(n: Node) -> Dict[str, Any]:
    out: Dict[str, Any] = {"chamber": n.chamber, "parent": n.parent, "link": n.link}
    if n.link == "pipe":
        out.update(pipe_length=n.pipe_length, pipe_diameter=n.pipe_diameter)
    return out


def dumps_vehicle(vehicle: Vehicle) -> str:
    """The text :func:`save_vehicle` writes."""
    import tomli_w
    return "# hydrolink vehicle file (docs/vehicles.md); SI units, pressures absolute\n" + tomli_w.dumps(
        vehicle_document(vehicle))


def save_vehicle(vehicle: Vehicle, path: PathLike) -> Path:
    """Write ``vehicle`` (a Config or a FullVehicle) as a vehicle file; ``load_vehicle``
    reads back an equal one. A FullVehicle split from its config is written with the two
    axles explicit. The file is written whole or not at all."""
    from .output.atomic import atomic_path
    text = dumps_vehicle(vehicle)
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)



@functools.lru_cache(maxsize=None)
def _read_preset(name: str) -> Config:
    # Read once per session: a Config is immutable, and the thesis' studies build presets
    # thousands of times (parsing the file is ~4x the cost of building the model).
    cfg = load_vehicle(VEHICLE_DIR / f"{name}.toml")
    if not isinstance(cfg, Config):  # a shipped file of the wrong type is a packaging bug
        raise RuntimeError(f"{VEHICLE_DIR / name}.toml: expected a roll-plane vehicle, got {type(cfg).__name__}")
    return cfg


_config._preset_reader = _read_preset


def schema_tables() -> str:
    """Markdown tables of every key (unit, default, meaning and range), for docs/vehicles.md
    (tests/python/test_vehicle_file.py checks the document holds them)."""
    def fmt(v: Any) -> str:
        if v is _REQUIRED:
            return "required"
        if v is None:
            return "(absent)"
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, str):
            return f'"{v}"'
        return f"{v:g}" if isinstance(v, float) else str(v)

    def table(title: str, keys: Mapping[str, Key]) -> str:
        rows = [f"#### `{title}`", "", "| key | unit | default | meaning, range |", "|---|---|---|---|"]
        for k, spec in keys.items():
            unit = spec.unit if spec.unit else ("-" if spec.unit == "" else "")
            rows.append(f"| `{k}` | {unit} | {fmt(spec.default)} | {spec.doc} |")
        return "\n".join(rows)

    parts = ["### Roll-plane files (`type = \"roll-plane\"`)", "",
             table("top level", _TOP_ROLL)]
    parts += [table(f"[{s}]", keys) for s, keys in ROLL_PLANE.items()]
    parts += ["### Full-vehicle files (`type = \"full\"`)", "", table("top level", _TOP), table("[body]", FULL_BODY),
              table("[environment]", FULL_ENVIRONMENT), table("[fluid]", ROLL_PLANE["fluid"]),
              table("[hydraulics]", FULL_HYDRAULICS), table("[strut.<name>]", STRUT),
              table("[axle.front], [axle.rear]", AXLE), table("[[circuit]]", CIRCUIT),
              table("[[circuit]] nodes = [{...}]", NODE),
              "### Both types", "", table("damper: \"fixed\", \"multistage\" or a table with type = \"multistage\"", MULTISTAGE),
              table("damper: a table with type = \"table\" (a measured force-velocity curve)", TABLE),
              table("[compressible]", COMPRESSIBLE)]
    return "\n\n".join(parts) + "\n"
