#include "hydrolink/solvers/integrator.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_version.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>


namespace hydrolink {

namespace {
void add_counters(SolverStats& to, const SolverStats& c) {
  to.steps += c.steps;
  to.rhs_evals += c.rhs_evals;
  to.jac_evals += c.jac_evals;
  to.linear_setups += c.linear_setups;
  to.nonlinear_iterations += c.nonlinear_iterations;
  to.nonlinear_failures += c.nonlinear_failures;
  to.error_test_failures += c.error_test_failures;
}

std::string flag_name(int flag) {
  char* s = CVodeGetReturnFlagName(flag);  // malloc'd by SUNDIALS 6.4: ours to free
  std::string out = s ? s : "CV_UNKNOWN";
  std::free(s);
  return out;
}
}  // namespace

struct Integrator::Impl {
  OdeSystem& sys;
  SolverOptions opt;
  SUNContext ctx{nullptr};
  N_Vector y{nullptr};
  SUNMatrix a{nullptr};
  SUNLinearSolver ls{nullptr};
  SUNNonlinearSolver nls{nullptr};
  void* mem{nullptr};
  std::exception_ptr pending;  // exception thrown inside a callback
  std::string message;         // CVODE's last error message
  long restarts{0};
  double wall{0.0};
  SolverStats before_reinit;  // CVodeReInit zeroes CVODE's counters: keep the sum here
  explicit Impl(OdeSystem& s, const SolverOptions& o) : sys(s), opt(o) {}
  ~Impl() {
    if (mem) CVodeFree(&mem);
    if (nls) SUNNonlinSolFree(nls);
    if (ls) SUNLinSolFree(ls);
    if (a) SUNMatDestroy(a);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
};

namespace {
// Once a callback has thrown, every later call fails too: CVODE treats some failures as
// recoverable and would otherwise retry with smaller steps and maybe carry on, and an
// exception must end the run, never vanish.
int rhs_cb(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  auto* impl = static_cast<Integrator::Impl*>(user);
  if (impl->pending) return -1;
  try {
    return impl->sys.rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  } catch (...) {
    impl->pending = std::current_exception();
    return -1;
  }
}

int jac_cb(sunrealtype t, N_Vector y, N_Vector, SUNMatrix j, void* user, N_Vector, N_Vector, N_Vector) {
  auto* impl = static_cast<Integrator::Impl*>(user);
  if (impl->pending) return -1;
  try {
    return impl->sys.jacobian(t, N_VGetArrayPointer(y), SUNDenseMatrix_Data(j));
  } catch (...) {
    impl->pending = std::current_exception();
    return -1;
  }
}

void err_cb(int, const char*, const char*, char* msg, void* user) {
  static_cast<Integrator::Impl*>(user)->message = msg ? msg : "";
}
}  // namespace

#define HL_CHECK(call)                                                          \
  do {                                                                          \
    const int flag_ = (call);                                                   \
    if (flag_ < 0) fail(flag_, t0, y0);                                         \
  } while (0)

Integrator::Integrator(OdeSystem& system, const SolverOptions& options, double t0, const double* y0)
    : impl_(new Impl(system, options)) {
  try {
    options.validate();
    // Never a silent Adams run for a method CVODE does not have: make_stepper() picks dopri5.
    if (options.method != Method::kBdf && options.method != Method::kAdams)
      throw std::invalid_argument(std::string("method: expected 'bdf' or 'adams' for CVODE, got '") +
                                  method_name(options.method) + "' (make_stepper() chooses the stepper)");
    const int n = system.size();
#if SUNDIALS_VERSION_MAJOR >= 7
    if (SUNContext_Create(SUN_COMM_NULL, &impl_->ctx) != 0) fail(-1, t0, y0);
#else
    if (SUNContext_Create(nullptr, &impl_->ctx) != 0) fail(-1, t0, y0);
#endif
    impl_->y = N_VNew_Serial(n, impl_->ctx);
    if (!impl_->y) fail(CV_MEM_FAIL, t0, y0);
    std::copy(y0, y0 + n, N_VGetArrayPointer(impl_->y));
    impl_->mem = CVodeCreate(options.method == Method::kBdf ? CV_BDF : CV_ADAMS, impl_->ctx);
    if (!impl_->mem) fail(CV_MEM_FAIL, t0, y0);
    HL_CHECK(CVodeSetErrHandlerFn(impl_->mem, err_cb, impl_));
    HL_CHECK(CVodeInit(impl_->mem, rhs_cb, t0, impl_->y));
    HL_CHECK(CVodeSetUserData(impl_->mem, impl_));
    {
      std::vector<double> scale(n, 1.0);
      system.tolerance_scales(scale.data());
      if (std::all_of(scale.begin(), scale.end(), [](double x) { return x == 1.0; })) {
        HL_CHECK(CVodeSStolerances(impl_->mem, options.rtol, options.atol));
      } else {
        N_Vector atol = N_VNew_Serial(n, impl_->ctx);  // CVODE keeps its own copy
        if (!atol) fail(CV_MEM_FAIL, t0, y0);
        for (int i = 0; i < n; ++i) N_VGetArrayPointer(atol)[i] = options.atol * scale[i];
        const int flag = CVodeSVtolerances(impl_->mem, options.rtol, atol);
        N_VDestroy(atol);
        if (flag < 0) fail(flag, t0, y0);
      }
    }
    HL_CHECK(CVodeSetMaxNumSteps(impl_->mem, options.max_steps));
    if (options.max_step > 0.0) HL_CHECK(CVodeSetMaxStep(impl_->mem, options.max_step));
    if (options.method == Method::kBdf) {
      impl_->a = SUNDenseMatrix(n, n, impl_->ctx);
      impl_->ls = SUNLinSol_Dense(impl_->y, impl_->a, impl_->ctx);
      if (!impl_->a || !impl_->ls) fail(CV_MEM_FAIL, t0, y0);
      HL_CHECK(CVodeSetLinearSolver(impl_->mem, impl_->ls, impl_->a));
      if (options.jacobian == JacobianKind::kAnalytic && system.has_jacobian())
        HL_CHECK(CVodeSetJacFn(impl_->mem, jac_cb));
    } else {
      // Adams for a non-stiff problem: fixed-point iteration needs no Jacobian.
      impl_->nls = SUNNonlinSol_FixedPoint(impl_->y, 0, impl_->ctx);
      if (!impl_->nls) fail(CV_MEM_FAIL, t0, y0);
      HL_CHECK(CVodeSetNonlinearSolver(impl_->mem, impl_->nls));
    }
  } catch (...) {
    delete impl_;
    throw;
  }
}

#undef HL_CHECK

Integrator::~Integrator() { delete impl_; }

void Integrator::fail(int flag, double t, const double* y) {
  std::exception_ptr p = impl_->pending;
  impl_->pending = nullptr;
  detail::throw_run_failure(flag_name(flag), t, y, impl_->sys.size(), p, impl_->sys.failure_cause(), impl_->message);
}

bool Integrator::advance(double tout, double tstop, double* y, double& t_reached) {
  const auto start = std::chrono::steady_clock::now();
  const int n = impl_->sys.size();
  double tn = 0.0;
  CVodeGetCurrentTime(impl_->mem, &tn);
  const bool has_stop = std::isfinite(tstop);
  const double target = has_stop ? std::min(tout, tstop) : tout;
  if (has_stop && tstop <= tn) {
    // An earlier step landed exactly on the stop while returning an interpolated output:
    // the solution up to it is known, so read it off without stepping.
    const int f = CVodeGetDky(impl_->mem, target, 0, impl_->y);
    if (f < 0) fail(f, tn, N_VGetArrayPointer(impl_->y));
    t_reached = target;
  } else {
    // SUNDIALS 6.4 cannot clear a stop time (nor does CVodeReInit): always set one, far
    // away when there is no kink ahead, so a stale stop never sits on the current time.
    const int f = CVodeSetStopTime(impl_->mem, has_stop ? tstop : 1e300);
    if (f < 0) fail(f, tn, N_VGetArrayPointer(impl_->y));
    const int flag = CVode(impl_->mem, target, impl_->y, &t_reached, CV_NORMAL);
    if (flag < 0 || impl_->pending) {  // a callback that threw fails the run even if CVODE coped
      double tcur = t_reached;
      CVodeGetCurrentTime(impl_->mem, &tcur);
      fail(flag < 0 ? flag : CV_RHSFUNC_FAIL, tcur, N_VGetArrayPointer(impl_->y));
    }
  }
  impl_->wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double* yp = N_VGetArrayPointer(impl_->y);
  std::copy(yp, yp + n, y);
  return has_stop && t_reached >= tstop;
}

void Integrator::reinit(double t, const double* y) {
  std::copy(y, y + impl_->sys.size(), N_VGetArrayPointer(impl_->y));
  add_counters(impl_->before_reinit, counters());
  const int f = CVodeReInit(impl_->mem, t, impl_->y);
  if (f < 0) fail(f, t, y);
  ++impl_->restarts;
}

SolverStats Integrator::stats() const {
  SolverStats s = counters();
  add_counters(s, impl_->before_reinit);
  s.restarts = impl_->restarts;
  s.wall_time = impl_->wall;
  return s;
}

SolverStats Integrator::counters() const {
  SolverStats s;
  void* m = impl_->mem;
  CVodeGetNumSteps(m, &s.steps);
  CVodeGetNumRhsEvals(m, &s.rhs_evals);
  CVodeGetNumErrTestFails(m, &s.error_test_failures);
  CVodeGetNumNonlinSolvIters(m, &s.nonlinear_iterations);
  CVodeGetNumNonlinSolvConvFails(m, &s.nonlinear_failures);
  CVodeGetNumLinSolvSetups(m, &s.linear_setups);
  if (impl_->opt.method == Method::kBdf) {
    long nje = 0, nfels = 0;
    CVodeGetNumJacEvals(m, &nje);
    CVodeGetNumLinRhsEvals(m, &nfels);  // difference-quotient Jacobian rhs calls
    s.jac_evals = nje;
    s.rhs_evals += nfels;
  }
  return s;
}

}  // namespace hydrolink
