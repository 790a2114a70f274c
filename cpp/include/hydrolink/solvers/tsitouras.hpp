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
// The step (stages, error test, the stabilised PI controller of DOPRI5, beta = 0.04), the
// starting step and the failures (flags RK_*) are the explicit pairs' (explicit_pair.hpp),
// as for Dormand-Prince; the driver, the landing on tstop and the restart at kinks are the
// one-step methods' (one_step_method.hpp). Allocation-free after construction.
#pragma once

#include "hydrolink/solvers/explicit_pair.hpp"

namespace hydrolink {

namespace tsitouras {
// Tsitouras (2011), Table 1: the nodes c_i, the coefficients a_ij and the 5th-order weights
// b_i = a_7i (first same as last), in double precision (OrdinaryDiffEq.jl's Tsit5 tableau).
inline constexpr double c2 = 0.161, c3 = 0.327, c4 = 0.9, c5 = 0.9800255409045097;
inline constexpr double a21 = 0.161;
inline constexpr double a31 = -0.008480655492356989, a32 = 0.335480655492357;
inline constexpr double a41 = 2.8971530571054935, a42 = -6.359448489975075, a43 = 4.3622954328695815;
inline constexpr double a51 = 5.325864828439257, a52 = -11.748883564062828, a53 = 7.4955393428898365,
                        a54 = -0.09249506636175525;
inline constexpr double a61 = 5.86145544294642, a62 = -12.92096931784711, a63 = 8.159367898576159,
                        a64 = -0.071584973281401, a65 = -0.028269050394068383;
inline constexpr double a71 = 0.09646076681806523, a72 = 0.01, a73 = 0.4798896504144996, a74 = 1.379008574103742,
                        a75 = -3.290069515436081, a76 = 2.324710524099774;
// b_i - b^_i: the local error estimate against the embedded 4th-order solution.
inline constexpr double e1 = -0.00178001105222577714, e2 = -0.0008164344596567469, e3 = 0.007880878010261995,
                 e4 = -0.1447110071732629, e5 = 0.5823571654525552, e6 = -0.45808210592918697,
                 e7 = 0.015151515151515152;

// The pair as the explicit pairs' step takes it (explicit_pair.hpp).
inline constexpr ExplicitPairTableau tableau{
    {0.0, c2, c3, c4, c5, 1.0, 1.0},
    {{{},
      {a21},
      {a31, a32},
      {a41, a42, a43},
      {a51, a52, a53, a54},
      {a61, a62, a63, a64, a65},
      {a71, a72, a73, a74, a75, a76}}},
    {e1, e2, e3, e4, e5, e6, e7}};
}  // namespace tsitouras

namespace tsitouras {
// y(t_old_ + theta h) = y_old + h sum_i b_i(theta) k_i (Tsitouras 2011, Sec. 4), kept as a
// polynomial in theta per state: a state's dense output from its five coefficients (Horner).
struct DenseForm {
  template <class V>
  static V value(const V& c0, const V& c1, const V& c2, const V& c3, const V& c4, double th) {
    return c0 + th * (c1 + th * (c2 + th * (c3 + th * c4)));
  }
};
}  // namespace tsitouras

class Tsitouras5 final : public ExplicitPair<tsitouras::tableau, tsitouras::DenseForm> {
 public:
  Tsitouras5(OdeSystem& system, const SolverOptions& options, double t0, const double* y0);

 private:
  void form_dense(double h, const double* y, const double* yt, const double* const* k) override;
};

}  // namespace hydrolink
