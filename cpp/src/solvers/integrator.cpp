#include "hydrolink/solvers/integrator.hpp"

#include <cvode/cvode.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <stdexcept>
#include <string>

namespace hydrolink {

namespace {
void cvode_counters(void* m, bool linear_solver, SolverStats& s) {
  CVodeGetNumSteps(m, &s.steps);
  CVodeGetNumRhsEvals(m, &s.rhs_evals);
  CVodeGetNumErrTestFails(m, &s.error_test_failures);
  CVodeGetNumNonlinSolvIters(m, &s.nonlinear_iterations);
  CVodeGetNumNonlinSolvConvFails(m, &s.nonlinear_failures);
  CVodeGetNumLinSolvSetups(m, &s.linear_setups);
  if (linear_solver) {  // BDF
    long nje = 0, nfels = 0;
    CVodeGetNumJacEvals(m, &nje);
    CVodeGetNumLinRhsEvals(m, &nfels);  // difference-quotient Jacobian rhs calls
    s.jac_evals = nje;
    s.rhs_evals += nfels;
  }
}

const SundialsStepper::Api kCvode{
    CVodeSetErrHandlerFn, CVodeSetUserData, CVodeSStolerances, CVodeSVtolerances, CVodeSetMaxNumSteps,
    CVodeSetMaxStep, CVodeSetLinearSolver, CVodeSetJacFn, CVodeSetStopTime, CVodeGetCurrentTime, CVodeGetDky,
    CVode, CVodeReInit, cvode_counters, CVodeGetReturnFlagName, CVodeFree, "CV_UNKNOWN", CV_MEM_FAIL,
    CV_RHSFUNC_FAIL, CV_NORMAL};
}  // namespace

Integrator::Integrator(OdeSystem& system, const SolverOptions& options, double t0, const double* y0)
    : SundialsStepper(kCvode, system, options, t0, y0) {
  // Never a silent Adams run for a method CVODE does not have: make_stepper() picks dopri5.
  if (options.method != Method::kBdf && options.method != Method::kAdams)
    throw std::invalid_argument(std::string("method: expected 'bdf' or 'adams' for CVODE, got '") +
                                method_name(options.method) + "' (make_stepper() chooses the stepper)");
  const bool bdf = options.method == Method::kBdf;
  h_.mem = CVodeCreate(bdf ? CV_BDF : CV_ADAMS, h_.ctx);
  if (!h_.mem) fail(CV_MEM_FAIL, t0, y0);
  check(CVodeInit(h_.mem, rhs_callback, t0, h_.y), t0, y0);
  configure(bdf, t0, y0);
  if (!bdf) {
    // Adams for a non-stiff problem: fixed-point iteration needs no Jacobian.
    h_.nls = SUNNonlinSol_FixedPoint(h_.y, 0, h_.ctx);
    if (!h_.nls) fail(CV_MEM_FAIL, t0, y0);
    check(CVodeSetNonlinearSolver(h_.mem, h_.nls), t0, y0);
  }
}

}  // namespace hydrolink
