#include "hydrolink/solvers/arkode_dirk.hpp"

#include <arkode/arkode_arkstep.h>

namespace hydrolink {

namespace {
void arkstep_counters(void* m, bool, SolverStats& s) {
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
}

int arkstep_reinit(void* m, sunrealtype t, N_Vector y) {
  return ARKStepReInit(m, nullptr, SundialsStepper::rhs_callback, t, y);  // all implicit
}

const SundialsStepper::Api kArkStep{
    ARKStepSetErrHandlerFn, ARKStepSetUserData, ARKStepSStolerances, ARKStepSVtolerances, ARKStepSetMaxNumSteps,
    ARKStepSetMaxStep, ARKStepSetLinearSolver, ARKStepSetJacFn, ARKStepSetStopTime, ARKStepGetCurrentTime,
    ARKStepGetDky, ARKStepEvolve, arkstep_reinit, arkstep_counters, ARKStepGetReturnFlagName, ARKStepFree,
    "ARK_UNKNOWN", ARK_MEM_FAIL, ARK_RHSFUNC_FAIL, ARK_NORMAL};
}  // namespace

ArkodeDirk::ArkodeDirk(OdeSystem& system, const SolverOptions& options, double t0, const double* y0)
    : SundialsStepper(kArkStep, system, options, t0, y0) {
  h_.mem = ARKStepCreate(nullptr, rhs_callback, t0, h_.y, h_.ctx);  // all implicit
  configure(true, t0, y0);
  check(ARKStepSetTableNum(h_.mem, ARKODE_ARK548L2SA_DIRK_8_4_5, ARKODE_ERK_NONE), t0, y0);
}

}  // namespace hydrolink
