// SUNDIALS ARKODE's ARKStep with an L-stable, stiffly accurate diagonally implicit
// Runge-Kutta method, one of the Steppers (stepper.hpp), for stiff systems: Kennedy &
// Carpenter's ARK5(4)8L[2]SA implicit table (ARKODE_ARK548L2SA_DIRK_8_4_5, 5th order,
// embedded 4th), Newton with the dense linear solver and the analytic (or
// difference-quotient) Jacobian, ARKODE's own error and step control. A one-step method,
// so, like Rodas5P (rosenbrock.hpp), not held to BDF's stability limit on the lightly
// damped oil-column modes (docs/performance.md, "What bounds the stiff step"). As the
// CVODE Integrator: one SUNContext per run, callbacks that catch exceptions, the same
// tolerance weights, max_steps per advance() call, tstop; ARK_* flags on failure.
#pragma once

#include "hydrolink/solvers/stepper.hpp"

namespace hydrolink {

class ArkodeDirk final : public Stepper {
 public:
  ArkodeDirk(OdeSystem& system, const SolverOptions& options, double t0, const double* y0);
  ~ArkodeDirk();
  ArkodeDirk(const ArkodeDirk&) = delete;
  ArkodeDirk& operator=(const ArkodeDirk&) = delete;
  bool advance(double tout, double tstop, double* y, double& t_reached) override;
  void reinit(double t, const double* y) override;
  SolverStats stats() const override;

  struct Impl;  // ARKODE handles; public only so the C callbacks can name it

 private:
  [[noreturn]] void fail(int flag, double t, const double* y);
  SolverStats counters() const;
  Impl* impl_;
};

}  // namespace hydrolink
