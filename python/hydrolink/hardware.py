"""Per-axle hardware of a full vehicle: the strut types (:class:`Strut`), the axles
(:class:`Axle`) and any hydraulic netlist of the stations (:class:`Circuit` of
:class:`Node`). ``hl.FullVehicle(axles=(front, rear), circuits=...)`` takes them;
``hl.FullVehicle.from_roll_plane(config)`` splits a roll-plane config evenly over two.

    front = hl.Axle(mass=900.0, roll_inertia=600.0, tyre_stiffness=1.0e6, strut=hl.Strut(gas_volume=3e-3))
    rear = hl.Axle.from_config(hl.preset("unconnected"))       # half the roll-plane axle
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any, Optional, Sequence, Tuple, Union

from . import _core, dampers, plausibility
from ._field_docs import document_fields
from .config import Config, PerSide, _number, _per_side as _pair, field_default
from .dampers import Damper

#: The strut fields the C++ StrutParams has (all but the damper).
STRUT_FIELDS = ("head_area", "rod_side_area", "gas_volume", "static_pressure", "orifice_area", "bump_travel",
                "rebound_travel", "stop_stiffness", "stop_cubic_stiffness", "stop_damping")
#: The wheel stations of a two-axle vehicle (axles named front and rear), in the order of
#: every per-station array and of the C++ netlist's struts: front left, front right, rear
#: left, rear right. A vehicle's own: ``FullVehicle.stations`` (each axle's initial and L, R).
STATIONS = ("FL", "FR", "RL", "RR")
#: The axles' names of a vehicle whose axles have none, by number of axles.
DEFAULT_AXLE_NAMES = {2: ("front", "rear"), 3: ("front", "middle", "rear"), 4: ("front", "second", "third", "rear")}
#: A station's chambers: "head" is chamber II (A_2), "rod" chamber I (the annulus, A_1).
CHAMBERS = {"head": _core.ChamberKind.head, "rod": _core.ChamberKind.rod}
#: How a chamber joins its parent: "orifice" (its station's damper) or "pipe" (laminar, eq 2.38).
LINKS = ("orifice", "pipe")


def _side(value: PerSide) -> Tuple[float, float]:
    return value if isinstance(value, tuple) else (value, value)


@document_fields
@dataclass(frozen=True)
class Strut:
    """One strut type (Table 3.2's strut): its areas, gas charge and damper. Ranges are
    checked when a vehicle is built (by the C++ core, naming the station)."""

    head_area: float = 0.0289  #: m^2, A_2, piston head area, > 0
    rod_side_area: float = 0.0  #: m^2, A_1, annulus area, in [0, head_area) (0: single-acting)
    gas_volume: float = 0.00672  #: m^3, v_0, gas volume at design height, > 0
    static_pressure: float = 7.0e5  #: Pa abs, p_0, gas pressure at design height, > 0
    orifice_area: float = 3.0e-4  #: m^2, a, the fixed damper orifice, > 0
    damper: Damper = "fixed"  #: -, "fixed", "multistage", a :class:`MultiStageDamper` or a :class:`TableDamper`
    # end stops (docs/model.md), the defaults Config's: F = k d + k3 d^3 + c d' beyond the travel, never pulling
    bump_travel: float = field_default("bump_travel")  #: m, compression from the static position to the bump stop, > 0
    rebound_travel: float = field_default("rebound_travel")  #: m, extension from the static position to the rebound stop, > 0
    stop_stiffness: float = field_default("stop_stiffness")  #: N/m, k of the stops, >= 0
    stop_cubic_stiffness: float = field_default("stop_cubic_stiffness")  #: N/m^3, k3 of the stops, >= 0
    stop_damping: float = field_default("stop_damping")  #: N s/m, c of the stops, >= 0
    #: -, the strut type's name (a vehicle file's [strut.<name>]; "": named for its first station when saved)
    name: str = ""

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            if f.name == "damper":
                object.__setattr__(self, "damper", dampers.normalise(self.damper))
            elif f.name == "name":
                if not isinstance(self.name, str):
                    raise ValueError(f"name: expected a string, got {self.name!r}")
            else:
                object.__setattr__(self, f.name, _number(f.name, getattr(self, f.name),
                                                         inf_ok=f.name in ("bump_travel", "rebound_travel")))
        if self.damper != "fixed":
            # The orifice area is the fixed damper's: with another damper it changes nothing, and
            # it holds the class default so that equal struts compare equal (and a saved file,
            # which leaves it out, reads back equal).
            object.__setattr__(self, "orifice_area", Strut.__dataclass_fields__["orifice_area"].default)
        plausibility.check_fields("Strut", ((f.name, getattr(self, f.name)) for f in dataclasses.fields(self)
                                            if f.name != "orifice_area" or self.damper == "fixed"))

    @classmethod
    def from_config(cls, config: Config, side: int) -> Strut:
        """The strut of ``config``'s left (``side`` 0) or right (1) side."""
        d = config.damper
        values: dict[str, Any] = {k: config.side(k)[side] for k in STRUT_FIELDS}
        return cls(**values, damper=d[side] if isinstance(d, tuple) else d)

    def to_core(self) -> _core.StrutParams:
        s = _core.StrutParams()
        for k in STRUT_FIELDS:
            setattr(s, k, getattr(self, k))
        return s


#: An axle's strut: one :class:`Strut` for both stations or a ``(left, right)`` pair.
StrutChoice = Union[Strut, Tuple[Strut, Strut]]


@document_fields
@dataclass(frozen=True)
class Axle:
    """One beam axle with its two wheel stations (C++ ``AxleParams``)."""

    mass: float = 1808.0  #: kg, unsprung mass of the axle, > 0
    roll_inertia: float = 1909.95  #: kg m^2, of the axle about its centre, > 0
    tyre_stiffness: PerSide = 1787.4e3  #: N/m per wheel, > 0
    tyre_damping: PerSide = 4750.0  #: N s/m per wheel, >= 0
    strut_half_track: PerSide = 0.7  #: m, strut to the body's centre plane, > 0
    tyre_half_track: PerSide = 1.03  #: m, tyre to the axle's centre, > 0
    struts_per_station: int = 2  #: -, identical struts at each wheel station, an integer in [1, 1000]
    anti_roll_stiffness: float = 0.0  #: N m/rad, the bar between body and this axle, >= 0
    strut: StrutChoice = Strut()  #: -, the strut type at both stations, or a (left, right) pair
    #: -, the axle's name (a vehicle file's [axle.<name>]; its initial names the stations: front -> FL, FR;
    #: "": the vehicle's default, front and rear on two axles, front, middle, rear on three)
    name: str = ""
    #: m, behind the first axle: an axle between the first and the last only (None there: not placed);
    #: the first is at 0, the last at the vehicle's wheelbase
    position: Optional[float] = None

    def __post_init__(self) -> None:
        for k in ("mass", "roll_inertia", "anti_roll_stiffness"):
            object.__setattr__(self, k, _number(k, getattr(self, k)))
        if not isinstance(self.name, str) or (self.name and not self.name[0].isalpha()):
            raise ValueError(f"name: expected a name starting with a letter (its initial names the stations), "
                             f"got {self.name!r}")
        if self.position is not None:
            object.__setattr__(self, "position", _number("position", self.position))
        for k in ("tyre_stiffness", "tyre_damping", "strut_half_track", "tyre_half_track"):
            object.__setattr__(self, k, _pair(k, getattr(self, k)))
        n = self.struts_per_station
        if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= 1000:
            raise ValueError(f"struts_per_station: expected an integer in [1, 1000], got {n!r}")
        s = self.strut
        if isinstance(s, (tuple, list)):
            if len(s) != 2 or not all(isinstance(x, Strut) for x in s):
                raise ValueError(f"strut: expected a hl.Strut or a (left, right) pair of them, got {s!r}")
            object.__setattr__(self, "strut", s[0] if s[0] == s[1] else (s[0], s[1]))
        elif not isinstance(s, Strut):
            raise ValueError(f"strut: expected a hl.Strut or a (left, right) pair of them, got {s!r}")
        plausibility.check_fields("Axle", ((f.name, getattr(self, f.name)) for f in dataclasses.fields(self)
                                           if f.name not in ("name", "position")))

    def struts(self) -> Tuple[Strut, Strut]:
        """(left, right) strut."""
        s = self.strut
        return s if isinstance(s, tuple) else (s, s)

    def side(self, name: str) -> Tuple[float, float]:
        """(left, right) of a per-wheel field."""
        v = getattr(self, name)
        return _side(v)

    @classmethod
    def from_config(cls, config: Config) -> Axle:
        """Half the roll-plane axle of ``config``: half its struts, unsprung mass, axle roll
        inertia, tyre rates and anti-roll bar (what FullVehicle.from_roll_plane(config) builds per axle)."""
        if config.struts_per_side % 2:
            raise ValueError(f"config.struts_per_side: expected an even number to split over two axles, "
                             f"got {config.struts_per_side}")
        left, right = Strut.from_config(config, 0), Strut.from_config(config, 1)
        return cls(mass=0.5 * config.unsprung_mass, roll_inertia=0.5 * config.unsprung_inertia,
                   tyre_stiffness=tuple(0.5 * v for v in config.side("tyre_stiffness")),  # type: ignore[arg-type]
                   tyre_damping=tuple(0.5 * v for v in config.side("tyre_damping")),  # type: ignore[arg-type]
                   strut_half_track=config.strut_half_track, tyre_half_track=config.tyre_half_track,
                   struts_per_station=config.struts_per_side // 2, anti_roll_stiffness=0.5 * config.anti_roll_stiffness,
                   strut=(left, right))

    def to_core(self) -> _core.AxleParams:
        a = _core.AxleParams()
        a.mass, a.roll_inertia = self.mass, self.roll_inertia
        for k in ("tyre_stiffness", "tyre_damping", "strut_half_track", "tyre_half_track"):
            setattr(a, k, list(self.side(k)))
        a.struts_per_station, a.anti_roll_stiffness = self.struts_per_station, self.anti_roll_stiffness
        return a


def _chamber(name: str, value: object, stations: Optional[Sequence[str]] = None) -> Tuple[str, str]:
    """(station, kind) of a chamber "FL.head"; with ``stations`` (the vehicle's) the station
    must be one of them."""
    station, _, kind = str(value).partition(".")
    well_formed = (isinstance(value, str) and len(station) == 2 and station[0].isupper() and station[1] in "LR"
                   and kind in CHAMBERS)
    if not well_formed or (stations is not None and station not in stations):
        among = f"one of {', '.join(stations)}" if stations is not None else "an axle's initial and L or R"
        raise ValueError(f"{name}: expected '<station>.<chamber>' with station {among} and "
                         f"chamber 'head' or 'rod' (e.g. 'FL.head'), got {value!r}")
    return station, kind


@dataclass(frozen=True)
class Node:
    """One chamber of a circuit and its link to its parent: ``chamber`` "FL.head" (chamber
    II of the front-left struts) or "RR.rod" (chamber I); ``parent`` "accumulator" or an
    earlier node's chamber; ``link`` "orifice" (the station's damper) or "pipe"."""

    chamber: str  #: -, "<station>.<head|rod>", station one of the vehicle's (FL, FR, RL, RR on two axles)
    parent: str = "accumulator"  #: -, "accumulator" or the chamber of an earlier node of the circuit
    link: str = "orifice"  #: -, "orifice" (the damper of this chamber's station) or "pipe"
    pipe_length: float = 1.5  #: m, of a pipe link, > 0
    pipe_diameter: float = 0.03  #: m, inner, of a pipe link, > 0

    def __post_init__(self) -> None:
        _chamber("chamber", self.chamber)
        if self.parent != "accumulator":
            _chamber("parent", self.parent)
        if self.link not in LINKS:
            raise ValueError(f"link: expected 'orifice' or 'pipe', got {self.link!r}")
        for k in ("pipe_length", "pipe_diameter"):
            object.__setattr__(self, k, _number(k, getattr(self, k)))
        if self.link == "pipe":  # an orifice link has no pipe: its pipe fields are not used
            plausibility.check_fields("Node", ((k, getattr(self, k)) for k in ("pipe_length", "pipe_diameter")))


@dataclass(frozen=True)
class Circuit:
    """One circuit of a netlist: a gas accumulator and a tree of chambers hanging from it
    (parents before children). Chambers in no circuit are vented. The accumulator's charge
    is its own (``gas_volume``, ``gas_pressure``) or, where None, the charge of the strut
    whose chamber is the circuit's first node: one value, read when the vehicle is built, so
    a change of that strut's ``gas_volume`` or ``static_pressure`` changes the circuit."""

    gas_volume: Optional[float] = None  #: m^3, the accumulator's gas volume at design height, > 0 (None: the first chamber's strut's)
    gas_pressure: Optional[float] = None  #: Pa abs, its pressure at design height, > 0 (None: the first chamber's strut's static_pressure)
    nodes: Tuple[Node, ...] = ()  #: -, the chambers, parents first

    def __post_init__(self) -> None:
        for k in ("gas_volume", "gas_pressure"):
            if getattr(self, k) is not None:
                object.__setattr__(self, k, _number(k, getattr(self, k)))
        if not isinstance(self.nodes, (tuple, list)) or not all(isinstance(n, Node) for n in self.nodes):
            raise ValueError(f"nodes: expected a sequence of hl.Node, got {self.nodes!r}")
        object.__setattr__(self, "nodes", tuple(self.nodes))
        if not self.nodes:
            raise ValueError("nodes: expected one or more hl.Node (the chambers of the circuit), got none")
        seen: list[str] = []
        for i, n in enumerate(self.nodes):
            if n.parent != "accumulator" and n.parent not in seen:
                raise ValueError(f"nodes[{i}].parent: expected 'accumulator' or the chamber of an earlier node "
                                 f"({', '.join(map(repr, seen)) or 'none yet'}), got {n.parent!r}")
            seen.append(n.chamber)
        plausibility.check_fields("Circuit", ((k, getattr(self, k)) for k in ("gas_volume", "gas_pressure")))

    @property
    def first_station(self) -> str:
        """The station (e.g. "FL") of the first node's chamber: the strut whose charge the
        circuit takes where it has none of its own."""
        return _chamber("chamber", self.nodes[0].chamber)[0]

    def charge(self, struts: Sequence[Strut], stations: Sequence[str] = STATIONS) -> Tuple[float, float]:
        """(gas_volume, gas_pressure) of the accumulator; ``struts``: the vehicle's station
        struts in the order of ``stations``, for a charge the circuit takes from its first strut."""
        first = struts[list(stations).index(_chamber("chamber", self.nodes[0].chamber, stations)[0])]
        return (first.gas_volume if self.gas_volume is None else self.gas_volume,
                first.static_pressure if self.gas_pressure is None else self.gas_pressure)

    def to_core(self, struts: Sequence[Strut], stations: Sequence[str] = STATIONS) -> _core.Circuit:
        c = _core.Circuit()
        c.gas_volume, c.gas_pressure = self.charge(struts, stations)
        order = [n.chamber for n in self.nodes]
        nodes = []
        for i, n in enumerate(self.nodes):
            name, kind = _chamber(f"nodes[{i}].chamber", n.chamber, stations)
            station = list(stations).index(name)
            cn = _core.CircuitNode()
            ref = _core.ChamberRef()
            ref.strut, ref.kind = station, CHAMBERS[kind]
            cn.chamber = ref
            cn.parent = -1 if n.parent == "accumulator" else order.index(n.parent)
            link = _core.Link()
            if n.link == "orifice":
                link.kind, link.damper = _core.LinkKind.orifice, station
            else:
                pipe = _core.PipeParams()
                pipe.length, pipe.diameter = n.pipe_length, n.pipe_diameter
                link.kind, link.pipe = _core.LinkKind.pipe, pipe
            cn.link = link
            nodes.append(cn)
        c.nodes = nodes
        return c
