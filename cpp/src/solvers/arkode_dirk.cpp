#include "hydrolink/solvers/arkode_dirk.hpp"

#include <arkode/arkode_arkstep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

namespace hydrolink {

struct ArkodeDirk::Impl {
  OdeSystem& sys;
  SolverOptions opt;
  SUNContext ctx{nullptr};
  N_Vector y{nullptr};
  SUNMatrix a{nullptr};
  SUNLinearSolver ls{nullptr};
  void* mem{nullptr};
  std::exception_ptr pending;
  std::string message;
  long restarts{0};
  double wall{0.0};
  SolverStats before_reinit;  // ARKStepReInit zeroes the counters
  Impl(OdeSystem& s, const SolverOptions& o) : sys(s), opt(o) {}
  ~Impl() {
    if (mem) ARKStepFree(&mem);
    if (ls) SUNLinSolFree(ls);
    if (a) SUNMatDestroy(a);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
};

namespace {
std::string flag_name(int flag) {
  char* s = ARKStepGetReturnFlagName(flag);  // malloc'd, as CVODE's
  std::string out = s ? s : "ARK_UNKNOWN";
  std::free(s);
  return out;
}
// As the CVODE callbacks (integrator.cpp): once one has thrown, every later call fails.
int rhs_cb(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  auto* impl = static_cast<ArkodeDirk::Impl*>(user);
  if (impl->pending) return -1;
  try {
    return impl->sys.rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  } catch (...) {
    impl->pending = std::current_exception();
    return -1;
  }
}
int jac_cb(sunrealtype t, N_Vector y, N_Vector, SUNMatrix j, void* user, N_Vector, N_Vector, N_Vector) {
  auto* impl = static_cast<ArkodeDirk::Impl*>(user);
  if (impl->pending) return -1;
  try {
    return impl->sys.jacobian(t, N_VGetArrayPointer(y), SUNDenseMatrix_Data(j));
  } catch (...) {
    impl->pending = std::current_exception();
    return -1;
  }
}
void err_cb(int, const char*, const char*, char* msg, void* user) {
  static_cast<ArkodeDirk::Impl*>(user)->message = msg ? msg : "";
}
}  // namespace

#define HL_CHECK(call)                  \
  do {                                  \
    const int flag_ = (call);           \
    if (flag_ < 0) fail(flag_, t0, y0); \
  } while (0)

ArkodeDirk::ArkodeDirk(OdeSystem& system, const SolverOptions& options, double t0, const double* y0)
    : impl_(new Impl(system, options)) {
  try {
    options.validate();
    const int n = system.size();
#if SUNDIALS_VERSION_MAJOR >= 7
    if (SUNContext_Create(SUN_COMM_NULL, &impl_->ctx) != 0) fail(-1, t0, y0);
#else
    if (SUNContext_Create(nullptr, &impl_->ctx) != 0) fail(-1, t0, y0);
#endif
    impl_->y = N_VNew_Serial(n, impl_->ctx);
    if (!impl_->y) fail(ARK_MEM_FAIL, t0, y0);
    std::copy(y0, y0 + n, N_VGetArrayPointer(impl_->y));
    impl_->mem = ARKStepCreate(nullptr, rhs_cb, t0, impl_->y, impl_->ctx);  // all implicit
    if (!impl_->mem) fail(ARK_MEM_FAIL, t0, y0);
    HL_CHECK(ARKStepSetErrHandlerFn(impl_->mem, err_cb, impl_));
    HL_CHECK(ARKStepSetUserData(impl_->mem, impl_));
    {
      N_Vector atol = N_VNew_Serial(n, impl_->ctx);  // ARKODE keeps its own copy
      if (!atol) fail(ARK_MEM_FAIL, t0, y0);
      std::vector<double> scale(n, 1.0);
      system.tolerance_scales(scale.data());
      for (int i = 0; i < n; ++i) N_VGetArrayPointer(atol)[i] = options.atol * scale[i];
      const int flag = ARKStepSVtolerances(impl_->mem, options.rtol, atol);
      N_VDestroy(atol);
      if (flag < 0) fail(flag, t0, y0);
    }
    HL_CHECK(ARKStepSetTableNum(impl_->mem, ARKODE_ARK548L2SA_DIRK_8_4_5, ARKODE_ERK_NONE));
    HL_CHECK(ARKStepSetMaxNumSteps(impl_->mem, options.max_steps));
    if (options.max_step > 0.0) HL_CHECK(ARKStepSetMaxStep(impl_->mem, options.max_step));
    impl_->a = SUNDenseMatrix(n, n, impl_->ctx);
    impl_->ls = SUNLinSol_Dense(impl_->y, impl_->a, impl_->ctx);
    if (!impl_->a || !impl_->ls) fail(ARK_MEM_FAIL, t0, y0);
    HL_CHECK(ARKStepSetLinearSolver(impl_->mem, impl_->ls, impl_->a));
    if (options.jacobian == JacobianKind::kAnalytic && system.has_jacobian())
      HL_CHECK(ARKStepSetJacFn(impl_->mem, jac_cb));
  } catch (...) {
    delete impl_;
    throw;
  }
}

#undef HL_CHECK

ArkodeDirk::~ArkodeDirk() { delete impl_; }

void ArkodeDirk::fail(int flag, double t, const double* y) {
  std::exception_ptr p = impl_->pending;
  impl_->pending = nullptr;
  detail::throw_run_failure(flag_name(flag), t, y, impl_->sys.size(), p, impl_->sys.failure_cause(), impl_->message);
}

bool ArkodeDirk::advance(double tout, double tstop, double* y, double& t_reached) {
  const auto start = std::chrono::steady_clock::now();
  const int n = impl_->sys.size();
  double tn = 0.0;
  ARKStepGetCurrentTime(impl_->mem, &tn);
  const bool has_stop = std::isfinite(tstop);
  const double target = has_stop ? std::min(tout, tstop) : tout;
  if (has_stop && tstop <= tn) {
    const int f = ARKStepGetDky(impl_->mem, target, 0, impl_->y);
    if (f < 0) fail(f, tn, N_VGetArrayPointer(impl_->y));
    t_reached = target;
  } else {
    const int f = ARKStepSetStopTime(impl_->mem, has_stop ? tstop : 1e300);
    if (f < 0) fail(f, tn, N_VGetArrayPointer(impl_->y));
    const int flag = ARKStepEvolve(impl_->mem, target, impl_->y, &t_reached, ARK_NORMAL);
    if (flag < 0 || impl_->pending) {
      double tcur = t_reached;
      ARKStepGetCurrentTime(impl_->mem, &tcur);
      fail(flag < 0 ? flag : ARK_RHSFUNC_FAIL, tcur, N_VGetArrayPointer(impl_->y));
    }
  }
  impl_->wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double* yp = N_VGetArrayPointer(impl_->y);
  std::copy(yp, yp + n, y);
  return has_stop && t_reached >= tstop;
}

void ArkodeDirk::reinit(double t, const double* y) {
  std::copy(y, y + impl_->sys.size(), N_VGetArrayPointer(impl_->y));
  const SolverStats c = counters();
  SolverStats& b = impl_->before_reinit;
  b.steps += c.steps;
  b.rhs_evals += c.rhs_evals;
  b.jac_evals += c.jac_evals;
  b.linear_setups += c.linear_setups;
  b.nonlinear_iterations += c.nonlinear_iterations;
  b.nonlinear_failures += c.nonlinear_failures;
  b.error_test_failures += c.error_test_failures;
  const int f = ARKStepReInit(impl_->mem, nullptr, rhs_cb, t, impl_->y);
  if (f < 0) fail(f, t, y);
  ++impl_->restarts;
}

SolverStats ArkodeDirk::stats() const {
  SolverStats s = counters();
  const SolverStats& b = impl_->before_reinit;
  s.steps += b.steps;
  s.rhs_evals += b.rhs_evals;
  s.jac_evals += b.jac_evals;
  s.linear_setups += b.linear_setups;
  s.nonlinear_iterations += b.nonlinear_iterations;
  s.nonlinear_failures += b.nonlinear_failures;
  s.error_test_failures += b.error_test_failures;
  s.restarts = impl_->restarts;
  s.wall_time = impl_->wall;
  return s;
}

SolverStats ArkodeDirk::counters() const {
  SolverStats s;
  void* m = impl_->mem;
  long nfe = 0, nfi = 0, nje = 0, nfels = 0;
  ARKStepGetNumSteps(m, &s.steps);
  ARKStepGetNumRhsEvals(m, &nfe, &nfi);
  ARKStepGetNumErrTestFails(m, &s.error_test_failures);
  ARKStepGetNumNonlinSolvIters(m, &s.nonlinear_iterations);
  ARKStepGetNumNonlinSolvConvFails(m, &s.nonlinear_failures);
  ARKStepGetNumLinSolvSetups(m, &s.linear_setups);
  ARKStepGetNumJacEvals(m, &nje);
  ARKStepGetNumLinRhsEvals(m, &nfels);
  s.rhs_evals = nfe + nfi + nfels;
  s.jac_evals = nje;
  return s;
}

}  // namespace hydrolink
