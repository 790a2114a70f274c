#include "hydrolink/solvers/stepper.hpp"

#include <sstream>
#include <stdexcept>
#include <vector>

#include "hydrolink/core/errors.hpp"
#include "hydrolink/solvers/arkode_dirk.hpp"
#include "hydrolink/solvers/integrator.hpp"
#include "hydrolink/core/params.hpp"
#include "hydrolink/solvers/rosenbrock.hpp"
#include "hydrolink/solvers/runge_kutta.hpp"
#include "hydrolink/solvers/tsitouras.hpp"

namespace hydrolink {

const char* method_name(Method m) {
  switch (m) {
    case Method::kBdf: return "bdf";
    case Method::kAdams: return "adams";
    case Method::kDopri5: return "dopri5";
    case Method::kTsit5: return "tsit5";
    case Method::kRodas5p: return "rodas5p";
    case Method::kArkodeDirk: return "arkode_dirk";
    case Method::kDefault: return "default";
  }
  return "unknown";
}

void SolverOptions::validate() const {
  detail::require_positive("rtol", rtol);
  if (rtol < 1e-14 || rtol > 0.1) detail::throw_invalid("rtol", rtol, "in [1e-14, 0.1]");
  detail::require_positive("atol", atol);
  if (atol > 1.0) detail::throw_invalid("atol", atol, "in (0, 1]");
  if (max_steps < 1) detail::throw_invalid("max_steps", static_cast<double>(max_steps), ">= 1");
  detail::require_nonnegative("max_step", max_step);
  if (method != Method::kBdf && method != Method::kAdams && method != Method::kDopri5 && method != Method::kTsit5 &&
      method != Method::kRodas5p && method != Method::kArkodeDirk && method != Method::kDefault)
    detail::throw_invalid("method", static_cast<double>(method),
                          "bdf (0), adams (1), dopri5 (2), rodas5p (3), arkode_dirk (4), tsit5 (5) or default (6)");
}

void check_method(Method method, bool stiff, const std::string& what) {
  if (stiff && (method == Method::kDopri5 || method == Method::kTsit5))
    throw std::invalid_argument("method: expected 'bdf', 'rodas5p', 'arkode_dirk' or 'adams' for " + what +
                                " (stiff: an explicit Runge-Kutta method would need steps of microseconds), got '" +
                                method_name(method) + "'");
}

std::unique_ptr<Stepper> make_stepper(OdeSystem& system, const SolverOptions& options, double t0, const double* y0) {
  options.validate();
  SolverOptions opt = options;
  opt.method = resolved(options.method, system.stiff());
  check_method(opt.method, system.stiff(), "a stiff system");
  if (opt.method == Method::kDopri5) return std::make_unique<DormandPrince>(system, opt, t0, y0);
  if (opt.method == Method::kTsit5) return std::make_unique<Tsitouras5>(system, opt, t0, y0);
  if (opt.method == Method::kRodas5p) return std::make_unique<Rodas5P>(system, opt, t0, y0);
  if (opt.method == Method::kArkodeDirk) return std::make_unique<ArkodeDirk>(system, opt, t0, y0);
  return std::make_unique<Integrator>(system, opt, t0, y0);
}

namespace detail {
void throw_run_failure(const std::string& flag, double t, const double* y, int n, std::exception_ptr pending,
                       const std::string& cause, const std::string& message) {
  std::vector<double> state;
  if (y) state.assign(y, y + n);
  std::ostringstream os;
  os.precision(10);
  os << "simulation failed at t = " << t << " s (" << flag << ")";
  if (pending) {
    // A callback threw. A SimulationError already says what happened; anything else (a
    // bug, bad_alloc, a model that throws) still ends the run, so it becomes a
    // SimulationError too, with the solver's flag, the time reached and the last good state.
    try {
      std::rethrow_exception(pending);
    } catch (const SimulationError&) {
      throw;
    } catch (const std::exception& e) {
      os << ": the right-hand side or Jacobian threw: " << e.what();
    } catch (...) {
      os << ": the right-hand side or Jacobian threw an unknown exception";
    }
    throw SimulationError(os.str(), t, flag, state);
  }
  if (!cause.empty()) os << ": " << cause;
  else if (!message.empty()) os << ": " << message;
  throw SimulationError(os.str(), t, flag, state);
}
}  // namespace detail

}  // namespace hydrolink
