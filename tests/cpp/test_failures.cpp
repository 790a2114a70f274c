// Failure paths of a run: every way CVODE or the model can stop a run comes back as a
// SimulationError with the time reached, CVODE's flag and the last good state, and with
// OnError::kPartial as the prefix of the samples computed before it. `make valgrind` runs
// this binary under valgrind: SUNDIALS objects are freed on every one of these paths.
#include <cmath>
#include <limits>
#include <stdexcept>

#include "check.hpp"
#include "hydrolink/core/errors.hpp"
#include "hydrolink/inputs/half_sine.hpp"
#include "hydrolink/inputs/rounded_step.hpp"
#include "hydrolink/runs/derived_outputs.hpp"
#include "hydrolink/runs/grid_run.hpp"
#include "hydrolink/runs/vehicle_system.hpp"
#include "hydrolink/solvers/integrator.hpp"
#include "hydrolink/vehicles/full_vehicle_presets.hpp"

using namespace hydrolink;

namespace {

// A scalar decay y' = -y whose right-hand side (or Jacobian) throws once t passes `at`.
class Throwing final : public OdeSystem {
 public:
  Throwing(double at, bool in_jacobian) : at_(at), in_jacobian_(in_jacobian) {}
  int size() const override { return 1; }
  int rhs(double t, const double* y, double* ydot) override {
    if (!in_jacobian_ && t > at_) throw std::runtime_error("model blew up");
    ydot[0] = -y[0];
    return 0;
  }
  int jacobian(double t, const double*, double* jac) override {
    if (in_jacobian_ && t > at_) throw std::logic_error("jacobian blew up");
    jac[0] = -1.0;
    return 0;
  }
  bool has_jacobian() const override { return true; }

 private:
  double at_;
  bool in_jacobian_;
};

// y' = NaN from t = at on: CVODE's error test can never pass.
class NotANumber final : public OdeSystem {
 public:
  explicit NotANumber(double at) : at_(at) {}
  int size() const override { return 1; }
  int rhs(double t, const double* y, double* ydot) override {
    ydot[0] = t < at_ ? -y[0] : NAN;
    return 0;
  }
  int jacobian(double, const double*, double*) override { return 0; }
  bool has_jacobian() const override { return false; }

 private:
  double at_;
};

// Runs a system to t = 1 and returns the error it ended with (flag "" if none).
SimulationError integrate(OdeSystem& sys, Method method) {
  SolverOptions o;
  o.method = method;
  double y[1] = {1.0}, t = 0.0;
  try {
    Integrator integ(sys, o, 0.0, y);
    integ.advance(1.0, INFINITY, y, t);
  } catch (const SimulationError& e) {
    return e;
  }
  return SimulationError("", t, "", {});
}

void check_partial_is_the_prefix(const VehicleModel& m, const Excitation& ex, const SolverOptions& failing,
                                 const char* flag) {
  const auto t = check::grid(0.5, 0.01);
  const Result part = simulate(m, ex, t, failing, {}, OnError::kPartial);
  SolverOptions ok = failing;
  ok.max_steps = SolverOptions{}.max_steps;
  CHECK(!part.complete);
  CHECK(part.failure.flag == flag);
  if (part.failure.flag != flag) std::printf("  flag was %s: %s\n", part.failure.flag.c_str(), part.failure.message.c_str());
  CHECK(static_cast<int>(part.failure.state.size()) == m.state_size(Fidelity::kIncompressible) &&
        std::isfinite(part.failure.t));
  CHECK(part.t.size() < static_cast<Eigen::Index>(t.size()));
  CHECK(part.q.rows() == part.t.size() && part.p2.rows() == part.t.size() && part.damper_stage.rows() == part.t.size());
  CHECK(part.longitudinal.size() == part.t.size() && part.levelled_volume.rows() == part.t.size());
  if (std::string(flag) == "CV_TOO_MUCH_WORK") {
    // Up to the failure the same steps were taken: the prefix of the full run, bit for bit.
    const Result full = simulate(m, ex, t, ok);
    CHECK(full.complete);
    const Eigen::Index n = part.t.size();
    CHECK(n >= 2);
    CHECK((full.q.topRows(n).array() == part.q.array()).all());
    CHECK((full.p2.topRows(n).array() == part.p2.array()).all());
    CHECK(part.failure.t >= part.t[n - 1]);
  }
  bool raised = false;  // and OnError::kRaise, the default, raises the same error
  try {
    simulate(m, ex, t, failing);
  } catch (const SimulationError& e) {
    raised = e.flag() == flag && e.t() == part.failure.t;
  }
  CHECK(raised);
}
}  // namespace

TEST(a_normal_run_is_complete) {
  const Result r = simulate(check::model("IC-3"), check::bump(0.05, {1.0, -1.0}, 0.1), check::grid(0.5, 0.01), SolverOptions{});
  CHECK(r.complete && r.failure.flag.empty());
  CHECK(r.t.size() == 51 && r.q.allFinite());
}

namespace {
// CVODE's failure paths (the default method's are test_runge_kutta's).
SolverOptions cvode(long max_steps = 200000) {
  SolverOptions o;
  o.method = Method::kAdams;
  o.max_steps = max_steps;
  return o;
}
}  // namespace

TEST(too_much_work_partial_is_the_prefix_of_the_full_run) {
  SolverOptions o = cvode(40);  // enough before the bump, too few across it
  check_partial_is_the_prefix(check::model("IC-3"), check::bump(0.05, {1.0, -1.0}, 0.2, 0.02), o, "CV_TOO_MUCH_WORK");
}

TEST(error_test_failures_end_the_run) {
  // A 1e100 m bump: no step is small enough for the error test.
  check_partial_is_the_prefix(check::model("IC-1"), check::bump(1e100, {1.0, 1.0}, 0.05, 0.1), cvode(), "CV_ERR_FAILURE");
}

// The full vehicle runs through the same driver: partial runs, named failures.
namespace {
VehicleModel full_ic3() { return VehicleModel(build_full_params(full_preset("IC-3"))); }
Excitation full_bump(double h, double start, double duration) {
  Excitation ex = check::bump(h, {1.0, -1.0}, start, duration);
  ex.delays[1] = 0.05;  // the rear axle meets it later
  return ex;
}
}  // namespace

TEST(full_vehicle_too_much_work_partial_is_the_prefix_of_the_full_run) {
  SolverOptions o = cvode(40);
  check_partial_is_the_prefix(full_ic3(), full_bump(0.05, 0.2, 0.02), o, "CV_TOO_MUCH_WORK");
}

TEST(full_vehicle_error_test_failures_end_the_run) {
  check_partial_is_the_prefix(full_ic3(), full_bump(1e100, 0.05, 0.1), cvode(), "CV_ERR_FAILURE");
}

TEST(full_vehicle_non_finite_right_hand_side_is_named) {
  // A pitch rate whose orifice flows square beyond the double range: the right-hand side
  // is refused as non-finite at the first sample, the error names the derivative, and a
  // partial run has no rows.
  const VehicleModel m = full_ic3();
  std::vector<double> y0(m.mechanical_states(), 0.0);
  y0[m.num_coordinates() + kPhi] = 1e200;
  const Result r = simulate(m, Excitation{}, check::grid(0.5, 0.01), SolverOptions{}, y0, OnError::kPartial);
  std::printf("  %s\n", r.failure.message.c_str());
  CHECK(!r.complete && r.t.size() == 0 && r.q.rows() == 0 && r.failure.t == 0.0);
  CHECK(r.failure.message.find("not finite") != std::string::npos);
  CHECK(r.failure.message.find("/dt = ") != std::string::npos);  // names the derivative
  CHECK_THROWS_WITH(simulate(m, Excitation{}, check::grid(0.5, 0.01), SolverOptions{}, y0), SimulationError,
                    "not finite");
}

TEST(one_axle_refuses_a_longitudinal_input) {
  Excitation ex;
  ex.longitudinal = std::make_shared<RoundedStepLateral>(-3.0, 5.0, 0.0);
  CHECK_THROWS_WITH(simulate(check::model("IC-3"), ex, check::grid(0.1, 0.01), SolverOptions{}), std::invalid_argument,
                    "longitudinal");
}

TEST(record_evaluations_are_counted) {
  // The derived outputs cost one more right-hand-side evaluation per row: simulate()'s
  // stats are the stepper's own (the same run on the same grid without outputs) plus one
  // per row, exactly.
  const VehicleModel m = check::model("IC-3");
  const Excitation ex = check::bump(0.05, {1.0, -1.0});
  const auto t = check::grid(1.0, 0.01);
  for (Method method : {Method::kDopri5, Method::kAdams}) {
    SolverOptions o;
    o.method = method;
    const Result r = simulate(m, ex, t, o);
    VehicleSystem sys(m, ex, Fidelity::kIncompressible);
    std::vector<double> y = m.rest_state(Fidelity::kIncompressible);
    SolverStats bare;
    run_on_grid(sys, run_options(m, ex, o, Fidelity::kIncompressible), t, ex.kinks(), y,
                [](size_t, double, const double*) {}, bare);
    std::printf("  %ld rhs evaluations: %ld the stepper's, %zu rows\n", r.stats.rhs_evals, bare.rhs_evals, t.size());
    CHECK(r.stats.steps == bare.steps);
    CHECK(r.stats.rhs_evals == bare.rhs_evals + static_cast<long>(t.size()));
  }
}

TEST(derived_outputs_later_equal_the_recorded_ones) {
  // A run asked for no derived outputs costs the stepper's evaluations and one at the first
  // sample (which is kept only where the model can be evaluated); deriving them
  // afterwards from its states gives the recorded run's arrays bit for bit (one
  // DerivedRecorder evaluates both at the same (t, y)), at either fidelity.
  const VehicleModel m = check::model("IC-3");
  const Excitation ex = check::bump(0.05, {1.0, -1.0});
  const auto t = check::grid(0.5, 0.01);
  for (Fidelity f : {Fidelity::kIncompressible, Fidelity::kCompressible}) {
    SolverOptions o;
    o.method = f == Fidelity::kCompressible ? Method::kBdf : Method::kDopri5;
    const Result all = simulate(m, ex, t, o, {}, OnError::kRaise, f);
    Result states = simulate(m, ex, t, o, {}, OnError::kRaise, f, OutputSet());
    CHECK(states.derived.none() && states.p2.rows() == 0);
    CHECK(states.stats.rhs_evals - 1 + static_cast<long>(t.size()) == all.stats.rhs_evals);
    CHECK(states.q == all.q && states.hydraulic_state == all.hydraulic_state);
    derive_outputs(m, ex, states, OutputSet().set());
    for (const DerivedArray& a : derived_arrays()) {
      const bool same = a.real ? (states.*a.real) == (all.*a.real) : (states.*a.integer) == (all.*a.integer);
      if (!same) std::printf("  %s differs\n", a.name);
      CHECK(same);
    }
  }
  CHECK_THROWS_WITH(output_set({"p2", "pressure"}), std::invalid_argument, "outputs: unknown output 'pressure'");
}

TEST(a_derived_value_that_is_not_finite_is_the_first_failure) {
  // The recorder checks its arrays once over the rows written: a value that is not finite
  // (poisoned here: with finite states the model gives none) is found at its row, named by
  // array and column, at that row's time and state.
  const VehicleModel m = check::model("IC-3");
  const Excitation ex = check::bump(0.05, {1.0, -1.0});
  const auto t = check::grid(0.2, 0.01);
  Result r = simulate(m, ex, t, SolverOptions{});
  VehicleSystem sys(m, ex, Fidelity::kIncompressible);
  OutputSet every;
  every.set();
  const DerivedRecorder rec(m, ex, sys, every);
  CHECK(rec.first_non_finite(r, r.t.size()) == -1);
  r.gas_temperature(12, 1) = std::numeric_limits<double>::infinity();
  r.p2(7, 1) = std::nan("");
  CHECK(rec.first_non_finite(r, r.t.size()) == 7 && rec.first_non_finite(r, 7) == -1);
  const SimulationError e = rec.non_finite_error(r, r, 7);
  std::printf("  %s\n", e.what());
  CHECK(e.flag() == "NON_FINITE_OUTPUT" && e.t() == r.t[7] && e.state()[0] == r.q(7, 0));
  CHECK(std::string(e.what()).find("output p2[1] = nan is not finite") != std::string::npos);
}

TEST(a_collapsed_gas_volume_at_the_start) {
  const VehicleModel m = check::model("unconnected");
  const std::vector<double> y0 = {-0.3, 0, 0, 0, 0, 0, 0, 0};
  const Result r = simulate(m, Excitation{}, {0.0, 1.0}, SolverOptions{}, y0, OnError::kPartial);
  CHECK(!r.complete && r.t.size() == 0 && r.failure.flag == "RHS_DOMAIN");
  CHECK(r.failure.message.find("gas volume of the left strut") != std::string::npos);
}

TEST(a_state_next_to_collapse_fails_in_the_solver) {
  // 1 mm of gas left and closing at 1 m/s: every step CVODE tries collapses it.
  const VehicleModel m = check::model("unconnected");
  const double room = m.equilibrium().gas_volume[0] / m.params().struts[0].head_area;
  const std::vector<double> y0 = {-(room - 1e-3), 0, 0, 0, -1.0, 0, 0, 0};
  for (Method method : {Method::kAdams, Method::kBdf}) {
    SolverOptions o;
    o.method = method;
    try {
      const Result r = simulate(m, Excitation{}, check::grid(0.1, 0.01), o, y0);
      CHECK(r.q.allFinite());  // or it survived: then finite
    } catch (const SimulationError& e) {
      std::printf("  %s: %s\n", method == Method::kBdf ? "BDF" : "Adams", e.what());
      CHECK(e.state().size() == 8 && !e.flag().empty());
      CHECK(std::string(e.what()).find("gas volume") != std::string::npos);
    }
  }
}

TEST(a_throwing_right_hand_side_becomes_a_simulation_error) {
  for (Method method : {Method::kAdams, Method::kBdf}) {
    Throwing sys(0.25, false);
    const SimulationError e = integrate(sys, method);
    std::printf("  %s\n", e.what());
    // Adams' fixed-point iteration and BDF's Newton report it differently; the cause is the same.
    CHECK(!e.flag().empty());
    CHECK(std::string(e.what()).find("model blew up") != std::string::npos);
    CHECK(e.t() > 0.0 && e.t() <= 0.25);  // the last good step, before the throw
    CHECK(e.state().size() == 1 && std::fabs(e.state()[0] - std::exp(-e.t())) < 1e-6);
  }
}

TEST(a_throwing_jacobian_becomes_a_simulation_error) {
  Throwing sys(0.0, true);  // the first Jacobian is evaluated after t = 0
  const SimulationError e = integrate(sys, Method::kBdf);
  std::printf("  %s\n", e.what());
  CHECK(e.flag() == "CV_LSETUP_FAIL");
  CHECK(std::string(e.what()).find("jacobian blew up") != std::string::npos);
}

TEST(a_nan_right_hand_side_is_an_error_not_a_result) {
  for (Method method : {Method::kAdams, Method::kBdf}) {
    NotANumber sys(0.5);
    const SimulationError e = integrate(sys, method);
    std::printf("  %s\n", e.what());
    CHECK(!e.flag().empty());
    CHECK(e.t() <= 0.5 && e.state().size() == 1 && std::isfinite(e.state()[0]));
  }
}

TEST(bad_options_throw_before_any_sundials_object_exists) {
  Throwing sys(1.0, false);
  SolverOptions o;
  o.rtol = 0.5;
  double y[1] = {1.0};
  CHECK_THROWS_WITH(Integrator(sys, o, 0.0, y), std::invalid_argument, "rtol");
  // CVODE's wrapper refuses the Runge-Kutta method instead of quietly running Adams.
  SolverOptions rk;
  rk.method = Method::kDopri5;
  CHECK_THROWS_WITH(Integrator(sys, rk, 0.0, y), std::invalid_argument, "method: expected 'bdf' or 'adams' for CVODE");
}

TEST_MAIN()
