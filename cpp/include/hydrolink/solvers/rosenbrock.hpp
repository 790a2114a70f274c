// Rodas5P, a linearly implicit (Rosenbrock-Wanner) 5(4) method, stiffly accurate and
// L-stable, with its 4th-order dense output, one of the Steppers (stepper.hpp), for STIFF
// systems (the compressible fidelity). Source of the method and
// its coefficients: G. Steinebach, "Construction of Rosenbrock-Wanner method Rodas5P and
// numerical benchmarks within the Julia Differential Equations package", BIT Numerical
// Mathematics 63, 27 (2023); the coefficients in the W-transformed form of
// OrdinaryDiffEq.jl's Rodas5PTableau (SciML), to 16 digits. Why it is here: CVODE's BDF of
// orders 3-5 is not A-stable near the imaginary axis, and the compressible model's oil
// columns ring at 130 Hz with a damping ratio of 0.02, so BDF's step stays at the
// stability limit (about 0.7 ms) whatever the tolerance (docs/performance.md, "What bounds
// the stiff step"); an L-stable one-step method has no such limit.
//
// The Jacobian: the system's analytic one, or forward differences (jacobian =
// kFiniteDifference, or a system without one: self-levelling). One step from (t, y) with h: W = I/(gamma h) - J(t, y), one LU; eight stages
//   W k_i = f(t + c_i h, y + sum_j a_ij k_j) + d_i h df/dt + sum_j (C_ij / h) k_j,
// y_new = the last stage's argument + k_8, the local error estimate k_8 (the stiffly
// accurate pair). df/dt by a forward difference in t inside the step. The driver (max_steps,
// tstop, reinit() at kinks), the weights and the failure flags are the one-step methods'
// shared ones (one_step_method.hpp), with flags RODAS_*: RODAS_TOO_MUCH_WORK,
// RODAS_STEP_TOO_SMALL, RODAS_RHS_FAIL (also a failed Jacobian), RODAS_ILL_INPUT, and its
// own RODAS_SINGULAR (W not invertible). Allocation-free after construction.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "hydrolink/solvers/one_step_method.hpp"

namespace hydrolink {

class Rodas5P final : public OneStepMethod {
 public:
  Rodas5P(OdeSystem& system, const SolverOptions& options, double t0, const double* y0);

 private:
  int call_jacobian(double t, const double* y);  // into jac_; counts, catches exceptions
  void step(double tstop) override;
  // The step for n = N at compile time (Eigen::Dynamic: any n): step() picks N.
  template <int N>
  void step_n(double tstop);
  void interpolate(double t, double* y) const override;

  Eigen::VectorXd f0_, dfdt_, u_, fu_, rhs_, ynew_;
  Eigen::MatrixXd k_;        // (n, 8) the stages
  Eigen::MatrixXd jac_, w_;  // (n, n); w_ holds W's LU factors after the step's lu_factor
  std::vector<int> piv_;     // (n) the LU's row interchanges
  Eigen::MatrixXd dense_;    // (n, 4): y_old, then the three dense-output vectors
  bool fd_jacobian_;         // difference quotients: asked for, or the system has no Jacobian
};

}  // namespace hydrolink
