#include "hydrolink/solvers/rosenbrock.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>

namespace hydrolink {

namespace {
// Rodas5P (Steinebach 2023), W-transformed coefficients as OrdinaryDiffEq.jl's Rodas5PTableau.
constexpr double kGamma = 0.21193756319429014;
constexpr double A[6][5] = {
    {0, 0, 0, 0, 0},
    {3.0, 0, 0, 0, 0},
    {2.849394379747939, 0.45842242204463923, 0, 0, 0},
    {-6.954028509809101, 2.489845061869568, -10.358996098473584, 0, 0},
    {2.8029986275628964, 0.5072464736228206, -0.3988312541770524, -0.04721187230404641, 0},
    {-7.502846399306121, 2.561846144803919, -11.627539656261098, -0.18268767659942256, 0.030198172008377946}};
constexpr double C[8][7] = {
    {0, 0, 0, 0, 0, 0, 0},
    {-14.155112264123755, 0, 0, 0, 0, 0, 0},
    {-17.97296035885952, -2.859693295451294, 0, 0, 0, 0, 0},
    {147.12150275711716, -1.41221402718213, 71.68940251302358, 0, 0, 0, 0},
    {165.43517024871676, -0.4592823456491126, 42.90938336958603, -5.961986721573306, 0, 0, 0},
    {24.854864614690072, -3.0009227002832186, 47.4931110020768, 5.5814197821558125, -0.6610691825249471, 0, 0},
    {30.91273214028599, -3.1208243349937974, 77.79954646070892, 34.28646028294783, -19.097331116725623,
     -28.087943162872662, 0},
    {37.80277123390563, -3.2571969029072276, 112.26918849496327, 66.9347231244047, -40.06618937091002,
     -54.66780262877968, -9.48861652309627}};
constexpr double Cs[6] = {0.0, 0.6358126895828704, 0.4095798393397535, 0.9769306725060716, 0.4288403609558664, 1.0};
constexpr double D[5] = {0.21193756319429014, -0.42387512638858027, -0.3384627126235924, 1.8046452872882734,
                         2.325825639765069};
// Dense output: y(theta) = (1 - theta) y0 + theta (y1 + (1 - theta) (K1 + theta (K2 + theta K3))), K = H k.
constexpr double H[3][8] = {
    {25.948786856663858, -2.5579724845846235, 10.433815404888879, -2.3679251022685204, 0.524948541321073,
     1.1241088310450404, 0.4272876194431874, -0.17202221070155493},
    {-9.91568850695171, -0.9689944594115154, 3.0438037242978453, -24.495224566215796, 20.176138334709044,
     15.98066361424651, -6.789040303419874, -6.710236069923372},
    {11.419903575922262, 2.8879645146136994, 72.92137995996029, 80.12511834622643, -52.072871366152654,
     -59.78993625266729, -0.15582684282751913, 4.883087185713722}};
// Step control: the embedded pair is 5(4), error ~ h^5; Hairer's RODAS bounds 0.2..6. (RODAS's
// predictive controller of Gustafsson, tried on the compressible IC-3 10 s run at rtol 1e-8:
// 146 rejections instead of 177 but 3 334 accepted steps instead of 3 257, 1.4 % more RHS
// calls; not adopted.)
constexpr double kSafe = 0.9, kFacMin = 0.2, kFacMax = 6.0, kExpo = 1.0 / 5.0;
constexpr double kEps = std::numeric_limits<double>::epsilon();

// The LU of W with partial pivoting (row interchanges; the pivot the first largest |entry|
// of its column, as Eigen's PartialPivLU), in place on the column-major n x n matrix a
// (unit lower L below the diagonal, U on and above), and the solve with it. N: n at compile
// time (Eigen::Dynamic: any n), so that for the common state sizes the loops have constant
// bounds. Measured by callgrind on the compressible IC-3 run (16 x 16 W): Eigen's dynamic-size
// PartialPivLU and one pair of its triangular solves cost about 15 300 and 2 300 instructions,
// these 7 900 and 1 560 (the same flops; Eigen's blocking is set-up for a matrix this small).
// False: a zero or non-finite pivot (W singular, or overflowed).
template <int N>
bool lu_factor(double* a, int n_runtime, int* piv) {
  const int n = N == Eigen::Dynamic ? n_runtime : N;
  for (int k = 0; k < n; ++k) {
    double* ck = a + static_cast<std::ptrdiff_t>(k) * n;
    int p = k;
    double best = std::fabs(ck[k]);
    for (int i = k + 1; i < n; ++i) {
      const double v = std::fabs(ck[i]);
      if (v > best) {
        best = v;
        p = i;
      }
    }
    piv[k] = p;
    if (!(best > 0.0) || !std::isfinite(best)) return false;
    if (p != k)
      for (int j = 0; j < n; ++j) std::swap(a[static_cast<std::ptrdiff_t>(j) * n + k], a[static_cast<std::ptrdiff_t>(j) * n + p]);
    const double pivot = ck[k];
    for (int i = k + 1; i < n; ++i) ck[i] /= pivot;
    // The trailing update, four columns a pass so that each multiplier is loaded once (the
    // same operations per entry, in the same order: 25 % fewer instructions at n = 16).
    int j = k + 1;
    for (; j + 3 < n; j += 4) {
      double* __restrict c0 = a + static_cast<std::ptrdiff_t>(j) * n;
      double* __restrict c1 = c0 + n;
      double* __restrict c2 = c1 + n;
      double* __restrict c3 = c2 + n;
      const double a0 = c0[k], a1 = c1[k], a2 = c2[k], a3 = c3[k];
      for (int i = k + 1; i < n; ++i) {
        const double l = ck[i];
        c0[i] -= l * a0;
        c1[i] -= l * a1;
        c2[i] -= l * a2;
        c3[i] -= l * a3;
      }
    }
    for (; j < n; ++j) {
      double* cj = a + static_cast<std::ptrdiff_t>(j) * n;
      const double akj = cj[k];
      for (int i = k + 1; i < n; ++i) cj[i] -= ck[i] * akj;
    }
  }
  return true;
}

// Solves (P^T L U) x = b in place (b becomes x), with lu and piv from lu_factor<N>.
template <int N>
void lu_solve(const double* lu, int n_runtime, const int* piv, double* b) {
  const int n = N == Eigen::Dynamic ? n_runtime : N;
  for (int k = 0; k < n; ++k)
    if (piv[k] != k) std::swap(b[k], b[piv[k]]);
  for (int k = 0; k < n; ++k) {  // L y = P b, unit diagonal, column by column
    const double* ck = lu + static_cast<std::ptrdiff_t>(k) * n;
    const double bk = b[k];
    for (int i = k + 1; i < n; ++i) b[i] -= ck[i] * bk;
  }
  for (int k = n - 1; k >= 0; --k) {  // U x = y
    const double* ck = lu + static_cast<std::ptrdiff_t>(k) * n;
    b[k] /= ck[k];
    const double bk = b[k];
    for (int i = 0; i < k; ++i) b[i] -= ck[i] * bk;
  }
}
}  // namespace

Rodas5P::Rodas5P(OdeSystem& system, const SolverOptions& options, double t0, const double* y0)
    : OneStepMethod(system, options, t0, y0, "RODAS"),
      f0_(n_), dfdt_(n_), u_(n_), fu_(n_), rhs_(n_), ynew_(n_),
      k_(n_, 8),
      jac_(n_, n_), w_(n_, n_),
      piv_(n_),
      dense_(n_, 4),
      fd_jacobian_(options.jacobian == JacobianKind::kFiniteDifference || !system.has_jacobian()) {}

int Rodas5P::call_jacobian(double t, const double* y) {
  ++stats_.jac_evals;
  if (fd_jacobian_) {
    // Forward differences, CVODE's increments: sqrt(eps) max(|y_j|, atol_j / rtol).
    u_ = Eigen::Map<const Eigen::VectorXd>(y, n_);
    for (int j = 0; j < n_; ++j) {
      const double yj = u_[j];
      const double inc = std::sqrt(kEps) * std::max(std::fabs(yj), atol_[j] / rtol_);
      u_[j] = yj + inc;
      const int r = call_rhs(t, u_.data(), fu_.data());
      u_[j] = yj;
      if (r != 0) return r;
      jac_.col(j) = (fu_ - f0_) / inc;
    }
    return 0;
  }
  try {
    return sys_.jacobian(t, y, jac_.data());
  } catch (...) {
    pending_ = std::current_exception();
    return -1;
  }
}

void Rodas5P::step(double tstop) {
  // Fixed sizes for the roll plane's and the full vehicle's compressible states (16 and 30 with
  // the default hydraulics), any other size dynamic; the same arithmetic either way.
  switch (n_) {
    case 16:
      return step_n<16>(tstop);
    case 30:
      return step_n<30>(tstop);
    default:
      return step_n<Eigen::Dynamic>(tstop);
  }
}

template <int N>
void Rodas5P::step_n(double tstop) {
  using Vec = Eigen::Matrix<double, N, 1>;
  using Stages = Eigen::Matrix<double, N, 8>;
  using Square = Eigen::Matrix<double, N, N>;
  const int n = n_;
  Eigen::Map<Vec> y(y_.data(), n), f0(f0_.data(), n), dfdt(dfdt_.data(), n), u(u_.data(), n), fu(fu_.data(), n),
      rhs(rhs_.data(), n), ynew(ynew_.data(), n);
  const Eigen::Map<const Vec> atol(atol_.data(), n);
  Eigen::Map<Stages> k(k_.data(), n, 8);
  Eigen::Map<Square> w(w_.data(), n, n);
  const Eigen::Map<const Square> jac(jac_.data(), n, n);
  // f and J at the step's start (one ulp after a kink we restarted at), df/dt by a forward
  // difference that stays inside the step.
  const double tf = start_time();
  int r = call_rhs(tf, y_.data(), f0_.data());
  if (r == 0) r = call_jacobian(tf, y_.data());
  if (r != 0) fail_rhs("the right-hand side or Jacobian failed at the current state");
  // A first step from the sizes of y and f (the controller corrects it at once).
  if (h_ == 0.0) h_ = starting_step(f0_.data());
  std::string rhs_cause;
  bool have_dfdt = false;
  double dfdt_h = 0.0;
  for (;;) {
    const Span span = next_span(tstop, rhs_cause);
    const double h = span.h, t_end = span.t_end;
    if (!have_dfdt || h < dfdt_h) {
      const double dt = std::min(std::sqrt(kEps) * std::max(std::fabs(t_), 1.0), 0.01 * h);
      u = y;
      r = call_rhs(tf + dt, u_.data(), fu_.data());
      if (r < 0) fail_rhs("the right-hand side failed");
      if (r == 0) {
        dfdt = (fu - f0) / dt;
      } else {
        dfdt.setZero();
      }
      have_dfdt = true;
      dfdt_h = h;
    }
    // W = I / (gamma h) - J.
    w = -jac;
    w.diagonal().array() += 1.0 / (kGamma * h);
    ++stats_.linear_setups;
    if (!w.allFinite()) fail("SINGULAR", "I / (gamma h) - J is not finite");
    if (!lu_factor<N>(w_.data(), n, piv_.data())) fail("SINGULAR", "I / (gamma h) - J is singular");
    r = 0;
    for (int s = 0; s < 8 && r == 0; ++s) {
      double ts = t_end;
      if (s == 0) {
        fu = f0;
      } else {
        if (s <= 5) {
          u = y;
          for (int j = 0; j < s; ++j) u.noalias() += A[s][j] * k.col(j);
          if (s < 5) ts = t_ + Cs[s] * h;
        } else {
          u += k.col(s - 1);  // stages 7 and 8: the previous argument plus its k
        }
        r = call_rhs(ts, u_.data(), fu_.data());
        if (r != 0) break;
      }
      rhs = fu;
      if (s < 5) rhs.noalias() += (D[s] * h) * dfdt;
      for (int j = 0; j < s; ++j) rhs.noalias() += (C[s][j] / h) * k.col(j);
      lu_solve<N>(w_.data(), n, piv_.data(), rhs_.data());
      k.col(s) = rhs;
    }
    if (r < 0) fail_rhs("the right-hand side failed");
    if (r > 0) {
      reject_rhs_failure(h, rhs_cause);
      continue;
    }
    ynew = u + k.col(7);
    double err = 0.0;
    for (int i = 0; i < n; ++i) {
      const double e = k(i, 7) / (atol[i] + rtol_ * std::max(std::fabs(y[i]), std::fabs(ynew[i])));
      err += e * e;
    }
    err = std::sqrt(err / n);
    if (!std::isfinite(err)) {
      reject(kFacMin * h);
      continue;
    }
    double fac = std::max(kFacMin, std::min(kFacMax, kSafe * std::pow(std::max(err, 1e-10), -kExpo)));
    if (err > 1.0) {
      reject(h * std::min(fac, 0.9));
      continue;
    }
    if (rejected_) fac = std::min(fac, 1.0);  // no growth right after a rejection
    Eigen::Map<Eigen::Matrix<double, N, 4>> dense(dense_.data(), n, 4);
    dense.col(0) = y;
    dense.col(1).noalias() = k * Eigen::Map<const Eigen::Matrix<double, 8, 1>>(H[0]);
    dense.col(2).noalias() = k * Eigen::Map<const Eigen::Matrix<double, 8, 1>>(H[1]);
    dense.col(3).noalias() = k * Eigen::Map<const Eigen::Matrix<double, 8, 1>>(H[2]);
    y_.swap(ynew_);
    accept(span.t_new, h * fac);
    return;
  }
}

void Rodas5P::interpolate(double t, double* y) const {
  const double th = (t - t_old_) / (t_ - t_old_), th1 = 1.0 - th;
  for (int i = 0; i < n_; ++i)
    y[i] = th1 * dense_(i, 0) +
           th * (y_[i] + th1 * (dense_(i, 1) + th * (dense_(i, 2) + th * dense_(i, 3))));
}

}  // namespace hydrolink
