// CVODE (SUNDIALS 6.x) behind a small RAII class, one of the Steppers (stepper.hpp): one
// SUNContext per run (thread-safe runs), BDF + Newton + dense linear solver with an
// analytic or difference-quotient Jacobian, or Adams with fixed-point iteration. Exceptions
// never cross CVODE's C stack: the callbacks catch them and the integrator rethrows after
// CVode() returns.
#pragma once

#include "hydrolink/solvers/stepper.hpp"

namespace hydrolink {

class Integrator final : public Stepper {
 public:
  Integrator(OdeSystem& system, const SolverOptions& options, double t0, const double* y0);
  ~Integrator();
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  // Integrates to tout, never stepping past tstop (pass +inf for none); y at the returned
  // time. Returns true if it returned at tstop (<= tout). Throws SimulationError, also for
  // an exception thrown by a callback (even one CVODE recovered from).
  bool advance(double tout, double tstop, double* y, double& t_reached) override;
  // Restart at (t, y) with order 1: after a kink the old history is invalid.
  void reinit(double t, const double* y) override;
  SolverStats stats() const override;

  struct Impl;  // CVODE handles; public only so the C callbacks can name it

 private:
  [[noreturn]] void fail(int flag, double t, const double* y);
  SolverStats counters() const;  // CVODE's counters since the last (re)init
  Impl* impl_;
};

}  // namespace hydrolink
