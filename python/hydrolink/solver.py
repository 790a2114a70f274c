"""The solver's vocabulary, shared by every run (hl.simulate, batches, sweeps, the full
vehicle's results): the methods and Jacobians by name, what a failed run does, the default
method, the error a failed run raises and a run's counters."""

from __future__ import annotations

from typing import TypedDict

import numpy as np
import numpy.typing as npt

from . import _core

SimulationError = _core.SimulationError
SimulationError.__doc__ = """A run that failed (a RuntimeError): the message says why, ``t`` [s] is the time
reached, ``flag`` the solver's flag (e.g. "CV_TOO_MUCH_WORK", "CV_CONV_FAILURE") and
``state`` the last good state vector. Raised by :func:`simulate` and the sweeps; ``simulate(..., on_error="partial")`` returns the samples before it instead."""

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
