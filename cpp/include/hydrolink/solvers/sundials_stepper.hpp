// The adapter shared by the SUNDIALS steppers (stepper.hpp): CVODE's Integrator
// (integrator.hpp) and ARKODE's ArkodeDirk (arkode_dirk.hpp). It owns what does not depend
// on the package:
//   - one SUNContext per run (thread-safe runs), the state vector, the dense matrix and
//     linear solver, the package's memory, all freed in one place;
//   - the callbacks: the right-hand side and Jacobian, which catch every exception (none
//     crosses SUNDIALS' C stack) and, once one has thrown, fail every later call (SUNDIALS
//     treats some failures as recoverable and would otherwise retry with smaller steps and
//     maybe carry on, and an exception must end the run, never vanish); the error handler
//     that keeps the package's last message for the SimulationError;
//   - the options: the tolerances (atol times each state's OdeSystem::tolerance_scales),
//     max_steps per advance() call, max_step, the analytic Jacobian unless
//     difference quotients are asked for or the system has none;
//   - advance() with tstop, reinit() at kinks, the counters summed over re-initialisations
//     and the wall time; failures as SimulationError with the package's flag name.
// The package's own functions come in a table (Api), one per package, since CVODE's and
// ARKStep's setters and getters have the same signatures; what differs (creation, method
// choice, re-initialisation, the counters) is the owner's constructor and the table's
// reinit/counters entries.
#pragma once

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nonlinearsolver.h>
#include <sundials/sundials_nvector.h>

#include <exception>
#include <string>

#include "hydrolink/solvers/stepper.hpp"

namespace hydrolink {

class SundialsStepper : public Stepper {
 public:
  using ErrFn = void (*)(int, const char*, const char*, char*, void*);
  using JacFn = int (*)(sunrealtype, N_Vector, N_Vector, SUNMatrix, void*, N_Vector, N_Vector, N_Vector);
  using RhsFn = int (*)(sunrealtype, N_Vector, N_Vector, void*);
  // One package's functions (CVODE's CVode*, ARKODE's ARKStep*).
  struct Api {
    int (*set_err_handler)(void*, ErrFn, void*);
    int (*set_user_data)(void*, void*);
    int (*ss_tolerances)(void*, sunrealtype, sunrealtype);
    int (*sv_tolerances)(void*, sunrealtype, N_Vector);
    int (*set_max_num_steps)(void*, long);
    int (*set_max_step)(void*, sunrealtype);
    int (*set_linear_solver)(void*, SUNLinearSolver, SUNMatrix);
    int (*set_jac_fn)(void*, JacFn);
    int (*set_stop_time)(void*, sunrealtype);
    int (*get_current_time)(void*, sunrealtype*);
    int (*get_dky)(void*, sunrealtype, int, N_Vector);
    int (*evolve)(void*, sunrealtype, N_Vector, sunrealtype*, int);
    int (*reinit)(void*, sunrealtype, N_Vector);
    // The package's counters since the last (re)init; linear_solver: one is attached.
    void (*counters)(void*, bool linear_solver, SolverStats&);
    char* (*return_flag_name)(long);  // malloc'd by SUNDIALS 6.4: ours to free
    void (*free)(void**);
    const char* unknown_flag;  // "CV_UNKNOWN"
    int mem_fail, rhs_fail;    // CV_MEM_FAIL, CV_RHSFUNC_FAIL
    int normal;                // CV_NORMAL: return at tout, interpolated
  };

  ~SundialsStepper() override = default;
  SundialsStepper(const SundialsStepper&) = delete;
  SundialsStepper& operator=(const SundialsStepper&) = delete;

  // Integrates to tout, never stepping past tstop (pass +inf for none); y at the returned
  // time. Returns true if it returned at tstop (<= tout). Throws SimulationError, also for
  // an exception thrown by a callback (even one the package recovered from).
  bool advance(double tout, double tstop, double* y, double& t_reached) final;
  // Restart at (t, y): after a kink the old history is invalid (CVODE: order 1 again).
  void reinit(double t, const double* y) final;
  SolverStats stats() const final;

  // The callbacks, user data = the SundialsStepper.
  static int rhs_callback(sunrealtype t, N_Vector y, N_Vector ydot, void* user);
  static int jacobian_callback(sunrealtype t, N_Vector y, N_Vector, SUNMatrix j, void* user, N_Vector, N_Vector,
                               N_Vector);

 protected:
  // Validates the options, makes the context and the state vector holding y0.
  SundialsStepper(const Api& api, OdeSystem& system, const SolverOptions& options, double t0, const double* y0);
  // After the owner has created and initialised mem_ (its CVodeCreate + CVodeInit): the error
  // handler, user data, tolerances, max_steps, max_step and, if newton, the dense linear
  // solver with the analytic Jacobian where there is one and it is asked for.
  void configure(bool newton, double t0, const double* y0);
  // A negative flag from set-up ends the run (SimulationError at (t0, y0)).
  void check(int flag, double t0, const double* y0);
  [[noreturn]] void fail(int flag, double t, const double* y);

  // The handles, freed in reverse order of creation whatever throws while they are made.
  struct Handles {
    const Api& api;
    SUNContext ctx{nullptr};
    N_Vector y{nullptr};
    SUNMatrix a{nullptr};
    SUNLinearSolver ls{nullptr};
    SUNNonlinearSolver nls{nullptr};
    void* mem{nullptr};
    explicit Handles(const Api& a_) : api(a_) {}
    ~Handles();
    Handles(const Handles&) = delete;
    Handles& operator=(const Handles&) = delete;
  };

  OdeSystem& sys_;
  const SolverOptions opt_;
  Handles h_;

 private:
  SolverStats counters() const;  // the package's counters since the last (re)init
  std::exception_ptr pending_;   // exception thrown inside a callback
  std::string message_;          // the package's last error message
  long restarts_{0};
  double wall_{0.0};
  SolverStats before_reinit_;  // a re-init zeroes the package's counters: keep the sum here
  static void error_callback(int, const char*, const char*, char* msg, void* user);
  // Runs call(system) for a callback: exceptions caught into pending_; after one, fails.
  template <class Call>
  static int guarded(void* user, Call call);
};

}  // namespace hydrolink
