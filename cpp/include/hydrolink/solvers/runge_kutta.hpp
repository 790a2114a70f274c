// Dormand & Prince's explicit Runge-Kutta 5(4) pair with its free 4th-order dense output,
// one of the Steppers (stepper.hpp), for NON-STIFF systems (the thesis' incompressible
// model). Source: E. Hairer, S. P. Norsett, G. Wanner, Solving Ordinary Differential
// Equations I, 2nd ed., Springer 1993: the coefficients (Table 5.2 of Sec. II.5), error
// estimation and step size selection with the starting step (Sec. II.4), dense output
// (Sec. II.6) and the code DOPRI5 printed there, whose stabilised (PI) step size
// controller, beta = 0.04, is used here (Gustafsson's PI control, Solving ODEs II, Sec. IV.2).
//
// The error test is CVODE's weighted RMS norm with weights 1 / (rtol |y_n| + atol s_i)
// (s_i: OdeSystem::tolerance_scales, y_n: the state at the start of the step) and passes
// at <= 1; rhs() > 0 rejects the step and retries one a quarter as long. The driver, the
// landing on tstop, the restart at kinks, max_steps and the failure flags RK_TOO_MUCH_WORK,
// RK_STEP_TOO_SMALL, RK_RHS_FAIL (rhs() < 0, rhs() threw, rhs() failed at the current
// state itself, or kept failing recoverably down to a step of round-off size) and
// RK_ILL_INPUT are the one-step methods' shared ones (one_step_method.hpp).
// Allocation-free after construction; the step loop calls nothing but the right-hand side.
#pragma once

#include <vector>

#include "hydrolink/solvers/one_step_method.hpp"

namespace hydrolink {

class DormandPrince final : public OneStepMethod {
 public:
  DormandPrince(OdeSystem& system, const SolverOptions& options, double t0, const double* y0);

 private:
  void step(double tstop) override;  // one accepted step from t_, never past tstop
  void interpolate(double t, double* y) const override;
  // After a kink: f afresh (from the right), the PI controller's history forgotten; the
  // next step tries its last proposal.
  void restart() override;

  std::vector<double> f_;      // (n) f(t_, y_) (first same as last)
  bool have_f_{false};
  double facold_{1e-4};        // the previous accepted step's error (PI controller)
  std::vector<double> k2_, k3_, k4_, k5_, k6_, k7_, ewt_;  // (n) stages, weights
  Eigen::VectorXd ytmp_;       // (n) the trial state (swapped with y_ on acceptance)
  std::vector<double> dense_;  // (5 n) the step's dense-output coefficients
};

}  // namespace hydrolink
