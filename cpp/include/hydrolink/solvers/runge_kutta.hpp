// Dormand & Prince's explicit Runge-Kutta 5(4) pair with its free 4th-order dense output,
// one of the Steppers (stepper.hpp), for NON-STIFF systems (the thesis' incompressible
// model). Source: E. Hairer, S. P. Norsett, G. Wanner, Solving Ordinary Differential
// Equations I, 2nd ed., Springer 1993: the coefficients (Table 5.2 of Sec. II.5), error
// estimation and step size selection with the starting step (Sec. II.4), dense output
// (Sec. II.6) and the code DOPRI5 printed there, whose stabilised (PI) step size
// controller, beta = 0.04, is used here (Gustafsson's PI control, Solving ODEs II, Sec. IV.2).
//
// The step (stages, error test in CVODE's weighted RMS norm, PI control) is the explicit
// pairs' one (explicit_pair.hpp); rhs() > 0 rejects the step and retries one a quarter as
// long. The driver, the
// landing on tstop, the restart at kinks, max_steps and the failure flags RK_TOO_MUCH_WORK,
// RK_STEP_TOO_SMALL, RK_RHS_FAIL (rhs() < 0, rhs() threw, rhs() failed at the current
// state itself, or kept failing recoverably down to a step of round-off size) and
// RK_ILL_INPUT are the one-step methods' shared ones (one_step_method.hpp).
// Allocation-free after construction; the step loop calls nothing but the right-hand side.
#pragma once

#include <vector>

#include "hydrolink/solvers/explicit_pair.hpp"

namespace hydrolink {

namespace dormand_prince {
// Dormand-Prince 5(4), Hairer, Norsett & Wanner, Solving ODEs I, Table II.5.2 (as in DOPRI5).
inline constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
inline constexpr double a21 = 1.0 / 5;
inline constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
inline constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
inline constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
inline constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                        a65 = -5103.0 / 18656;
// The 5th-order solution (b_i = a7i: first same as last).
inline constexpr double a71 = 35.0 / 384, a73 = 500.0 / 1113, a74 = 125.0 / 192, a75 = -2187.0 / 6784, a76 = 11.0 / 84;
// Its difference from the embedded 4th-order one: the local error estimate.
inline constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200, e6 = 22.0 / 525,
                 e7 = -1.0 / 40;

// The pair as the explicit pairs' step takes it (explicit_pair.hpp).
inline constexpr ExplicitPairTableau tableau{
    {0.0, c2, c3, c4, c5, 1.0, 1.0},
    {{{},
      {a21},
      {a31, a32},
      {a41, a42, a43},
      {a51, a52, a53, a54},
      {a61, a62, a63, a64, a65},
      {a71, 0.0, a73, a74, a75, a76}}},
    {e1, 0.0, e3, e4, e5, e6, e7}};
}  // namespace dormand_prince

namespace dormand_prince {
// A state's dense output at theta from its five coefficients (CONTD5's form).
struct DenseForm {
  template <class V>
  static V value(const V& c0, const V& c1, const V& c2, const V& c3, const V& c4, double theta) {
    const double theta1 = 1.0 - theta;
    return c0 + theta * (c1 + theta1 * (c2 + theta * (c3 + theta1 * c4)));
  }
};
}  // namespace dormand_prince

class DormandPrince final : public ExplicitPair<dormand_prince::tableau, dormand_prince::DenseForm> {
 public:
  DormandPrince(OdeSystem& system, const SolverOptions& options, double t0, const double* y0);

 private:
  void form_dense(double h, const double* y, const double* yt, const double* const* k) override;  // DOPRI5's CONTD5
};

}  // namespace hydrolink
