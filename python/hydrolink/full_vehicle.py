"""The full vehicle: a 7-DOF body (bounce, pitch, roll) on two beam axles (bounce, roll),
four wheel stations and a hydraulic layout joining their struts (C++ ``FullVehicleModel``).

    bus = hl.FullVehicle(hl.preset("IC-3"), layout="x")      # the thesis bus on two axles
    res = hl.simulate_full(bus, road=hl.excitation.half_sine(0.05, 0.2, 0.1), speed=20.0)
    hl.mode_properties(bus)                                    # bounce/pitch/roll/warp rates

The roll-plane configuration gives the struts, fluid, tyres and masses; they are split
evenly over a front and a rear axle (half the struts, unsprung mass, axle roll inertia and
tyre rates each), so that with both axles under the same input the full vehicle is the
roll-plane model twice (tested). Layouts: "unconnected" (each strut its own accumulator),
"roll" (FL-FR, RL-RR: Fig 2.6 on each axle), "pitch" (front chamber II piped to the rear
chamber I, per side), "x" (FL-RR, FR-RL), or "custom": any netlist given as ``circuits``.

Per-axle hardware (different struts, tracks, tyres, unsprung masses and bars front and
rear): ``axles=(front, rear)`` of :class:`hl.Axle` replaces the even split; the config then
gives the body's roll inertia, roll-centre height, fluid, gravity and compressible
parameters (and the body mass unless ``body_mass``).

    front = hl.Axle(mass=700.0, roll_inertia=450.0, strut=hl.Strut(rod_side_area=0.01))
    truck = hl.FullVehicle(cfg, axles=(front, hl.Axle.from_config(cfg)), circuits=(...))
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from collections.abc import Callable, Mapping
from typing import Dict, List, Optional, Tuple

import numpy as np
import numpy.typing as npt

from . import _core, _deprecated, config as _config_module, dampers as _dampers, excitation, plausibility, validity
from ._field_docs import document_fields
from ._typing import BoolArray, FloatArray, IntArray
from .compressible import fidelity_code
from .outputs import DERIVED, STATES, DerivedArrays, Outputs, RunInputs, output_names
from .config import Config
from .hardware import Axle, Circuit, Strut
from .simulation import (JACOBIANS, METHODS, ON_ERROR, SimulationError, _run_stats, _simulation_error, _time_grid,
                         check_method, default_method)

#: Hydraulic layouts of the full vehicle (hl.FULL_LAYOUTS); "unconnected" and "roll" as for
#: the roll-plane Config (hl.LAYOUTS).
LAYOUTS = tuple(_core.full_layout_names())
#: The layout of a vehicle with its own netlist (``FullVehicle.circuits``).
CUSTOM = "custom"
#: The wheel stations, in the order of every per-station array: front left, front right,
#: rear left, rear right.
STATIONS = ("FL", "FR", "RL", "RR")
#: The 7 coordinates of ``FullResult.q``: body bounce [m], pitch [rad], roll [rad], front axle
#: bounce [m] and roll [rad], rear axle bounce [m] and roll [rad].
COORDINATES = ("z_b", "phi", "theta", "z_f", "theta_f", "z_r", "theta_r")


@document_fields
@dataclass(frozen=True)
class FullVehicle:
    """A full vehicle built from a roll-plane ``Config`` (validated; ``ValueError`` naming
    the field). ``cg_to_front`` None: the c.g. midway; ``pitch_inertia`` None: a uniform
    body of ``body_length`` [m]; ``levelling_time_constant`` > 0 adds a levelling valve per
    circuit (incompressible fidelity)."""

    config: Config  #: -, the roll-plane configuration split over the two axles (unless ``axles``)
    #: -, one of hl.FULL_LAYOUTS, "custom" (the netlist of ``circuits``) or "auto": "custom"
    #: with circuits, else the config's ("roll" or "unconnected")
    layout: str = "auto"
    wheelbase: float = 6.0  #: m, > 0
    cg_to_front: Optional[float] = None  #: m, a, c.g. behind the front axle (None: wheelbase / 2)
    body_length: float = 11.0  #: m, for the default pitch inertia m L^2 / 12, > 0
    pitch_inertia: Optional[float] = None  #: kg m^2, > 0 (None: from body_length)
    pitch_centre_height: Optional[float] = None  #: m, c.g. above the pitch axis (None: roll_centre_height)
    body_mass: Optional[float] = None  #: kg, > 0 (None: the config's sprung_mass)
    levelling_time_constant: float = 0.0  #: s, of the levelling valves, >= 0 (0: none)
    name: str = ""  #: -, label ("": config name and layout)
    #: -, (front, rear) :class:`hl.Axle` with their struts (None: the config split evenly)
    axles: Optional[Tuple[Axle, Axle]] = None
    #: -, the netlist of :class:`hl.Circuit` for layout "custom" (None: the named layout's)
    circuits: Optional[Tuple[Circuit, ...]] = None

    _model: Optional[_core.VehicleModel] = field(default=None, init=False, repr=False, compare=False)
    #: the vehicle file it was read from, (file, text), kept by replace() (save_vehicle edits it)
    _source: Optional[Tuple[str, str]] = field(default=None, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if not isinstance(self.config, Config):
            raise ValueError(f"config: expected a hydrolink Config (hl.preset(...)), got {type(self.config).__name__}")
        if self.layout != "auto" and self.layout not in LAYOUTS + (CUSTOM,):
            raise ValueError(f"layout: expected 'auto', 'custom' or one of {', '.join(map(repr, LAYOUTS))}, got {self.layout!r}")
        if self.axles is not None:
            if (not isinstance(self.axles, (tuple, list)) or len(self.axles) != 2
                    or not all(isinstance(a, Axle) for a in self.axles)):
                raise ValueError(f"axles: expected a (front, rear) pair of hl.Axle, got {self.axles!r}")
            object.__setattr__(self, "axles", tuple(self.axles))
        if self.circuits is not None:
            if not isinstance(self.circuits, (tuple, list)) or not all(isinstance(c, Circuit) for c in self.circuits):
                raise ValueError(f"circuits: expected a sequence of hl.Circuit, got {self.circuits!r}")
            object.__setattr__(self, "circuits", tuple(self.circuits))
            if self.layout not in ("auto", CUSTOM):
                raise ValueError(f"layout: expected 'custom' (or 'auto') with circuits, got {self.layout!r}")
        elif self.layout == CUSTOM:
            raise ValueError("circuits: expected the netlist (a sequence of hl.Circuit) for layout 'custom', got None")
        for name in ("wheelbase", "cg_to_front", "body_length", "pitch_inertia", "pitch_centre_height", "body_mass",
                     "levelling_time_constant"):
            v = getattr(self, name)
            if v is None:
                continue
            if isinstance(v, bool) or not isinstance(v, (int, float, np.floating, np.integer)) or not math.isfinite(v):
                raise ValueError(f"{name}: expected a finite number, got {v!r}")
            object.__setattr__(self, name, float(v))
        for name in ("wheelbase", "body_length", "body_mass", "pitch_inertia"):
            v = getattr(self, name)
            if v is not None and not v > 0:
                raise ValueError(f"{name}: expected > 0, got {v!r}")
        if self.axles is None and self.config.struts_per_side % 2:
            raise ValueError(f"config.struts_per_side: expected an even number to split over two axles, "
                             f"got {self.config.struts_per_side}")
        object.__setattr__(self, "_model", _core.FullVehicleModel(self.to_design()))
        plausibility.check_fields("FullVehicle", ((f.name, getattr(self, f.name)) for f in dataclasses.fields(self)))

    @property
    def hydraulic_layout(self) -> str:
        """The layout this vehicle builds (``"auto"`` resolved)."""
        if self.layout != "auto":
            return self.layout
        if self.circuits is not None:
            return CUSTOM
        return self.config.hydraulic_layout  # the roll-plane layouts' names are the full vehicle's

    @property
    def model(self) -> _core.VehicleModel:
        """The compiled model (validated, static equilibrium solved)."""
        assert self._model is not None  # built by __post_init__, which every construction runs
        return self._model

    @property
    def label(self) -> str:
        """``name``, or the configuration's name and the layout."""
        if self.name:
            return self.name
        return self.config.name if self.config.name == self.hydraulic_layout else f"{self.config.name}-{self.hydraulic_layout}"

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
        # The values are checked by __post_init__ at run time, not known statically.
        new = dataclasses.replace(self, **changes)  # type: ignore[arg-type]
        object.__setattr__(new, "_source", self._source)
        return new

    def to_design(self) -> _core.FullDesign:
        """The C++ design this vehicle builds its model from."""
        if not self.wheelbase > 0:
            raise ValueError(f"wheelbase: expected > 0 m, got {self.wheelbase!r}")
        d = _core.full_design(self.config.to_design(), self.wheelbase)
        v = d.vehicle
        if self.body_mass is not None:
            v.body_mass = self.body_mass
        if self.cg_to_front is not None:
            v.cg_to_front = self.cg_to_front
        if self.pitch_inertia is not None:
            v.pitch_inertia = self.pitch_inertia
        else:
            inertia = v.body_mass * self.body_length * self.body_length / 12  # inf, not OverflowError, when huge
            if not (math.isfinite(inertia) and inertia > 0):
                raise ValueError(f"body_length: {self.body_length!r} m with body_mass {v.body_mass!r} kg gives the pitch "
                                 f"inertia m L^2 / 12 = {inertia!r} kg m^2, expected a finite value > 0 (or give pitch_inertia)")
            v.pitch_inertia = inertia
        if self.pitch_centre_height is not None:
            v.pitch_centre_height = self.pitch_centre_height
        v.levelling_time_constant = self.levelling_time_constant
        if self.axles is not None:
            v.axles = [a.to_core() for a in self.axles]
            v.struts = [s.to_core() for s in self.station_struts()]
            d.dampers = [_dampers.to_core(s.damper) for s in self.station_struts()]
        if self.circuits is not None:
            d.circuits = [c.to_core(self.station_struts()) for c in self.circuits]
        d.vehicle = v
        d.layout = self.hydraulic_layout
        d.name = self.label
        return d

    def station_struts(self) -> Tuple[Strut, Strut, Strut, Strut]:
        """The strut at each station (FL, FR, RL, RR): the axles' or, split from the
        config, its left and right struts on both axles."""
        if self.axles is not None:
            (fl, fr), (rl, rr) = (a.struts() for a in self.axles)
            return (fl, fr, rl, rr)
        left, right = Strut.from_config(self.config, 0), Strut.from_config(self.config, 1)
        return (left, right, left, right)

    def station_positions(self) -> FloatArray:
        """(x, y) [m] of each station's strut from the c.g.: x forward, y to the right."""
        v = self.to_design().vehicle
        a, b = v.cg_to_front, v.wheelbase - v.cg_to_front
        (fl, fr), (rl, rr) = (tuple(ax.strut_half_track) for ax in v.axles)
        return np.array([[a, -fl], [a, fr], [-b, -rl], [-b, rr]])

    def struts_per_station(self) -> Tuple[int, int, int, int]:
        """N_u of each station (FL, FR, RL, RR): the identical struts it stands for."""
        front, rear = (ax.struts_per_station for ax in self.to_design().vehicle.axles)
        return (front, front, rear, rear)

    def unsprung_mass(self) -> float:
        """kg, both axles'."""
        return float(sum(ax.mass for ax in self.to_design().vehicle.axles))

    def __reduce__(self) -> Tuple[Callable[[Dict[str, object]], FullVehicle], Tuple[Dict[str, object]]]:
        return (_rebuild, ({f.name: getattr(self, f.name) for f in dataclasses.fields(self) if not f.name.startswith("_")},))


def _rebuild(fields: Dict[str, object]) -> FullVehicle:
    # The fields of a FullVehicle by name (__reduce__), validated again by __post_init__.
    return FullVehicle(**fields)  # type: ignore[arg-type]


class FullResult(DerivedArrays):
    """Time histories of a full-vehicle run. q, qd, qdd (n, 7): z_b [m], phi [rad, + lifts the
    front], theta [rad, + lifts the right], z_f, theta_f, z_r, theta_r about static
    equilibrium (the body's also by name: bounce, pitch, roll, as on the roll-plane Result);
    per station (n, 4) in the order FL, FR, RL, RR: z, zd, p1, p2, p3,
    gas_volume, orifice_flow, strut_force, stop_force, tyre_force, road, damper_stage, gas_temperature,
    cavitating, in_contact; pipe_flow, pipe_reynolds (n, npipe); fluid_mass (n, ncircuit, compressible);
    hydraulic_state (n, nh, compressible); levelled_volume (n, ncircuit) [m^3]; lateral,
    longitudinal (n,) [m/s^2]; stats; complete and error as hl.Result (on_error="partial");
    warnings: the run's hydrolink.validity.Finding list, as hl.Result's."""

    #: the columns of ``q`` that are angles (validity.detect)
    _ANGLES = {"body pitch": 1, "body roll": 2, "front axle roll": 4, "rear axle roll": 6}

    _ARRAYS = STATES + DERIVED

    t: FloatArray  #: (n,) s
    q: FloatArray  #: (n, 7) z_b [m], phi [rad], theta [rad], z_f [m], theta_f [rad], z_r [m], theta_r [rad]
    qd: FloatArray  #: (n, 7) their rates
    qdd: FloatArray  #: (n, 7) their accelerations
    z: FloatArray  #: (n, 4) m, strut deflection about equilibrium, FL, FR, RL, RR
    zd: FloatArray  #: (n, 4) m/s, strut velocity
    p1: FloatArray  #: (n, 4) Pa abs, chamber I
    p2: FloatArray  #: (n, 4) Pa abs, chamber II
    p3: FloatArray  #: (n, 4) Pa abs, the station's accumulator
    gas_volume: FloatArray  #: (n, 4) m^3
    orifice_flow: FloatArray  #: (n, 4) m^3/s, through the station's damper
    strut_force: FloatArray  #: (n, 4) N, increment over static
    stop_force: FloatArray  #: (n, 4) N, the struts' end stops: > 0 extending (bump stop), < 0 (rebound stop)
    tyre_force: FloatArray  #: (n, 4) N, increment over static
    road: FloatArray  #: (n, 4) m, road under each wheel
    damper_stage: IntArray  #: (n, 4) 1, 2 or 3
    gas_temperature: FloatArray  #: (n, 4) K, the station's accumulator
    pipe_flow: FloatArray  #: (n, npipe) m^3/s, each interconnecting pipe's flow
    pipe_reynolds: FloatArray  #: (n, npipe) -, its Reynolds number
    cavitating: BoolArray  #: (n, 4) a chamber below the vapour pressure
    in_contact: BoolArray  #: (n, 4) the tyre touches the road (total tyre force > 0)
    fluid_mass: FloatArray  #: (n, ncircuit) kg, fluid in each circuit (compressible; n x 0 otherwise)
    hydraulic_state: FloatArray  #: (n, nh) the compressible model's hydraulic states (n x 0 otherwise)
    levelled_volume: FloatArray  #: (n, ncircuit) m^3, fluid the levelling valves pumped in
    lateral: FloatArray  #: (n,) m/s^2, a_y
    longitudinal: FloatArray  #: (n,) m/s^2, a_x (< 0 brakes)

    def __init__(self, raw: _core.Result, vehicle: FullVehicle, method: str, fidelity: str,
                 inputs: Optional[RunInputs] = None, emit: bool = False):
        # inputs: the run's (model, road, lateral, longitudinal, rear_road, rear_delay); emit:
        # as hl.Result's.
        self._hold(raw, inputs or (vehicle.model, None, None, None, None, 0.0), vehicle.label if emit else None)
        self.stats = _run_stats(raw.stats, method, fidelity)  #: the solver's counters and wall time
        self.vehicle = vehicle  #: the vehicle that ran
        self.fidelity = fidelity  #: "incompressible" or "compressible"
        self.complete = bool(raw.complete)  #: the run reached the end of its grid
        #: what a failed ``on_error="partial"`` run would have raised (None when complete)
        self.error: Optional[SimulationError] = None if self.complete else _simulation_error(
            raw.failure_message, raw.failure_t, raw.failure_flag, raw.failure_state)

    def _findings(self) -> List[validity.Finding]:
        return validity.detect(self, self.vehicle.config, angles=self._ANGLES, stations=STATIONS,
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

    z_b = _deprecated.attribute("bounce", "FullResult.z_b", "FullResult.bounce")

    def acceleration_at(self, x: float, y: float) -> FloatArray:
        """Vertical acceleration [m/s^2] of the body at (x forward, y right) from the c.g."""
        return self.qdd[:, 0] + x * self.qdd[:, 1] + y * self.qdd[:, 2]

    def __repr__(self) -> str:
        return f"<hydrolink.FullResult {self.vehicle.label}: {len(self.t)} samples, {self.stats['steps']} steps>"


def simulate_full(vehicle: FullVehicle, road: Optional[excitation.RoadInput] = None,
                  lateral: Optional[excitation.AccelerationInput] = None,
                  longitudinal: Optional[excitation.AccelerationInput] = None, *,
                  rear_road: Optional[excitation.RoadInput] = None, speed: Optional[float] = None,
                  t_end: float = 5.0, dt: float = 1e-3, t: Optional[npt.ArrayLike] = None, rtol: float = 1e-8,
                  atol: float = 1e-10, method: Optional[str] = None, jacobian: str = "analytic",
                  max_steps: int = 200_000, max_step: float = 0.0, y0: Optional[npt.ArrayLike] = None,
                  fidelity: str = "incompressible", on_error: str = "raise", outputs: Outputs = "states") -> FullResult:
    """Integrate the full vehicle from static equilibrium (or ``y0``). ``road``: the input
    under the front wheels (left, right); the rear wheels get ``rear_road``, or the front road
    delayed by wheelbase / ``speed`` [m/s] (None or 0 speed with no rear road: the rear
    wheels see the front road at the same time). ``lateral``, ``longitudinal``: accelerations
    (a_x < 0 brakes). Otherwise as hl.simulate, also ``on_error="partial"`` and the one
    hl.ModelValidityWarning for a run whose assumptions broke (``res.warnings``)."""
    if not isinstance(vehicle, FullVehicle):
        raise ValueError(f"vehicle: expected a hl.FullVehicle, got {type(vehicle).__name__}")
    for name, v, kind in (("road", road, excitation.RoadInput), ("rear_road", rear_road, excitation.RoadInput),
                          ("lateral", lateral, excitation.AccelerationInput), ("longitudinal", longitudinal, excitation.AccelerationInput)):
        if v is not None and not isinstance(v, kind):
            raise ValueError(f"{name}: expected an input from hl.excitation, got {type(v).__name__}")
    delay = 0.0
    if speed is not None:
        if isinstance(speed, bool) or not isinstance(speed, (int, float)) or not math.isfinite(speed) or speed <= 0:
            raise ValueError(f"speed: expected a finite speed > 0 m/s, got {speed!r}")
        delay = vehicle.wheelbase / float(speed)
    fid = fidelity_code(fidelity)
    method = method or default_method(fidelity)
    check_method(method, fidelity)
    if jacobian not in JACOBIANS:
        raise ValueError(f"jacobian: expected one of {', '.join(map(repr, JACOBIANS))}, got {jacobian!r}")
    if not isinstance(on_error, str) or on_error not in ON_ERROR:
        raise ValueError(f"on_error: expected one of {', '.join(map(repr, ON_ERROR))}, got {on_error!r}")
    opts = _core.SolverOptions()
    opts.rtol, opts.atol, opts.max_step, opts.max_steps = float(rtol), float(atol), float(max_step), int(max_steps)
    opts.method, opts.jacobian = METHODS[method], JACOBIANS[jacobian]
    names = output_names(outputs)
    y = [] if y0 is None else [float(v) for v in np.asarray(y0, dtype=float).ravel()]
    raw = _core.simulate(vehicle.model, road, lateral, _time_grid(t_end, dt, t), opts, y, ON_ERROR[on_error], fid,
                         longitudinal=longitudinal, rear_road=rear_road, rear_delay=delay, outputs=names)
    res = FullResult(raw, vehicle, method, fidelity, (vehicle.model, road, lateral, longitudinal, rear_road, delay),
                     emit=True)
    if names is None:  # every array recorded: the findings cost nothing more (else on access)
        res._found(stacklevel=2)
    return res


#: Modal strut-deflection patterns (FL, FR, RL, RR) with the axles held: body bounce,
#: pitch and roll are the columns of the strut kinematics; warp lifts FL and RR.
def _patterns(vehicle: FullVehicle) -> Dict[str, FloatArray]:
    j = np.asarray(vehicle.model.strut_kinematics)
    return {"bounce": j[:, 0], "pitch": j[:, 1], "roll": j[:, 2], "warp": np.array([1.0, -1.0, -1.0, 1.0]) / 2.0}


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
    st0 = m.strut_state(z, [0.0] * 4)
    f0, k = st0.force, st0.dforce_dz
    out: Dict[str, Dict[str, float]] = {}
    for mode, v in _patterns(vehicle).items():
        f = m.strut_state(z, list(v * velocity)).force
        out[mode] = {"stiffness": float(-v @ (units * (np.asarray(k) @ v))),
                     "damping": float(-v @ (units * (np.asarray(f) - np.asarray(f0))) / velocity)}
    return out
