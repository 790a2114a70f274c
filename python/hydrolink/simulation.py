"""One run of the roll-plane model: the whole time loop in C++ (CVODE), the GIL released."""

from __future__ import annotations

import math
from typing import List, Optional, Tuple, TypedDict, Union

import numpy as np
import numpy.typing as npt

from . import _core, _deprecated, excitation, validity
from .outputs import DERIVED, STATES, DerivedArrays, Outputs, RunInputs, output_names
from ._typing import BoolArray, FloatArray, IntArray
from .compressible import fidelity_code
from .config import Config

SimulationError = _core.SimulationError
SimulationError.__doc__ = """A run that failed (a RuntimeError): the message says why, ``t`` [s] is the time
reached, ``flag`` the solver's flag (e.g. "CV_TOO_MUCH_WORK", "CV_CONV_FAILURE") and
``state`` the last good state vector. Raised by :func:`simulate`, :func:`simulate_full`
and the sweeps; ``simulate(..., on_error="partial")`` returns the samples before it instead."""

#: CVODE methods: "adams" (non-stiff, fixed-point iteration) and "bdf" (Newton, dense);
#: "dopri5": explicit Dormand-Prince 5(4) with dense output, "tsit5": Tsitouras' explicit
#: 5(4) pair with dense output (both non-stiff only: refused for fidelity="compressible"); "rodas5p": the L-stable Rosenbrock method Rodas5P, and
#: "arkode_dirk": ARKODE's L-stable 5th-order DIRK (stiff or not). What method=None runs is
#: default_method(fidelity), which the C++ core decides (the FMUs read the same).
METHODS = {"bdf": _core.Method.bdf, "adams": _core.Method.adams, "dopri5": _core.Method.dopri5,
           "tsit5": _core.Method.tsit5, "rodas5p": _core.Method.rodas5p, "arkode_dirk": _core.Method.arkode_dirk}
JACOBIANS = {"analytic": _core.JacobianKind.analytic, "finite-difference": _core.JacobianKind.finite_difference}
#: What a failed run does: "raise" hl.SimulationError, or return the "partial" result.
ON_ERROR = {"raise": _core.OnError.raise_, "partial": _core.OnError.partial}
#: Output samples one run may return. Each costs about 280 B in the C++ result and as much
#: again in the numpy copies, so 1e7 is about 5.6 GB: far more and the machine would run out
#: of memory (the kernel kills the process: a crash, not an error) instead of answering.
MAX_SAMPLES = 10_000_000
#: CVodeSetMaxNumSteps takes a C long.
_MAX_STEPS_LIMIT = 2**63 - 1


def _simulation_error(message: str, t: float, flag: str, state: npt.ArrayLike) -> SimulationError:
    """A SimulationError instance like the one the C++ core raises (with .t, .flag, .state)."""
    err = SimulationError(message)
    err.t, err.flag, err.state = float(t), str(flag), [float(x) for x in np.ravel(state)]
    return err


class RunStats(TypedDict):
    """The solver's counters of one run (``Result.stats``, ``FullResult.stats``)."""

    steps: int  #: internal steps taken
    rhs_evals: int  #: right-hand-side evaluations
    jac_evals: int  #: Jacobian evaluations (BDF)
    linear_setups: int  #: linear solver setups (BDF)
    nonlinear_iterations: int  #: Newton (BDF) or fixed-point (Adams) iterations
    nonlinear_failures: int  #: their convergence failures
    error_test_failures: int  #: steps rejected by the local error test
    restarts: int  #: integrator restarts at the inputs' kinks
    wall_time: float  #: s, of the C++ run
    method: str  #: "tsit5", "dopri5", "rodas5p", "arkode_dirk", "adams" or "bdf"
    fidelity: str  #: "incompressible" or "compressible"


def _run_stats(s: _core.SolverStats, method: str, fidelity: str) -> RunStats:
    return RunStats(steps=s.steps, rhs_evals=s.rhs_evals, jac_evals=s.jac_evals, linear_setups=s.linear_setups,
                    nonlinear_iterations=s.nonlinear_iterations, nonlinear_failures=s.nonlinear_failures,
                    error_test_failures=s.error_test_failures, restarts=s.restarts, wall_time=s.wall_time,
                    method=method, fidelity=fidelity)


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

    x_s = _deprecated.attribute("bounce", "Result.x_s", "Result.bounce")
    theta_s = _deprecated.attribute("roll", "Result.theta_s", "Result.roll")
    x_u = _deprecated.attribute("axle_bounce", "Result.x_u", "Result.axle_bounce")
    theta_u = _deprecated.attribute("axle_roll", "Result.theta_u", "Result.axle_roll")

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


#: What the core runs: (model, road, lateral, times, options, y0, fidelity, outputs), a
#: simulate_batch job (outputs: None for all, else the names of the derived arrays to record).
RunArgs = Tuple[_core.VehicleModel, Optional[excitation.RoadInput], Optional[excitation.AccelerationInput],
                FloatArray, _core.SolverOptions, List[float], _core.Fidelity, Optional[List[str]]]


def _prepare(config: Config, road: Optional[excitation.RoadInput] = None,
             lateral: Optional[excitation.AccelerationInput] = None, t_end: float = 5.0, dt: float = 1e-3,
             rtol: float = 1e-8, atol: float = 1e-10, *, t: Optional[npt.ArrayLike] = None,
             method: Optional[str] = None, jacobian: str = "analytic", max_steps: int = 200_000,
             max_step: float = 0.0, q0: Optional[npt.ArrayLike] = None, qd0: Optional[npt.ArrayLike] = None,
             on_error: str = "raise", fidelity: str = "incompressible",
             outputs: Outputs = "all") -> Tuple[RunArgs, _core.OnError]:
    """Check simulate()'s arguments (ValueError naming the bad one) and build the C++ inputs:
    (model, road, lateral, times, options, y0, fidelity, outputs) and the on_error code.
    ``outputs`` defaults to "all" here, for a batch job: a batch reads every job's findings
    (its flag columns), which need the derived arrays, best computed in the batch's own
    threads during the run; hl.simulate passes its own default ("states")."""
    fid = fidelity_code(fidelity)
    if method is None:
        method = default_method(fidelity)
    if not isinstance(config, Config):
        raise ValueError(f"config: expected a hydrolink Config (hl.preset(...)), got {type(config).__name__}")
    if road is not None and not isinstance(road, excitation.RoadInput):
        raise ValueError(f"road: expected a road input from hl.excitation, got {type(road).__name__}")
    if lateral is not None and not isinstance(lateral, excitation.AccelerationInput):
        raise ValueError(f"lateral: expected an acceleration input from hl.excitation (rounded_step_acceleration, "
                         f"lane_change, sampled_acceleration), got {type(lateral).__name__}")
    check_method(method, fidelity)
    if jacobian not in JACOBIANS:
        raise ValueError(f"jacobian: expected one of {', '.join(map(repr, JACOBIANS))}, got {jacobian!r}")
    if not isinstance(on_error, str) or on_error not in ON_ERROR:
        raise ValueError(f"on_error: expected one of {', '.join(map(repr, ON_ERROR))}, got {on_error!r}")
    opts = _core.SolverOptions()
    for name, v in (("rtol", rtol), ("atol", atol), ("max_step", max_step)):
        if isinstance(v, bool) or not isinstance(v, (int, float, np.floating, np.integer)):
            raise ValueError(f"{name}: expected a number, got {v!r}")
    if (isinstance(max_steps, bool) or not isinstance(max_steps, (int, np.integer))
            or not 1 <= max_steps <= _MAX_STEPS_LIMIT):
        # Range-checked here: a Python int beyond a C long would otherwise fail in the
        # binding with a TypeError that does not name the argument.
        raise ValueError(f"max_steps: expected an integer in [1, 2**63 - 1], got {max_steps!r}")
    opts.rtol, opts.atol, opts.max_step, opts.max_steps = float(rtol), float(atol), float(max_step), int(max_steps)
    opts.method, opts.jacobian = METHODS[method], JACOBIANS[jacobian]
    y0: List[float] = []
    if q0 is not None or qd0 is not None:
        y0 = [float(x) for x in np.concatenate([_state4("q0", q0), _state4("qd0", qd0)])]
    return (config.model, road, lateral, _time_grid(t_end, dt, t), opts, y0, fid,
            output_names(outputs)), ON_ERROR[on_error]


#: Methods for the stiff compressible fidelity (the core refuses dopri5 and tsit5 there too; checked
#: here as well so that a batch refuses such a job before any job runs).
COMPRESSIBLE_METHODS = ("bdf", "rodas5p", "arkode_dirk", "adams")


def check_method(method: object, fidelity: str = "incompressible") -> None:
    """ValueError naming ``method`` unless it is one of METHODS and, for the compressible
    fidelity, an implicit one."""
    if not isinstance(method, str) or method not in METHODS:
        raise ValueError(f"method: expected one of {', '.join(map(repr, METHODS))}, got {method!r}")
    if fidelity == "compressible" and method not in COMPRESSIBLE_METHODS:
        raise ValueError(f"method: expected 'bdf', 'rodas5p', 'arkode_dirk' or 'adams' for the compressible fidelity (stiff: an explicit "
                         f"Runge-Kutta method would need steps of microseconds), got {method!r}")


def default_method(fidelity: str) -> str:
    """What ``method=None`` runs: the method measured fastest at the requested accuracy for
    the fidelity (docs/performance.md, "The default method"), decided in one place, the C++
    core's ``default_method`` (solvers/stepper.hpp), which the FMUs use too: tsit5 for the
    thesis' non-stiff incompressible model, rodas5p for the stiff compressible one."""
    return _core.default_method(fidelity == "compressible")


def simulate(config: Config, road: Optional[excitation.RoadInput] = None,
             lateral: Optional[excitation.AccelerationInput] = None, t_end: float = 5.0, dt: float = 1e-3,
             rtol: float = 1e-8, atol: float = 1e-10, *, t: Optional[npt.ArrayLike] = None,
             method: Optional[str] = None, jacobian: str = "analytic", max_steps: int = 200_000,
             max_step: float = 0.0, q0: Optional[npt.ArrayLike] = None, qd0: Optional[npt.ArrayLike] = None,
             on_error: str = "raise", fidelity: str = "incompressible", outputs: Outputs = "states") -> Result:
    """Integrate the roll-plane model from static equilibrium (or q0, qd0).

    road: a road input (hl.excitation.half_sine, sampled_road, ...) or None;
    lateral: an acceleration input (hl.excitation.rounded_step_acceleration, lane_change,
    sampled_acceleration) used as the lateral a_y, or None; output on t = 0, dt, ..., t_end or on the
    given array t; rtol, atol: CVODE tolerances (atol in state units, m and rad);
    method: "tsit5", "dopri5", "rodas5p", "adams" or "bdf" (default None: the fastest measured,
    tsit5, rodas5p when compressible; tsit5 and dopri5, explicit Runge-Kutta pairs, are for the
    incompressible model only; rodas5p, a Rosenbrock method, for either); jacobian: "analytic" or
    "finite-difference" (BDF); fidelity: "incompressible" (the thesis' model) or
    "compressible" (pressures, gas, pipe flows as states; parameters in cfg.compressible,
    atol scaled per state: Pa, m^3, K, m^3/s).
    A run whose assumptions broke (``res.warnings``) emits one hl.ModelValidityWarning when
    its findings are found: with its derived arrays, on first access to one of them or to
    ``res.warnings`` (at the call with outputs="all").
    Raises ValueError for bad arguments, hl.SimulationError (with .t, .flag, .state) if
    the run fails; with on_error="partial" a failed run instead returns the samples computed
    before the failure, with ``res.complete`` False and ``res.error`` the SimulationError.
    outputs: the derived arrays recorded during the run: "states" (default: none, the run
    costs its steps alone; every derived array is computed on first access to any, about
    one right-hand-side evaluation a sample), "all" or a list of names (hl.outputs.DERIVED);
    the values are the same either way, bit for bit.
    """
    args, code = _prepare(config, road, lateral, t_end, dt, rtol, atol, t=t, method=method, jacobian=jacobian,
                          max_steps=max_steps, max_step=max_step, q0=q0, qd0=qd0, on_error=on_error,
                          fidelity=fidelity, outputs=outputs)
    model, road_in, lateral_in, times, options, y0, fid, names = args
    res = Result(_core.simulate(model, road_in, lateral_in, times, options, y0, code, fid, outputs=names), config,
                 method or default_method(fidelity), fidelity, (model, road_in, lateral_in, None, None, ()), emit=True)
    if names is None:  # every array recorded: the findings cost nothing more (else on access)
        res._found(stacklevel=2)
    return res


def _state4(name: str, v: Optional[npt.ArrayLike]) -> FloatArray:
    if v is None:
        return np.zeros(4)
    try:
        a = np.asarray(v, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected 4 numbers (x_s, theta_s, x_u, theta_u), got {v!r}") from None
    if a.shape != (4,):
        raise ValueError(f"{name}: expected 4 values (x_s, theta_s, x_u, theta_u), got shape {a.shape}")
    bad = np.flatnonzero(~np.isfinite(a))
    if bad.size:  # named here: the core only knows "initial state[i]"
        raise ValueError(f"{name}[{bad[0]}]: expected a finite number, got {a[bad[0]]!r}")
    return a
