// The explicit 5(4) pairs (explicit_pair.hpp): Dormand-Prince (runge_kutta.hpp) and
// Tsitouras (tsitouras.hpp). Both: with steps held at a fixed size the global error falls
// as h^5 at the steps and between them (the dense output; a transcription error in a
// coefficient would drop the order); adaptive, it follows rtol on a problem with a known
// solution; through simulate() they agree with CVODE on the thesis model and stop at the
// bump's kinks; they are refused for the stiff compressible fidelity. The shared driver:
// it stops exactly at kinks and ends every failure with a SimulationError carrying an RK_*
// flag, the time reached and the state (run with dopri5). (That it allocates nothing while
// stepping: test_allocations.cpp, which replaces operator new and so is not run under valgrind.)
#include <cmath>
#include <stdexcept>

#include "check.hpp"
#include "hydrolink/core/errors.hpp"
#include "hydrolink/inputs/half_sine.hpp"
#include "hydrolink/solvers/runge_kutta.hpp"
#include "hydrolink/runs/vehicle_system.hpp"

using namespace hydrolink;

namespace {
SolverOptions pair(Method method, double rtol = 1e-8, double atol = 1e-10) {
  SolverOptions o;
  o.method = method;
  o.rtol = rtol;
  o.atol = atol;
  return o;
}
SolverOptions dopri(double rtol = 1e-8, double atol = 1e-10) { return pair(Method::kDopri5, rtol, atol); }

const Method kPairs[] = {Method::kDopri5, Method::kTsit5};
const char* pair_name(Method m) { return m == Method::kDopri5 ? "dopri5" : "tsit5"; }

using check::Rotation;

// Largest error over [0, 10] at outputs every h/4 (nearly all from the dense output), the
// steps held at h (after the first few, which grow from the starting step) by a loose
// tolerance and max_step = h.
double fixed_step_error(Method method, double h) {
  Rotation sys;
  SolverOptions o = pair(method, 0.1, 1.0);
  o.max_step = h;
  double y[2] = {1.0, 0.0}, t = 0.0, worst = 0.0;
  const std::unique_ptr<Stepper> rk = make_stepper(sys, o, 0.0, y);
  const int n = static_cast<int>(std::lround(40.0 / h));
  for (int k = 1; k <= n; ++k) {
    rk->advance(0.25 * h * k, INFINITY, y, t);
    const double p = Rotation::phase(t);
    worst = std::max({worst, std::fabs(y[0] - std::cos(p)), std::fabs(y[1] - std::sin(p))});
  }
  return worst;
}

// y' = 1 before `at`, 3 after (a jump in the slope of y); remembers the latest t evaluated.
class SlopeJump final : public OdeSystem {
 public:
  explicit SlopeJump(double at) : at_(at) {}
  int size() const override { return 1; }
  int rhs(double t, const double*, double* ydot) override {
    latest = std::max(latest, t);
    ydot[0] = t < at_ ? 1.0 : 3.0;
    return 0;
  }
  int jacobian(double, const double*, double*) override { return 0; }
  bool has_jacobian() const override { return false; }
  double latest{-INFINITY};

 private:
  double at_;
};

// y' = -y, failing in one of several ways for t > at.
enum class Failure { kThrow, kNegative, kRecoverableForever, kRecoverableOnce, kNaN };
class Failing final : public OdeSystem {
 public:
  Failing(double at, Failure how) : at_(at), how_(how) {}
  int size() const override { return 1; }
  int rhs(double t, const double* y, double* ydot) override {
    ydot[0] = -y[0];
    if (t <= at_) return 0;
    switch (how_) {
      case Failure::kThrow: throw std::runtime_error("model blew up");
      case Failure::kNegative: return -1;
      case Failure::kRecoverableForever: return 1;
      case Failure::kRecoverableOnce: return failed_++ < 3 ? 1 : 0;
      case Failure::kNaN: ydot[0] = NAN; return 0;
    }
    return 0;
  }
  int jacobian(double, const double*, double*) override { return 0; }
  bool has_jacobian() const override { return false; }
  std::string failure_cause() const override { return how_ == Failure::kRecoverableForever ? "the valve jammed" : ""; }

 private:
  double at_;
  Failure how_;
  int failed_{0};
};

SimulationError run_failing(Failure how, SolverOptions o = dopri()) {
  Failing sys(0.25, how);
  double y[1] = {1.0}, t = 0.0;
  try {
    DormandPrince rk(sys, o, 0.0, y);
    for (int k = 1; k <= 100; ++k) rk.advance(0.01 * k, INFINITY, y, t);
  } catch (const SimulationError& e) {
    return e;
  }
  return SimulationError("", t, "", {y[0]});
}
}  // namespace

TEST(fifth_order_convergence_with_the_dense_output) {
  for (Method method : kPairs) {
    const double e1 = fixed_step_error(method, 0.2), e2 = fixed_step_error(method, 0.1),
                 e3 = fixed_step_error(method, 0.05);
    const double o12 = std::log2(e1 / e2), o23 = std::log2(e2 / e3);
    std::printf("  %s, h 0.2, 0.1, 0.05: max error %.3g, %.3g, %.3g: observed order %.2f, %.2f\n", pair_name(method), e1,
                e2, e3, o12, o23);
    CHECK(o12 > 4.3 && o12 < 5.8);
    CHECK(o23 > 4.3 && o23 < 5.8);
  }
}

TEST(global_error_follows_rtol_at_steps_and_between_them) {
  // Outputs every 0.01 s over 20 s: nearly all of them from the dense output.
  for (Method method : kPairs) {
    double prev = INFINITY;
    for (double rtol : {1e-5, 1e-7, 1e-9, 1e-11}) {
      Rotation sys;
      double y[2] = {1.0, 0.0}, t = 0.0, worst = 0.0;
      const std::unique_ptr<Stepper> rk = make_stepper(sys, pair(method, rtol, 1e-3 * rtol), 0.0, y);
      for (int k = 1; k <= 2000; ++k) {
        rk->advance(0.01 * k, INFINITY, y, t);
        const double p = Rotation::phase(t);
        worst = std::max({worst, std::fabs(y[0] - std::cos(p)), std::fabs(y[1] - std::sin(p))});
      }
      const SolverStats s = rk->stats();
      std::printf("  %s rtol %.0e: max error %.3g, %ld steps, %ld rhs, %ld rejected\n", pair_name(method), rtol, worst,
                  s.steps, s.rhs_evals, s.error_test_failures);
      CHECK(worst < 200.0 * rtol);  // the global error is of the size of the tolerance
      CHECK(worst < 0.1 * prev);    // and falls with it (100x tighter: >= 10x smaller)
      // 6 RHS calls a step (first same as last), f0 and one for the starting step.
      CHECK(s.rhs_evals == 2 + 6 * (s.steps + s.error_test_failures));
      prev = worst;
    }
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
  for (Method method : kPairs) {
    for (double rtol : {1e-8, 1e-11}) {
      const Result r = simulate(m, ex, t, pair(method, rtol, rtol * 1e-2));
      const double d = (r.q - r_ref.q).cwiseAbs().maxCoeff() / scale;
      std::printf("  %s rtol %.0e vs BDF rtol 1e-12: max |q diff| %.3g of max |q|; %ld steps, %ld restarts\n",
                  pair_name(method), rtol, d, r.stats.steps, r.stats.restarts);
      CHECK(d < 100.0 * rtol);
      CHECK(r.stats.restarts == 2);  // the bump's start and end
    }
  }
}

TEST(stops_exactly_at_a_kink_and_restarts_there) {
  SlopeJump sys(0.5);
  double y[1] = {0.0}, t = 0.0;
  DormandPrince rk(sys, dopri(), 0.0, y);
  CHECK(rk.advance(1.0, 0.5, y, t));  // returned at the stop
  CHECK(t == 0.5);
  CHECK(sys.latest <= 0.5);           // never evaluated beyond it
  CHECK_NEAR(y[0], 0.5, 1e-14);
  rk.reinit(t, y);
  CHECK(!rk.advance(1.0, INFINITY, y, t));
  CHECK(t == 1.0);
  // Piecewise linear: exact, because no step straddled the jump.
  CHECK_NEAR(y[0], 0.5 + 3.0 * 0.5, 1e-13);
  CHECK(rk.stats().restarts == 1);
  // An output before the stop is interpolated without reaching the stop.
  SlopeJump sys2(0.5);
  double y2[1] = {0.0};
  DormandPrince rk2(sys2, dopri(), 0.0, y2);
  CHECK(!rk2.advance(0.3, 0.5, y2, t));
  CHECK(t == 0.3);
  CHECK_NEAR(y2[0], 0.3, 1e-14);
  CHECK(sys2.latest <= 0.5);
}

// A stop one ulp after the end of a step (the grid moves a kink onto a nearby output time)
// makes a step of one ulp, whose proposal can grow only tenfold: the restart there chooses
// its starting step afresh instead of failing RK_STEP_TOO_SMALL (tsit5 did, on the full
// vehicle at the rear axle's kink).
TEST(restarts_after_a_step_of_one_ulp) {
  for (Method method : kPairs) {
    SlopeJump sys(0.5);
    double y[1] = {0.0}, t = 0.0;
    const std::unique_ptr<Stepper> rk = make_stepper(sys, pair(method), 0.0, y);
    CHECK(rk->advance(1.0, 0.5, y, t));
    rk->reinit(t, y);
    const double next = std::nextafter(0.5, 1.0);
    CHECK(rk->advance(1.0, next, y, t));  // one step of one ulp
    CHECK(t == next);
    rk->reinit(t, y);
    CHECK(!rk->advance(1.0, INFINITY, y, t));
    CHECK(t == 1.0);
    CHECK_NEAR(y[0], 0.5 + 3.0 * 0.5, 1e-13);
    CHECK(rk->stats().restarts == 2);
  }
}

// y_i' = -(1 + i / 25) y_i, i < 25: decays from y0.
class Decay final : public OdeSystem {
 public:
  int size() const override { return 25; }
  int rhs(double, const double* y, double* ydot) override {
    for (int i = 0; i < 25; ++i) ydot[i] = -(1.0 + 0.04 * i) * y[i];
    return 0;
  }
  int jacobian(double, const double*, double*) override { return 0; }
  bool has_jacobian() const override { return false; }
};

// Stepper::dense_outputs writes every output inside the step just taken bit for bit as
// advance() returns it, the steps unchanged. Where the dense output's coefficients and the
// state sum beyond half the double range it writes none, and the outputs come from
// advance() one at a time, still the same values: 25 states from 4e306 (each value and
// stage finite; the coefficients and the state sum to 2e308 at first) decaying.
TEST(dense_outputs_are_what_advance_returns) {
  for (Method method : kPairs) {
    for (int problem = 0; problem < 2; ++problem) {
      check::Rotation rot_a, rot_b;
      Decay dec_a, dec_b;
      OdeSystem& a_sys = problem == 0 ? static_cast<OdeSystem&>(rot_a) : dec_a;
      OdeSystem& b_sys = problem == 0 ? static_cast<OdeSystem&>(rot_b) : dec_b;
      const int n = a_sys.size();
      std::vector<double> ya(n, 4e306);
      if (problem == 0) ya = {1.0, 0.0};
      std::vector<double> yb = ya;
      const std::vector<double> times = check::grid(4.0, 1e-3);
      const size_t n_out = times.size();
      double t = 0.0;
      const std::unique_ptr<Stepper> a = make_stepper(a_sys, pair(method, 1e-6, 1e-8), 0.0, ya.data());
      const std::unique_ptr<Stepper> b = make_stepper(b_sys, pair(method, 1e-6, 1e-8), 0.0, yb.data());
      std::vector<double> ref(n * n_out), got_t(n_out), first(n_out), rest((n - 1) * n_out);
      for (size_t k = 1; k < n_out; ++k) {
        a->advance(times[k], INFINITY, ya.data(), t);
        for (int i = 0; i < n; ++i) ref[n * k + i] = ya[i];
      }
      OutputRows rows;  // two segments, as the Result's q and qd
      rows.t = got_t.data();
      rows.add(0, 1, first.data());
      rows.add(1, n - 1, rest.data());
      size_t batched = 0, first_batched = 0;
      for (size_t k = 1; k < n_out; ++k) {
        b->advance(times[k], INFINITY, yb.data(), t);
        first[k] = yb[0];
        for (int i = 1; i < n; ++i) rest[(n - 1) * k + i - 1] = yb[i];
        got_t[k] = times[k];
        const size_t m = b->dense_outputs(times.data(), k + 1, n_out, rows);
        if (m > 0 && batched == 0) first_batched = k + 1;
        batched += m;
        k += m;
      }
      bool same = true;
      for (size_t k = 1; k < n_out; ++k) {
        same = same && got_t[k] == times[k] && first[k] == ref[n * k];
        for (int i = 1; i < n; ++i) same = same && rest[(n - 1) * k + i - 1] == ref[n * k + i];
      }
      std::printf("  %s, %s: %zu of %zu outputs written at once (the first at t = %g), %ld steps\n", pair_name(method),
                  problem == 0 ? "rotation" : "decay from 4e306", batched, n_out - 1, times[first_batched],
                  b->stats().steps);
      CHECK(same);
      CHECK(a->stats().steps == b->stats().steps && a->stats().rhs_evals == b->stats().rhs_evals);
      CHECK(batched > (n_out - 1) / 2);  // most outputs lie inside a step after its first
      // 2 x 25 x 4e306 e^-t stays above half the double range (8.99e307) until t = 0.8
      // (a little less: the faster states decay faster):
      if (problem == 1) CHECK(times[first_batched] > 0.5);
    }
  }
}

TEST(too_much_work) {
  SolverOptions o = dopri();
  o.max_steps = 3;
  Rotation sys;
  double y[2] = {1.0, 0.0}, t = 0.0;
  DormandPrince rk(sys, o, 0.0, y);
  try {
    rk.advance(10.0, INFINITY, y, t);
    CHECK(false);
  } catch (const SimulationError& e) {
    std::printf("  %s\n", e.what());
    CHECK(e.flag() == "RK_TOO_MUCH_WORK");
    CHECK(e.t() > 0.0 && e.t() < 10.0 && e.state().size() == 2);
    CHECK_NEAR(e.state()[0], std::cos(Rotation::phase(e.t())), 1e-7);  // the last good state
  }
}

TEST(too_much_work_through_simulate_keeps_the_prefix) {
  const VehicleModel m = check::model("IC-3");
  const Excitation ex = check::bump(0.05, {1.0, -1.0}, 0.2, 0.02);
  const auto t = check::grid(0.5, 0.01);
  SolverOptions o = dopri();
  o.max_steps = 10;  // enough before the bump, too few across it
  const Result part = simulate(m, ex, t, o, {}, OnError::kPartial);
  CHECK(!part.complete && part.failure.flag == "RK_TOO_MUCH_WORK");
  const Result full = simulate(m, ex, t, dopri());
  const Eigen::Index n = part.t.size();
  CHECK(n >= 2 && n < static_cast<Eigen::Index>(t.size()));
  CHECK((full.q.topRows(n).array() == part.q.array()).all());  // the same steps, bit for bit
}

TEST(failures_have_rk_flags_time_and_state) {
  {
    const SimulationError e = run_failing(Failure::kThrow);
    std::printf("  %s\n", e.what());
    CHECK(e.flag() == "RK_RHS_FAIL");
    CHECK(std::string(e.what()).find("model blew up") != std::string::npos);
    CHECK(e.t() > 0.0 && e.t() <= 0.25);
    CHECK(e.state().size() == 1 && std::fabs(e.state()[0] - std::exp(-e.t())) < 1e-7);
  }
  {
    const SimulationError e = run_failing(Failure::kNegative);
    CHECK(e.flag() == "RK_RHS_FAIL" && e.t() <= 0.25);
  }
  {
    const SimulationError e = run_failing(Failure::kRecoverableForever);
    std::printf("  %s\n", e.what());
    CHECK(e.flag() == "RK_RHS_FAIL");
    CHECK(std::string(e.what()).find("the valve jammed") != std::string::npos);
    CHECK(e.t() <= 0.25 && e.t() > 0.24);  // it crept up to the failure
  }
  {
    const SimulationError e = run_failing(Failure::kNaN);
    std::printf("  %s\n", e.what());
    CHECK(e.flag() == "RK_STEP_TOO_SMALL");
    CHECK(e.t() <= 0.25 && std::isfinite(e.state()[0]));
  }
  {
    // A few recoverable failures only: rejected, retried shorter, and the run goes on.
    const SimulationError e = run_failing(Failure::kRecoverableOnce);
    CHECK(e.flag().empty());
    CHECK_NEAR(e.state()[0], std::exp(-1.0), 1e-7);
  }
}

TEST(an_output_behind_the_last_step_is_ill_input) {
  Rotation sys;
  double y[2] = {1.0, 0.0}, t = 0.0;
  DormandPrince rk(sys, dopri(), 0.0, y);
  rk.advance(1.0, INFINITY, y, t);
  CHECK_THROWS_WITH(rk.advance(-1.0, INFINITY, y, t), SimulationError, "RK_ILL_INPUT");
}

TEST(an_explicit_method_is_refused_for_the_compressible_fidelity) {
  const VehicleModel m = check::model("IC-3");
  CHECK_THROWS_WITH(simulate(m, check::bump(0.05, {1.0, -1.0}), check::grid(0.1, 0.01), dopri(), {}, OnError::kRaise,
                             Fidelity::kCompressible),
                    std::invalid_argument, "method: expected 'bdf', 'rodas5p', 'arkode_dirk' or 'adams' for the compressible fidelity");
  VehicleSystem sys(m, Excitation{}, Fidelity::kCompressible);
  std::vector<double> y = m.rest_state(Fidelity::kCompressible);
  for (Method method : kPairs)
    CHECK_THROWS_WITH(make_stepper(sys, pair(method), 0.0, y.data()), std::invalid_argument, "method");
}

TEST_MAIN()
