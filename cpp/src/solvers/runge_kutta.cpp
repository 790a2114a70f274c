#include "hydrolink/solvers/runge_kutta.hpp"


namespace hydrolink {

using namespace dormand_prince;

namespace {
// The 4th-order continuous extension (Sec. II.6; DOPRI5's CONTD5).
constexpr double d1 = -12715105075.0 / 11282082432, d3 = 87487479700.0 / 32700410799,
                 d4 = -10690763975.0 / 1880347072, d5 = 701980252875.0 / 199316789632,
                 d6 = -1453857185.0 / 822651844, d7 = 69997945.0 / 29380423;
}  // namespace

DormandPrince::DormandPrince(OdeSystem& system, const SolverOptions& options, double t0, const double* y0)
    : ExplicitPair(system, options, t0, y0) {}

namespace {
// form_dense's loop with every array restrict-qualified (the rows of dense_ do not overlap,
// nor the stages), so that GCC vectorises it without testing the pointers for overlap.
void contd5(int n, double h, const double* __restrict y, const double* __restrict yt, const double* __restrict k1,
            const double* __restrict k3, const double* __restrict k4, const double* __restrict k5,
            const double* __restrict k6, const double* __restrict k7, double* __restrict c0, double* __restrict c1,
            double* __restrict c2, double* __restrict c3, double* __restrict c4) {
  for (int i = 0; i < n; ++i) {
    const double dy = yt[i] - y[i], bspl = h * k1[i] - dy;
    c0[i] = y[i];
    c1[i] = dy;
    c2[i] = bspl;
    c3[i] = dy - h * k7[i] - bspl;
    c4[i] = h * (d1 * k1[i] + d3 * k3[i] + d4 * k4[i] + d5 * k5[i] + d6 * k6[i] + d7 * k7[i]);
  }
}
}  // namespace

void DormandPrince::form_dense(double h, const double* y, const double* yt, const double* const* k) {
  // Dense output on [t_, t_new] (DOPRI5's CONTD5 coefficients).
  const size_t n = static_cast<size_t>(n_);
  double* dc = dense_.data();
  contd5(n_, h, y, yt, k[0], k[2], k[3], k[4], k[5], k[6], dc, dc + n, dc + 2 * n, dc + 3 * n, dc + 4 * n);
}

}  // namespace hydrolink
