"""The vehicle's parameters, each declared once: the key users write in a vehicle file, its
unit, default, hard bounds (an error outside), plausible range (a warning outside: "is the
unit right?") and one line of doc.

    >>> schema.lookup("axle.front.tyre_stiffness").unit
    'N/m'

A parameter is addressed by the path a file spells: ``body.mass``,
``axle.front.tyre_stiffness``, ``strut.rear.orifice_area``, ``circuit[2].gas_volume``,
``circuit[0].nodes[1].pipe_diameter``, ``strut.corner.damper.crack_pressure``,
``compressible.bulk_modulus``. A table's declaration names the places it stands in a file
with ``*`` for a name the user chooses (``strut.*``) and ``[]`` for an array of tables
(``circuit[]``).

What is generated from this module or reads it: the vehicle-file reader and writer
(:mod:`hydrolink.vehicle_file`: which keys a table has, their units, defaults, bounds and
the warnings at ``file:line: key``), the plausibility table of the Python API
(:data:`hydrolink.plausibility.RANGES`), the defaults of the compressible and damper
parameter classes, and the reference tables of docs/vehicles.md and docs/parameters.md.
The roll-plane file dialect (``type = "roll-plane"``) names the same parameters by its own
keys; :data:`ROLL_PLANE` maps each of them onto its declaration here.

Hard bounds that relate two parameters (``rod_side_area < head_area``, a strut inboard of
its tyre, ``cg_to_front < wheelbase``, a gas charge that can carry the static load) are the
C++ core's checks (``validate()`` in cpp/src/core/params.cpp, the static equilibrium); the
bounds here are each parameter's own. tests/python/test_schema.py checks that the core
refuses what these bounds refuse.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from typing import Any, Dict, Iterator, Mapping, Optional, Tuple

__all__ = ["Bounds", "Plausible", "Param", "Table", "TABLES", "ROLL_PLANE", "REQUIRED", "lookup", "table_for",
           "default"]


class _Required:
    def __repr__(self) -> str:
        return "REQUIRED"


#: The default of a key a file must give.
REQUIRED: Any = _Required()


@dataclass(frozen=True)
class Bounds:
    """A parameter's own hard range: ``low`` to ``high``, each end open or closed; a value
    outside is an error. ``inf_ok``: +inf is allowed (an end stop's travel: no stop)."""

    low: float = -math.inf
    high: float = math.inf
    low_open: bool = False
    high_open: bool = False
    inf_ok: bool = False

    def contains(self, value: float) -> bool:
        if math.isnan(value):
            return False
        if math.isinf(value):
            return self.inf_ok and value > 0
        above = value > self.low if self.low_open else value >= self.low
        below = value < self.high if self.high_open else value <= self.high
        return above and below

    def describe(self) -> str:
        """"> 0", ">= 0", "in (0, 1]", with ", or inf (none)" where inf is allowed."""
        if math.isinf(self.high) and math.isinf(self.low):
            text = "finite"
        elif math.isinf(self.high):
            text = f"{'>' if self.low_open else '>='} {self.low:g}"
        elif math.isinf(self.low):
            text = f"{'<' if self.high_open else '<='} {self.high:g}"
        else:
            text = f"in {'(' if self.low_open else '['}{self.low:g}, {self.high:g}{')' if self.high_open else ']'}"
        return text + (" (inf: none)" if self.inf_ok else "")


POSITIVE = Bounds(0.0, low_open=True)
NONNEGATIVE = Bounds(0.0)
TRAVEL = Bounds(0.0, low_open=True, inf_ok=True)


def _interval(text: str) -> Bounds:
    """Bounds from "(0, 1]", "[1, 1.7]", "[0, 1)"."""
    m = re.fullmatch(r"([(\[])\s*([-\w.+]+)\s*,\s*([-\w.+]+)\s*([)\]])", text)
    assert m, text
    return Bounds(float(m.group(2)), float(m.group(3)), m.group(1) == "(", m.group(4) == ")")


@dataclass(frozen=True)
class Plausible:
    """The usual range of a parameter on road vehicles of this kind (wheeled, on
    hydro-pneumatic or gas-spring struts, from a small car to a heavy truck): ``low <=
    |value| <= high``; ``why`` says what lies at its ends; ``zero_ok``: 0 is a deliberate
    choice (nothing there) and is not flagged. The ranges are wide on purpose, about a
    factor of 3 beyond that span, so that a value outside is more likely a unit than a
    design."""

    low: float
    high: float
    why: str
    zero_ok: bool = False

    def contains(self, value: float) -> bool:
        magnitude = abs(value)
        return (self.zero_ok and magnitude == 0.0) or math.isinf(magnitude) or self.low <= magnitude <= self.high

    def describe(self, unit: str) -> str:
        return f"{self.low:g} to {self.high:g} {unit}".rstrip()


@dataclass(frozen=True)
class Param:
    """One parameter. ``unit``: its SI unit as pint spells it ("" dimensionless, None: not a
    number); ``kind``: "number", "pair" (a number or [left, right]), "int", "bool", "str",
    "array" (a list of numbers), or a kind the reader resolves itself ("strut", "nodes",
    "damper", "gas_model"); ``default``: :data:`REQUIRED`, None (absent: derived, as
    ``doc`` says) or the value."""

    key: str
    unit: Optional[str]
    kind: str
    default: Any
    doc: str
    bounds: Optional[Bounds] = None
    plausible: Optional[Plausible] = None

    @property
    def numeric(self) -> bool:
        return self.kind in ("number", "pair", "int", "array")

    def range_text(self) -> str:
        """The hard range as the docs and errors say it."""
        if self.bounds is None:
            return ""
        return self.bounds.describe() + (f" {self.unit}" if self.unit and self.bounds.describe() != "finite" else "")


@dataclass(frozen=True)
class Table:
    """One table of a vehicle file: ``path`` with ``*`` for a user's name and ``[]`` for an
    array of tables (``strut.*``, ``circuit[]``), its parameters by key, and one line of doc."""

    path: str
    doc: str
    params: Dict[str, Param] = field(default_factory=dict)

    def __iter__(self) -> Iterator[Param]:
        return iter(self.params.values())

    def __getitem__(self, key: str) -> Param:
        return self.params[key]

    def __contains__(self, key: object) -> bool:
        return key in self.params


def _table(path: str, doc: str, *params: Param) -> Table:
    return Table(path, doc, {p.key: p for p in params})


def _p(key: str, unit: Optional[str], default: Any, doc: str, bounds: Optional[Bounds] = None,
       plausible: Optional[Tuple[float, float, str]] = None, zero_ok: bool = False, kind: str = "number") -> Param:
    return Param(key, unit, kind, default, doc, bounds,
                 None if plausible is None else Plausible(plausible[0], plausible[1], plausible[2], zero_ok))


_STRUT_AREA = (1e-4, 0.1, "an 11 mm to a 36 cm bore (the thesis 19 cm)")
_ORIFICE = (1e-7, 5e-3, "0.1 mm^2 (a car's bleed) to 50 cm^2 (the thesis 3 cm^2)")
_GAS_VOLUME = (5e-5, 0.05, "a car's 0.4 L sphere to a truck's 20 L accumulator (the thesis 6.7 L)")
_GAS_PRESSURE = (2e5, 3e7, "absolute: gas springs from 2 bar to hydro-pneumatic struts at 300 bar")
_PIPE_LENGTH = (0.1, 30.0, "across one axle to the length of an articulated truck")
_PIPE_DIAMETER = (2e-3, 0.1, "a 2 mm hose to a 10 cm pipe (the thesis 3 cm)")
_CENTRE_HEIGHT = (0.01, 3.0, "c.g. above the axis: a few cm (car) to 1-2 m (tall truck)")
_VALVE_PRESSURE = (1e4, 5e7, "0.1 bar to 500 bar across a damper valve (the thesis 1.5 bar)")

BODY = _table(
    "body", "the sprung body: mass, inertias, where its c.g. sits between the axles",
    _p("mass", "kg", REQUIRED, "the body (sprung) mass", POSITIVE, (100.0, 1e5, "a small car's body (~800 kg) to a 40 t truck's")),
    _p("roll_inertia", "kg m^2", REQUIRED, "body roll inertia about its c.g.", POSITIVE,
       (50.0, 5e5, "a car's roll inertia (~400) to a loaded truck's")),
    _p("pitch_inertia", "kg m^2", None, "body pitch inertia (absent: m L^2 / 12 of body_length)", POSITIVE,
       (100.0, 2e6, "a car's (~1500) to a loaded coach's")),
    _p("body_length", "m", 11.0, "for the default pitch inertia", POSITIVE, (2.0, 25.0, "a city car to an articulated bus")),
    _p("wheelbase", "m", REQUIRED, "first axle to last", POSITIVE,
       (1.5, 15.0, "a city car's (~2.3 m) to a long coach's (the default 6 m)")),
    _p("cg_to_front", "m", None, "a: c.g. behind the front axle, < wheelbase (absent: wheelbase / 2)", POSITIVE,
       (0.2, 15.0, "as wheelbase")),
    _p("roll_centre_height", "m", REQUIRED, "c.g. above the roll axis", NONNEGATIVE, _CENTRE_HEIGHT, zero_ok=True),
    _p("pitch_centre_height", "m", None, "c.g. above the pitch axis (absent: roll_centre_height)", NONNEGATIVE,
       _CENTRE_HEIGHT, zero_ok=True),
)

ENVIRONMENT = _table(
    "environment", "gravity and the tyres' contact law",
    _p("gravity", "m/s^2", 9.81, "g", POSITIVE, (9.7, 9.9, "on the Earth's surface 9.76 to 9.83")),
    _p("gravity_moments", None, True, "include the m g h theta and m g h phi moments (eq 4.3)", kind="bool"),
    _p("tyre_lift_off", None, True, "the tyres can only push (false: the thesis' linear tyres that can pull)", kind="bool"),
    _p("tyre_contact_smoothing", "", 0.01,
       "width of the contact law's rounding, a share of the static tyre load (0: the exact kink)", _interval("[0, 1]")),
)

FLUID = _table(
    "fluid", "the oil and the gas law",
    _p("density", "kg/m^3", 797.0, "of the oil", POSITIVE, (600.0, 1200.0, "mineral oils ~850, water-glycol ~1070")),
    _p("viscosity", "Pa s", 0.6, "dynamic, of the oil", POSITIVE, (1e-3, 5.0, "hot thin oil to cold thick oil (the thesis 0.6)")),
    _p("discharge_coefficient", "", 0.7, "C_d of the orifices", _interval("(0, 1]"),
       (0.4, 1.0, "sharp-edged orifices ~0.6, rounded ones up to 1")),
    _p("polytropic_index", "", 1.38, "n of the gas (isothermal to beyond adiabatic)", _interval("[1, 1.7]")),
    _p("atmospheric_pressure", "Pa", 101300.0, "absolute", POSITIVE, (5e4, 1.1e5, "5500 m altitude to sea level (absolute)")),
)

HYDRAULICS = _table(
    "hydraulics", "the layout that joins the struts' chambers, and self-levelling",
    _p("layout", None, "unconnected", "'unconnected', 'roll', 'pitch', 'x' or 'custom' (the [[circuit]]s)", kind="str"),
    _p("pipe_length", "m", 1.5, "of each pipe of a named layout", POSITIVE, _PIPE_LENGTH),
    _p("pipe_diameter", "m", 0.03, "inner, of each pipe of a named layout", POSITIVE, _PIPE_DIAMETER),
    _p("levelling_time_constant", "s", 0.0, "self-levelling valves' time constant (0: none)", NONNEGATIVE,
       (0.1, 1000.0, "a fast valve (~1 s) to a slow pump"), zero_ok=True),
)

AXLE = _table(
    "axle.*", "one beam axle with its two wheel stations, front first ([axle.front], [axle.rear]; 2 to 4 axles, "
    "their names' initials naming the stations: FL, FR, ...)",
    _p("position", "m", None, "behind the first axle, of an axle between the first and the last (the first is at 0, "
       "the last at body.wheelbase)", POSITIVE, (0.5, 15.0, "a tandem's leading axle ~1.3 m ahead of its trailing one")),
    _p("mass", "kg", REQUIRED, "unsprung mass of the axle", POSITIVE, (10.0, 2e4, "a car's axle (~50 kg) to a truck's tandem; "
                                                                       "the thesis 3616 kg")),
    _p("roll_inertia", "kg m^2", REQUIRED, "axle roll inertia about its centre", POSITIVE,
       (5.0, 5e4, "a car's axle to a truck's; the thesis 3820")),
    _p("tyre_stiffness", "N/m", REQUIRED, "per wheel", POSITIVE,
       (5e4, 2e7, "one car tyre (~2e5) to four truck tyres a side (the thesis 3.6e6)"), kind="pair"),
    _p("tyre_damping", "N s/m", 0.0, "per wheel", NONNEGATIVE, (10.0, 1e5, "tyres are lightly damped (the thesis 9500)"),
       zero_ok=True, kind="pair"),
    _p("strut_half_track", "m", REQUIRED, "strut to the body's centre plane, < tyre_half_track", POSITIVE,
       (0.2, 2.0, "half the track of a narrow car's to a wide truck's (legal width 2.6 m)"), kind="pair"),
    _p("tyre_half_track", "m", REQUIRED, "tyre to the axle's centre", POSITIVE, (0.3, 2.0, "as strut_half_track; the thesis 1.03 m"),
       kind="pair"),
    _p("struts_per_station", "", 1, "identical struts at each wheel station", _interval("[1, 1000]"), kind="int"),
    _p("anti_roll_stiffness", "N m/rad", 0.0, "the axle's anti-roll bar (0: none)", NONNEGATIVE,
       (1e3, 1e7, "a car's bar (~2e4) to a truck's (the thesis 2.6e5)"), zero_ok=True),
    _p("strut", None, REQUIRED, "the name of a [strut.<name>] type, or [left, right] names", kind="strut"),
)

STRUT = _table(
    "strut.*", "one strut type ([strut.<name>]): areas, gas charge, damper orifice and end stops",
    _p("head_area", "m^2", REQUIRED, "A_2, the piston head", POSITIVE, _STRUT_AREA),
    _p("rod_side_area", "m^2", 0.0, "A_1, the annulus, < head_area (0: single-acting)", NONNEGATIVE,
       (1e-5, 0.1, "the annulus of such a bore"), zero_ok=True),
    _p("gas_volume", "m^3", REQUIRED, "v_0, the strut's accumulator at design height", POSITIVE, _GAS_VOLUME),
    _p("static_pressure", "Pa", REQUIRED, "p_0 (absolute) at design height, > atmospheric_pressure", POSITIVE, _GAS_PRESSURE),
    _p("orifice_area", "m^2", REQUIRED, "a, the fixed orifice (also the 'fixed' damper), < head_area", POSITIVE, _ORIFICE),
    _p("bump_travel", "m", 0.07, "compression from the static position to the bump stop", TRAVEL,
       (0.01, 0.5, "strut compression to the bump stop: a car's ~0.07 m to an off-road truck's")),
    _p("rebound_travel", "m", 0.10, "extension from the static position to the rebound stop", TRAVEL,
       (0.01, 0.5, "strut extension to the rebound stop")),
    _p("stop_stiffness", "N/m", 3.0e5, "k of the stops (F = k d + k3 d^3 + c d')", NONNEGATIVE,
       (1e3, 1e8, "elastomer stops, linear part (the default 3e5)"), zero_ok=True),
    _p("stop_cubic_stiffness", "N/m^3", 1.2e9, "k3 of the stops", NONNEGATIVE,
       (1e5, 1e12, "elastomer stops, cubic part (the default 1.2e9)"), zero_ok=True),
    _p("stop_damping", "N s/m", 3.0e3, "c of the stops", NONNEGATIVE, (10.0, 1e5, "elastomer stops' damping (the default 3000)"),
       zero_ok=True),
    _p("damper", None, "fixed", "'fixed', 'multistage' or a [strut.<name>.damper] table", kind="damper"),
)

MULTISTAGE = _table(
    "strut.*.damper", "a damper table with type = \"multistage\" (Sec. 5.2: a pressure-control valve)",
    _p("stage1_area", "m^2", 2e-4, "a_1, the stage-I orifice", POSITIVE, _ORIFICE),
    _p("open_area", "m^2", 6.1e-4, "a_2, fully open, > stage1_area", POSITIVE, _ORIFICE),
    _p("crack_pressure", "Pa", 150e3, "p_01, the valve cracks", POSITIVE, _VALVE_PRESSURE),
    _p("open_pressure", "Pa", 156e3, "p_02, fully open, > crack_pressure", POSITIVE, _VALVE_PRESSURE),
    _p("rebound_crack_pressure", "Pa", None, "p_01 for flow out of the accumulator (absent: crack_pressure)", NONNEGATIVE,
       _VALVE_PRESSURE, zero_ok=True),
    _p("rebound_open_pressure", "Pa", None, "p_02 out of the accumulator, > its crack pressure (absent: open_pressure)",
       NONNEGATIVE, _VALVE_PRESSURE, zero_ok=True),
    _p("tuning", "", 1.0, "delta (eq 5.6), scales both pressures", POSITIVE, (0.1, 10.0, "a valve retuned by a factor 10")),
    _p("smoothing", "Pa", 0.0, "width of the valve's rounding (0: sharp)", NONNEGATIVE, _VALVE_PRESSURE, zero_ok=True),
)

DAMPER_TABLE = _table(
    "strut.*.damper", "a damper table with type = \"table\": a measured force-velocity curve",
    _p("velocity", "m/s", REQUIRED, "strut extension rate v (> 0 rebound), >= 2 values, strictly increasing, first < 0 < last",
       plausible=(1e-4, 10.0, "a dyno sweeps to a few m/s"), zero_ok=True, kind="array"),
    _p("force", "N", REQUIRED, "damping force F(v) resisting v (> 0 in rebound), strictly increasing, as many as velocity; "
       "F(0) is taken off", plausible=(1.0, 1e6, "a car damper's 100 N to a truck strut's 100 kN"), zero_ok=True, kind="array"),
)

CIRCUIT = _table(
    "circuit[]", "one circuit of a custom netlist: an accumulator and the chambers it joins",
    _p("gas_volume", "m^3", None, "the accumulator at design height (absent: the first chamber's strut's gas_volume)",
       POSITIVE, _GAS_VOLUME),
    _p("gas_pressure", "Pa", None, "absolute, at design height (absent: the first chamber's strut's static_pressure)",
       POSITIVE, _GAS_PRESSURE),
    _p("nodes", None, REQUIRED, "the chambers, parents first: {chamber, parent, link, pipe_length, pipe_diameter}", kind="nodes"),
)

NODE = _table(
    "circuit[].nodes[]", "one chamber of a circuit and its link to its parent",
    _p("chamber", None, REQUIRED, "'<station>.<head|rod>', station FL, FR, RL or RR", kind="str"),
    _p("parent", None, "accumulator", "'accumulator' or an earlier node's chamber", kind="str"),
    _p("link", None, "orifice", "'orifice' (the station's damper) or 'pipe'", kind="str"),
    _p("pipe_length", "m", 1.5, "of a pipe link", POSITIVE, _PIPE_LENGTH),
    _p("pipe_diameter", "m", 0.03, "inner, of a pipe link", POSITIVE, _PIPE_DIAMETER),
)

COMPRESSIBLE = _table(
    "compressible", "the compressible fidelity's parameters (docs/model.md, \"Compressible hydraulics\")",
    _p("bulk_modulus", "Pa", 1.5e9, "effective bulk modulus of the oil", POSITIVE,
       (1e8, 3e9, "aerated oil (~0.2 GPa) to stiff mineral oil (~2 GPa)")),
    _p("wall_bulk_modulus", "Pa", 0.0, "hose/wall compliance in series (0: rigid)", NONNEGATIVE,
       (1e7, 1e12, "a soft hose to a steel pipe"), zero_ok=True),
    _p("air_fraction", "", 0.0, "undissolved air by volume at atmospheric pressure", _interval("[0, 1)"),
       (1e-5, 0.2, "well bled (~1e-4) to badly aerated oil"), zero_ok=True),
    _p("air_polytropic_index", "", 1.0, "of the air bubbles", _interval("[1, 1.7]")),
    _p("vapour_pressure", "Pa", 2.0e3, "absolute, cavitation threshold (flagged in res.cavitating)", POSITIVE,
       (10.0, 1e5, "mineral oil's vapour pressure to dissolved-air release near 1 bar")),
    _p("head_column", "m", 0.15, "fluid column in chamber II at design height", NONNEGATIVE,
       (0.01, 2.0, "a short car strut to a long truck strut"), zero_ok=True),
    _p("rod_column", "m", 0.15, "fluid column in chamber I", NONNEGATIVE, (0.01, 2.0, "as head_column"), zero_ok=True),
    _p("head_dead_volume", "m^3", 2.0e-4, "chamber II's volume beyond the column (ports, fittings)", NONNEGATIVE,
       (1e-7, 0.05, "a car strut's ports to a truck's manifold"), zero_ok=True),
    _p("rod_dead_volume", "m^3", 1.0e-4, "chamber I's", NONNEGATIVE, (1e-7, 0.05, "as head_dead_volume"), zero_ok=True),
    _p("orifice_transition_pressure", "Pa", None,
       "laminar-turbulent blend width of the orifice law (absent: each orifice's own from Merritt's laminar law)",
       POSITIVE, (1.0, 1e7, "a few Pa to 100 bar")),
    _p("orifice_laminar_coefficient", "", 0.2, "delta of Merritt's laminar orifice law C_d = delta sqrt(Re)", POSITIVE,
       (0.01, 1.0, "Merritt's 0.2 for sharp orifices")),
    _p("valve_time_constant", "s", 0.0, "first-order lag of a multi-stage valve's area (0: none)", NONNEGATIVE,
       (1e-5, 1.0, "a fast poppet to a slow spool"), zero_ok=True),
    _p("pipe_segments", "", 1, "lumped segments per pipe", _interval("[1, 100]"), kind="int"),
    _p("inertance_factor", "", 1.0, "scales the pipes' inertance rho L / A (1: physical)", POSITIVE,
       (0.01, 100.0, "a study of the pipes' inertia")),
    _p("turbulent_friction", None, True, "false: laminar friction at every Reynolds number (eq 2.38)", kind="bool"),
    _p("laminar_reynolds", "", 2000.0, "upper end of laminar pipe flow", POSITIVE, (100.0, 1e4, "the usual 2000-2300")),
    _p("turbulent_reynolds", "", 4000.0, "lower end of turbulent (Blasius) pipe flow, > laminar_reynolds", POSITIVE,
       (100.0, 1e5, "the usual 3000-4000")),
    _p("entry_loss", "", 0.5, "loss coefficient K of the pipe entry", NONNEGATIVE, (0.01, 10.0, "a rounded (0.05) to a "
                                                                                    "re-entrant entry (1)"), zero_ok=True),
    _p("exit_loss", "", 1.0, "loss coefficient K of the pipe exit", NONNEGATIVE, (0.01, 10.0, "1 for a sudden expansion"),
       zero_ok=True),
    _p("gas_model", None, "polytropic", "'polytropic', 'thermal' or [left, right]", kind="gas_model"),
    _p("heat_capacity_ratio", "", 1.4, "gamma of the gas (thermal model)", _interval("(1, 1.7]")),
    _p("thermal_time_constant", "s", 2.0, "heat exchange with the wall (Pourmovahed & Otis 1990)", POSITIVE,
       (0.01, 1000.0, "a small sphere to a large insulated accumulator")),
    _p("gas_temperature", "K", 293.15, "wall temperature = gas temperature at rest", POSITIVE,
       (200.0, 450.0, "-70 C to 180 C (a Celsius figure in K is below this)")),
)

#: Every table of a vehicle file (``type = "full"``) by its path pattern.
TABLES: Dict[str, Table] = {t.path: t for t in (BODY, ENVIRONMENT, FLUID, HYDRAULICS, AXLE, STRUT, CIRCUIT, NODE,
                                                 COMPRESSIBLE)}
#: The damper tables by their ``type``.
DAMPERS: Dict[str, Table] = {"multistage": MULTISTAGE, "table": DAMPER_TABLE}


@dataclass(frozen=True)
class Alias:
    """A key of the roll-plane dialect: the ``Config`` field of its name, the schema path of
    the parameter it is (``*`` standing for the one axle's or strut's name), and the thesis'
    symbol. Its default is the Config field's (Tables 3.1, 3.2)."""

    path: str
    symbol: str = ""

    @property
    def param(self) -> Param:
        return lookup(self.path)


#: The roll-plane dialect (``type = "roll-plane"``, the five presets): section -> {key: Alias}.
#: The keys are Config's fields; a per-side key takes a number or [left, right].
ROLL_PLANE: Dict[str, Dict[str, Alias]] = {
    "vehicle": {
        "sprung_mass": Alias("body.mass", "m_s"),
        "sprung_inertia": Alias("body.roll_inertia", "I_s"),
        "unsprung_mass": Alias("axle.*.mass", "m_u"),
        "unsprung_inertia": Alias("axle.*.roll_inertia", "I_u"),
        "tyre_stiffness": Alias("axle.*.tyre_stiffness", "k_t per side"),
        "tyre_damping": Alias("axle.*.tyre_damping", "c_t per side"),
        "strut_half_track": Alias("axle.*.strut_half_track", "l_l, l_r"),
        "tyre_half_track": Alias("axle.*.tyre_half_track", "l_wl, l_wr"),
        "roll_centre_height": Alias("body.roll_centre_height", "h_2"),
        "struts_per_side": Alias("axle.*.struts_per_station", "N_u"),
        "anti_roll_stiffness": Alias("axle.*.anti_roll_stiffness", "k_g"),
        "gravity": Alias("environment.gravity"),
        "gravity_roll_moment": Alias("environment.gravity_moments"),
        "tyre_lift_off": Alias("environment.tyre_lift_off"),
        "tyre_contact_smoothing": Alias("environment.tyre_contact_smoothing"),
    },
    "fluid": {k: Alias(f"fluid.{k}") for k in FLUID.params},
    "strut": {k: Alias(f"strut.*.{k}") for k in STRUT.params if k != "damper"},
    "pipe": {"pipe_length": Alias("hydraulics.pipe_length", "L"), "pipe_diameter": Alias("hydraulics.pipe_diameter", "D")},
}
#: Roll-plane keys that a file must give (the rest default to the thesis' values).
ROLL_PLANE_REQUIRED = frozenset({"sprung_mass", "sprung_inertia", "unsprung_mass", "unsprung_inertia", "gas_volume",
                                 "static_pressure", "head_area", "orifice_area"})
#: Roll-plane keys given per side (a number or [left, right]).
ROLL_PLANE_PER_SIDE = frozenset(k for k in ROLL_PLANE["strut"]) | frozenset(
    {"tyre_stiffness", "tyre_damping", "strut_half_track", "tyre_half_track"})

#: The Python API's parameter classes: {class name: {field: schema path}}, for the
#: plausibility checks of :mod:`hydrolink.plausibility` on what a script builds.
API_FIELDS: Dict[str, Dict[str, str]] = {
    "Config": {k: a.path for section in ROLL_PLANE.values() for k, a in section.items()},
    "FullVehicle": {**{"body_mass": "body.mass"}, **{k: f"body.{k}" for k in BODY.params if k != "mass"},
                    **{k: f"environment.{k}" for k in ENVIRONMENT.params}, **{k: f"fluid.{k}" for k in FLUID.params},
                    **{k: f"hydraulics.{k}" for k in HYDRAULICS.params if k != "layout"}},
    "Axle": {k: f"axle.*.{k}" for k in AXLE.params if k not in ("strut", "position")},
    "Strut": {k: f"strut.*.{k}" for k in STRUT.params if k != "damper"},
    "Circuit": {"gas_volume": "circuit[].gas_volume", "gas_pressure": "circuit[].gas_pressure"},
    "Node": {"pipe_length": "circuit[].nodes[].pipe_length", "pipe_diameter": "circuit[].nodes[].pipe_diameter"},
    "MultiStageDamper": {k: f"strut.*.damper.{k}" for k in MULTISTAGE.params},
    "CompressibleHydraulics": {k: f"compressible.{k}" for k in COMPRESSIBLE.params},
}


_INDEX = re.compile(r"\[\d+\]")


def table_for(path: str) -> Tuple[Table, str]:
    """The table a concrete key path's parameter is in, and its key there:
    ``"strut.rear.orifice_area"`` -> (STRUT, "orifice_area"). KeyError if none."""
    general = _INDEX.sub("[]", path)
    head, _, key = general.rpartition(".")
    for pattern, table in list(TABLES.items()) + [("strut.*.damper", MULTISTAGE)]:
        regex = "^" + re.escape(pattern).replace(r"\*", r"[^.\[\]]+") + "$"
        if re.match(regex, head) and key in table:
            return table, key
    if re.match(r"^strut\.[^.]+\.damper$", head) and key in DAMPER_TABLE:
        return DAMPER_TABLE, key
    raise KeyError(path)


def lookup(path: str) -> Param:
    """The declaration of the parameter at a key path (``"axle.front.tyre_stiffness"``,
    ``"circuit[2].gas_volume"``; ``*`` and ``[]`` are taken too). KeyError if none."""
    table, key = table_for(path)
    return table[key]


def default(path: str) -> Any:
    """The declared default of a parameter (for the classes whose defaults are these)."""
    value = lookup(path).default
    assert value is not REQUIRED, f"{path} has no default"
    return value


def api_param(where: str, name: str) -> Optional[Param]:
    """The declaration behind a Python class's field (:data:`API_FIELDS`), or None."""
    path = API_FIELDS.get(where, {}).get(name)
    return None if path is None else lookup(path)


def paths() -> Iterator[Tuple[str, Param]]:
    """Every (table path . key, declaration), tables in file order."""
    for t in list(TABLES.values()) + [MULTISTAGE, DAMPER_TABLE]:
        for p in t:
            yield f"{t.path}.{p.key}", p


def _fmt(v: Any) -> str:
    if v is REQUIRED:
        return "required"
    if v is None:
        return "(absent)"
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return f'"{v}"'
    return f"{v:g}" if isinstance(v, float) else str(v)


def markdown_table(title: str, params: Mapping[str, Param]) -> str:
    """One table's keys as Markdown (docs/vehicles.md): key, unit, default, the hard range
    (an error outside), the usual range (a warning outside) with why, and the meaning."""
    rows = [f"#### `{title}`", "", "| key | unit | default | allowed | usual (a warning outside) | meaning |",
            "|---|---|---|---|---|---|"]
    for k, p in params.items():
        unit = p.unit if p.unit else ("-" if p.unit == "" else "")
        usual = ""
        if p.plausible is not None:
            usual = f"{p.plausible.describe(p.unit or '')}: {p.plausible.why}" + (" (0: none)" if p.plausible.zero_ok else "")
        rows.append(f"| `{k}` | {unit} | {_fmt(p.default)} | {p.bounds.describe() if p.bounds else ''} | {usual} | "
                    f"{p.doc} |")
    return "\n".join(rows)
