// What a run steps through, whichever integrator does it: the OdeSystem integrated, the
// solver options and counters, and the Stepper interface that simulate() and the
// steady-state sweeps drive (CVODE's Integrator, the Dormand-Prince Runge-Kutta, Rodas5P).
// make_stepper() picks one from SolverOptions::method.
#pragma once

#include <array>
#include <cstddef>
#include <exception>
#include <memory>
#include <string>

namespace hydrolink {

// kBdf, kAdams: CVODE (integrator.hpp); kDopri5: explicit Dormand-Prince 5(4) with dense
// output (runge_kutta.hpp) and kTsit5: Tsitouras' explicit 5(4) pair (tsitouras.hpp), for
// non-stiff systems only; kRodas5p: the L-stable Rosenbrock
// method Rodas5P (rosenbrock.hpp); kArkodeDirk: ARKODE's L-stable 5th-order DIRK
// (arkode_dirk.hpp). Both for stiff systems (and non-stiff ones).
// kDefault: the method a run takes when none is asked for (hl.simulate's method=None, the
// FMUs): default_method() of the system, decided here alone.
enum class Method : int { kBdf = 0, kAdams = 1, kDopri5 = 2, kRodas5p = 3, kArkodeDirk = 4, kTsit5 = 5, kDefault = 6 };

// The method measured fastest at the requested accuracy (docs/performance.md, "The default
// method"): Tsitouras' 5(4) pair for a non-stiff system (the thesis' incompressible model),
// Rodas5P for a stiff one (the compressible fidelity).
constexpr Method default_method(bool stiff) { return stiff ? Method::kRodas5p : Method::kTsit5; }
// kDefault as the method it stands for; any other method as it is.
constexpr Method resolved(Method m, bool stiff) { return m == Method::kDefault ? default_method(stiff) : m; }
enum class JacobianKind : int { kAnalytic = 0, kFiniteDifference = 1 };

const char* method_name(Method m);  // "bdf", "adams", "dopri5", "rodas5p", "arkode_dirk", "tsit5"

struct SolverOptions {
  double rtol{1e-8};          // -, relative tolerance
  double atol{1e-10};         // state units (m, rad, m/s, rad/s), absolute tolerance
  Method method{Method::kDefault};  // default_method() of the system that runs
  JacobianKind jacobian{JacobianKind::kAnalytic};  // BDF only
  long max_steps{200000};     // per output interval (CVodeSetMaxNumSteps)
  double max_step{0.0};       // s, 0 = no limit beyond the excitation's own
  void validate() const;      // std::invalid_argument naming the field
};

struct SolverStats {
  long steps{0}, rhs_evals{0}, jac_evals{0}, linear_setups{0};
  long nonlinear_iterations{0}, nonlinear_failures{0};
  long error_test_failures{0};  // rejected steps (Runge-Kutta: also those a recoverable RHS failure rejected)
  long restarts{0};           // re-initialisations at excitation kinks
  double wall_time{0.0};      // s
};

// What is integrated: dy/dt = f(t, y). Return 0 on success, > 0 for a recoverable
// failure (the solver retries with a smaller step), < 0 to stop. May throw: the run then
// ends with a SimulationError carrying the solver's flag and the exception's message.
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
  // True if the system is stiff: an explicit method is then refused (make_stepper).
  virtual bool stiff() const { return false; }
};

// Where a run's output rows go when a stepper writes them itself (Stepper::dense_outputs):
// output k's time into t[k] and its state y in segments, y[first, first + count) into row k
// of a row-major array of `count` columns at `data` (the Result's q, qd and hydraulic
// states, so no copy between).
struct OutputRows {
  struct Segment {
    int first{0}, count{0};
    double* data{nullptr};
  };
  double* t{nullptr};
  std::array<Segment, 3> segment{};
  int segments{0};
  void add(int first, int count, double* data) {
    if (count > 0) segment[segments++] = Segment{first, count, data};
  }
  // Output k's state, written, back into y.
  void gather(size_t k, double* y) const {
    for (int s = 0; s < segments; ++s)
      for (int c = 0; c < segment[s].count; ++c) y[segment[s].first + c] = segment[s].data[k * segment[s].count + c];
  }
};

class Stepper {
 public:
  virtual ~Stepper() = default;
  // Integrates to tout, never stepping past tstop (pass +inf for none); y at the returned
  // time. Returns true if it returned at tstop (<= tout). Throws SimulationError, also for
  // an exception thrown by a callback (even one the solver recovered from).
  virtual bool advance(double tout, double tstop, double* y, double& t_reached) = 0;
  // After advance() returned short of its stop: the outputs times[k], times[k + 1], ... before
  // times[end] that lie within the steps already taken, written into `rows` without stepping
  // as advance() would return them; how many (0: none, the default; the caller then advances
  // to each). Written only when every one is finite (so never a silent NaN: where a step's
  // dense output might not be, none is written and the caller's advance() and check name
  // the sample). The one-step methods write all outputs inside a step at once.
  virtual size_t dense_outputs(const double* /*times*/, size_t /*k*/, size_t /*end*/, const OutputRows& /*rows*/) {
    return 0;
  }
  // Restart at (t, y): after a kink the old history is invalid.
  virtual void reinit(double t, const double* y) = 0;
  virtual SolverStats stats() const = 0;
};

// Throws std::invalid_argument naming `method` if it cannot integrate a (stiff) system.
void check_method(Method method, bool stiff, const std::string& what);

// The stepper SolverOptions::method names, started at (t0, y0). Validates the options
// (std::invalid_argument), refuses an explicit method for a stiff system.
std::unique_ptr<Stepper> make_stepper(OdeSystem& system, const SolverOptions& options, double t0, const double* y0);

namespace detail {
// Ends a failed run: rethrows `pending` if it is a SimulationError, else throws one with
// "simulation failed at t = .. s (flag)", then the exception's message, the model's
// `cause` or the solver's `message` (first non-empty), the time reached and state y.
[[noreturn]] void throw_run_failure(const std::string& flag, double t, const double* y, int n,
                                    std::exception_ptr pending, const std::string& cause,
                                    const std::string& message);
}  // namespace detail

}  // namespace hydrolink
