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
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

from . import _core, config as _config, dampers as _dampers, plausibility, schema
from .validity_warning import ModelValidityWarning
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
        # "key = value unit: expected ..." reads as the line the user wrote
        sep = " " if message.startswith("= ") else ": "
        super().__init__(f"{where}: {key}{sep}{message}" if key else f"{where}: {message}")


# -- the keys: every table's from hydrolink.schema ---------------------------------------------

_REQUIRED = schema.REQUIRED
#: One key of the format (a :class:`hydrolink.schema.Param`).
Key = schema.Param


def _roll_plane_keys() -> Dict[str, Dict[str, Key]]:
    """The roll-plane dialect's tables: each key the schema parameter it is (unit, bounds,
    usual range), its default Config's (the thesis' Tables 3.1, 3.2), per side where the
    roll plane has two values."""
    defaults = {f.name: f.default for f in dataclasses.fields(Config)}
    out: Dict[str, Dict[str, Key]] = {}
    for section, aliases in schema.ROLL_PLANE.items():
        out[section] = {}
        for k, alias in aliases.items():
            p = alias.param
            kind = "pair" if k in schema.ROLL_PLANE_PER_SIDE else ("number" if p.kind == "pair" else p.kind)
            doc = f"{alias.symbol}: {p.doc}" if alias.symbol else p.doc
            out[section][k] = dataclasses.replace(
                p, key=k, kind=kind, doc=doc, default=_REQUIRED if k in schema.ROLL_PLANE_REQUIRED else defaults[k])
    return out


#: Roll-plane files: section -> {key: Key}; each key is the Config field of its name.
ROLL_PLANE: Dict[str, Dict[str, Key]] = _roll_plane_keys()
#: Full-vehicle files' tables, as hydrolink.schema declares them.
FULL_BODY = schema.BODY.params
FULL_ENVIRONMENT = schema.ENVIRONMENT.params
FLUID = schema.FLUID.params
FULL_HYDRAULICS = schema.HYDRAULICS.params
AXLE = schema.AXLE.params
STRUT = schema.STRUT.params
MULTISTAGE = schema.MULTISTAGE.params
TABLE = schema.DAMPER_TABLE.params
CIRCUIT = schema.CIRCUIT.params
NODE = schema.NODE.params
COMPRESSIBLE = schema.COMPRESSIBLE.params


def _top_key(key: str, kind: str, default: Any, doc: str) -> Key:
    return Key(key, None if kind == "str" else "", kind, default, doc)


_TOP = {k: _top_key(k, kind, d, doc) for k, kind, d, doc in (
    ("format", "str", _REQUIRED, f"'{FORMAT}'"), ("version", "int", _REQUIRED, f"{VERSION}"),
    ("type", "str", _REQUIRED, "'roll-plane' or 'full'"), ("name", "str", "custom", "a label"),
    ("description", "str", "", "free text (read, not kept)"))}
_TOP_ROLL = dict(_TOP, layout=_top_key("layout", "str", "auto", "'auto', 'unconnected' or 'roll'"))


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

    def __init__(self, file: str, text: str, lines: bool = True):
        self.file, self.text = file, text
        self.lines = _key_lines(text) if lines else {}
        #: (key path, message) of each value outside its usual range, in file order
        self.hints: List[Tuple[str, str]] = []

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
            return self.number(v, spec, kp)
        if spec.kind == "pair":
            if isinstance(v, list):
                if len(v) != 2:
                    raise self.error(kp, f"got {v!r}: expected a number or a [left, right] pair")
                return (self.number(v[0], spec, kp + "[left]"), self.number(v[1], spec, kp + "[right]"))
            return self.number(v, spec, kp)
        if spec.kind == "array":
            if not isinstance(v, list):
                raise self.error(kp, f"got {v!r}: expected a list of numbers in {spec.unit} (or strings with a unit)")
            values = tuple(self.number(x, spec, f"{kp}[{i}]", usual=False) for i, x in enumerate(v))
            if values and spec.plausible is not None:  # the array's largest magnitude, once
                i = max(range(len(values)), key=lambda j: abs(values[j]))
                self.usual(spec, values[i], f"{kp}[{i}]")
            return values
        if spec.kind == "int":
            if isinstance(v, bool) or not isinstance(v, int):
                raise self.error(kp, f"got {v!r}: expected an integer ({spec.doc})")
            self.bounded(spec, float(v), kp, v)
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

    def number(self, v: Any, spec: Key, kp: str, usual: bool = True) -> float:
        """``v`` in SI, within the parameter's hard bounds (an error naming the key, the
        value as written and the range) and, unless ``usual`` is False, checked against its
        usual range (a hint, kept in :attr:`hints`)."""
        unit = spec.unit or ""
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
        inf_ok = spec.bounds is not None and spec.bounds.inf_ok
        if not math.isfinite(x) and not (inf_ok and x > 0):
            raise self.error(kp, f"got {v!r}: expected a finite number" + (" or inf (no stop)" if inf_ok else ""))
        self.bounded(spec, x, kp, v)
        if usual:
            self.usual(spec, x, kp)
        return x

    def bounded(self, spec: Key, x: float, kp: str, written: Any) -> None:
        """An error unless ``x`` is within the parameter's own hard bounds."""
        if spec.bounds is not None and not spec.bounds.contains(x):
            shown = "" if not isinstance(written, str) else f" ({written!r})"
            unit = f" {spec.unit}" if spec.unit else ""
            raise self.error(kp, f"= {x:g}{unit}{shown}: expected {spec.range_text()}")

    def usual(self, spec: Key, x: float, kp: str) -> None:
        """Keep a hint if ``x`` lies outside the parameter's usual range."""
        r = spec.plausible
        if r is not None and not r.contains(x):
            line = self.line(kp)
            where = f"{self.file}:{line}" if line else self.file
            self.hints.append((kp, f"{where}: {plausibility.hint(kp, x, spec.unit or '', r)}"))

    def warn(self) -> None:
        """Every hint as a ModelValidityWarning, at the caller of load_vehicle."""
        for _, message in self.hints:
            warnings.warn(message, ModelValidityWarning, stacklevel=plausibility._stacklevel())

    def with_hints(self, message: str) -> str:
        """A build error's message with the values outside their usual range, which most
        often are what made it (a wrong unit)."""
        if not self.hints:
            return message
        return message + "; outside their usual range (a wrong unit?): " + ", ".join(k for k, _ in self.hints)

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


_INLINE = re.compile(r"([A-Za-z0-9_\-]+)\s*=")


def _key_lines(text: str) -> Dict[str, int]:
    """{dotted key path: its line} from a plain scan of the file (tables, arrays of tables,
    keys; an inline table on a line of its own in a multi-line array, ``nodes = [`` then
    ``{ chamber = ... }``, is ``<key>[j]`` with its keys on that line)."""
    out: Dict[str, int] = {}
    table = ""
    counts: Dict[str, int] = {}
    array: Optional[str] = None  # the key of the multi-line array the scan is in
    item = 0
    for n, line in enumerate(text.splitlines(), 1):
        code = line.split("#", 1)[0]
        if array is not None:
            if code.strip().startswith("{"):
                path = f"{array}[{item}]"
                out.setdefault(path, n)
                for key in _INLINE.findall(code):
                    out.setdefault(f"{path}.{key}", n)
                item += 1
            if code.strip().startswith("]") or code.rstrip().endswith("]") and "{" not in code:
                array = None
            continue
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
            rest = code.split("=", 1)[1].strip()
            if rest.startswith("[") and rest.count("[") > rest.count("]"):
                array, item = _join(table, key), 0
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


def loads_vehicle(text: str, file: str = "<string>", _lines: bool = True) -> Vehicle:
    """:func:`load_vehicle` of the file's text; ``file`` names it in errors."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        m = re.search(r"line (\d+)", str(e))
        raise VehicleFileError(file, "", f"not valid TOML: {e}", int(m.group(1)) if m else None) from None
    r = _Reader(file, text, _lines)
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
    if kind in ("roll-plane", "full"):
        vehicle: Vehicle = _read_roll_plane(r, data) if kind == "roll-plane" else _read_full(r, data)
        object.__setattr__(vehicle, "_source", (file, text))
        return vehicle
    raise r.error("type", "missing (expected 'roll-plane' or 'full')" if kind is _REQUIRED
                  else f"got {kind!r}: expected 'roll-plane' or 'full'")


def _top(r: _Reader, data: Mapping[str, Any], keys: Mapping[str, Key], sections: Sequence[str]) -> Dict[str, Any]:
    r.check_keys(data, list(keys) + list(sections), "")
    return r.values({k: v for k, v in data.items() if k in keys}, keys, "")


# -- what a vehicle uses ------------------------------------------------------------------

#: Strut keys that a file need not give where the vehicle does not use them (a damper that
#: is not the fixed orifice; a custom netlist whose circuits give their own charges).
_CONDITIONAL = ("orifice_area", "gas_volume", "static_pressure")
_STOPS = ("stop_stiffness", "stop_cubic_stiffness", "stop_damping")
_PIPE_COMPRESSIBLE = ("pipe_segments", "inertance_factor", "turbulent_friction", "entry_loss", "exit_loss")


def _unused_compressible(c: CompressibleHydraulics, dampers: Sequence[_dampers.Damper], pipes: bool,
                         rod_chambers: bool) -> Dict[str, str]:
    """{compressible.<key>: why it changes nothing} for this vehicle's hydraulics."""
    out: Dict[str, str] = {}
    if "thermal" not in c.side("gas_model"):
        for k in ("heat_capacity_ratio", "thermal_time_constant"):
            out[k] = "the gas model is polytropic (gas_model = 'thermal' uses it)"
    if c.air_fraction == 0.0:
        out["air_polytropic_index"] = "air_fraction = 0: no air bubbles"
    if c.orifice_transition_pressure is not None:
        out["orifice_laminar_coefficient"] = "orifice_transition_pressure is given (the coefficient derives it)"
    if not any(isinstance(d, MultiStageDamper) for d in dampers):
        out["valve_time_constant"] = "no multi-stage valve (the lag is of a valve's area)"
    if not pipes:
        for k in _PIPE_COMPRESSIBLE + ("laminar_reynolds", "turbulent_reynolds"):
            out[k] = "the netlist has no pipes"
    elif not c.turbulent_friction:
        for k in ("laminar_reynolds", "turbulent_reynolds"):
            out[k] = "turbulent_friction = false: laminar friction at every Reynolds number"
    if not rod_chambers:
        for k in ("rod_column", "rod_dead_volume"):
            out[k] = "no rod-side chamber (chamber I) is in a circuit"
    return {f"compressible.{k}": v for k, v in out.items()}


def _unused_stops(strut: Strut, prefix: str) -> Dict[str, str]:
    if math.isinf(strut.bump_travel) and math.isinf(strut.rebound_travel):
        return {f"{prefix}.{k}": "both travels are inf: the strut has no end stops" for k in _STOPS}
    return {}


def unused_keys(vehicle: Vehicle, strut_names: Optional[Mapping[str, Strut]] = None) -> Dict[str, str]:
    """{key path in the vehicle's file: why it changes nothing} of every key this vehicle
    does not use: a file that gives one is refused with the reason (no dead data), and
    :func:`save_vehicle` writes none. ``strut_names``: the full vehicle's strut types by
    the names the file gives them (default: as save_vehicle names them)."""
    out: Dict[str, str] = {}
    if isinstance(vehicle, Config):
        if not vehicle.tyre_lift_off:
            out["vehicle.tyre_contact_smoothing"] = "tyre_lift_off = false: the linear tyre has no contact law to round"
        sides = vehicle.damper if isinstance(vehicle.damper, tuple) else (vehicle.damper, vehicle.damper)
        if all(d != "fixed" for d in sides):
            out["strut.orifice_area"] = "the damper is not 'fixed' (the multi-stage valve's stage1_area is its orifice)"
        pipes = vehicle.hydraulic_layout != "unconnected"
        if not pipes:
            out.update({f"pipe.{k}": "layout 'unconnected' has no pipes" for k in ("pipe_length", "pipe_diameter")})
        for s in (0, 1):
            out.update(_unused_stops(Strut.from_config(vehicle, s), "strut"))
        out.update(_unused_compressible(vehicle.compressible, sides, pipes, pipes))
        return out
    names = dict(strut_names) if strut_names is not None else {n: s for s, n in _strut_names(vehicle).items()}
    if not vehicle.tyre_lift_off:
        out["environment.tyre_contact_smoothing"] = "tyre_lift_off = false: the linear tyres have no contact law to round"
    if vehicle.pitch_inertia is not None:
        out["body.body_length"] = "pitch_inertia is given (body_length only sets the default m L^2 / 12)"
    layout = vehicle.hydraulic_layout
    if layout in ("unconnected", CUSTOM):
        why = "layout 'unconnected' has no pipes" if layout == "unconnected" else "a custom netlist's pipes are its nodes'"
        out.update({f"hydraulics.{k}": why for k in ("pipe_length", "pipe_diameter")})
    stations = vehicle.station_struts()
    circuits = vehicle.circuits or ()
    for name, strut in names.items():
        kp = f"strut.{name}"
        if strut.damper != "fixed":
            out[f"{kp}.orifice_area"] = "its damper is not 'fixed' (a multi-stage valve's stage1_area is its orifice)"
        out.update(_unused_stops(strut, kp))
        if layout == CUSTOM:
            takes = [ci for ci in circuits if stations[vehicle.stations.index(ci.first_station)] == strut]
            for key, own in (("gas_volume", "gas_volume"), ("static_pressure", "gas_pressure")):
                if not any(getattr(ci, own) is None for ci in takes):
                    out[f"{kp}.{key}"] = (f"every circuit that starts at a {name} strut gives its own {own}" if takes
                                          else f"no circuit starts at a {name} strut (its charge is a circuit's first "
                                          f"chamber's)")
    for i, ci in enumerate(circuits):
        for j, n in enumerate(ci.nodes):
            if n.link != "pipe":
                out.update({f"circuit[{i}].nodes[{j}].{k}": "its link is an orifice, not a pipe"
                            for k in ("pipe_length", "pipe_diameter")})
    if layout == CUSTOM:
        pipes = any(n.link == "pipe" for ci in circuits for n in ci.nodes)
        rods = any(n.chamber.endswith(".rod") for ci in circuits for n in ci.nodes)
    else:
        pipes = rods = layout != "unconnected"
    out.update(_unused_compressible(vehicle.compressible, [s.damper for s in stations], pipes, rods))
    return out


def _refuse_unused(r: _Reader, data: Mapping[str, Any], unused: Mapping[str, str]) -> None:
    """An error for the first key the file gives that the vehicle does not use."""
    for key, why in unused.items():
        if _given(data, key):
            raise r.error(key, f"not used: {why}; drop the key (every key of a vehicle file changes the result)")


def _given(data: Any, key: str) -> bool:
    """The file gives the key path (``strut.front.gas_volume``, ``circuit[1].nodes[0].link``)."""
    node = data
    for part in re.findall(r"[^.\[\]]+|\[\d+\]", key):
        if part.startswith("["):
            i = int(part[1:-1])
            if not isinstance(node, list) or i >= len(node):
                return False
            node = node[i]
        else:
            if not isinstance(node, dict) or part not in node:
                return False
            node = node[part]
    return True


def _missing_used(r: _Reader, absent: Sequence[str], unused: Mapping[str, str]) -> None:
    """An error for a conditional key the file left out that the vehicle uses."""
    for key in absent:
        if key not in unused:
            raise r.error(key, "missing (the vehicle uses it: " + (
                "the strut's damper is 'fixed')" if key.endswith("orifice_area") else
                "a circuit that starts at this strut takes its charge, or a named layout's accumulators are the struts')"))


def _build(r: _Reader, make: Any, key_of: Any) -> Any:
    """``make()`` with the usual-range hints already given (they name where the value was
    written); a core's ValueError as a file error at ``key_of(message)``, with the hints."""
    r.warn()
    try:
        with plausibility.deferred():
            return make()
    except ValueError as e:
        raise r.error(key_of(str(e)), r.with_hints(str(e))) from None


def _warn_chambers(r: _Reader, vehicle: Vehicle) -> None:
    """The vehicle's chambers that empty before their end stops (``chamber_travel``), each a
    ModelValidityWarning at the line of its key (or of [compressible], or the file)."""
    for key, message in vehicle.chamber_travel():
        line = r.line(key)
        where = f"{r.file}:{line}" if line else r.file
        warnings.warn(f"{where}: {message}", ModelValidityWarning, stacklevel=plausibility._stacklevel())


# -- reading a roll-plane file ---------------------------------------------------------------

def _read_roll_plane(r: _Reader, data: Mapping[str, Any]) -> Config:
    top = _top(r, data, _TOP_ROLL, list(ROLL_PLANE) + ["damper", "compressible"])
    fields: Dict[str, Any] = {"name": top["name"], "layout": top["layout"]}
    where: Dict[str, str] = {"name": "name", "layout": "layout"}
    defaults = {f.name: f.default for f in dataclasses.fields(Config)}
    absent: List[str] = []
    for section, keys in ROLL_PLANE.items():
        table = r.table(data.get(section, {}), section)
        relaxed = {k: dataclasses.replace(p, default=defaults[k]) if k == "orifice_area" else p for k, p in keys.items()}
        fields.update(r.values(table, relaxed, section))
        absent += [f"{section}.{k}" for k in keys if k == "orifice_area" and k not in table]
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

    def key_of(message: str) -> str:
        field = _field_key(message, "")
        base = field.split("[")[0].split(".")[0]
        key = where.get(base, "")
        return key + field[len(base):] if key else ""

    cfg: Config = _build(r, lambda: Config(**fields), key_of)
    _warn_chambers(r, cfg)
    unused = unused_keys(cfg)
    _refuse_unused(r, data, unused)
    _missing_used(r, absent, unused)
    return cfg


_FULL_SECTIONS = ["body", "environment", "fluid", "hydraulics", "strut", "axle", "circuit", "compressible"]


# -- reading a full-vehicle file -------------------------------------------------------------

def _read_full(r: _Reader, data: Mapping[str, Any]) -> FullVehicle:
    top = _top(r, data, _TOP, _FULL_SECTIONS)
    body = r.values(r.table(data.get("body", {}), "body"), FULL_BODY, "body")
    env = r.values(r.table(data.get("environment", {}), "environment"), FULL_ENVIRONMENT, "environment")
    fluid = r.values(r.table(data.get("fluid", {}), "fluid"), FLUID, "fluid")
    hyd = r.values(r.table(data.get("hydraulics", {}), "hydraulics"), FULL_HYDRAULICS, "hydraulics")
    struts_data = r.table(_need(r, data, "strut"), "strut")
    struts: Dict[str, Strut] = {}
    absent: List[str] = []
    placeholders = {f.name: f.default for f in dataclasses.fields(Strut)}
    strut_keys = {k: dataclasses.replace(p, default=placeholders[k]) if k in _CONDITIONAL else p for k, p in STRUT.items()}
    for name, sd in struts_data.items():
        kp = f"strut.{name}"
        t = r.table(sd, kp)
        vals = r.values({k: v for k, v in t.items() if k != "damper"}, strut_keys, kp)
        absent += [f"{kp}.{k}" for k in _CONDITIONAL if k not in t]
        vals["damper"] = r.damper(t.get("damper", "fixed"), f"{kp}.damper")
        try:
            with plausibility.deferred():
                struts[name] = Strut(**vals, name=name)
        except ValueError as e:
            raise r.error(f"{kp}.{_field_key(str(e), '')}", str(e)) from None
    axles_data = r.table(_need(r, data, "axle"), "axle")
    if not 2 <= len(axles_data) <= _core.MAX_AXLES:
        raise r.error("axle", f"{len(axles_data)} [axle.<name>] tables: expected 2 to {_core.MAX_AXLES}, front first "
                      f"(e.g. [axle.front], [axle.rear])")
    axles = []
    station_struts: List[str] = []  # the strut type's name at each station
    for i, pos in enumerate(axles_data):
        kp = f"axle.{pos}"
        t = r.table(axles_data[pos], kp)
        middle = 0 < i < len(axles_data) - 1
        if "position" in t and not middle:
            raise r.error(f"{kp}.position", f"given for the {'first' if i == 0 else 'last'} axle, which is at "
                          f"{'0' if i == 0 else 'body.wheelbase'} (only an axle between them has a position)")
        if middle and "position" not in t:
            raise r.error(f"{kp}.position", "missing: an axle between the first and the last is placed by its "
                          "distance behind the first [m]")
        vals = r.values(t, AXLE, kp)
        vals["name"] = pos
        choice = vals["strut"]
        station_struts.extend(choice if isinstance(choice, list) else [choice, choice])
        vals["strut"] = _strut_choice(r, choice, struts, f"{kp}.strut")
        try:
            with plausibility.deferred():
                axles.append(Axle(**vals))
        except ValueError as e:
            raise r.error(f"{kp}.{_field_key(str(e), '')}", str(e)) from None
    for name in struts:
        if name not in station_struts:
            raise r.error(f"strut.{name}", f"not used: no axle's strut is {name!r}; drop the table (every key of a "
                          f"vehicle file changes the result)")
    layout = hyd["layout"]
    circuits: Optional[Tuple[Circuit, ...]] = None
    if layout == CUSTOM:
        circuits = tuple(_read_circuits(r, _need(r, data, "circuit")))
    elif layout not in FULL_LAYOUTS:
        raise r.error("hydraulics.layout", f"got {layout!r}: expected one of {', '.join(map(repr, FULL_LAYOUTS + (CUSTOM,)))}")
    elif "circuit" in data:
        raise r.error("circuit", f"given with hydraulics.layout = {layout!r}: expected layout = 'custom' with circuits")
    compressible = r.compressible(data)

    def make() -> FullVehicle:
        return FullVehicle(axles=tuple(axles), layout=layout, circuits=circuits, name=top["name"],
                           body_mass=body["mass"], roll_inertia=body["roll_inertia"],
                           pitch_inertia=body["pitch_inertia"], body_length=body["body_length"],
                           wheelbase=body["wheelbase"], cg_to_front=body["cg_to_front"],
                           roll_centre_height=body["roll_centre_height"], pitch_centre_height=body["pitch_centre_height"],
                           **env, **fluid, pipe_length=hyd["pipe_length"], pipe_diameter=hyd["pipe_diameter"],
                           levelling_time_constant=hyd["levelling_time_constant"], compressible=compressible)

    def key_of(message: str) -> str:
        return _full_key(message, station_struts, list(axles_data))

    vehicle: FullVehicle = _build(r, make, key_of)
    _warn_chambers(r, vehicle)
    unused = unused_keys(vehicle, struts)
    _refuse_unused(r, data, unused)
    _missing_used(r, absent, unused)
    return vehicle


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


def _read_circuits(r: _Reader, data: Any) -> List[Circuit]:
    if not isinstance(data, list) or not data:
        raise r.error("circuit", f"got {data!r}: expected one or more [[circuit]] tables")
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
                with plausibility.deferred():
                    nodes.append(Node(**nv))
            except ValueError as e:
                raise r.error(f"{nkp}.{_field_key(str(e), '')}", str(e)) from None
        try:  # an absent charge stays None: the first chamber's strut's, read when the vehicle is built
            with plausibility.deferred():
                out.append(Circuit(gas_volume=vals["gas_volume"], gas_pressure=vals["gas_pressure"], nodes=tuple(nodes)))
        except ValueError as e:
            raise r.error(f"{kp}.{_field_key(str(e), '')}", str(e)) from None
    return out


def _full_key(message: str, station_struts: Sequence[str], axle_names: Sequence[str]) -> str:
    """The key path of a full-vehicle error from the core's field name: "head_area[FL]" is
    the strut type's at FL, "rear.mass" the rear axle's."""
    stations = _core.station_names(list(axle_names))
    m = re.match(r"(\w+)\[([A-Z][LR])\]", message)
    if m and m.group(2) in stations:
        return f"strut.{station_struts[stations.index(m.group(2))]}.{m.group(1)}"
    m = re.match(r"(\w+)\.(\w+)", message)
    if m and m.group(1) in axle_names:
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
        return _drop_unused(_roll_plane_document(vehicle), unused_keys(vehicle))
    if isinstance(vehicle, FullVehicle):
        return _drop_unused(_full_document(vehicle), unused_keys(vehicle))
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
    body: Dict[str, Any] = {"mass": v.body_mass, "roll_inertia": v.roll_inertia}
    if v.pitch_inertia is not None:
        body["pitch_inertia"] = v.pitch_inertia
    body["body_length"] = v.body_length
    body["wheelbase"] = v.wheelbase
    if v.cg_to_front is not None:
        body["cg_to_front"] = v.cg_to_front
    body["roll_centre_height"] = v.roll_centre_height
    if v.pitch_centre_height is not None:
        body["pitch_centre_height"] = v.pitch_centre_height
    doc: Dict[str, Any] = {"format": FORMAT, "version": VERSION, "type": "full", "name": v.label, "body": body,
                           "environment": {k: getattr(v, k) for k in FULL_ENVIRONMENT},
                           "fluid": {k: getattr(v, k) for k in FLUID},
                           "hydraulics": {"layout": v.hydraulic_layout, "pipe_length": v.pipe_length,
                                          "pipe_diameter": v.pipe_diameter,
                                          "levelling_time_constant": v.levelling_time_constant}}
    names = _strut_names(v)
    doc["strut"] = {n: dict({k: getattr(s, k) for k in STRUT if k != "damper"}, damper=_damper_doc(s.damper))
                    for s, n in names.items()}
    doc["axle"] = {}
    for pos, a in zip(v.axle_names, v.axles):
        left, right = a.struts()
        doc["axle"][pos] = {**({} if a.position is None else {"position": a.position}),
                            "mass": a.mass, "roll_inertia": a.roll_inertia,
                            **{k: _pair_value(getattr(a, k)) for k in ("tyre_stiffness", "tyre_damping",
                                                                       "strut_half_track", "tyre_half_track")},
                            "struts_per_station": a.struts_per_station, "anti_roll_stiffness": a.anti_roll_stiffness,
                            "strut": names[left] if left == right else [names[left], names[right]]}
    if v.circuits is not None:
        doc["circuit"] = [{**{k: x for k, x in (("gas_volume", ci.gas_volume), ("gas_pressure", ci.gas_pressure))
                              if x is not None}, "nodes": [_node_doc(n) for n in ci.nodes]} for ci in v.circuits]
    doc["compressible"] = _compressible_doc(v.compressible)
    return doc


def _strut_names(v: FullVehicle) -> Dict[Strut, str]:
    """The full vehicle's strut types and their names in its file: the name each was read
    with (``Strut.name``), else the station where it first stands (FL, FR, RL, RR)."""
    names: Dict[Strut, str] = {}
    for station, s in zip(v.stations, v.station_struts()):
        if s not in names:
            names[s] = s.name or station
    return names


def _drop_unused(doc: Dict[str, Any], unused: Mapping[str, str]) -> Dict[str, Any]:
    """``doc`` without the keys the vehicle does not use (what the reader refuses)."""
    for key in unused:
        parts = re.findall(r"[^.\[\]]+|\[\d+\]", key)
        node: Any = doc
        for part in parts[:-1]:
            node = node[int(part[1:-1])] if part.startswith("[") else node.get(part, {}) if isinstance(node, dict) else {}
        if isinstance(node, dict):
            node.pop(parts[-1], None)
    return doc


def _node_doc(n: Node) -> Dict[str, Any]:
    out: Dict[str, Any] = {"chamber": n.chamber, "parent": n.parent, "link": n.link}
    if n.link == "pipe":
        out.update(pipe_length=n.pipe_length, pipe_diameter=n.pipe_diameter)
    return out


def dumps_vehicle(vehicle: Vehicle) -> str:
    """The text :func:`save_vehicle` writes: a vehicle read from a file is that file with
    its changed values replaced and the keys it no longer uses dropped (comments, unit
    strings, key and strut names and layout kept: a value as written where it is unchanged);
    any other, the document in SI numbers."""
    doc = vehicle_document(vehicle)
    source = vehicle._source
    if source is not None:
        import tomlkit
        text = source[1]
        merged = tomlkit.parse(text)
        _merge(merged, doc, "", "full" if isinstance(vehicle, FullVehicle) else "roll-plane")
        return tomlkit.dumps(merged)
    import tomli_w
    return "# hydrolink vehicle file (docs/vehicles.md); SI units, pressures absolute\n" + tomli_w.dumps(doc)


def _param_at(path: str, kind: str) -> Optional[Key]:
    """The declaration of the key at ``path`` of a file of ``kind`` (None: a format key or
    a structural one without a declaration)."""
    if kind == "roll-plane":
        section, _, key = path.partition(".")
        if section in ROLL_PLANE and key in ROLL_PLANE[section]:
            return ROLL_PLANE[section][key]
        if path.startswith("damper"):
            path = "strut.*." + re.sub(r"^damper(\[\w+\])?", "damper", path)
    try:
        return schema.lookup(path)
    except KeyError:
        return _TOP_ROLL.get(path)


def _same(written: Any, value: Any, param: Optional[Key]) -> bool:
    """The value as the file writes it (a number, a string with a unit, a pair or array of
    them) is ``value``."""
    unit = (param.unit or "") if param is not None else ""
    if isinstance(written, list) and isinstance(value, list):
        return len(written) == len(value) and all(_same(w, v, param) for w, v in zip(written, value))
    if isinstance(written, str) and isinstance(value, (int, float)) and not isinstance(value, bool):
        try:
            return _to_si(written, unit) == value
        except ValueError:
            return False
    if isinstance(written, bool) or isinstance(value, bool):
        return written is value
    if isinstance(written, (int, float)) and isinstance(value, (int, float)):
        return float(written) == float(value)
    return bool(written == value)


def _without_defaults(doc: Mapping[str, Any], path: str, kind: str) -> Dict[str, Any]:
    """``doc`` without the keys whose value is their declared default (a table the file did
    not have is added with what differs only)."""
    out: Dict[str, Any] = {}
    for key, value in doc.items():
        kp = _join(path, key)
        if isinstance(value, dict):
            inner = _without_defaults(value, kp, kind)
            if inner:
                out[key] = inner
            continue
        param = _param_at(kp, kind)
        if param is None or param.default is _REQUIRED or not _same(param.default, value, param):
            out[key] = value
    return out


def _merge(src: Any, doc: Mapping[str, Any], path: str, kind: str) -> None:
    """Edit the parsed file ``src`` (tomlkit) in place into ``doc``: keep every item whose
    value is unchanged, replace the changed ones, add the new ones (unless a default the
    file left out), drop those ``doc`` has not (``description`` aside: free text)."""
    for key in [k for k in src if k not in doc and not (path == "" and k == "description")]:
        del src[key]
    for key, value in doc.items():
        kp = _join(path, key)
        if isinstance(value, dict):
            if key in src and isinstance(src[key], dict):
                _merge(src[key], value, kp, kind)
            else:
                given = _without_defaults(value, kp, kind)
                if given:
                    src[key] = given
        elif isinstance(value, list) and value and all(isinstance(x, dict) for x in value):
            old = src.get(key)
            if isinstance(old, list) and len(old) == len(value) and all(isinstance(x, dict) for x in old):
                for i, (o, v) in enumerate(zip(old, value)):
                    _merge(o, v, f"{kp}[{i}]", kind)
            else:
                src[key] = value
        elif key in src:
            if not _same(src[key].unwrap() if hasattr(src[key], "unwrap") else src[key], value, _param_at(kp, kind)):
                src[key] = value
        else:
            param = _param_at(kp, kind)
            if param is None or param.default is _REQUIRED or not _same(param.default, value, param):
                src[key] = value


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


# -- parameters by key path ----------------------------------------------------------------

_PART = re.compile(r"[^.\[\]]+|\[\d+\]")


def _walk(doc: Any, path: str) -> Tuple[Any, Union[str, int]]:
    """(the table or array holding ``path``'s last part, that part) in a document."""
    parts = _PART.findall(path)
    if not parts or "".join(p if p.startswith("[") else "." + p for p in parts).lstrip(".") != path:
        raise ValueError(f"path: expected a key path as a vehicle file spells it (e.g. 'axle.front.tyre_stiffness', "
                         f"'circuit[2].gas_volume'), got {path!r}")
    node = doc
    for part in parts[:-1]:
        key: Union[str, int] = int(part[1:-1]) if part.startswith("[") else part
        if isinstance(key, int):
            if not isinstance(node, list) or key >= len(node):
                raise KeyError(path)
        elif not isinstance(node, dict) or key not in node:
            raise KeyError(path)
        node = node[key]
    last = parts[-1]
    return node, int(last[1:-1]) if last.startswith("[") else last


def _file_path(vehicle: Vehicle, doc: Any, path: str) -> str:
    """``path`` as the vehicle's file spells it: a roll-plane file writes the schema's paths
    in its own dialect (``body.mass`` is its ``vehicle.sprung_mass``; ROLL_PLANE says which is
    which, ``*`` standing for the one axle's or strut's name, which may be left out)."""
    if not isinstance(vehicle, Config):
        return path
    try:
        _walk(doc, path)
        return path
    except (KeyError, IndexError, TypeError):
        pass
    parts = path.split(".")
    for section, aliases in schema.ROLL_PLANE.items():
        for key, alias in aliases.items():
            want = alias.path.split(".")
            for pattern in (want, [w for w in want if w != "*"]):
                if len(pattern) == len(parts) and all(w in ("*", p) for w, p in zip(pattern, parts)):
                    return f"{section}.{key}"
    return path


def get_parameter(vehicle: Vehicle, path: str) -> Any:
    """The value (SI; a per-side value as (left, right)) at a key path of the vehicle's file:
    ``get_parameter(truck, "axle.front.tyre_stiffness")``. ValueError naming the path (and,
    for a key the vehicle does not use, why)."""
    doc = vehicle_document(vehicle)
    path = _file_path(vehicle, doc, path)
    try:
        node, key = _walk(doc, path)
        value = node[key]
    except (KeyError, IndexError, TypeError):
        why = unused_keys(vehicle).get(path)
        if why:
            raise ValueError(f"{path}: not used by this vehicle: {why}") from None
        near = difflib.get_close_matches(path, [p for p, _ in _leaf_paths(doc)], n=3, cutoff=0.6)
        raise ValueError(f"{path}: no such parameter in this vehicle" +
                         (f" (did you mean {', '.join(map(repr, near))}?)" if near else "")) from None
    return tuple(value) if isinstance(value, list) and len(value) == 2 and all(
        isinstance(x, float) for x in value) else value


def _leaf_paths(doc: Any, prefix: str = "") -> List[Tuple[str, Any]]:
    out: List[Tuple[str, Any]] = []
    if isinstance(doc, dict):
        for k, v in doc.items():
            out += _leaf_paths(v, _join(prefix, k))
    elif isinstance(doc, list) and doc and all(isinstance(x, dict) for x in doc):
        for i, v in enumerate(doc):
            out += _leaf_paths(v, f"{prefix}[{i}]")
    else:
        out.append((prefix, doc))
    return out


def replace_parameters(vehicle: Vehicle, changes: Mapping[str, Any]) -> Vehicle:
    """A new vehicle with the values at the given key paths changed, validated as its file
    would be (each error and usual-range warning names the path): ``{"body.mass": 12e3,
    "strut.rear.static_pressure": "30 bar"}``. Values are SI numbers or strings with a unit;
    a per-side value a (left, right) pair."""
    if not isinstance(changes, Mapping):
        raise ValueError(f"changes: expected a mapping of key paths to values, got {type(changes).__name__}")
    doc = vehicle_document(vehicle)
    for path, value in changes.items():
        if not isinstance(path, str):
            raise ValueError(f"changes: expected key paths (strings) as keys, got {path!r}")
        path = _file_path(vehicle, doc, path)
        try:
            node, key = _walk(doc, path)
        except KeyError:  # a table the document has not (an absent optional key's parent): made
            parts = _PART.findall(path)
            node = doc
            for part in parts[:-1]:
                if part.startswith("[") or not isinstance(node, dict):
                    raise ValueError(f"{path}: no such parameter in this vehicle") from None
                node = node.setdefault(part, {})
            key = parts[-1]
        if isinstance(key, int) or not isinstance(node, dict):
            raise ValueError(f"{path}: expected the path of a key, not of a table or an array element")
        node[key] = list(value) if isinstance(value, tuple) else value
    import tomli_w
    while True:
        try:
            text = tomli_w.dumps(doc)
        except (TypeError, ValueError) as e:
            raise ValueError(f"changes: a value TOML cannot hold ({e}): expected numbers, strings with units, "
                             f"booleans or (left, right) pairs") from None
        try:
            new = loads_vehicle(text, "replace", _lines=False)
            break
        except VehicleFileError as e:
            # a key the changes left unused (a damper's orifice once the damper is a valve):
            # dropped, unless the changes set it themselves
            if ": not used: " not in str(e) or e.key in changes or not e.key:
                raise
            node, key = _walk(doc, e.key)
            del node[key]
    object.__setattr__(new, "_source", vehicle._source)
    if isinstance(vehicle, Config) and isinstance(new, Config):
        object.__setattr__(new, "_preset", vehicle._preset)
    return new


_config._path_get = get_parameter
_config._path_replace = replace_parameters


def schema_tables() -> str:
    """Markdown tables of every key (unit, default, allowed and usual range, meaning), for
    docs/vehicles.md (tests/python/test_vehicle_file.py checks the document holds them)."""
    table = schema.markdown_table
    parts = ["### Roll-plane files (`type = \"roll-plane\"`)", "",
             table("top level", _TOP_ROLL)]
    parts += [table(f"[{s}]", keys) for s, keys in ROLL_PLANE.items()]
    parts += ["### Full-vehicle files (`type = \"full\"`)", "", table("top level", _TOP), table("[body]", FULL_BODY),
              table("[environment]", FULL_ENVIRONMENT), table("[fluid]", FLUID),
              table("[hydraulics]", FULL_HYDRAULICS), table("[strut.<name>]", STRUT),
              table("[axle.<name>] (2 to 4, front first)", AXLE), table("[[circuit]]", CIRCUIT),
              table("[[circuit]] nodes = [{...}]", NODE),
              "### Both types", "", table("damper: \"fixed\", \"multistage\" or a table with type = \"multistage\"", MULTISTAGE),
              table("damper: a table with type = \"table\" (a measured force-velocity curve)", TABLE),
              table("[compressible]", COMPRESSIBLE)]
    return "\n\n".join(parts) + "\n"
