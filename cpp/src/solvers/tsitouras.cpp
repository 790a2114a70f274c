#include "hydrolink/solvers/tsitouras.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace hydrolink {

namespace {
// Tsitouras (2011), Table 1: the nodes c_i, the coefficients a_ij and the 5th-order weights
// b_i = a_7i (first same as last), in double precision (OrdinaryDiffEq.jl's Tsit5 tableau).
constexpr double c2 = 0.161, c3 = 0.327, c4 = 0.9, c5 = 0.9800255409045097;
constexpr double a21 = 0.161;
constexpr double a31 = -0.008480655492356989, a32 = 0.335480655492357;
constexpr double a41 = 2.8971530571054935, a42 = -6.359448489975075, a43 = 4.3622954328695815;
constexpr double a51 = 5.325864828439257, a52 = -11.748883564062828, a53 = 7.4955393428898365,
                 a54 = -0.09249506636175525;
constexpr double a61 = 5.86145544294642, a62 = -12.92096931784711, a63 = 8.159367898576159,
                 a64 = -0.071584973281401, a65 = -0.028269050394068383;
constexpr double a71 = 0.09646076681806523, a72 = 0.01, a73 = 0.4798896504144996, a74 = 1.379008574103742,
                 a75 = -3.290069515436081, a76 = 2.324710524099774;
// b_i - b^_i: the local error estimate against the embedded 4th-order solution.
constexpr double e1 = -0.00178001105222577714, e2 = -0.0008164344596567469, e3 = 0.007880878010261995,
                 e4 = -0.1447110071732629, e5 = 0.5823571654525552, e6 = -0.45808210592918697,
                 e7 = 0.015151515151515152;
// The continuous extension (Sec. 4): b_1(theta) = theta (r11 + r12 theta + r13 theta^2 +
// r14 theta^3), b_i(theta) = theta^2 (ri2 + ri3 theta + ri4 theta^2) for i = 2..7;
// b_i(1) = a_7i.
constexpr double r11 = 1.0, r12 = -2.763706197274826, r13 = 2.9132554618219126, r14 = -1.0530884977290216;
constexpr double r22 = 0.13169999999999998, r23 = -0.2234, r24 = 0.1017;
constexpr double r32 = 3.9302962368947516, r33 = -5.941033872131505, r34 = 2.490627285651253;
constexpr double r42 = -12.411077166933676, r43 = 30.33818863028232, r44 = -16.548102889244902;
constexpr double r52 = 37.50931341651104, r53 = -88.1789048947664, r54 = 47.37952196281928;
constexpr double r62 = -27.896526289197286, r63 = 65.09189467479366, r64 = -34.87065786149661;
constexpr double r72 = 1.5, r73 = -4.0, r74 = 2.5;
// Step size control: DOPRI5's stabilised PI controller (OneStepMethod::pi_step_control), as
// for Dormand-Prince 5(4): both pairs are of order 5(4).
}  // namespace

Tsitouras5::Tsitouras5(OdeSystem& system, const SolverOptions& options, double t0, const double* y0)
    : OneStepMethod(system, options, t0, y0, "RK"),
      f_(n_),
      k2_(n_), k3_(n_), k4_(n_), k5_(n_), k6_(n_), k7_(n_), ewt_(n_),
      ytmp_(n_),
      dense_(5 * static_cast<size_t>(n_)) {}

void Tsitouras5::step(double tstop) {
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
    if (r == 0) {  // c6 = 1
      for (int i = 0; i < n; ++i)
        yt[i] = y[i] + h * (a61 * k1[i] + a62 * k2[i] + a63 * k3[i] + a64 * k4[i] + a65 * k5[i]);
      r = call_rhs(t_end, yt, k6);
    }
    if (r == 0) {  // the 5th-order solution; c7 = 1
      for (int i = 0; i < n; ++i)
        yt[i] = y[i] + h * (a71 * k1[i] + a72 * k2[i] + a73 * k3[i] + a74 * k4[i] + a75 * k5[i] + a76 * k6[i]);
      r = call_rhs(t_end, yt, k7);
    }
    if (r < 0) fail_rhs("the right-hand side failed");
    if (r > 0) {  // recoverable: reject and retry a shorter step
      reject_rhs_failure(h, rhs_cause);
      continue;
    }
    double err = 0.0;
    for (int i = 0; i < n; ++i) {
      const double e =
          h * (e1 * k1[i] + e2 * k2[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] + e7 * k7[i]) * ewt_[i];
      err += e * e;
    }
    err = std::sqrt(err / n);
    double h_new = 0.0;
    if (!pi_step_control(err, h, facold_, h_new)) continue;
    // The continuous extension as a polynomial in theta per state, y_old + theta (d1 +
    // theta (d2 + theta (d3 + theta d4))), its coefficients sum_i r_ij h k_i formed once a
    // step: an output then costs a Horner evaluation (the seven b_i(theta) and their sum per
    // state took twice the instructions, docs/performance.md).
    double* dc = dense_.data();
    for (int i = 0; i < n; ++i) {
      const double h1 = h * k1[i], h2 = h * k2[i], h3 = h * k3[i], h4 = h * k4[i], h5 = h * k5[i], h6 = h * k6[i],
                   h7 = h * k7[i];
      dc[i] = y[i];
      dc[n + i] = r11 * h1;
      dc[2 * n + i] = r12 * h1 + r22 * h2 + r32 * h3 + r42 * h4 + r52 * h5 + r62 * h6 + r72 * h7;
      dc[3 * n + i] = r13 * h1 + r23 * h2 + r33 * h3 + r43 * h4 + r53 * h5 + r63 * h6 + r73 * h7;
      dc[4 * n + i] = r14 * h1 + r24 * h2 + r34 * h3 + r44 * h4 + r54 * h5 + r64 * h6 + r74 * h7;
    }
    y_.swap(ytmp_);
    std::swap(f_, k7_);  // first same as last: f(t_new, y_new) starts the next step
    accept(span.t_new, h_new);
    return;
  }
}

void Tsitouras5::interpolate(double t, double* y) const {
  const int n = n_;
  const double th = (t - t_old_) / (t_ - t_old_);
  const double* dc = dense_.data();
  for (int i = 0; i < n; ++i)
    y[i] = dc[i] + th * (dc[n + i] + th * (dc[2 * n + i] + th * (dc[3 * n + i] + th * dc[4 * n + i])));
}

void Tsitouras5::restart() {
  have_f_ = false;  // the last step's f was the left limit at the kink
  facold_ = 1e-4;
}

}  // namespace hydrolink
