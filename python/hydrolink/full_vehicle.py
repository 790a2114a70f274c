"""The full vehicle: a body (bounce, pitch, roll) on 2 to 4 beam axles (bounce, roll each),
two wheel stations an axle and a hydraulic layout joining their struts (C++ ``FullVehicleModel``).

    front = hl.Axle(mass=700.0, roll_inertia=450.0, strut=hl.Strut(rod_side_area=0.01))
    truck = hl.FullVehicle(axles=(front, hl.Axle()), body_mass=9000.0, wheelbase=4.2, circuits=(...))
    bus = hl.FullVehicle.from_roll_plane(hl.preset("IC-3"), layout="x")   # the thesis bus on two axles
    res = hl.simulate(bus, road=hl.excitation.half_sine(0.05, 0.2, 0.1), speed=20.0)

A vehicle holds every value it runs with: the body (mass, inertias, wheelbase, c.g.), the
environment (gravity, the tyres' contact law), the fluid, the pipes of a named layout, the
compressible parameters and its axles (:class:`hl.Axle`, each with its struts, tracks, tyres,
unsprung mass, bar and, between the first and the last, its ``position`` behind the first).
Each axle's name (front, rear; front, middle, rear by default) names its stations by its
initial: FL, FR, ML, MR. Layouts: "unconnected" (each strut its own accumulator), "roll"
(FL-FR, RL-RR: Fig 2.6 on each axle), "pitch" (front chamber II piped to the rear chamber I,
per side), "x" (FL-RR, FR-RL), or "custom": any netlist given as ``circuits``.

:meth:`FullVehicle.from_roll_plane` splits a roll-plane ``Config`` evenly over a front and a
rear axle (half the struts, unsprung mass, axle roll inertia, tyre rates and bar each), so
that with both axles under the same input the full vehicle is the roll-plane model twice
(tested); the vehicle it returns holds the values, not the Config.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from collections.abc import Callable, Mapping
from typing import Any, Dict, List, Optional, Tuple

import numpy as np

from . import _core, config as _config_module, dampers as _dampers, plausibility, validity
from ._field_docs import document_fields
from ._typing import BoolArray, FloatArray, IntArray
from .compressible import CompressibleHydraulics, normalise as _normalise_compressible
from .outputs import DERIVED, STATES, DerivedArrays, RunInputs
from .config import Config, _number, field_default
from .hardware import DEFAULT_AXLE_NAMES, Axle, Circuit, Strut
from .solver import SimulationError, _run_stats, _simulation_error

#: Hydraulic layouts of the full vehicle (hl.FULL_LAYOUTS); "unconnected" and "roll" as for
#: the roll-plane Config (hl.LAYOUTS).
LAYOUTS = tuple(_core.full_layout_names())
#: The layout of a vehicle with its own netlist (``FullVehicle.circuits``).
CUSTOM = "custom"
#: The wheel stations of a two-axle vehicle, in the order of every per-station array: front
#: left, front right, rear left, rear right (any vehicle's: ``FullVehicle.stations``).
STATIONS = ("FL", "FR", "RL", "RR")
#: The 7 coordinates of a two-axle ``FullResult.q``: body bounce [m], pitch [rad], roll
#: [rad], front axle bounce [m] and roll [rad], rear axle bounce [m] and roll [rad] (any
#: vehicle's: ``FullVehicle.coordinates``).
COORDINATES = ("z_b", "phi", "theta", "z_f", "theta_f", "z_r", "theta_r")

#: The full vehicle's fields that are the roll-plane Config's under another name (or the
#: same): their defaults are Config's (config.field_default), and from_roll_plane copies them.
FROM_CONFIG = {"body_mass": "sprung_mass", "roll_inertia": "sprung_inertia", "roll_centre_height": "roll_centre_height",
               "gravity": "gravity", "gravity_moments": "gravity_roll_moment", "tyre_lift_off": "tyre_lift_off",
               "tyre_contact_smoothing": "tyre_contact_smoothing", "density": "density", "viscosity": "viscosity",
               "discharge_coefficient": "discharge_coefficient", "polytropic_index": "polytropic_index",
               "atmospheric_pressure": "atmospheric_pressure", "pipe_length": "pipe_length",
               "pipe_diameter": "pipe_diameter"}
#: The fluid's fields (C++ FluidParams).
FLUID_FIELDS = ("density", "viscosity", "discharge_coefficient", "polytropic_index", "atmospheric_pressure")
#: Fields that are True or False.
_BOOL_FIELDS = ("gravity_moments", "tyre_lift_off")
#: Fields that may be None (derived from others, as their docs say).
_OPTIONAL_FIELDS = ("cg_to_front", "pitch_inertia", "pitch_centre_height")


@document_fields
@dataclass(frozen=True)
class FullVehicle:
    """A full vehicle (validated; ``ValueError`` naming the field). ``cg_to_front`` None: the
    c.g. midway; ``pitch_inertia`` None: a uniform body of ``body_length`` [m];
    ``levelling_time_constant`` > 0 adds a levelling valve per circuit (incompressible
    fidelity). The defaults are the thesis' bus (Table 3.1) on two unconnected axles."""

    #: -, 2 to 4 :class:`hl.Axle` with their struts, front first
    axles: Tuple[Axle, ...] = (Axle(), Axle())
    #: -, one of hl.FULL_LAYOUTS, "custom" (the netlist of ``circuits``) or "auto": "custom"
    #: with circuits, else "roll" if every strut has a rod side (``rod_side_area > 0``), else "unconnected"
    layout: str = "auto"
    #: -, the netlist of :class:`hl.Circuit` for layout "custom" (None: the named layout's)
    circuits: Optional[Tuple[Circuit, ...]] = None
    name: str = ""  #: -, label for tables, plots and recordings ("": the layout's name)
    # body
    body_mass: float = field_default(FROM_CONFIG["body_mass"])  #: kg, the body (sprung) mass, > 0
    roll_inertia: float = field_default(FROM_CONFIG["roll_inertia"])  #: kg m^2, body roll inertia about its c.g., > 0
    pitch_inertia: Optional[float] = None  #: kg m^2, > 0 (None: m L^2 / 12 of body_length)
    body_length: float = 11.0  #: m, for the default pitch inertia m L^2 / 12, > 0
    wheelbase: float = 6.0  #: m, first axle to last, > 0
    cg_to_front: Optional[float] = None  #: m, a, c.g. behind the front axle (None: wheelbase / 2)
    roll_centre_height: float = field_default(FROM_CONFIG["roll_centre_height"])  #: m, c.g. above the roll axis, >= 0
    pitch_centre_height: Optional[float] = None  #: m, c.g. above the pitch axis (None: roll_centre_height)
    # environment
    gravity: float = field_default(FROM_CONFIG["gravity"])  #: m/s^2, > 0
    #: -, include the m g h theta and m g h phi moments (eq 4.3)
    gravity_moments: bool = field_default(FROM_CONFIG["gravity_moments"])
    #: -, the tyres can only push (False: the thesis' linear tyres)
    tyre_lift_off: bool = field_default(FROM_CONFIG["tyre_lift_off"])
    #: -, the width of the tyre contact law's rounding as a share of the static tyre load, in [0, 1]
    tyre_contact_smoothing: float = field_default(FROM_CONFIG["tyre_contact_smoothing"])
    # fluid and gas
    density: float = field_default(FROM_CONFIG["density"])  #: kg/m^3, of the oil, > 0
    viscosity: float = field_default(FROM_CONFIG["viscosity"])  #: Pa s, dynamic, of the oil, > 0
    discharge_coefficient: float = field_default(FROM_CONFIG["discharge_coefficient"])  #: -, C_d of the orifices, in (0, 1]
    polytropic_index: float = field_default(FROM_CONFIG["polytropic_index"])  #: -, n of the gas, in [1, 1.7]
    atmospheric_pressure: float = field_default(FROM_CONFIG["atmospheric_pressure"])  #: Pa abs, > 0
    # hydraulics
    pipe_length: float = field_default(FROM_CONFIG["pipe_length"])  #: m, of each pipe of a named layout, > 0
    pipe_diameter: float = field_default(FROM_CONFIG["pipe_diameter"])  #: m, inner, of each pipe of a named layout, > 0
    levelling_time_constant: float = 0.0  #: s, of the levelling valves, >= 0 (0: none)
    #: -, the compressible fidelity's parameters; a dict of :class:`CompressibleHydraulics` fields is accepted too
    compressible: CompressibleHydraulics = CompressibleHydraulics()

    _model: Optional[_core.VehicleModel] = field(default=None, init=False, repr=False, compare=False)
    #: the vehicle file it was read from, (file, text), kept by replace() (save_vehicle edits it)
    _source: Optional[Tuple[str, str]] = field(default=None, init=False, repr=False, compare=False)
    #: what from_roll_plane made it from: (the Config's describe_changes(), the fields it built),
    #: for a study's log (hydrolink.thesis.studies.print_configs); kept by replace()
    _origin: Optional[Tuple[str, Dict[str, Any]]] = field(default=None, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if self.layout != "auto" and self.layout not in LAYOUTS + (CUSTOM,):
            raise ValueError(f"layout: expected 'auto', 'custom' or one of {', '.join(map(repr, LAYOUTS))}, got {self.layout!r}")
        if not isinstance(self.name, str):
            raise ValueError(f"name: expected a string, got {self.name!r}")
        if (not isinstance(self.axles, (tuple, list)) or not 2 <= len(self.axles) <= _core.MAX_AXLES
                or not all(isinstance(a, Axle) for a in self.axles)):
            raise ValueError(f"axles: expected 2 to {_core.MAX_AXLES} hl.Axle, front first, got {self.axles!r}")
        object.__setattr__(self, "axles", tuple(self.axles))
        for i, a in enumerate(self.axles):
            middle = 0 < i < len(self.axles) - 1
            if middle and a.position is None:
                raise ValueError(f"axles[{i}].position: expected the distance behind the first axle [m] of an "
                                 f"axle between the first and the last, got None")
            if not middle and a.position is not None:
                raise ValueError(f"axles[{i}].position: given as {a.position!r} m for the "
                                 f"{'first' if i == 0 else 'last'} axle, which is at "
                                 f"{'0' if i == 0 else 'the wheelbase'}; expected None")
        names = self.axle_names
        for i, name in enumerate(names):
            for other in names[:i]:
                if name[0].upper() == other[0].upper():
                    st = f"{name[0].upper()}L, {name[0].upper()}R"
                    raise ValueError(f"axle_names: {other!r} and {name!r} name the same stations ({st}): expected "
                                     f"axle names with different initials")
        if self.circuits is not None:
            if not isinstance(self.circuits, (tuple, list)) or not all(isinstance(c, Circuit) for c in self.circuits):
                raise ValueError(f"circuits: expected a sequence of hl.Circuit, got {self.circuits!r}")
            object.__setattr__(self, "circuits", tuple(self.circuits))
            if self.layout not in ("auto", CUSTOM):
                raise ValueError(f"layout: expected 'custom' (or 'auto') with circuits, got {self.layout!r}")
        elif self.layout == CUSTOM:
            raise ValueError("circuits: expected the netlist (a sequence of hl.Circuit) for layout 'custom', got None")
        for f in dataclasses.fields(self):
            name, value = f.name, getattr(self, f.name)
            if name.startswith("_") or name in ("axles", "layout", "circuits", "name"):
                continue
            if name == "compressible":
                object.__setattr__(self, name, _normalise_compressible(value))
            elif name in _BOOL_FIELDS:
                if not isinstance(value, bool):
                    raise ValueError(f"{name}: expected True or False, got {value!r}")
            elif not (value is None and name in _OPTIONAL_FIELDS):
                object.__setattr__(self, name, _number(name, value))
        for name in ("wheelbase", "body_length", "body_mass", "pitch_inertia"):
            v = getattr(self, name)
            if v is not None and not v > 0:
                raise ValueError(f"{name}: expected > 0, got {v!r}")
        # Builds the C++ model: every range check and the static equilibrium happen there.
        object.__setattr__(self, "_model", _core.FullVehicleModel(self.to_design()))
        plausibility.check_fields("FullVehicle", ((f.name, getattr(self, f.name)) for f in dataclasses.fields(self)))
        plausibility.check_chambers(self)

    @classmethod
    def from_roll_plane(cls, config: Config, **changes: Any) -> FullVehicle:
        """The roll-plane ``config`` on two axles: its body, environment, fluid, pipes and
        compressible parameters, and its axle split evenly over a front and a rear axle
        (:meth:`hl.Axle.from_config`), with ``changes`` (any field: ``layout="x"``,
        ``wheelbase=5.5``, ``axles=(...)``) applied; layout "auto" is the config's. The thesis
        bus on two axles: ``FullVehicle.from_roll_plane(hl.preset("IC-3"), layout="x")``."""
        if not isinstance(config, Config):
            raise ValueError(f"config: expected a hydrolink Config (hl.preset(...)), got {type(config).__name__}")
        _check_names(changes)
        base: Dict[str, Any] = {ours: getattr(config, theirs) for ours, theirs in FROM_CONFIG.items()}
        axle = Axle.from_config(config)
        base.update(axles=(axle, axle), compressible=config.compressible)
        fields = dict(base, **changes)
        if fields.get("layout", "auto") == "auto":
            fields["layout"] = config.hydraulic_layout if fields.get("circuits") is None else CUSTOM
        if not fields.get("name"):
            layout = fields["layout"]
            fields["name"] = config.name if config.name == layout else f"{config.name}-{layout}"
        vehicle = cls(**fields)
        made = {f.name: f.default for f in dataclasses.fields(cls) if not f.name.startswith("_")}
        made.update(base, layout=fields["layout"], name=fields["name"])
        object.__setattr__(vehicle, "_origin", (config.describe_changes() if config.preset_name else config.name, made))
        return vehicle

    def chamber_travel(self) -> List[Tuple[str, str]]:
        """(key, message) for each chamber of the compressible model that empties before
        its strut reaches its end stop (:func:`hydrolink.plausibility.chamber_travel`)."""
        struts = self.station_struts()
        return plausibility.chamber_travel(self.model, self.stations, [s.bump_travel for s in struts],
                                           [s.rebound_travel for s in struts], self.compressible.head_column,
                                           self.compressible.rod_column)

    @property
    def hydraulic_layout(self) -> str:
        """The layout this vehicle builds (``"auto"`` resolved)."""
        if self.layout != "auto":
            return self.layout
        if self.circuits is not None:
            return CUSTOM
        return "roll" if all(s.rod_side_area > 0.0 for s in self.station_struts()) else "unconnected"

    @property
    def model(self) -> _core.VehicleModel:
        """The compiled model (validated, static equilibrium solved)."""
        assert self._model is not None  # built by __post_init__, which every construction runs
        return self._model

    @property
    def label(self) -> str:
        """``name``, or the layout's."""
        return self.name or self.hydraulic_layout

    def get(self, path: str) -> object:
        """The value at a key path of the vehicle's file (SI): ``bus.get("axle.front.mass")``,
        ``truck.get("strut.rear.orifice_area")``, ``truck.get("circuit[2].nodes[0].chamber")``."""
        assert _config_module._path_get is not None, "hydrolink.vehicle_file registers the path access on import"
        return _config_module._path_get(self, path)

    def replace(self, paths: Optional[Mapping[str, object]] = None, /, **changes: object) -> FullVehicle:
        """A validated copy with some fields changed (``bus.replace(wheelbase=5.5)``), or
        values at key paths of its vehicle file, checked as the file would be (errors and
        usual-range warnings name the path): ``truck.replace({"axle.front.tyre_stiffness":
        "950 kN/m", "strut.rear.static_pressure": 3.1e6})``."""
        if paths is not None:
            if changes:
                raise ValueError("replace: expected a mapping of key paths or field=value arguments, not both")
            assert _config_module._path_replace is not None, "hydrolink.vehicle_file registers the path access"
            new_vehicle = _config_module._path_replace(self, paths)
            assert isinstance(new_vehicle, FullVehicle)
            return new_vehicle
        _check_names(changes)
        # The values are checked by __post_init__ at run time, not known statically.
        new = dataclasses.replace(self, **changes)  # type: ignore[arg-type]
        object.__setattr__(new, "_source", self._source)
        object.__setattr__(new, "_origin", self._origin)
        return new

    def changes(self) -> Dict[str, Tuple[object, object]]:
        """{field: (value here, value in the split)} of a vehicle made by
        :meth:`from_roll_plane`: every field that differs from the config split over two axles
        (the changes given to from_roll_plane and any made since; ``name`` aside; {} for any
        other vehicle)."""
        if self._origin is None:
            return {}
        made = self._origin[1]
        return {k: (v, made[k]) for k, v in self.as_dict().items() if k != "name" and v != made[k]}

    @property
    def origin(self) -> Optional[str]:
        """What :meth:`from_roll_plane` made this vehicle from (the Config's
        ``describe_changes()``, or its name), or None."""
        return None if self._origin is None else self._origin[0]

    def to_design(self) -> _core.FullDesign:
        """The C++ design this vehicle builds its model from."""
        d = _core.FullDesign()
        v = _core.FullVehicleParams()
        v.body_mass, v.roll_inertia, v.wheelbase = self.body_mass, self.roll_inertia, self.wheelbase
        v.cg_to_front = 0.5 * self.wheelbase if self.cg_to_front is None else self.cg_to_front
        if self.pitch_inertia is not None:
            v.pitch_inertia = self.pitch_inertia
        else:
            inertia = self.body_mass * self.body_length * self.body_length / 12  # inf, not OverflowError, when huge
            if not (math.isfinite(inertia) and inertia > 0):
                raise ValueError(f"body_length: {self.body_length!r} m with body_mass {self.body_mass!r} kg gives the pitch "
                                 f"inertia m L^2 / 12 = {inertia!r} kg m^2, expected a finite value > 0 (or give pitch_inertia)")
            v.pitch_inertia = inertia
        v.roll_centre_height = self.roll_centre_height
        v.pitch_centre_height = self.roll_centre_height if self.pitch_centre_height is None else self.pitch_centre_height
        v.gravity, v.gravity_moments = self.gravity, self.gravity_moments
        v.tyre_lift_off, v.tyre_contact_smoothing = self.tyre_lift_off, self.tyre_contact_smoothing
        v.levelling_time_constant = self.levelling_time_constant
        fluid = _core.FluidParams()
        for k in FLUID_FIELDS:
            setattr(fluid, k, getattr(self, k))
        v.fluid = fluid
        comp = self.compressible.to_core()
        if len(comp.gas_model) == 2:  # a (left, right) pair: the accumulators of each axle's left and right struts
            comp.gas_model = list(comp.gas_model) * len(self.axles)
        v.compressible = comp
        v.axles = [a.to_core() for a in self.axles]
        v.axle_names = list(self.axle_names)
        v.axle_distance = [float(a.position) for a in self.axles[1:-1] if a.position is not None]
        struts = self.station_struts()
        v.struts = [s.to_core() for s in struts]
        d.vehicle = v
        d.dampers = [_dampers.to_core(s.damper) for s in struts]
        pipe = _core.PipeParams()
        pipe.length, pipe.diameter = self.pipe_length, self.pipe_diameter
        d.pipe = pipe
        if self.circuits is not None:
            d.circuits = [c.to_core(struts, self.stations) for c in self.circuits]
        d.layout = self.hydraulic_layout
        d.name = self.label
        return d

    @property
    def axle_names(self) -> Tuple[str, ...]:
        """The axles' names, front first: their own, else front and rear (two axles), front,
        middle and rear (three) or front, second, third and rear (four)."""
        default = DEFAULT_AXLE_NAMES[len(self.axles)]
        return tuple(a.name or default[i] for i, a in enumerate(self.axles))

    @property
    def stations(self) -> Tuple[str, ...]:
        """The wheel stations, in the order of every per-station array: axle by axle, left then
        right, each named by its axle's initial and L or R (FL, FR, RL, RR on two axles)."""
        return tuple(_core.station_names(list(self.axle_names)))

    @property
    def coordinates(self) -> Tuple[str, ...]:
        """The names of the columns of ``FullResult.q``: z_b, phi, theta, then each axle's
        bounce and roll (z_f, theta_f, z_r, theta_r on two axles; z_1, theta_1, ... on more)."""
        return tuple(_core.coordinate_names(len(self.axles)))

    def axle_distances(self) -> FloatArray:
        """m, each axle behind the first (the first 0, the last the wheelbase)."""
        middle = [float(a.position) for a in self.axles[1:-1] if a.position is not None]
        return np.array([0.0, *middle, self.wheelbase])

    def station_struts(self) -> Tuple[Strut, ...]:
        """The strut at each station (``stations``' order)."""
        return tuple(s for a in self.axles for s in a.struts())

    def station_positions(self) -> FloatArray:
        """(x, y) [m] of each station's strut from the c.g.: x forward, y to the right."""
        a = 0.5 * self.wheelbase if self.cg_to_front is None else self.cg_to_front
        x = a - self.axle_distances()
        return np.array([[xa, sign * ax.side("strut_half_track")[side]] for xa, ax in zip(x, self.axles)
                         for side, sign in ((0, -1.0), (1, 1.0))])

    def struts_per_station(self) -> Tuple[int, ...]:
        """N_u of each station: the identical struts it stands for."""
        return tuple(ax.struts_per_station for ax in self.axles for _ in range(2))

    def unsprung_mass(self) -> float:
        """kg, every axle's."""
        return float(sum(ax.mass for ax in self.axles))

    def as_dict(self) -> Dict[str, Any]:
        """The fields by name (what ``FullVehicle(**v.as_dict())`` rebuilds)."""
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self) if not f.name.startswith("_")}

    def __reduce__(self) -> Tuple[Callable[[Dict[str, object]], FullVehicle], Tuple[Dict[str, object]]]:
        return (_rebuild, (self.as_dict(),))


def _check_names(changes: Mapping[str, object]) -> None:
    """ValueError naming every key of ``changes`` that is no field of FullVehicle."""
    names = {f.name for f in dataclasses.fields(FullVehicle) if not f.name.startswith("_")}
    unknown = sorted(set(changes) - names)
    if unknown:
        raise ValueError(f"unknown FullVehicle field(s): {', '.join(unknown)}; known fields: {', '.join(sorted(names))}")


def _rebuild(fields: Dict[str, object]) -> FullVehicle:
    # The fields of a FullVehicle by name (__reduce__), validated again by __post_init__.
    return FullVehicle(**fields)  # type: ignore[arg-type]


class FullResult(DerivedArrays):
    """Time histories of a full-vehicle run. q, qd, qdd (n, nq): z_b [m], phi [rad, + lifts the
    front], theta [rad, + lifts the right], then each axle's bounce and roll (two axles: z_f,
    theta_f, z_r, theta_r) about static equilibrium (the body's also by name: bounce, pitch,
    roll, as on the roll-plane Result; the columns' names: ``vehicle.coordinates``);
    per station (n, nstation) in the order of ``vehicle.stations`` (FL, FR, RL, RR on two axles): z, zd, p1, p2, p3,
    gas_volume, orifice_flow, strut_force, stop_force, tyre_force, road, damper_stage, gas_temperature,
    cavitating, in_contact; pipe_flow, pipe_reynolds (n, npipe); fluid_mass (n, ncircuit, compressible);
    hydraulic_state (n, nh, compressible); levelled_volume (n, ncircuit) [m^3]; lateral,
    longitudinal (n,) [m/s^2]; stats; complete and error as hl.Result (on_error="partial");
    warnings: the run's hydrolink.validity.Finding list, as hl.Result's."""


    _ARRAYS = STATES + DERIVED

    t: FloatArray  #: (n,) s
    q: FloatArray  #: (n, nq) z_b [m], phi [rad], theta [rad], then each axle's bounce [m] and roll [rad]
    qd: FloatArray  #: (n, nq) their rates
    qdd: FloatArray  #: (n, nq) their accelerations
    z: FloatArray  #: (n, nstation) m, strut deflection about equilibrium, FL, FR, RL, RR
    zd: FloatArray  #: (n, nstation) m/s, strut velocity
    p1: FloatArray  #: (n, nstation) Pa abs, chamber I
    p2: FloatArray  #: (n, nstation) Pa abs, chamber II
    p3: FloatArray  #: (n, nstation) Pa abs, the station's accumulator
    gas_volume: FloatArray  #: (n, nstation) m^3
    orifice_flow: FloatArray  #: (n, nstation) m^3/s, through the station's damper
    strut_force: FloatArray  #: (n, nstation) N, increment over static
    stop_force: FloatArray  #: (n, nstation) N, the struts' end stops: > 0 extending (bump stop), < 0 (rebound stop)
    tyre_force: FloatArray  #: (n, nstation) N, increment over static
    road: FloatArray  #: (n, nstation) m, road under each wheel
    damper_stage: IntArray  #: (n, nstation) 1, 2 or 3
    gas_temperature: FloatArray  #: (n, nstation) K, the station's accumulator
    pipe_flow: FloatArray  #: (n, npipe) m^3/s, each interconnecting pipe's flow
    pipe_reynolds: FloatArray  #: (n, npipe) -, its Reynolds number
    cavitating: BoolArray  #: (n, nstation) a chamber below the vapour pressure
    in_contact: BoolArray  #: (n, nstation) the tyre touches the road (total tyre force > 0)
    fluid_mass: FloatArray  #: (n, ncircuit) kg, fluid in each circuit (compressible; n x 0 otherwise)
    hydraulic_state: FloatArray  #: (n, nh) the compressible model's hydraulic states (n x 0 otherwise)
    levelled_volume: FloatArray  #: (n, ncircuit) m^3, fluid the levelling valves pumped in
    lateral: FloatArray  #: (n,) m/s^2, a_y
    longitudinal: FloatArray  #: (n,) m/s^2, a_x (< 0 brakes)

    def __init__(self, raw: _core.Result, vehicle: FullVehicle, method: str, fidelity: str,
                 inputs: Optional[RunInputs] = None, emit: bool = False):
        # inputs: the run's (model, road, lateral, longitudinal, rear_road, axle_delays); emit:
        # as hl.Result's.
        self._hold(raw, inputs or (vehicle.model, None, None, None, None, ()), vehicle.label if emit else None)
        self.stats = _run_stats(raw.stats, method, fidelity)  #: the solver's counters and wall time
        self.vehicle = vehicle  #: the vehicle that ran
        self.fidelity = fidelity  #: "incompressible" or "compressible"
        self.complete = bool(raw.complete)  #: the run reached the end of its grid
        #: what a failed ``on_error="partial"`` run would have raised (None when complete)
        self.error: Optional[SimulationError] = None if self.complete else _simulation_error(
            raw.failure_message, raw.failure_t, raw.failure_flag, raw.failure_state)

    @property
    def _angles(self) -> Dict[str, int]:
        """The columns of ``q`` that are angles, by name (validity.detect)."""
        angles = {"body pitch": 1, "body roll": 2}
        for a, name in enumerate(self.vehicle.axle_names):
            angles[f"{name} axle roll"] = 4 + 2 * a
        return angles

    def _findings(self) -> List[validity.Finding]:
        return validity.detect(self, self.vehicle, angles=self._angles, stations=self.vehicle.stations,
                               struts=self.vehicle.station_struts(), inputs=self._run_inputs())

    # The same names as the roll-plane Result's: bounce, roll.
    @property
    def bounce(self) -> FloatArray:
        """z_b: body bounce [m], positive up."""
        return self.q[:, 0]

    @property
    def pitch(self) -> FloatArray:
        """phi: body pitch [rad], positive lifts the front."""
        return self.q[:, 1]

    @property
    def roll(self) -> FloatArray:
        """theta: body roll [rad], positive lifts the right side."""
        return self.q[:, 2]

    def acceleration_at(self, x: float, y: float) -> FloatArray:
        """Vertical acceleration [m/s^2] of the body at (x forward, y right) from the c.g."""
        return self.qdd[:, 0] + x * self.qdd[:, 1] + y * self.qdd[:, 2]

    def __repr__(self) -> str:
        return f"<hydrolink.FullResult {self.vehicle.label}: {len(self.t)} samples, {self.stats['steps']} steps>"


#: Modal strut-deflection patterns (per station) with the axles held: body bounce, pitch
#: and roll are the columns of the strut kinematics; warp extends the left struts and
#: compresses the right ones in proportion to their axle's distance from the axles' mean
#: position, by +-1/2 at the front (two axles: FL and RR extend, FR and RL compress).
def _patterns(vehicle: FullVehicle) -> Dict[str, FloatArray]:
    j = np.asarray(vehicle.model.strut_kinematics)
    x = -vehicle.axle_distances()
    along = (x - x.mean()) / (x[0] - x.mean())
    warp = np.ravel(np.column_stack([along, -along])) / 2.0
    return {"bounce": j[:, 0], "pitch": j[:, 1], "roll": j[:, 2], "warp": warp}


#: Units of :func:`mode_properties`' (stiffness, damping) per mode.
UNITS = {"bounce": ("N/m", "N s/m"), "pitch": ("N m/rad", "N m s/rad"), "roll": ("N m/rad", "N m s/rad"),
         "warp": ("N/m", "N s/m")}


def mode_properties(vehicle: FullVehicle, velocity: float = 0.1) -> Dict[str, Dict[str, float]]:
    """Per mode (bounce, pitch, roll, warp): the static rate of all struts about the static
    equilibrium with the axles held (k = -v^T N_u dF/dz v for the mode's deflection pattern
    v; warp: FL and RR extend by w/2, FR and RL compress by w/2), and the damping at a modal
    rate ``velocity`` (m/s or rad/s): c = -v^T N_u F(zd = v rate) / rate, the orifices being
    nonlinear. Rates of IC struts with a fixed orifice and the thesis bus: see docs/layouts.md."""
    m = vehicle.model
    z = list(m.equilibrium.deflection)
    units = np.array(vehicle.struts_per_station(), dtype=float)
    st0 = m.strut_state(z, [0.0] * len(z))
    f0, k = st0.force, st0.dforce_dz
    out: Dict[str, Dict[str, float]] = {}
    for mode, v in _patterns(vehicle).items():
        f = m.strut_state(z, list(v * velocity)).force
        out[mode] = {"stiffness": float(-v @ (units * (np.asarray(k) @ v))),
                     "damping": float(-v @ (units * (np.asarray(f) - np.asarray(f0))) / velocity)}
    return out
