#include "hydrolink/solvers/sundials_stepper.hpp"

#include <nvector/nvector_serial.h>
#include <sundials/sundials_version.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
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
}  // namespace

SundialsStepper::Handles::~Handles() {
  if (mem) api.free(&mem);
  if (nls) SUNNonlinSolFree(nls);
  if (ls) SUNLinSolFree(ls);
  if (a) SUNMatDestroy(a);
  if (y) N_VDestroy(y);
  if (ctx) SUNContext_Free(&ctx);
}

template <class Call>
int SundialsStepper::guarded(void* user, Call call) {
  auto* self = static_cast<SundialsStepper*>(user);
  if (self->pending_) return -1;
  try {
    return call(self->sys_);
  } catch (...) {
    self->pending_ = std::current_exception();
    return -1;
  }
}

int SundialsStepper::rhs_callback(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  return guarded(user, [&](OdeSystem& sys) { return sys.rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot)); });
}

int SundialsStepper::jacobian_callback(sunrealtype t, N_Vector y, N_Vector, SUNMatrix j, void* user, N_Vector,
                                       N_Vector, N_Vector) {
  return guarded(user,
                 [&](OdeSystem& sys) { return sys.jacobian(t, N_VGetArrayPointer(y), SUNDenseMatrix_Data(j)); });
}

void SundialsStepper::error_callback(int, const char*, const char*, char* msg, void* user) {
  static_cast<SundialsStepper*>(user)->message_ = msg ? msg : "";
}

SundialsStepper::SundialsStepper(const Api& api, OdeSystem& system, const SolverOptions& options, double t0,
                                 const double* y0)
    : sys_(system), opt_(options), h_(api) {
  options.validate();
  const int n = system.size();
#if SUNDIALS_VERSION_MAJOR >= 7
  if (SUNContext_Create(SUN_COMM_NULL, &h_.ctx) != 0) fail(-1, t0, y0);
#else
  if (SUNContext_Create(nullptr, &h_.ctx) != 0) fail(-1, t0, y0);
#endif
  h_.y = N_VNew_Serial(n, h_.ctx);
  if (!h_.y) fail(api.mem_fail, t0, y0);
  std::copy(y0, y0 + n, N_VGetArrayPointer(h_.y));
}

void SundialsStepper::check(int flag, double t0, const double* y0) {
  if (flag < 0) fail(flag, t0, y0);
}

void SundialsStepper::configure(bool newton, double t0, const double* y0) {
  const Api& api = h_.api;
  void* mem = h_.mem;
  if (!mem) fail(api.mem_fail, t0, y0);
  const int n = sys_.size();
  check(api.set_err_handler(mem, error_callback, this), t0, y0);
  check(api.set_user_data(mem, this), t0, y0);
  std::vector<double> scale(n, 1.0);
  sys_.tolerance_scales(scale.data());
  if (std::all_of(scale.begin(), scale.end(), [](double x) { return x == 1.0; })) {
    check(api.ss_tolerances(mem, opt_.rtol, opt_.atol), t0, y0);
  } else {
    N_Vector atol = N_VNew_Serial(n, h_.ctx);  // the package keeps its own copy
    if (!atol) fail(api.mem_fail, t0, y0);
    for (int i = 0; i < n; ++i) N_VGetArrayPointer(atol)[i] = opt_.atol * scale[i];
    const int flag = api.sv_tolerances(mem, opt_.rtol, atol);
    N_VDestroy(atol);
    check(flag, t0, y0);
  }
  check(api.set_max_num_steps(mem, opt_.max_steps), t0, y0);
  if (opt_.max_step > 0.0) check(api.set_max_step(mem, opt_.max_step), t0, y0);
  if (newton) {
    h_.a = SUNDenseMatrix(n, n, h_.ctx);
    h_.ls = SUNLinSol_Dense(h_.y, h_.a, h_.ctx);
    if (!h_.a || !h_.ls) fail(api.mem_fail, t0, y0);
    check(api.set_linear_solver(mem, h_.ls, h_.a), t0, y0);
    if (opt_.jacobian == JacobianKind::kAnalytic && sys_.has_jacobian())
      check(api.set_jac_fn(mem, jacobian_callback), t0, y0);
  }
}

void SundialsStepper::fail(int flag, double t, const double* y) {
  char* s = h_.api.return_flag_name(flag);
  const std::string name = s ? s : h_.api.unknown_flag;
  std::free(s);
  std::exception_ptr p = pending_;
  pending_ = nullptr;
  detail::throw_run_failure(name, t, y, sys_.size(), p, sys_.failure_cause(), message_);
}

bool SundialsStepper::advance(double tout, double tstop, double* y, double& t_reached) {
  const auto start = std::chrono::steady_clock::now();
  const Api& api = h_.api;
  const int n = sys_.size();
  double tn = 0.0;
  api.get_current_time(h_.mem, &tn);
  const bool has_stop = std::isfinite(tstop);
  const double target = has_stop ? std::min(tout, tstop) : tout;
  if (has_stop && tstop <= tn) {
    // An earlier step landed exactly on the stop while returning an interpolated output:
    // the solution up to it is known, so read it off without stepping.
    const int f = api.get_dky(h_.mem, target, 0, h_.y);
    if (f < 0) fail(f, tn, N_VGetArrayPointer(h_.y));
    t_reached = target;
  } else {
    // SUNDIALS 6.4 cannot clear a stop time (nor does a re-init): always set one, far
    // away when there is no kink ahead, so a stale stop never sits on the current time.
    const int f = api.set_stop_time(h_.mem, has_stop ? tstop : 1e300);
    if (f < 0) fail(f, tn, N_VGetArrayPointer(h_.y));
    const int flag = api.evolve(h_.mem, target, h_.y, &t_reached, api.normal);
    if (flag < 0 || pending_) {  // a callback that threw fails the run even if the package coped
      double tcur = t_reached;
      api.get_current_time(h_.mem, &tcur);
      fail(flag < 0 ? flag : api.rhs_fail, tcur, N_VGetArrayPointer(h_.y));
    }
  }
  wall_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double* yp = N_VGetArrayPointer(h_.y);
  std::copy(yp, yp + n, y);
  return has_stop && t_reached >= tstop;
}

void SundialsStepper::reinit(double t, const double* y) {
  std::copy(y, y + sys_.size(), N_VGetArrayPointer(h_.y));
  add_counters(before_reinit_, counters());
  const int f = h_.api.reinit(h_.mem, t, h_.y);
  if (f < 0) fail(f, t, y);
  ++restarts_;
}

SolverStats SundialsStepper::counters() const {
  SolverStats s;
  h_.api.counters(h_.mem, h_.ls != nullptr, s);
  return s;
}

SolverStats SundialsStepper::stats() const {
  SolverStats s = counters();
  add_counters(s, before_reinit_);
  s.restarts = restarts_;
  s.wall_time = wall_;
  return s;
}

}  // namespace hydrolink
