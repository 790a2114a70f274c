// Dormand & Prince's explicit Runge-Kutta 5(4) pair with its free 4th-order dense output,
// one of the Steppers (stepper.hpp), for NON-STIFF systems (the thesis' incompressible
// model). Source: E. Hairer, S. P. Norsett, G. Wanner, Solving Ordinary Differential
// Equations I, 2nd ed., Springer 1993: the coefficients (Table 5.2 of Sec. II.5), error
// estimation and step size selection with the starting step (Sec. II.4), dense output
// (Sec. II.6) and the code DOPRI5 printed there, whose stabilised (PI) step size
// controller, beta = 0.04, is used here (Gustafsson's PI control, Solving ODEs II, Sec. IV.2).
//
// As CVODE: the error test is the weighted RMS norm with weights 1 / (rtol |y_n| + atol s_i)
// (s_i: OdeSystem::tolerance_scales, y_n: the state at the start of the step) and passes
// at <= 1; max_steps counts the steps of one advance() call; it never steps past tstop and
// lands on it exactly, evaluating the step's last stages one ulp before it and, after
// reinit(), the first f one ulp after it, so that each side of an input's kink sees only its
// own slope; rhs() > 0 rejects the step and retries one a quarter as long.
// Allocation-free after construction; the step loop calls nothing but the right-hand side.
//
// Failures (SimulationError with t, flag and the last accepted state):
//   RK_TOO_MUCH_WORK   max_steps steps in one advance() call
//   RK_STEP_TOO_SMALL  the error test kept failing down to a step of round-off size
//   RK_RHS_FAIL        rhs() < 0, rhs() threw, rhs() failed at the current state itself,
//                      or kept failing recoverably down to a step of round-off size
//   RK_ILL_INPUT       an output time behind the last step
#pragma once

#include <exception>
#include <vector>

#include "hydrolink/solvers/stepper.hpp"

namespace hydrolink {

class DormandPrince final : public Stepper {
 public:
  DormandPrince(OdeSystem& system, const SolverOptions& options, double t0, const double* y0);
  bool advance(double tout, double tstop, double* y, double& t_reached) override;
  // Restarts at (t, y) after a kink: f is evaluated afresh one ulp after t (the input seen
  // from the side the next steps are on), the controller forgets its history and the next
  // step tries its last proposal.
  void reinit(double t, const double* y) override;
  SolverStats stats() const override;

 private:
  int call_rhs(double t, const double* y, double* ydot);  // counts, catches exceptions
  void step(double tstop);           // one accepted step from t_, never past tstop
  double initial_step(double tstop);  // Hairer's starting step (Sec. II.4)
  void interpolate(double t, double* y) const;
  [[noreturn]] void fail(const char* flag, const std::string& message);

  OdeSystem& sys_;
  const int n_;
  double rtol_, max_step_;
  long max_steps_;
  std::vector<double> atol_;   // (n) atol times each state's scale
  double t_;                   // s, time of the last accepted step
  std::vector<double> y_, f_;  // (n) state at t_ and f(t_, y_) (first same as last)
  bool have_f_{false};
  bool from_right_{false};     // evaluate the next f one ulp after t_ (a restart at a kink)
  double h_{0.0};              // s, the next step to try (0: not chosen yet)
  double facold_{1e-4};        // the previous accepted step's error (PI controller)
  bool rejected_{false};       // the last step tried was rejected: do not grow
  double t_old_;               // s, start of the last accepted step (dense output on [t_old_, t_])
  bool have_dense_{false};
  std::vector<double> k2_, k3_, k4_, k5_, k6_, k7_, ytmp_, ewt_;  // (n) stages, trial state, weights
  std::vector<double> dense_;  // (5 n) the step's dense-output coefficients
  std::exception_ptr pending_;  // what rhs() threw
  SolverStats stats_;
};

}  // namespace hydrolink
