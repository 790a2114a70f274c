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

void DormandPrince::form_dense(double h, const double* y, const double* yt, const double* const* k) {
  // Dense output on [t_, t_new] (DOPRI5's CONTD5 coefficients).
  const int n = n_;
  const double *k1 = k[0], *k3 = k[2], *k4 = k[3], *k5 = k[4], *k6 = k[5], *k7 = k[6];
  double* dc = dense_.data();
  for (int i = 0; i < n; ++i) {
    const double dy = yt[i] - y[i], bspl = h * k1[i] - dy;
    dc[i] = y[i];
    dc[n + i] = dy;
    dc[2 * n + i] = bspl;
    dc[3 * n + i] = dy - h * k7[i] - bspl;
    dc[4 * n + i] = h * (d1 * k1[i] + d3 * k3[i] + d4 * k4[i] + d5 * k5[i] + d6 * k6[i] + d7 * k7[i]);
  }
}

void DormandPrince::interpolate(double t, double* y) const {
  const int n = n_;
  const double theta = (t - t_old_) / (t_ - t_old_);
  const double* dc = dense_.data();
  for (int i = 0; i < n; ++i) y[i] = value(dc[i], dc[n + i], dc[2 * n + i], dc[3 * n + i], dc[4 * n + i], theta);
}

size_t DormandPrince::dense_outputs(const double* times, size_t k, size_t end, const OutputRows& rows) {
  return fill_outputs(times, k, end, rows, [](double c0, double c1, double c2, double c3, double c4, double theta) {
    return value(c0, c1, c2, c3, c4, theta);  // inlined into the loop (a lambda, not a pointer)
  });
}

}  // namespace hydrolink
