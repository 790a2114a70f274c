"""One run of a vehicle (roll plane or full): the whole time loop in C++, the GIL released."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, List, Optional, Tuple, TypedDict, Union, overload

import numpy as np
import numpy.typing as npt

from . import _core, excitation, validity
from .outputs import DERIVED, STATES, DerivedArrays, Outputs, RunInputs, output_names
from ._typing import BoolArray, FloatArray, IntArray
from .compressible import fidelity_code
from .config import Config
from .solver import (JACOBIANS, MAX_SAMPLES, METHODS, ON_ERROR, _MAX_STEPS_LIMIT, RunStats, SimulationError,
                     _run_stats, _simulation_error, check_method, default_method)

if TYPE_CHECKING:
    from .full_vehicle import FullResult, FullVehicle

class Result(DerivedArrays):
    """Time histories of one run, as numpy arrays; [:, 0] is left, [:, 1] right.

    t (n,) s; q, qd, qdd (n, 4): x_s [m], theta_s [rad], x_u [m], theta_u [rad] about static
    equilibrium and their rates, also by name: bounce, roll, axle_bounce, axle_roll (q's
    columns; the names FullResult uses for its body too); z, zd (n, 2): strut deflection [m] (extension > 0) and
    velocity about equilibrium; p1, p2, p3 (n, 2): chamber I, chamber II and accumulator
    pressure [Pa abs]; gas_volume (n, 2) [m^3]; orifice_flow (n, 2): Q_23 [m^3/s];
    strut_force, tyre_force (n, 2): generalised increments over static [N] (strut_force the
    hydraulics'); stop_force (n, 2): the struts' end stops [N], > 0 extending (bump stop), < 0
    at the rebound stop, 0 clear (the strut's total is strut_force + stop_force); road (n, 2) [m];
    lateral (n,) [m/s^2]; damper_stage (n, 2) int; stats: solver counters and wall time.
    gas_temperature (n, 2) [K]; pipe_flow, pipe_reynolds (n, npipe): each pipe's flow
    [m^3/s] towards its accumulator and Reynolds number; cavitating (n, 2) bool: a chamber of
    the strut below the vapour pressure (the incompressible model can even go below zero
    absolute); in_contact (n, 2) bool: the tyre touches the road (total tyre force > 0; with
    ``tyre_lift_off`` the tyre_force is then -static); fidelity: "incompressible" or "compressible"; compressible runs also have
    fluid_mass (n, ncircuit) [kg] and hydraulic_state (n, nh) with hydraulic_state_names.

    warnings: the list of :class:`hydrolink.validity.Finding` of the run, one per condition
    under which the model's assumptions broke (cavitation, large angles, turbulent pipes, a
    damper beyond its range, inputs that do not cover the run; docs/model.md); empty for a
    run inside them.

    complete: True for a run that reached the end of its grid. A run made with
    ``on_error="partial"`` that failed has complete False, only the samples computed before
    the failure (a prefix of the grid, possibly empty), and error: the hl.SimulationError it
    would have raised (with .t, .flag, .state); error is None for a complete run.

    t, q, qd and hydraulic_state are the run's states; the other arrays are derived from
    them: on first access (the default), or during the run for those ``simulate(...,
    outputs=...)`` asked for (hl.outputs; the same values bit for bit).
    """

    # The roll plane has neither levelling nor a longitudinal input.
    _ARRAYS = tuple(n for n in STATES + DERIVED if n not in ("levelled_volume", "longitudinal"))

    t: FloatArray  #: (n,) s
    q: FloatArray  #: (n, 4) x_s [m], theta_s [rad], x_u [m], theta_u [rad] about static equilibrium
    qd: FloatArray  #: (n, 4) their rates [m/s, rad/s]
    qdd: FloatArray  #: (n, 4) their accelerations [m/s^2, rad/s^2]
    z: FloatArray  #: (n, 2) m, strut deflection about equilibrium, extension > 0
    zd: FloatArray  #: (n, 2) m/s, strut velocity
    p1: FloatArray  #: (n, 2) Pa abs, chamber I
    p2: FloatArray  #: (n, 2) Pa abs, chamber II
    p3: FloatArray  #: (n, 2) Pa abs, the strut's accumulator
    gas_volume: FloatArray  #: (n, 2) m^3, the strut's accumulator
    orifice_flow: FloatArray  #: (n, 2) m^3/s, Q_23 through the damper
    strut_force: FloatArray  #: (n, 2) N, generalised (N_u struts) increment over static
    stop_force: FloatArray  #: (n, 2) N, the struts' end stops: > 0 extending (bump stop), < 0 (rebound stop)
    tyre_force: FloatArray  #: (n, 2) N, increment over static, positive pushing the axle up
    road: FloatArray  #: (n, 2) m, road under each tyre
    lateral: FloatArray  #: (n,) m/s^2, a_y
    damper_stage: IntArray  #: (n, 2) 1, 2 or 3 (the fixed orifice: 1)
    gas_temperature: FloatArray  #: (n, 2) K, the strut's accumulator
    pipe_flow: FloatArray  #: (n, npipe) m^3/s, each pipe's flow towards its accumulator
    pipe_reynolds: FloatArray  #: (n, npipe) -, its Reynolds number
    cavitating: BoolArray  #: (n, 2) a chamber of the strut below the vapour pressure
    in_contact: BoolArray  #: (n, 2) the tyre touches the road (total tyre force > 0)
    fluid_mass: FloatArray  #: (n, ncircuit) kg, fluid in each circuit (compressible; n x 0 otherwise)
    hydraulic_state: FloatArray  #: (n, nh) the compressible model's hydraulic states (n x 0 otherwise)

    #: the columns of ``q`` that are angles, and the per-side columns (validity.detect)
    _ANGLES = {"body roll": 1, "axle roll": 3}
    _STATIONS = ("left", "right")

    def __init__(self, raw: _core.Result, config: Config, method: str, fidelity: str = "incompressible",
                 inputs: Optional[RunInputs] = None, emit: bool = False):
        # inputs: the run's (model, road, lateral, longitudinal, rear_road, axle_delays), to
        # derive the arrays the run did not record; emit: the findings are emitted when found
        # (hl.simulate's result; a batch's never).
        self._hold(raw, inputs or (config.model, None, None, None, None, ()), config.name if emit else None)
        self.fidelity = fidelity  #: "incompressible" or "compressible"
        #: names of hydraulic_state's columns (compressible; () otherwise)
        self.hydraulic_state_names: Tuple[str, ...] = (tuple(config.model.hydraulic_state_names)
                                                       if fidelity == "compressible" else ())
        self.stats = _run_stats(raw.stats, method, fidelity)  #: the solver's counters and wall time
        self.config = config  #: the configuration that ran
        self.complete = bool(raw.complete)  #: the run reached the end of its grid
        #: what a failed ``on_error="partial"`` run would have raised (None when complete)
        self.error: Optional[SimulationError] = None if self.complete else _simulation_error(raw.failure_message, raw.failure_t,
                                                                   raw.failure_flag, raw.failure_state)

    def _findings(self) -> List[validity.Finding]:
        c = self.config
        pair = c.damper if isinstance(c.damper, tuple) else (c.damper, c.damper)
        struts = tuple(validity.Station(c.side("head_area")[i], c.side("rod_side_area")[i], pair[i]) for i in (0, 1))
        return validity.detect(self, c, angles=self._ANGLES, stations=self._STATIONS, struts=struts,
                               inputs=self._run_inputs())

    # The same quantity has the same name on FullResult: bounce, roll (and pitch there).
    @property
    def bounce(self) -> FloatArray:
        """x_s: body (sprung mass) bounce [m], positive up."""
        return self.q[:, 0]

    @property
    def roll(self) -> FloatArray:
        """theta_s: body (sprung mass) roll [rad], positive lifts the right side."""
        return self.q[:, 1]

    @property
    def axle_bounce(self) -> FloatArray:
        """x_u: axle (unsprung mass) bounce [m]."""
        return self.q[:, 2]

    @property
    def axle_roll(self) -> FloatArray:
        """theta_u: axle (unsprung mass) roll [rad]."""
        return self.q[:, 3]

    def __repr__(self) -> str:
        span = f"t = {self.t[0]:g}..{self.t[-1]:g} s" if len(self.t) else "no samples"
        tail = "" if self.error is None else f", PARTIAL: {self.error.flag} at t = {self.error.t:g} s"
        return f"<hydrolink.Result {self.config.name}: {len(self.t)} samples, {span}, {self.stats['steps']} steps{tail}>"


def _time_grid(t_end: float, dt: float, t: Optional[npt.ArrayLike]) -> FloatArray:
    if t is not None:
        grid = np.asarray(t, dtype=float)
        if grid.ndim != 1:
            raise ValueError(f"t: expected a 1-D array of output times, got shape {grid.shape}")
        if grid.size > MAX_SAMPLES:
            raise ValueError(f"t: expected at most {MAX_SAMPLES:.0e} output times, got {grid.size}")
        return grid  # C++ checks finite, sorted, at least 2
    for name, v in (("t_end", t_end), ("dt", dt)):
        if isinstance(v, bool) or not isinstance(v, (int, float, np.floating, np.integer)) or not math.isfinite(v) or v <= 0:
            raise ValueError(f"{name}: expected a finite number > 0, got {v!r}")
    ratio = t_end / dt  # may overflow to inf (t_end = 1e308, dt = 1e-3): checked before int()
    if not ratio <= MAX_SAMPLES:
        raise ValueError(f"dt: t_end/dt = {ratio:.3g} output samples requested (t_end = {t_end!r}); "
                         f"expected at most {MAX_SAMPLES:.0e}")
    n = int(round(ratio))
    if n < 1:
        raise ValueError(f"dt: expected <= t_end = {t_end!r}, got {dt!r}")
    return np.linspace(0.0, n * dt, n + 1)


#: What the core runs: (model, road, lateral, times, options, y0, fidelity, outputs,
#: longitudinal, rear_road, axle_delays), a simulate_batch job (outputs: None for all, else
#: the names of the derived arrays to record; the last three None, None, [] on a roll plane).
RunArgs = Tuple[_core.VehicleModel, Optional[excitation.RoadInput], Optional[excitation.AccelerationInput],
                FloatArray, _core.SolverOptions, List[float], _core.Fidelity, Optional[List[str]],
                Optional[excitation.AccelerationInput], Optional[excitation.RoadInput], List[float]]


def _prepare(vehicle: Union[Config, FullVehicle], road: Optional[excitation.RoadInput] = None,
             lateral: Optional[excitation.AccelerationInput] = None, t_end: float = 5.0, dt: float = 1e-3,
             rtol: float = 1e-8, atol: float = 1e-10, *, longitudinal: Optional[excitation.AccelerationInput] = None,
             rear_road: Optional[excitation.RoadInput] = None, speed: Optional[float] = None,
             t: Optional[npt.ArrayLike] = None, method: Optional[str] = None, jacobian: str = "analytic",
             max_steps: int = 200_000, max_step: float = 0.0, q0: Optional[npt.ArrayLike] = None,
             qd0: Optional[npt.ArrayLike] = None, y0: Optional[npt.ArrayLike] = None, on_error: str = "raise",
             fidelity: str = "incompressible", outputs: Outputs = "all") -> Tuple[RunArgs, _core.OnError]:
    """Check simulate()'s arguments (ValueError naming the bad one) and build the C++ inputs
    (RunArgs) and the on_error code.
    ``outputs`` defaults to "all" here, for a batch job: a batch reads every job's findings
    (its flag columns), which need the derived arrays, best computed in the batch's own
    threads during the run; hl.simulate passes its own default ("states")."""
    from .full_vehicle import FullVehicle  # full_vehicle builds on this module

    fid = fidelity_code(fidelity)
    if method is None:
        method = default_method(fidelity)
    full = isinstance(vehicle, FullVehicle)
    if not full and not isinstance(vehicle, Config):
        raise ValueError(f"vehicle: expected a hydrolink vehicle (hl.preset(...), hl.load_vehicle(...)), got "
                         f"{type(vehicle).__name__}")
    for name, v, kind in (("road", road, excitation.RoadInput), ("rear_road", rear_road, excitation.RoadInput),
                          ("lateral", lateral, excitation.AccelerationInput),
                          ("longitudinal", longitudinal, excitation.AccelerationInput)):
        if v is not None and not isinstance(v, kind):
            raise ValueError(f"{name}: expected an input from hl.excitation, got {type(v).__name__}")
    delays: Tuple[float, ...] = ()
    if not isinstance(vehicle, FullVehicle):
        for name, given, why in (("longitudinal", longitudinal, "an a_x needs a pitch: two axles or more"),
                                 ("rear_road", rear_road, "a roll-plane vehicle has one axle"),
                                 ("speed", speed, "a roll-plane vehicle has one axle: nothing to delay")):
            if given is not None:
                raise ValueError(f"{name}: expected None for a roll-plane vehicle ({why}), got {given!r}")
    elif speed is not None:
        if isinstance(speed, bool) or not isinstance(speed, (int, float)) or not math.isfinite(speed) or speed <= 0:
            raise ValueError(f"speed: expected a finite speed > 0 m/s, got {speed!r}")
        delays = tuple(float(d) / float(speed) for d in vehicle.axle_distances())
    check_method(method, fidelity)
    if jacobian not in JACOBIANS:
        raise ValueError(f"jacobian: expected one of {', '.join(map(repr, JACOBIANS))}, got {jacobian!r}")
    if not isinstance(on_error, str) or on_error not in ON_ERROR:
        raise ValueError(f"on_error: expected one of {', '.join(map(repr, ON_ERROR))}, got {on_error!r}")
    opts = _core.SolverOptions()
    for name, x in (("rtol", rtol), ("atol", atol), ("max_step", max_step)):
        if isinstance(x, bool) or not isinstance(x, (int, float, np.floating, np.integer)):
            raise ValueError(f"{name}: expected a number, got {x!r}")
    if (isinstance(max_steps, bool) or not isinstance(max_steps, (int, np.integer))
            or not 1 <= max_steps <= _MAX_STEPS_LIMIT):
        # Range-checked here: a Python int beyond a C long would otherwise fail in the
        # binding with a TypeError that does not name the argument.
        raise ValueError(f"max_steps: expected an integer in [1, 2**63 - 1], got {max_steps!r}")
    opts.rtol, opts.atol, opts.max_step, opts.max_steps = float(rtol), float(atol), float(max_step), int(max_steps)
    opts.method, opts.jacobian = METHODS[method], JACOBIANS[jacobian]
    y: List[float] = []
    if y0 is not None:
        if q0 is not None or qd0 is not None:
            raise ValueError("y0: expected the whole state or q0 and qd0, not both")
        y = [float(x) for x in np.asarray(y0, dtype=float).ravel()]
    elif q0 is not None or qd0 is not None:
        names = vehicle.coordinates
        y = [float(x) for x in np.concatenate([_state("q0", q0, names), _state("qd0", qd0, names)])]
    return ((vehicle.model, road, lateral, _time_grid(t_end, dt, t), opts, y, fid, output_names(outputs),
             longitudinal, rear_road, list(delays)), ON_ERROR[on_error])


def result_of(raw: _core.Result, vehicle: Union[Config, FullVehicle], method: str, fidelity: str, args: RunArgs,
              emit: bool = False) -> Union[Result, FullResult]:
    """The Result (roll plane) or FullResult of a core run of ``vehicle`` with ``args``
    (its RunArgs: the inputs it keeps to derive its arrays later)."""
    from .full_vehicle import FullResult, FullVehicle  # full_vehicle builds on this module

    inputs = (args[0], args[1], args[2], args[8], args[9], tuple(args[10]))
    if isinstance(vehicle, FullVehicle):
        return FullResult(raw, vehicle, method, fidelity, inputs, emit=emit)
    return Result(raw, vehicle, method, fidelity, inputs, emit=emit)


@overload
def simulate(vehicle: Config, road: Optional[excitation.RoadInput] = None,
             lateral: Optional[excitation.AccelerationInput] = None, t_end: float = 5.0, dt: float = 1e-3,
             rtol: float = 1e-8, atol: float = 1e-10, *, longitudinal: Optional[excitation.AccelerationInput] = None,
             rear_road: Optional[excitation.RoadInput] = None, speed: Optional[float] = None,
             t: Optional[npt.ArrayLike] = None, method: Optional[str] = None, jacobian: str = "analytic",
             max_steps: int = 200_000, max_step: float = 0.0, q0: Optional[npt.ArrayLike] = None,
             qd0: Optional[npt.ArrayLike] = None, y0: Optional[npt.ArrayLike] = None, on_error: str = "raise",
             fidelity: str = "incompressible", outputs: Outputs = "states") -> Result: ...


@overload
def simulate(vehicle: FullVehicle, road: Optional[excitation.RoadInput] = None,
             lateral: Optional[excitation.AccelerationInput] = None, t_end: float = 5.0, dt: float = 1e-3,
             rtol: float = 1e-8, atol: float = 1e-10, *, longitudinal: Optional[excitation.AccelerationInput] = None,
             rear_road: Optional[excitation.RoadInput] = None, speed: Optional[float] = None,
             t: Optional[npt.ArrayLike] = None, method: Optional[str] = None, jacobian: str = "analytic",
             max_steps: int = 200_000, max_step: float = 0.0, q0: Optional[npt.ArrayLike] = None,
             qd0: Optional[npt.ArrayLike] = None, y0: Optional[npt.ArrayLike] = None, on_error: str = "raise",
             fidelity: str = "incompressible", outputs: Outputs = "states") -> FullResult: ...


def simulate(vehicle: Union[Config, FullVehicle], road: Optional[excitation.RoadInput] = None,
             lateral: Optional[excitation.AccelerationInput] = None, t_end: float = 5.0, dt: float = 1e-3,
             rtol: float = 1e-8, atol: float = 1e-10, *, longitudinal: Optional[excitation.AccelerationInput] = None,
             rear_road: Optional[excitation.RoadInput] = None, speed: Optional[float] = None,
             t: Optional[npt.ArrayLike] = None, method: Optional[str] = None, jacobian: str = "analytic",
             max_steps: int = 200_000, max_step: float = 0.0, q0: Optional[npt.ArrayLike] = None,
             qd0: Optional[npt.ArrayLike] = None, y0: Optional[npt.ArrayLike] = None, on_error: str = "raise",
             fidelity: str = "incompressible", outputs: Outputs = "states") -> Union[Result, FullResult]:
    """Integrate a vehicle, roll plane or full (two to four axles), from static
    equilibrium (or q0, qd0, or the whole state y0).

    road: a road input (hl.excitation.half_sine, sampled_road, ...) or None, under the
    (first) axle's wheels (left, right); on a full vehicle every axle behind gets
    ``rear_road`` (delayed behind the second axle by its distance over ``speed``), or the
    first axle's road delayed by its distance over ``speed`` [m/s] (None speed: every axle
    sees its road at the same time). lateral, longitudinal: acceleration inputs
    (hl.excitation.rounded_step_acceleration, lane_change, sampled_acceleration) used as
    a_y and (full vehicles) a_x, a_x < 0 braking. Output on t = 0, dt, ..., t_end or on the
    given array t; rtol, atol: the solver's tolerances (atol in state units, m and rad);
    method: "tsit5", "dopri5", "rodas5p", "arkode_dirk", "adams" or "bdf" (default None:
    :func:`default_method`; tsit5 and dopri5, explicit Runge-Kutta pairs, are for the
    incompressible model only); jacobian: "analytic" or "finite-difference" (BDF);
    fidelity: "incompressible" (the thesis' model) or "compressible" (pressures, gas, pipe
    flows as states, atol scaled per state: Pa, m^3, K, m^3/s). q0, qd0: the initial
    coordinates and rates about equilibrium (the vehicle's coordinates, in order); y0: the
    whole initial state instead (``res.y``'s layout).
    A run whose assumptions broke (``res.warnings``) emits one hl.ModelValidityWarning when
    its findings are found: with its derived arrays, on first access to one of them or to
    ``res.warnings`` (at the call with outputs="all").
    Raises ValueError for bad arguments, hl.SimulationError (with .t, .flag, .state) if
    the run fails; with on_error="partial" a failed run instead returns the samples computed
    before the failure, with ``res.complete`` False and ``res.error`` the SimulationError.
    outputs: the derived arrays recorded during the run: "states" (default: none, the run
    costs its steps alone; every derived array is computed on first access to any, about
    one right-hand-side evaluation a sample), "all" or a list of names (hl.outputs.DERIVED);
    the values are the same either way, bit for bit. Returns a :class:`Result` (roll
    plane) or a :class:`~hydrolink.FullResult`.
    """
    args, code = _prepare(
        vehicle, road, lateral, t_end, dt, rtol, atol, longitudinal=longitudinal, rear_road=rear_road, speed=speed,
        t=t, method=method, jacobian=jacobian, max_steps=max_steps, max_step=max_step, q0=q0, qd0=qd0, y0=y0,
        on_error=on_error, fidelity=fidelity, outputs=outputs)
    model, road_in, lateral_in, times, options, y, fid, names, longitudinal_in, rear_in, delays = args
    raw = _core.simulate(model, road_in, lateral_in, times, options, y, code, fid, longitudinal=longitudinal_in,
                         rear_road=rear_in, axle_delays=delays, outputs=names)
    used = method or default_method(fidelity)
    res = result_of(raw, vehicle, used, fidelity, args, emit=True)
    if names is None:  # every array recorded: the findings cost nothing more (else on access)
        res._found(stacklevel=2)
    return res


def _state(name: str, v: Optional[npt.ArrayLike], coordinates: Tuple[str, ...]) -> FloatArray:
    n = len(coordinates)
    if v is None:
        return np.zeros(n)
    try:
        a = np.asarray(v, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected {n} numbers ({', '.join(coordinates)}), got {v!r}") from None
    if a.shape != (n,):
        raise ValueError(f"{name}: expected {n} values ({', '.join(coordinates)}), got shape {a.shape}")
    bad = np.flatnonzero(~np.isfinite(a))
    if bad.size:  # named here: the core only knows "initial state[i]"
        raise ValueError(f"{name}[{bad[0]}]: expected a finite number, got {a[bad[0]]!r}")
    return a
