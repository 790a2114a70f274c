#include "hydrolink/solvers/tsitouras.hpp"


namespace hydrolink {

using namespace tsitouras;

namespace {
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
}  // namespace

Tsitouras5::Tsitouras5(OdeSystem& system, const SolverOptions& options, double t0, const double* y0)
    : ExplicitPair(system, options, t0, y0) {}

namespace {
// form_dense's loop with every array restrict-qualified (the rows of dense_ do not overlap,
// nor the stages): without, GCC 12 left it scalar rather than test eight pointers for
// overlap (646 instructions a step of the roll plane, callgrind; /work/notes/s6/perstep.md).
void tsit5_dense(int n, double h, const double* __restrict y, const double* __restrict k1,
                 const double* __restrict k2, const double* __restrict k3, const double* __restrict k4,
                 const double* __restrict k5, const double* __restrict k6, const double* __restrict k7,
                 double* __restrict d0, double* __restrict d1, double* __restrict d2, double* __restrict d3,
                 double* __restrict d4) {
  for (int i = 0; i < n; ++i) {
    const double h1 = h * k1[i], h2 = h * k2[i], h3 = h * k3[i], h4 = h * k4[i], h5 = h * k5[i], h6 = h * k6[i],
                 h7 = h * k7[i];
    d0[i] = y[i];
    d1[i] = r11 * h1;
    d2[i] = r12 * h1 + r22 * h2 + r32 * h3 + r42 * h4 + r52 * h5 + r62 * h6 + r72 * h7;
    d3[i] = r13 * h1 + r23 * h2 + r33 * h3 + r43 * h4 + r53 * h5 + r63 * h6 + r73 * h7;
    d4[i] = r14 * h1 + r24 * h2 + r34 * h3 + r44 * h4 + r54 * h5 + r64 * h6 + r74 * h7;
  }
}
}  // namespace

void Tsitouras5::form_dense(double h, const double* y, const double*, const double* const* k) {
  // The continuous extension as a polynomial in theta per state, y_old + theta (d1 +
  // theta (d2 + theta (d3 + theta d4))), its coefficients sum_i r_ij h k_i formed once a
  // step: an output then costs a Horner evaluation (the seven b_i(theta) and their sum per
  // state took twice the instructions, docs/performance.md).
  const size_t n = static_cast<size_t>(n_);
  double* dc = dense_.data();
  tsit5_dense(n_, h, y, k[0], k[1], k[2], k[3], k[4], k[5], k[6], dc, dc + n, dc + 2 * n, dc + 3 * n, dc + 4 * n);
}

}  // namespace hydrolink
