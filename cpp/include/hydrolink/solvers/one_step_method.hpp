// The driver shared by the embedded one-step methods with dense output, one of the
// Steppers (stepper.hpp): Dormand-Prince 5(4) (runge_kutta.hpp) and Rodas5P
// (rosenbrock.hpp). It owns what does not depend on the method's stages:
//   - advance(): steps until the output time is passed, never past tstop (landing on it
//     exactly), and reads the output off the method's dense output; at most max_steps
//     steps per call;
//   - reinit() at a kink: the next f is evaluated one ulp after it (each side of an input's
//     kink sees only its own slope), the controller forgets its history, the dense output
//     is void until the next step;
//   - the tolerances (atol times each state's OdeSystem::tolerance_scales), the right-hand
//     side call that counts and catches exceptions, the step-size bookkeeping (the step to
//     try clipped to max_step and tstop, rejections, acceptance) and the counters;
//   - the failures, SimulationError with t, the last accepted state and the flag
//     <prefix>_TOO_MUCH_WORK (max_steps in one advance() call), <prefix>_STEP_TOO_SMALL
//     (the error test kept failing down to a step of round-off size), <prefix>_RHS_FAIL,
//     <prefix>_ILL_INPUT (an output time behind the last step); prefix "RK" or "RODAS".
// A method supplies step() (one accepted step, its error test and step-size law) and
// interpolate() (its continuous extension on [t_old_, t_]). One virtual call per step and
// per output: when this base replaced the methods' own copies of the driver, CPU time
// (best of 20, IC-3) stayed 1.36-1.55 ms for a 10 s dopri5 run recording q only and
// 13-14 ms for a 2 s compressible rodas5p run, and every output and counter bit-identical.
#pragma once

#include <Eigen/Core>
#include <exception>
#include <string>

#include "hydrolink/solvers/stepper.hpp"

namespace hydrolink {

class OneStepMethod : public Stepper {
 public:
  bool advance(double tout, double tstop, double* y, double& t_reached) final;
  void reinit(double t, const double* y) final;
  SolverStats stats() const final { return stats_; }

 protected:
  // flag_prefix: a string literal, "RK" or "RODAS".
  OneStepMethod(OdeSystem& system, const SolverOptions& options, double t0, const double* y0,
                const char* flag_prefix);

  // One accepted step from t_, never past tstop: ends with accept().
  virtual void step(double tstop) = 0;
  // The dense output at t in [t_old_, t_] (have_dense_).
  virtual void interpolate(double t, double* y) const = 0;
  // What the method itself forgets at a restart (beyond the state this class resets).
  virtual void restart() {}

  int call_rhs(double t, const double* y, double* ydot);  // counts, catches exceptions
  // Throws the run's SimulationError with flag <prefix>_<what> (what: "RHS_FAIL", ...).
  [[noreturn]] void fail(const char* what, const std::string& message);
  // <prefix>_RHS_FAIL with `what` and the model's failure_cause().
  [[noreturn]] void fail_rhs(const std::string& what);

  // Where the step's first f is evaluated: one ulp after t_ right after a restart at a kink.
  double start_time() const;
  // The starting step's first guess, Hairer, Norsett & Wanner I, Sec. II.4: 0.01 |y| / |f|
  // in the weighted RMS norm (1e-6 s if either is tiny), f = f(t_, y_); |f| into f_norm.
  double starting_step(const double* f, double* f_norm = nullptr) const;
  // The explicit methods' starting step (Sec. II.4): that first guess, refined by one Euler
  // step's estimate of y'' for a method of the given order, within max_step and tstop;
  // f = f(t_, y_), y_scratch and f_scratch (n each) are overwritten. Dormand-Prince 5(4)
  // and Tsitouras 5(4).
  double explicit_starting_step(double tstop, const double* f, double* y_scratch, double* f_scratch, int order);
  // The explicit 5(4) pairs' error test and step control: DOPRI5's stabilised PI controller
  // (Hairer, Norsett & Wanner I, Sec. II.4; Gustafsson's PI control, II, Sec. IV.2), beta
  // 0.04. err: the step's weighted RMS error estimate, facold: the previous accepted step's.
  // False: the step of size h is rejected (reject() called with the next size to try);
  // true: accepted, h_next the next step to try, facold updated.
  bool pi_step_control(double err, double h, double& facold, double& h_next);
  // What an explicit 5(4) pair's step begins with: f = f(t_, y_) if not had (first same as
  // last: only at the start and after a restart), the starting step if none is chosen yet
  // (scratch as explicit_starting_step) and the error weights 1 / (rtol |y_n| + atol_i).
  void explicit_step_start(double tstop, double* f, bool& have_f, double* y_scratch, double* f_scratch, double* ewt);

  struct Span {
    double h;      // s, the step to try: h_ clipped to max_step and to tstop
    double t_new;  // s, its end (tstop exactly when clipped)
    double t_end;  // s, where its last stages are evaluated: one ulp before a stop it lands on
  };
  // Fails if h_ no longer changes t (Hairer's test): <prefix>_RHS_FAIL if recoverable RHS
  // failures shrank it (rhs_cause non-empty), else <prefix>_STEP_TOO_SMALL. Then the span.
  Span next_span(double tstop, const std::string& rhs_cause);
  // A rejected step (error test, overflow): the next one tried is h_next, without growth after.
  void reject(double h_next);
  // A recoverable RHS failure (rhs() > 0) in a step of size h: reject, retry a quarter as
  // long (as CVODE), remember the model's cause for the message if it comes to nothing.
  void reject_rhs_failure(double h, std::string& rhs_cause);
  // An accepted step to t_new (y_ already the new state, the dense output set); h_next the
  // next step to try (clipped to max_step here).
  void accept(double t_new, double h_next);

  OdeSystem& sys_;
  const int n_;
  const double rtol_, max_step_;
  const long max_steps_;
  Eigen::VectorXd atol_;  // (n) atol times each state's scale
  double t_;              // s, time of the last accepted step
  double t_old_;          // s, start of the last accepted step (dense output on [t_old_, t_])
  Eigen::VectorXd y_;     // (n) state at t_
  double h_{0.0};         // s, the next step to try (0: not chosen yet)
  bool rejected_{false};  // the last step tried was rejected: do not grow
  bool have_dense_{false};
  bool from_right_{false};  // evaluate the next f one ulp after t_ (a restart at a kink)
  std::exception_ptr pending_;  // what a callback threw
  SolverStats stats_;

 private:
  const char* prefix_;
};

}  // namespace hydrolink
