#include "hydrolink/solvers/runge_kutta.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace hydrolink {

namespace {
// Dormand-Prince 5(4), Hairer, Norsett & Wanner, Solving ODEs I, Table II.5.2 (as in DOPRI5).
constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
constexpr double a21 = 1.0 / 5;
constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                 a65 = -5103.0 / 18656;
// The 5th-order solution (b_i = a7i: first same as last).
constexpr double a71 = 35.0 / 384, a73 = 500.0 / 1113, a74 = 125.0 / 192, a75 = -2187.0 / 6784, a76 = 11.0 / 84;
// Its difference from the embedded 4th-order one: the local error estimate.
constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200, e6 = 22.0 / 525,
                 e7 = -1.0 / 40;
// The 4th-order continuous extension (Sec. II.6; DOPRI5's CONTD5).
constexpr double d1 = -12715105075.0 / 11282082432, d3 = 87487479700.0 / 32700410799,
                 d4 = -10690763975.0 / 1880347072, d5 = 701980252875.0 / 199316789632,
                 d6 = -1453857185.0 / 822651844, d7 = 69997945.0 / 29380423;
// Step size control: DOPRI5's stabilised PI controller (OneStepMethod::pi_step_control).
}  // namespace

DormandPrince::DormandPrince(OdeSystem& system, const SolverOptions& options, double t0, const double* y0)
    : OneStepMethod(system, options, t0, y0, "RK"),
      f_(n_),
      k2_(n_), k3_(n_), k4_(n_), k5_(n_), k6_(n_), k7_(n_), ewt_(n_),
      ytmp_(n_),
      dense_(5 * static_cast<size_t>(n_)) {}

void DormandPrince::step(double tstop) {
  const int n = n_;
  explicit_step_start(tstop, f_.data(), have_f_, ytmp_.data(), k2_.data(), ewt_.data());
  const double* y = y_.data();
  const double* k1 = f_.data();
  double *k2 = k2_.data(), *k3 = k3_.data(), *k4 = k4_.data(), *k5 = k5_.data(), *k6 = k6_.data(),
         *k7 = k7_.data(), *yt = ytmp_.data();
  std::string rhs_cause;  // set when a recoverable RHS failure rejected a step of this one
  for (;;) {
    const Span span = next_span(tstop, rhs_cause);
    const double h = span.h, t_end = span.t_end;
    int r = 0;
    for (int i = 0; i < n; ++i) yt[i] = y[i] + h * a21 * k1[i];
    r = call_rhs(t_ + c2 * h, yt, k2);
    if (r == 0) {
      for (int i = 0; i < n; ++i) yt[i] = y[i] + h * (a31 * k1[i] + a32 * k2[i]);
      r = call_rhs(t_ + c3 * h, yt, k3);
    }
    if (r == 0) {
      for (int i = 0; i < n; ++i) yt[i] = y[i] + h * (a41 * k1[i] + a42 * k2[i] + a43 * k3[i]);
      r = call_rhs(t_ + c4 * h, yt, k4);
    }
    if (r == 0) {
      for (int i = 0; i < n; ++i) yt[i] = y[i] + h * (a51 * k1[i] + a52 * k2[i] + a53 * k3[i] + a54 * k4[i]);
      r = call_rhs(t_ + c5 * h, yt, k5);
    }
    if (r == 0) {
      for (int i = 0; i < n; ++i)
        yt[i] = y[i] + h * (a61 * k1[i] + a62 * k2[i] + a63 * k3[i] + a64 * k4[i] + a65 * k5[i]);
      r = call_rhs(t_end, yt, k6);
    }
    if (r == 0) {
      for (int i = 0; i < n; ++i)
        yt[i] = y[i] + h * (a71 * k1[i] + a73 * k3[i] + a74 * k4[i] + a75 * k5[i] + a76 * k6[i]);
      r = call_rhs(t_end, yt, k7);
    }
    if (r < 0) fail_rhs("the right-hand side failed");
    if (r > 0) {  // recoverable: reject and retry a shorter step
      reject_rhs_failure(h, rhs_cause);
      continue;
    }
    double err = 0.0;
    for (int i = 0; i < n; ++i) {
      const double e = h * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] + e7 * k7[i]) * ewt_[i];
      err += e * e;
    }
    err = std::sqrt(err / n);
    double h_new = 0.0;
    if (!pi_step_control(err, h, facold_, h_new)) continue;
    // Dense output on [t_, t_new] (DOPRI5's CONTD5 coefficients).
    double* dc = dense_.data();
    for (int i = 0; i < n; ++i) {
      const double dy = yt[i] - y[i], bspl = h * k1[i] - dy;
      dc[i] = y[i];
      dc[n + i] = dy;
      dc[2 * n + i] = bspl;
      dc[3 * n + i] = dy - h * k7[i] - bspl;
      dc[4 * n + i] = h * (d1 * k1[i] + d3 * k3[i] + d4 * k4[i] + d5 * k5[i] + d6 * k6[i] + d7 * k7[i]);
    }
    y_.swap(ytmp_);
    std::swap(f_, k7_);  // first same as last: f(t_new, y_new) starts the next step
    accept(span.t_new, h_new);
    return;
  }
}

void DormandPrince::interpolate(double t, double* y) const {
  const int n = n_;
  const double theta = (t - t_old_) / (t_ - t_old_), theta1 = 1.0 - theta;
  const double* dc = dense_.data();
  for (int i = 0; i < n; ++i)
    y[i] = dc[i] + theta * (dc[n + i] + theta1 * (dc[2 * n + i] + theta * (dc[3 * n + i] + theta1 * dc[4 * n + i])));
}

void DormandPrince::restart() {
  have_f_ = false;  // the last step's f was the left limit at the kink
  facold_ = 1e-4;
}

}  // namespace hydrolink
