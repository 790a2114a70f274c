// The explicit Runge-Kutta 5(4) pairs of seven stages, first same as last (FSAL: the 7th
// stage is f at the accepted solution, c6 = c7 = 1, a_7j = b_j), that the Steppers offer
// for NON-STIFF systems: Dormand-Prince (runge_kutta.hpp) and Tsitouras (tsitouras.hpp).
// One step of any such pair is the same code over the pair's tableau: the stages, the
// local error estimate sum_j e_j k_j (e = b - b^), CVODE's weighted RMS norm with weights
// 1 / (rtol |y_n| + atol s_i), DOPRI5's stabilised PI controller (OneStepMethod::
// pi_step_control), rejection of a step whose right-hand side failed recoverably, and the
// restart at kinks. A pair adds its tableau and its continuous extension (form_dense /
// interpolate). The sums run left to right over the tableau's columns, the zero
// coefficients' terms left out, so the results are those of the stages written out by hand
// (bit for bit: checked against the hand-written Dormand-Prince and Tsitouras steps).
// Allocation-free after construction; the step loop calls nothing but the right-hand side.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "hydrolink/solvers/one_step_method.hpp"

namespace hydrolink {

struct ExplicitPairTableau {
  std::array<double, 7> c;                    // nodes; c[0] = 0, c[5] = c[6] = 1
  std::array<std::array<double, 6>, 7> a;     // a[s][j], j < s; a[6] = the 5th-order weights b
  std::array<double, 7> e;                    // b_j - b^_j: the local error estimate
};

// T: the pair's tableau, a constexpr object, so that every coefficient is a constant of
// the step's code (a runtime table cost 14-30 % more CPU in a states-only dopri5 run of
// IC-3, best of 40: 2.08-2.36 ms against 1.82 ms for the hand-written stages).
// Form: the pair's continuous extension of one state on the last step from its five
// coefficients in dense_, a struct with `template <class V> static V value(c0, .., c4, theta)`
// (V: double, or a pair of states at once, Eigen::Array2d: the same operations per state).
template <const ExplicitPairTableau& T, class Form>
class ExplicitPair : public OneStepMethod {
 public:
  void interpolate(double t, double* y) const final {
    const int n = n_;
    const double theta = (t - t_old_) / (t_ - t_old_);
    const double* dc = dense_.data();
    for (int i = 0; i < n; ++i)
      y[i] = Form::value(dc[i], dc[n + i], dc[2 * n + i], dc[3 * n + i], dc[4 * n + i], theta);
  }
  size_t dense_outputs(const double* times, size_t k, size_t end, const OutputRows& rows) final {
    return fill_outputs(times, k, end, rows,
                        [](const auto& c0, const auto& c1, const auto& c2, const auto& c3, const auto& c4, double theta) {
                          return Form::value(c0, c1, c2, c3, c4, theta);  // inlined into the loop
                        });
  }

 protected:
  ExplicitPair(OdeSystem& system, const SolverOptions& options, double t0, const double* y0)
      : OneStepMethod(system, options, t0, y0, "RK"), dense_(5 * static_cast<size_t>(n_)), ewt_(n_), ytmp_(n_) {
    for (auto& k : k_) k.assign(n_, 0.0);
  }

  // The continuous extension of the step just accepted, from y (its start) to yt (its end)
  // over h, from its stages k[0..6] (k[6] = f at yt); kept in dense_ for interpolate().
  virtual void form_dense(double h, const double* y, const double* yt, const double* const* k) = 0;

  std::vector<double> dense_;  // (5 n) the last step's dense-output coefficients

  // Stepper::dense_outputs for a pair whose continuous extension of a state on the last step
  // is value(c0, .., c4, theta) from its five coefficients in dense_ (c_m at dense_[m n + i]):
  // the same arithmetic as its interpolate(), so every output is bit for bit the one
  // advance() returns (y_ itself at the step's end).
  template <class Value>
  size_t fill_outputs(const double* times, size_t k, size_t end, const OutputRows& rows, Value value) const;

 private:
  // fill_outputs' rows of one segment: out[j count + c] = the state first + c at theta[j],
  // j < m; C = count at compile time (C = 0: any count).
  template <int C, class Value>
  void write_rows(int first, int count, const double* theta, size_t m, double* out, Value value) const {
    const int N = n_;
    const double* dc = dense_.data() + first;
    if constexpr (C > 0) {
      // Two states at a time (an SSE2 register; the same operations per state as one at a
      // time), the coefficients loaded once for all outputs; an odd last state alone.
      using Pair = Eigen::Array2d;
      constexpr int P = C / 2;
      Pair c0[P], c1[P], c2[P], c3[P], c4[P];
      for (int p = 0; p < P; ++p) {
        c0[p] = Eigen::Map<const Pair>(dc + 2 * p);
        c1[p] = Eigen::Map<const Pair>(dc + N + 2 * p);
        c2[p] = Eigen::Map<const Pair>(dc + 2 * N + 2 * p);
        c3[p] = Eigen::Map<const Pair>(dc + 3 * N + 2 * p);
        c4[p] = Eigen::Map<const Pair>(dc + 4 * N + 2 * p);
      }
      const double s0 = dc[C - 1], s1 = dc[N + C - 1], s2 = dc[2 * N + C - 1], s3 = dc[3 * N + C - 1],
                   s4 = dc[4 * N + C - 1];
      for (size_t j = 0; j < m; ++j) {
        const double th = theta[j];
        double* row = out + j * C;
        for (int p = 0; p < P; ++p) Eigen::Map<Pair>(row + 2 * p) = value(c0[p], c1[p], c2[p], c3[p], c4[p], th);
        if constexpr (C % 2 == 1) row[C - 1] = value(s0, s1, s2, s3, s4, th);
      }
    } else {
      for (size_t j = 0; j < m; ++j) {
        const double th = theta[j];
        double* row = out + j * static_cast<size_t>(count);
        for (int c = 0; c < count; ++c) row[c] = value(dc[c], dc[N + c], dc[2 * N + c], dc[3 * N + c], dc[4 * N + c], th);
      }
    }
  }

  void step(double tstop) final;  // one accepted step from t_, never past tstop
  // After a kink: f afresh (from the right), the PI controller's history forgotten; the
  // next step tries its last proposal.
  void restart() final {
    have_f_ = false;  // the last step's f was the left limit at the kink
    facold_ = 1e-4;
  }

  // sum_j a_Sj k_j[i] (row S = 6: the error coefficients e_j), left to right (J = 1 ..
  // after the first term); a zero coefficient's term is left out (it adds an exact 0 to a
  // finite sum), so a pair's results do not depend on its zeros.
  static constexpr double coefficient(int S, size_t j) { return S < 7 ? T.a[S][j] : T.e[j]; }
  template <int S, size_t... J>
  static double row_sum(const double* const* k, int i, std::index_sequence<J...>) {
    double sum = coefficient(S, 0) * k[0][i];
    (add_term<S, J + 1>(sum, k[J + 1][i]), ...);
    return sum;
  }
  template <int S, size_t J>
  static void add_term(double& sum, double kj) {
    if constexpr (coefficient(S, J) != 0.0) sum += coefficient(S, J) * kj;
  }
  // Stage S + 1 (S = 2..6): y + h sum_j a_Sj k_j, then k_S = f there (c6 = c7 = 1: at the
  // step's end exactly).
  template <int S>
  int stage(double h, double t_end, const double* y, double* yt, const double* const* k) {
    if (S <= 4 && n_ == 8) stage_state<S, 8>(n_, h, y, yt, k);
    else if (S <= 4 && n_ == 14) stage_state<S, 14>(n_, h, y, yt, k);
    else stage_state<S, 0>(n_, h, y, yt, k);
    return call_rhs(S >= 5 ? t_end : t_ + T.c[S] * h, yt, k_[S].data());
  }
  // The trial state yt (restrict: it overlaps neither y nor a stage, so GCC vectorises the
  // loop without testing the pointers for overlap at run time). N: the state count at
  // compile time (0: n), fully unrolled; used for the common sizes (8: the incompressible
  // roll plane, 14: the full vehicle) in stages 3-5 only: GCC 12 left the longer sums
  // scalar when unrolled (callgrind, /work/notes/s6/perstep.md).
  template <int S, int N>
  static void stage_state(int n, double h, const double* __restrict y, double* __restrict yt, const double* const* k) {
    const int m = N > 0 ? N : n;
    for (int i = 0; i < m; ++i) yt[i] = y[i] + h * row_sum<S>(k, i, std::make_index_sequence<S - 1>{});
  }

  std::array<std::vector<double>, 7> k_;  // (n) stages; k_[0] = f(t_, y_) (first same as last)
  bool have_f_{false};
  double facold_{1e-4};       // the previous accepted step's error (PI controller)
  std::vector<double> ewt_;   // (n) error weights
  Eigen::VectorXd ytmp_;      // (n) the trial state (swapped with y_ on acceptance)
};

template <const ExplicitPairTableau& T, class Form>
template <class Value>
size_t ExplicitPair<T, Form>::fill_outputs(const double* times, size_t k, size_t end, const OutputRows& rows,
                                     Value value) const {
  if (!have_dense_) return 0;
  size_t last = k;
  while (last < end && times[last] <= t_) ++last;
  if (last == k) return 0;
  // Never a silent NaN, checked once a step: the dense output is sum_j c_ij w_j(theta) with
  // |w_j| <= 1 on the step (the Horner forms in theta and 1 - theta, both in [0, 1]), so
  // |y_i(theta)| <= sum_j |c_ij| (times 1 + 10 eps for the rounding). All coefficients and
  // y_ summed in absolute value below half the largest double: every output is finite.
  // Otherwise (a non-finite or huge coefficient: an overflow on the way) nothing is
  // written here and the caller's per-output check names the first non-finite sample.
  // (Summed by Eigen in SSE2 pairs, not left to right: the bound only chooses between this
  // path and the per-output one, which return the same values; a different rounding of a
  // sum can move it by a few ulp, far inside the factor 2 of its margin. The sum left to
  // right cost 30 instructions an output of the roll plane.)
  const double bound = Eigen::Map<const Eigen::ArrayXd>(dense_.data(), static_cast<Eigen::Index>(dense_.size())).abs().sum() +
                       y_.array().abs().sum();
  if (!(bound <= 0.5 * std::numeric_limits<double>::max())) return 0;
  // Row by row: a segment's rows are contiguous (output j's states at data + j count), so
  // each output's values of a segment are one short loop over its states at one theta,
  // fixed-size at the model's segment sizes (4: the roll plane's q and qd, 7: the full
  // vehicle's), two states at a time with the coefficients in registers (write_rows).
  // State by state with a strided store, GCC vectorised across outputs with transposes and
  // spills: 169 instructions an output of the roll plane's tsit5 run against 112 now
  // (callgrind, /work/notes/s6/perstep.md). The same arithmetic per value as
  // interpolate(), so the same bits.
  const double t_start = t_old_, t_stop = t_, span = t_stop - t_start;
  constexpr size_t kChunk = 32;
  double theta[kChunk];
  for (size_t j0 = k; j0 < last; j0 += kChunk) {
    const size_t m = std::min(kChunk, last - j0);
    for (size_t jj = 0; jj < m; ++jj) {
      const double tj = times[j0 + jj];
      rows.t[j0 + jj] = tj;
      theta[jj] = (tj - t_start) / span;
    }
    // Only the step's last output can be at its end (times increase): y_ itself there.
    const bool at_end = times[j0 + m - 1] == t_stop;
    const size_t interpolated = at_end ? m - 1 : m;
    for (int s = 0; s < rows.segments; ++s) {
      const OutputRows::Segment seg = rows.segment[s];
      double* out = seg.data + j0 * static_cast<size_t>(seg.count);
      if (seg.count == 4) write_rows<4>(seg.first, 4, theta, interpolated, out, value);
      else if (seg.count == 7) write_rows<7>(seg.first, 7, theta, interpolated, out, value);
      else write_rows<0>(seg.first, seg.count, theta, interpolated, out, value);
      if (at_end) std::copy(y_.data() + seg.first, y_.data() + seg.first + seg.count, out + interpolated * seg.count);
    }
  }
  return last - k;
}

template <const ExplicitPairTableau& T, class Form>
void ExplicitPair<T, Form>::step(double tstop) {
  const int n = n_;
  explicit_step_start(tstop, k_[0].data(), have_f_, ytmp_.data(), k_[1].data(), ewt_.data());
  const double* y = y_.data();
  double* yt = ytmp_.data();
  const double* k[7];
  for (int s = 0; s < 7; ++s) k[s] = k_[s].data();
  std::string rhs_cause;  // set when a recoverable RHS failure rejected a step of this one
  for (;;) {
    const Span span = next_span(tstop, rhs_cause);
    const double h = span.h, t_end = span.t_end;
    const double ha21 = h * T.a[1][0];  // stage 2: y + (h a21) k1
    for (int i = 0; i < n; ++i) yt[i] = y[i] + ha21 * k[0][i];
    int r = call_rhs(t_ + T.c[1] * h, yt, k_[1].data());
    if (r == 0) r = stage<2>(h, t_end, y, yt, k);
    if (r == 0) r = stage<3>(h, t_end, y, yt, k);
    if (r == 0) r = stage<4>(h, t_end, y, yt, k);
    if (r == 0) r = stage<5>(h, t_end, y, yt, k);
    if (r == 0) r = stage<6>(h, t_end, y, yt, k);  // the 5th-order solution and f there
    if (r < 0) fail_rhs("the right-hand side failed");
    if (r > 0) {  // recoverable: reject and retry a shorter step
      reject_rhs_failure(h, rhs_cause);
      continue;
    }
    double err = 0.0;
    for (int i = 0; i < n; ++i) {
      const double d = h * row_sum<7>(k, i, std::make_index_sequence<6>{}) * ewt_[i];  // the error estimate
      err += d * d;
    }
    err = std::sqrt(err / n);
    double h_new = 0.0;
    if (!pi_step_control(err, h, facold_, h_new)) continue;
    form_dense(h, y, yt, k);
    y_.swap(ytmp_);
    std::swap(k_[0], k_[6]);  // first same as last: f(t_new, y_new) starts the next step
    accept(span.t_new, h_new);
    return;
  }
}

}  // namespace hydrolink
