// The stiff one-step methods, Rodas5P (rosenbrock.hpp) and ARKODE's L-stable DIRK
// (arkode_dirk.hpp): on a stiff problem with a known solution (Prothero-Robinson, plus a
// lightly damped 133 Hz oscillator like the compressible model's oil columns) their global
// error, dense output included, follows the tolerance; on the compressible IC-3 run
// (lane change + bump) they agree with CVODE BDF at rtol 1e-11; Rodas5P's
// difference-quotient Jacobian gives the same run; failures end with their flags.
#include <cmath>
#include <stdexcept>

#include "check.hpp"
#include "hydrolink/core/errors.hpp"
#include "hydrolink/inputs/half_sine.hpp"
#include "hydrolink/inputs/lane_change.hpp"
#include "hydrolink/solvers/arkode_dirk.hpp"
#include "hydrolink/solvers/rosenbrock.hpp"

using namespace hydrolink;

namespace {
// y0' = -L (y0 - sin t) + cos t (solution sin t whatever L), and a damped oscillator
// y1'' + 2 z w y1' + w^2 y1 = 0 started at y1 = 1, y1' = -z w (solution e^{-z w t} cos(w_d t)).
class StiffKnown final : public OdeSystem {
 public:
  static constexpr double L = 1e5, w = 835.0, z = 0.017;
  int size() const override { return 3; }
  int rhs(double t, const double* y, double* yd) override {
    yd[0] = -L * (y[0] - std::sin(t)) + std::cos(t);
    yd[1] = y[2];
    yd[2] = -2 * z * w * y[2] - w * w * y[1];
    return 0;
  }
  int jacobian(double, const double*, double* j) override {
    for (int i = 0; i < 9; ++i) j[i] = 0.0;
    j[0] = -L;                 // (0, 0)
    j[1 + 3 * 2] = 1.0;        // (1, 2)
    j[2 + 3 * 1] = -w * w;     // (2, 1)
    j[2 + 3 * 2] = -2 * z * w; // (2, 2)
    return 0;
  }
  bool has_jacobian() const override { return true; }
  bool stiff() const override { return true; }
};

SolverOptions opts(Method m, double rtol, JacobianKind jac = JacobianKind::kAnalytic) {
  SolverOptions o;
  o.method = m;
  o.rtol = rtol;
  o.atol = rtol * 1e-2;
  o.jacobian = jac;
  return o;
}

// Largest error over 0..0.05 s sampled every 0.1 ms (dense output between steps).
double known_error(Method m, double rtol) {
  StiffKnown sys;
  const double wd = StiffKnown::w * std::sqrt(1 - StiffKnown::z * StiffKnown::z);
  double y[3] = {0.0, 1.0, -StiffKnown::z * StiffKnown::w};
  auto st = make_stepper(sys, opts(m, rtol), 0.0, y);
  double worst = 0.0, tr = 0.0;
  for (int k = 1; k <= 500; ++k) {
    const double t = 1e-4 * k;
    st->advance(t, INFINITY, y, tr);
    const double e1 = std::exp(-StiffKnown::z * StiffKnown::w * t) * std::cos(wd * t);
    worst = std::max({worst, std::fabs(y[0] - std::sin(t)), std::fabs(y[1] - e1)});
  }
  return worst;
}

Excitation manoeuvre() {
  Excitation ex;
  ex.roads.fill(std::make_shared<HalfSineRoad>(0.02, 0.2, 1.0, PerSide{1.0, -1.0}));
  ex.lateral = std::make_shared<LaneChangeLateral>(0.3 * 9.80665, 0.3, 1.0, 0.0);
  return ex;
}
}  // namespace

TEST(global_error_follows_the_tolerance_on_a_stiff_problem_with_a_known_solution) {
  for (Method m : {Method::kRodas5p, Method::kArkodeDirk}) {
    const double e6 = known_error(m, 1e-6), e9 = known_error(m, 1e-9);
    std::printf("  %s: max error %.2e at rtol 1e-6, %.2e at rtol 1e-9\n", method_name(m), e6, e9);
    // Measured: rodas5p 3.3e-7 and 1.9e-10; arkode_dirk 8.4e-5 and 1.7e-7 (its dense output,
    // ARKODE's Hermite interpolant, is less accurate than its steps).
    const bool rodas = m == Method::kRodas5p;
    CHECK(e6 < (rodas ? 1e-5 : 1e-3));
    CHECK(e9 < (rodas ? 1e-8 : 1e-6));
    CHECK(e9 < 0.01 * e6);
  }
}

TEST(compressible_ic3_agrees_with_a_tight_cvode_reference) {
  const VehicleModel model(build_params(preset("IC-3")));
  const Excitation ex = manoeuvre();
  const std::vector<double> t = check::grid(3.0, 1e-3);
  SolverOptions ref_o = opts(Method::kBdf, 1e-11);
  ref_o.atol = 1e-13;
  const Result ref = simulate(model, ex, t, ref_o, {}, OnError::kRaise, Fidelity::kCompressible);
  const double scale = ref.q.col(1).cwiseAbs().maxCoeff();
  for (Method m : {Method::kRodas5p, Method::kArkodeDirk}) {
    SolverOptions o = opts(m, 1e-8);
    o.atol = 1e-10;
    const Result r = simulate(model, ex, t, o, {}, OnError::kRaise, Fidelity::kCompressible);
    const double err = (r.q.col(1) - ref.q.col(1)).cwiseAbs().maxCoeff() / scale;
    std::printf("  %s: %ld steps, theta_s error %.2e of its peak at rtol 1e-8\n", method_name(m), r.stats.steps, err);
    CHECK(err < 1e-7);
  }
  SolverOptions fd = opts(Method::kRodas5p, 1e-8, JacobianKind::kFiniteDifference);
  fd.atol = 1e-10;
  const Result r = simulate(model, ex, t, fd, {}, OnError::kRaise, Fidelity::kCompressible);
  CHECK((r.q.col(1) - ref.q.col(1)).cwiseAbs().maxCoeff() / scale < 1e-7);
}

TEST(failures_carry_the_methods_flags) {
  StiffKnown sys;
  double y[3] = {0.0, 1.0, 0.0}, tr = 0.0;
  SolverOptions o = opts(Method::kRodas5p, 1e-8);
  o.max_steps = 3;
  Rodas5P r(sys, o, 0.0, y);
  CHECK_THROWS_WITH(r.advance(1.0, INFINITY, y, tr), SimulationError, "RODAS_TOO_MUCH_WORK");
  o.method = Method::kArkodeDirk;
  ArkodeDirk a(sys, o, 0.0, y);
  CHECK_THROWS_WITH(a.advance(1.0, INFINITY, y, tr), SimulationError, "ARK_TOO_MUCH_WORK");
}

TEST_MAIN()
