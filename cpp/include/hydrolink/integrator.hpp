// CVODE (SUNDIALS 6.x) behind a small RAII class: one SUNContext per run (thread-safe
// runs), BDF + Newton + dense linear solver with an analytic or difference-quotient
// Jacobian, or Adams with fixed-point iteration. Exceptions never cross CVODE's C stack:
// the callbacks catch them and the integrator rethrows after CVode() returns.
#pragma once

#include <exception>
#include <string>

namespace hydrolink {

enum class Method : int { kBdf = 0, kAdams = 1 };
enum class JacobianKind : int { kAnalytic = 0, kFiniteDifference = 1 };

struct SolverOptions {
  double rtol{1e-8};          // -, relative tolerance
  double atol{1e-10};         // state units (m, rad, m/s, rad/s), absolute tolerance
  Method method{Method::kBdf};
  JacobianKind jacobian{JacobianKind::kAnalytic};  // BDF only
  long max_steps{200000};     // per output interval (CVodeSetMaxNumSteps)
  double max_step{0.0};       // s, 0 = no limit beyond the excitation's own
  void validate() const;      // std::invalid_argument naming the field
};

struct SolverStats {
  long steps{0}, rhs_evals{0}, jac_evals{0}, linear_setups{0};
  long nonlinear_iterations{0}, nonlinear_failures{0}, error_test_failures{0};
  long restarts{0};           // re-initialisations at excitation kinks
  double wall_time{0.0};      // s
};

// What CVODE integrates: dy/dt = f(t, y). Return 0 on success, > 0 for a recoverable
// failure (CVODE retries with a smaller step), < 0 to stop. May throw: the run then ends
// with a SimulationError carrying CVODE's flag and the exception's message.
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  virtual int size() const = 0;
  virtual int rhs(double t, const double* y, double* ydot) = 0;
  // Column-major size x size; only called when has_jacobian().
  virtual int jacobian(double t, const double* y, double* jac) = 0;
  virtual bool has_jacobian() const = 0;
  // Typical magnitude of each state: the absolute tolerance is atol times it (pressures in
  // Pa and volumes in m^3 beside metres). Default: 1 for every state.
  virtual void tolerance_scales(double* scale) const {
    for (int i = 0; i < size(); ++i) scale[i] = 1.0;
  }
  // Why the last rejected rhs() call failed, for the error message ("" = no model cause).
  virtual std::string failure_cause() const { return ""; }
};

class Integrator {
 public:
  Integrator(OdeSystem& system, const SolverOptions& options, double t0, const double* y0);
  ~Integrator();
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  // Integrates to tout, never stepping past tstop (pass +inf for none); y at the returned
  // time. Returns true if it returned at tstop (<= tout). Throws SimulationError, also for
  // an exception thrown by a callback (even one CVODE recovered from).
  bool advance(double tout, double tstop, double* y, double& t_reached);
  // Restart at (t, y) with order 1: after a kink the old history is invalid.
  void reinit(double t, const double* y);
  SolverStats stats() const;

  struct Impl;  // CVODE handles; public only so the C callbacks can name it

 private:
  [[noreturn]] void fail(int flag, double t, const double* y);
  SolverStats counters() const;  // CVODE's counters since the last (re)init
  Impl* impl_;
};

}  // namespace hydrolink
