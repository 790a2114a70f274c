// Tsitouras' 5(4) pair (tsitouras.hpp): with steps held at a fixed size its global error
// falls as h^5 at the steps and between them (the dense output), a transcription error in
// a coefficient would drop the order; adaptive, its error follows rtol; through simulate()
// (method kTsit5) it agrees with CVODE at a tight tolerance on the thesis model and stops
// at the bump's kinks; it is refused for the stiff compressible fidelity like dopri5.
#include <cmath>
#include <stdexcept>

#include "check.hpp"
#include "hydrolink/solvers/tsitouras.hpp"
#include "hydrolink/runs/vehicle_system.hpp"

using namespace hydrolink;

namespace {
SolverOptions tsit(double rtol = 1e-8, double atol = 1e-10) {
  SolverOptions o;
  o.method = Method::kTsit5;
  o.rtol = rtol;
  o.atol = atol;
  return o;
}

using check::Rotation;

// Largest error over [0, 10] at outputs every h/4 (nearly all from the dense output), the
// steps held at h (after the first few, which grow from the starting step) by a loose
// tolerance and max_step = h.
double fixed_step_error(double h) {
  Rotation sys;
  SolverOptions o = tsit(0.1, 1.0);
  o.max_step = h;
  double y[2] = {1.0, 0.0}, t = 0.0, worst = 0.0;
  Tsitouras5 rk(sys, o, 0.0, y);
  const int n = static_cast<int>(std::lround(40.0 / h));
  for (int k = 1; k <= n; ++k) {
    rk.advance(0.25 * h * k, INFINITY, y, t);
    const double p = Rotation::phase(t);
    worst = std::max({worst, std::fabs(y[0] - std::cos(p)), std::fabs(y[1] - std::sin(p))});
  }
  return worst;
}
}  // namespace

TEST(fifth_order_convergence_with_the_dense_output) {
  const double e1 = fixed_step_error(0.2), e2 = fixed_step_error(0.1), e3 = fixed_step_error(0.05);
  const double o12 = std::log2(e1 / e2), o23 = std::log2(e2 / e3);
  std::printf("  h 0.2, 0.1, 0.05: max error %.3g, %.3g, %.3g: observed order %.2f, %.2f\n", e1, e2, e3, o12, o23);
  CHECK(o12 > 4.3 && o12 < 5.8);
  CHECK(o23 > 4.3 && o23 < 5.8);
}

TEST(global_error_follows_rtol) {
  double prev = INFINITY;
  for (double rtol : {1e-5, 1e-7, 1e-9, 1e-11}) {
    Rotation sys;
    double y[2] = {1.0, 0.0}, t = 0.0, worst = 0.0;
    Tsitouras5 rk(sys, tsit(rtol, 1e-3 * rtol), 0.0, y);
    for (int k = 1; k <= 2000; ++k) {
      rk.advance(0.01 * k, INFINITY, y, t);
      const double p = Rotation::phase(t);
      worst = std::max({worst, std::fabs(y[0] - std::cos(p)), std::fabs(y[1] - std::sin(p))});
    }
    const SolverStats s = rk.stats();
    std::printf("  rtol %.0e: max error %.3g, %ld steps, %ld rhs, %ld rejected\n", rtol, worst, s.steps, s.rhs_evals,
                s.error_test_failures);
    CHECK(worst < 200.0 * rtol);
    CHECK(worst < 0.1 * prev);
    CHECK(s.rhs_evals == 2 + 6 * (s.steps + s.error_test_failures));  // first same as last
    prev = worst;
  }
}

TEST(agrees_with_cvode_on_the_thesis_model) {
  const VehicleModel m = check::model("IC-3");
  const Excitation ex = check::bump(0.05, {1.0, -1.0});
  const auto t = check::grid(3.0, 1e-3);
  SolverOptions ref;
  ref.rtol = 1e-12;
  ref.atol = 1e-14;
  const Result r_ref = simulate(m, ex, t, ref);
  const double scale = r_ref.q.cwiseAbs().maxCoeff();
  for (double rtol : {1e-8, 1e-11}) {
    const Result r = simulate(m, ex, t, tsit(rtol, rtol * 1e-2));
    const double d = (r.q - r_ref.q).cwiseAbs().maxCoeff() / scale;
    std::printf("  tsit5 rtol %.0e vs BDF rtol 1e-12: max |q diff| %.3g of max |q|; %ld steps, %ld restarts\n", rtol,
                d, r.stats.steps, r.stats.restarts);
    CHECK(d < 100.0 * rtol);
    CHECK(r.stats.restarts == 2);  // the bump's start and end
  }
}

TEST(refused_for_the_compressible_fidelity) {
  const VehicleModel m = check::model("IC-3");
  VehicleSystem sys(m, Excitation{}, Fidelity::kCompressible);
  std::vector<double> y = m.rest_state(Fidelity::kCompressible);
  CHECK_THROWS_WITH(make_stepper(sys, tsit(), 0.0, y.data()), std::invalid_argument, "method");
}

TEST_MAIN()
