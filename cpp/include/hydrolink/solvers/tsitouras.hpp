// Tsitouras' explicit Runge-Kutta 5(4) pair "Tsit5" with its free 4th-order dense output,
// one of the Steppers (stepper.hpp), for NON-STIFF systems (the thesis' incompressible
// model). Source: Ch. Tsitouras, "Runge-Kutta pairs of order 5(4) satisfying only the
// first column simplifying assumption", Computers & Mathematics with Applications 62
// (2011) 770-775 (the pair of its Table 1 and the continuous extension of Sec. 4); the
// double-precision values as SciML's OrdinaryDiffEq.jl tabulates them (Tsit5 tableau and
// interpolant). Seven stages, first same as last (six right-hand sides a step, as
// Dormand-Prince 5(4)), with smaller leading error coefficients: fewer steps at the same
// tolerances on the thesis' model (docs/performance.md, "The default method").
//
// Error test, step-size control (the stabilised PI controller of DOPRI5, beta = 0.04), the
// starting step and the failures (flags RK_*) are those of runge_kutta.hpp's Dormand-Prince
// pair; the driver, the landing on tstop and the restart at kinks are the one-step methods'
// (one_step_method.hpp). Allocation-free after construction.
#pragma once

#include <vector>

#include "hydrolink/solvers/one_step_method.hpp"

namespace hydrolink {

class Tsitouras5 final : public OneStepMethod {
 public:
  Tsitouras5(OdeSystem& system, const SolverOptions& options, double t0, const double* y0);

 private:
  void step(double tstop) override;  // one accepted step from t_, never past tstop
  // y(t_old_ + theta h) = y_old + h sum_i b_i(theta) k_i (Tsitouras 2011, Sec. 4).
  void interpolate(double t, double* y) const override;
  void restart() override;  // after a kink: f afresh (from the right), the controller's history forgotten

  std::vector<double> f_;   // (n) f(t_, y_) (first same as last)
  bool have_f_{false};
  double facold_{1e-4};     // the previous accepted step's error (PI controller)
  std::vector<double> k2_, k3_, k4_, k5_, k6_, k7_, ewt_;  // (n) stages, weights
  Eigen::VectorXd ytmp_;    // (n) the trial state (swapped with y_ on acceptance)
  std::vector<double> dense_;  // (5 n) the last step's y_old and its dense output's coefficients in theta
};

}  // namespace hydrolink
