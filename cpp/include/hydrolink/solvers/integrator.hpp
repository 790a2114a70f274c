// CVODE (SUNDIALS 6.x), one of the Steppers (stepper.hpp), through the shared SUNDIALS
// adapter (sundials_stepper.hpp: one SUNContext per run, callbacks that catch exceptions,
// the tolerances, max_steps, tstop, CV_* flags on failure): BDF + Newton + dense linear
// solver with an analytic or difference-quotient Jacobian, or Adams with fixed-point
// iteration. reinit() restarts at order 1: after a kink the old history is invalid.
#pragma once

#include "hydrolink/solvers/sundials_stepper.hpp"

namespace hydrolink {

class Integrator final : public SundialsStepper {
 public:
  // options.method: kBdf or kAdams (std::invalid_argument otherwise).
  Integrator(OdeSystem& system, const SolverOptions& options, double t0, const double* y0);
};

}  // namespace hydrolink
