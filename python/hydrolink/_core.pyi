"""Type stubs of hydrolink's compiled core, written from cpp/bindings/*.cpp (first draft by
pybind11-stubgen 3.0, then by hand: per-side pairs typed as what the casters accept and
give, Eigen matrices as float64 arrays, the enums on one base).

The units of each field are in the C++ header named beside its class; the Python wrappers
(hydrolink.Config, hydrolink.Result, ...) document them for users.
"""

from collections.abc import Sequence
from typing import ClassVar, type_check_only

import numpy as np
import numpy.typing as npt

_FloatArray = npt.NDArray[np.float64]
_IntArray = npt.NDArray[np.int32]
# std::vector<double> and std::array<double, N> arguments: any sequence of numbers
# (pybind11's list caster), numpy arrays included.
_Floats = Sequence[float] | npt.NDArray[np.float64]

# --- enums (pybind11 py::enum_) --------------------------------------------------------

@type_check_only
class _PybindEnum:
    """What every py::enum_ has (not a class of the module)."""
    def __init__(self, value: int) -> None: ...
    def __eq__(self, other: object) -> bool: ...
    def __ne__(self, other: object) -> bool: ...
    def __hash__(self) -> int: ...
    def __index__(self) -> int: ...
    def __int__(self) -> int: ...
    @property
    def name(self) -> str: ...
    @property
    def value(self) -> int: ...

class Fidelity(_PybindEnum):
    __members__: ClassVar[dict[str, Fidelity]]
    incompressible: ClassVar[Fidelity]
    compressible: ClassVar[Fidelity]

class GasModel(_PybindEnum):
    __members__: ClassVar[dict[str, GasModel]]
    polytropic: ClassVar[GasModel]
    thermal: ClassVar[GasModel]

class Method(_PybindEnum):
    __members__: ClassVar[dict[str, Method]]
    bdf: ClassVar[Method]
    adams: ClassVar[Method]
    dopri5: ClassVar[Method]
    tsit5: ClassVar[Method]
    rodas5p: ClassVar[Method]
    arkode_dirk: ClassVar[Method]
    default: ClassVar[Method]

def default_method(stiff: bool) -> str: ...

class JacobianKind(_PybindEnum):
    __members__: ClassVar[dict[str, JacobianKind]]
    analytic: ClassVar[JacobianKind]
    finite_difference: ClassVar[JacobianKind]

class OnError(_PybindEnum):
    __members__: ClassVar[dict[str, OnError]]
    raise_: ClassVar[OnError]
    partial: ClassVar[OnError]

class ResponseMode(_PybindEnum):
    __members__: ClassVar[dict[str, ResponseMode]]
    bounce: ClassVar[ResponseMode]
    roll: ClassVar[ResponseMode]
    pitch: ClassVar[ResponseMode]
    warp: ClassVar[ResponseMode]

# --- roll-plane parameters (register_model.cpp; cpp/include/hydrolink/vehicles/params.hpp) ---

class VehicleParams:
    def __init__(self) -> None: ...
    sprung_mass: float
    unsprung_mass: float
    sprung_inertia: float
    unsprung_inertia: float
    @property
    def tyre_stiffness(self) -> list[float]: ...
    @tyre_stiffness.setter
    def tyre_stiffness(self, value: _Floats) -> None: ...
    @property
    def tyre_damping(self) -> list[float]: ...
    @tyre_damping.setter
    def tyre_damping(self, value: _Floats) -> None: ...
    @property
    def strut_half_track(self) -> list[float]: ...
    @strut_half_track.setter
    def strut_half_track(self, value: _Floats) -> None: ...
    @property
    def tyre_half_track(self) -> list[float]: ...
    @tyre_half_track.setter
    def tyre_half_track(self, value: _Floats) -> None: ...
    roll_centre_height: float
    struts_per_side: int
    gravity: float
    anti_roll_stiffness: float
    gravity_roll_moment: bool
    tyre_lift_off: bool
    tyre_contact_smoothing: float

class FluidParams:
    def __init__(self) -> None: ...
    density: float
    viscosity: float
    discharge_coefficient: float
    polytropic_index: float
    atmospheric_pressure: float

class StrutParams:
    def __init__(self) -> None: ...
    head_area: float
    rod_side_area: float
    gas_volume: float
    static_pressure: float
    orifice_area: float
    bump_travel: float
    rebound_travel: float
    stop_stiffness: float
    stop_cubic_stiffness: float
    stop_damping: float

class PipeParams:
    def __init__(self) -> None: ...
    length: float
    diameter: float

class MultiStageParams:
    def __init__(self) -> None: ...
    stage1_area: float
    open_area: float
    crack_pressure: float
    open_pressure: float
    rebound_crack_pressure: float
    rebound_open_pressure: float
    tuning: float
    smoothing: float

class TableDamperParams:
    def __init__(self) -> None: ...
    velocity: list[float]
    force: list[float]
    def validate(self, where: str) -> None: ...

class DamperKind(_PybindEnum):
    __members__: ClassVar[dict[str, DamperKind]]
    fixed: ClassVar[DamperKind]
    multistage: ClassVar[DamperKind]
    table: ClassVar[DamperKind]

class DamperSpec:
    def __init__(self) -> None: ...
    kind: DamperKind
    multistage: MultiStageParams
    table: TableDamperParams

class CompressibleParams:
    def __init__(self) -> None: ...
    bulk_modulus: float
    wall_bulk_modulus: float
    air_fraction: float
    air_polytropic_index: float
    vapour_pressure: float
    head_column: float
    rod_column: float
    head_dead_volume: float
    rod_dead_volume: float
    orifice_transition_pressure: float
    orifice_laminar_coefficient: float
    valve_time_constant: float
    pipe_segments: int
    inertance_factor: float
    turbulent_friction: bool
    laminar_reynolds: float
    turbulent_reynolds: float
    entry_loss: float
    exit_loss: float
    @property
    def gas_model(self) -> list[GasModel]: ...
    @gas_model.setter
    def gas_model(self, value: Sequence[GasModel]) -> None: ...
    heat_capacity_ratio: float
    thermal_time_constant: float
    gas_temperature: float

class Design:
    def __init__(self) -> None: ...
    name: str
    vehicle: VehicleParams
    fluid: FluidParams
    @property
    def struts(self) -> list[StrutParams]: ...
    @struts.setter
    def struts(self, value: Sequence[StrutParams]) -> None: ...
    pipe: PipeParams
    layout: str
    @property
    def dampers(self) -> list[DamperSpec]: ...
    @dampers.setter
    def dampers(self, value: Sequence[DamperSpec]) -> None: ...
    compressible: CompressibleParams

def preset(name: str) -> Design: ...
def preset_names() -> list[str]: ...
def layout_names() -> list[str]: ...

# --- the vehicle model (one class for both vehicles; cpp/include/hydrolink/vehicles/vehicle_model.hpp)

class StaticEquilibrium:
    @property
    def q(self) -> list[float]: ...
    @property
    def load(self) -> list[float]: ...
    @property
    def deflection(self) -> list[float]: ...
    @property
    def p1(self) -> list[float]: ...
    @property
    def p2(self) -> list[float]: ...
    @property
    def p3(self) -> list[float]: ...
    @property
    def gas_volume(self) -> list[float]: ...
    @property
    def gas_pressure(self) -> list[float]: ...
    @property
    def tyre_load(self) -> list[float]: ...
    @property
    def iterations(self) -> int: ...

class StrutState:
    @property
    def force(self) -> list[float]: ...
    @property
    def dforce_dz(self) -> _FloatArray: ...
    @property
    def dforce_dzd(self) -> _FloatArray: ...
    @property
    def p1(self) -> list[float]: ...
    @property
    def p2(self) -> list[float]: ...
    @property
    def p3(self) -> list[float]: ...
    @property
    def gas_volume(self) -> list[float]: ...
    @property
    def orifice_flow(self) -> list[float]: ...
    @property
    def damper_pressure(self) -> list[float]: ...
    @property
    def damper_area(self) -> list[float]: ...
    @property
    def damper_stage(self) -> list[int]: ...

class Linearization:
    @property
    def mass(self) -> _FloatArray: ...
    @property
    def damping(self) -> _FloatArray: ...
    @property
    def stiffness(self) -> _FloatArray: ...
    @property
    def road_displacement(self) -> _FloatArray: ...
    @property
    def road_rate(self) -> _FloatArray: ...
    @property
    def lateral(self) -> _FloatArray: ...

class VehicleModel:
    @property
    def num_axles(self) -> int: ...
    @property
    def num_stations(self) -> int: ...
    @property
    def equilibrium(self) -> StaticEquilibrium: ...
    @property
    def static_force(self) -> list[float]: ...
    @property
    def netlist_name(self) -> str: ...
    @property
    def num_circuits(self) -> int: ...
    @property
    def strut_kinematics(self) -> _FloatArray: ...
    def chamber_empty_deflection(self) -> list[tuple[float, float]]: ...
    @property
    def tyre_kinematics(self) -> _FloatArray: ...
    def strut_state(self, z: _Floats, zd: _Floats) -> StrutState: ...
    def linearize(self, gravity_roll_moment: bool) -> Linearization: ...
    def state_size(self, fidelity: Fidelity) -> int: ...
    def rest_state(self, fidelity: Fidelity) -> list[float]: ...
    def state_scale(self, fidelity: Fidelity) -> list[float]: ...
    @property
    def hydraulic_state_names(self) -> list[str]: ...
    def jacobian(self, fidelity: Fidelity, y: _Floats) -> _FloatArray: ...
    def derivatives(self, fidelity: Fidelity, y: _Floats) -> _FloatArray: ...

# The builders (functions, not classes: both vehicles are the one VehicleModel).
def RollPlaneModel(design: Design) -> VehicleModel: ...  # the one-axle (roll-plane) build

# --- inputs (register_excitation.cpp; cpp/include/hydrolink/inputs/) -------------------

# How hydrolink.excitation built an input, so that it pickles by rebuilding (py::dynamic_attr).
_Spec = tuple[str, tuple[object, ...], dict[str, object]]

class RoadInput:
    _spec: _Spec
    @property
    def time_span(self) -> tuple[float, float] | None: ...  # set by hydrolink.excitation
    def __call__(self, t: float) -> tuple[list[float], list[float]]: ...
    def kinks(self) -> list[float]: ...
    def __add__(self, other: RoadInput) -> RoadSum: ...

class AccelerationInput:
    _spec: _Spec
    @property
    def time_span(self) -> tuple[float, float] | None: ...  # set by hydrolink.excitation
    def __call__(self, t: float) -> float: ...
    def kinks(self) -> list[float]: ...
    def __add__(self, other: AccelerationInput) -> AccelerationSum: ...

class HalfSineRoad(RoadInput):
    def __init__(self, height: float, duration: float, start: float, gain: _Floats) -> None: ...

class RoundedStepRoad(RoadInput):
    def __init__(self, height: float, rate: float, start: float, gain: _Floats) -> None: ...

class HarmonicRoad(RoadInput):
    def __init__(self, amplitude: float, frequency: float, start: float, gain: _Floats) -> None: ...

class RoundedStepLateral(AccelerationInput):
    def __init__(self, amplitude: float, rate: float, start: float) -> None: ...

class LaneChangeLateral(AccelerationInput):
    def __init__(self, amplitude: float, frequency: float, cycles: float, start: float) -> None: ...

class SampledRoad(RoadInput):
    def __init__(self, t: _Floats, left: _Floats, right: _Floats) -> None: ...

class SampledLateral(AccelerationInput):
    def __init__(self, t: _Floats, ay: _Floats) -> None: ...

class RoadSum(RoadInput):
    def __init__(self, parts: Sequence[RoadInput]) -> None: ...

class AccelerationSum(AccelerationInput):
    def __init__(self, parts: Sequence[AccelerationInput]) -> None: ...

# --- runs (register_simulate.cpp; cpp/include/hydrolink/runs/, solvers/stepper.hpp) -----

class SolverOptions:
    def __init__(self) -> None: ...
    rtol: float
    atol: float
    method: Method
    jacobian: JacobianKind
    max_steps: int
    max_step: float

class SolverStats:
    @property
    def steps(self) -> int: ...
    @property
    def rhs_evals(self) -> int: ...
    @property
    def jac_evals(self) -> int: ...
    @property
    def linear_setups(self) -> int: ...
    @property
    def nonlinear_iterations(self) -> int: ...
    @property
    def nonlinear_failures(self) -> int: ...
    @property
    def error_test_failures(self) -> int: ...
    @property
    def restarts(self) -> int: ...
    @property
    def wall_time(self) -> float: ...

def derived_output_names() -> list[str]: ...
def state_output_names() -> list[str]: ...

class Result:
    def arrays(self) -> dict[str, npt.NDArray[np.generic]]: ...
    def derive(self, model: VehicleModel, names: Sequence[str], road: RoadInput | None,
               lateral: AccelerationInput | None, longitudinal: AccelerationInput | None = None,
               rear_road: RoadInput | None = None, axle_delays: Sequence[float] = ...) -> None: ...
    @property
    def stats(self) -> SolverStats: ...
    @property
    def complete(self) -> bool: ...
    @property
    def failure_message(self) -> str: ...
    @property
    def failure_t(self) -> float: ...
    @property
    def failure_flag(self) -> str: ...
    @property
    def failure_state(self) -> list[float]: ...

class SimulationError(RuntimeError):
    # Set by the exception translator on every instance the core raises.
    t: float
    flag: str
    state: list[float]

class SteadyStateSettings:
    def __init__(self) -> None: ...
    mode: ResponseMode
    amplitude: float
    tolerance: float
    window: int
    min_cycles: int
    max_cycles: int
    max_time: float
    samples_per_cycle: int
    chain_length: int
    solver: SolverOptions
    fidelity: Fidelity

class SteadyStateResponse:
    @property
    def frequency(self) -> float: ...
    @property
    def amplitude(self) -> list[float]: ...
    @property
    def rate_amplitude(self) -> list[float]: ...
    @property
    def strut_velocity_amplitude(self) -> list[float]: ...
    @property
    def mode_amplitude(self) -> list[float]: ...
    @property
    def cycles(self) -> int: ...
    @property
    def converged(self) -> bool: ...
    @property
    def error(self) -> str: ...

class ResponsePattern:
    @property
    def road_gain(self) -> list[float]: ...
    @property
    def body(self) -> list[float]: ...
    @property
    def axles(self) -> list[float]: ...
    @property
    def road_reference(self) -> float: ...

def response_pattern(model: VehicleModel, mode: ResponseMode, amplitude: float = 1.0) -> ResponsePattern: ...

class SweepControl:
    def __init__(self) -> None: ...
    @property
    def done(self) -> int: ...
    def cancel(self) -> None: ...

def frequency_sweep(model: VehicleModel, freqs: _Floats, settings: SteadyStateSettings, threads: int = 0,
                    control: SweepControl | None = None) -> list[SteadyStateResponse]: ...

class BatchOutcome:
    @property
    def cpu_time(self) -> float: ...
    @property
    def worker(self) -> int: ...
    @property
    def ok(self) -> bool: ...
    @property
    def result(self) -> Result: ...
    @property
    def error(self) -> str: ...
    @property
    def kind(self) -> str: ...
    @property
    def t(self) -> float: ...
    @property
    def flag(self) -> str: ...
    @property
    def state(self) -> list[float]: ...

# One job, all seven entries given (the binding never guesses the fidelity).
_BatchJob = tuple[VehicleModel, RoadInput | None, AccelerationInput | None, npt.ArrayLike, SolverOptions, _Floats,
                  Fidelity, Sequence[str] | None, AccelerationInput | None, RoadInput | None, Sequence[float]]

def simulate_batch(jobs: Sequence[_BatchJob], threads: int = 0,
                   control: SweepControl | None = None) -> list[BatchOutcome]: ...
def rhs_cost(model: VehicleModel, road: RoadInput | None, lateral: AccelerationInput | None,
             n: int = 1000000) -> tuple[float, float]: ...
def simulate(model: VehicleModel, road: RoadInput | None, lateral: AccelerationInput | None, times: npt.ArrayLike,
             options: SolverOptions, y0: _Floats = ..., on_error: OnError = ...,
             fidelity: Fidelity = ..., longitudinal: AccelerationInput | None = None,
             rear_road: RoadInput | None = None, axle_delays: Sequence[float] = ...,
             outputs: Sequence[str] | None = None) -> Result: ...

# --- the full vehicle (register_full_vehicle.cpp; vehicles/full_vehicle*.hpp) -----------

class AxleParams:
    def __init__(self) -> None: ...
    mass: float
    roll_inertia: float
    @property
    def tyre_stiffness(self) -> list[float]: ...
    @tyre_stiffness.setter
    def tyre_stiffness(self, value: _Floats) -> None: ...
    @property
    def tyre_damping(self) -> list[float]: ...
    @tyre_damping.setter
    def tyre_damping(self, value: _Floats) -> None: ...
    @property
    def strut_half_track(self) -> list[float]: ...
    @strut_half_track.setter
    def strut_half_track(self, value: _Floats) -> None: ...
    @property
    def tyre_half_track(self) -> list[float]: ...
    @tyre_half_track.setter
    def tyre_half_track(self, value: _Floats) -> None: ...
    struts_per_station: int
    anti_roll_stiffness: float

class FullVehicleParams:
    def __init__(self) -> None: ...
    body_mass: float
    pitch_inertia: float
    roll_inertia: float
    wheelbase: float
    cg_to_front: float
    roll_centre_height: float
    pitch_centre_height: float
    gravity: float
    gravity_moments: bool
    tyre_lift_off: bool
    tyre_contact_smoothing: float
    @property
    def axles(self) -> list[AxleParams]: ...
    @axles.setter
    def axles(self, value: Sequence[AxleParams]) -> None: ...
    @property
    def axle_names(self) -> list[str]: ...
    @axle_names.setter
    def axle_names(self, value: Sequence[str]) -> None: ...
    @property
    def axle_distance(self) -> list[float]: ...
    @axle_distance.setter
    def axle_distance(self, value: Sequence[float]) -> None: ...
    fluid: FluidParams
    @property
    def struts(self) -> list[StrutParams]: ...
    @struts.setter
    def struts(self, value: Sequence[StrutParams]) -> None: ...
    compressible: CompressibleParams
    levelling_time_constant: float

class ChamberKind(_PybindEnum):
    __members__: ClassVar[dict[str, ChamberKind]]
    head: ClassVar[ChamberKind]
    rod: ClassVar[ChamberKind]

class LinkKind(_PybindEnum):
    __members__: ClassVar[dict[str, LinkKind]]
    orifice: ClassVar[LinkKind]
    pipe: ClassVar[LinkKind]

class ChamberRef:
    def __init__(self) -> None: ...
    strut: int
    kind: ChamberKind

class Link:
    def __init__(self) -> None: ...
    kind: LinkKind
    damper: int
    pipe: PipeParams

class CircuitNode:
    def __init__(self) -> None: ...
    chamber: ChamberRef
    parent: int
    link: Link

class Circuit:
    def __init__(self) -> None: ...
    gas_volume: float
    gas_pressure: float
    @property
    def nodes(self) -> list[CircuitNode]: ...
    @nodes.setter
    def nodes(self, value: Sequence[CircuitNode]) -> None: ...

class FullDesign:
    def __init__(self) -> None: ...
    name: str
    vehicle: FullVehicleParams
    pipe: PipeParams
    layout: str
    @property
    def dampers(self) -> list[DamperSpec]: ...
    @dampers.setter
    def dampers(self, value: Sequence[DamperSpec]) -> None: ...
    @property
    def circuits(self) -> list[Circuit]: ...
    @circuits.setter
    def circuits(self, value: Sequence[Circuit]) -> None: ...

def full_layout_names() -> list[str]: ...
def station_names(axle_names: Sequence[str]) -> list[str]: ...
def coordinate_names(num_axles: int) -> list[str]: ...
MAX_AXLES: int
SMALL_ANGLE_BOUND: float
LAMINAR_REYNOLDS: float
DAMPER_VELOCITY_RANGE: float

def FullVehicleModel(design: FullDesign) -> VehicleModel: ...  # the multi-axle build (see RollPlaneModel)
