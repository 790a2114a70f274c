// SUNDIALS ARKODE's ARKStep with an L-stable, stiffly accurate diagonally implicit
// Runge-Kutta method, one of the Steppers (stepper.hpp), for stiff systems: Kennedy &
// Carpenter's ARK5(4)8L[2]SA implicit table (ARKODE_ARK548L2SA_DIRK_8_4_5, 5th order,
// embedded 4th), Newton with the dense linear solver and the analytic (or
// difference-quotient) Jacobian, ARKODE's own error and step control. A one-step method,
// so, like Rodas5P (rosenbrock.hpp), not held to BDF's stability limit on the lightly
// damped oil-column modes (docs/performance.md, "What bounds the stiff step"). Through the
// SUNDIALS adapter it shares with CVODE's Integrator (sundials_stepper.hpp): one
// SUNContext per run, callbacks that catch exceptions, the same tolerance weights,
// max_steps per advance() call, tstop; ARK_* flags on failure.
#pragma once

#include "hydrolink/solvers/sundials_stepper.hpp"

namespace hydrolink {

class ArkodeDirk final : public SundialsStepper {
 public:
  ArkodeDirk(OdeSystem& system, const SolverOptions& options, double t0, const double* y0);
};

}  // namespace hydrolink
