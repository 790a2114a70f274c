// The multi-stage damper (Sec. 5.2): stages, the implicit pressure, continuity, slopes,
// tuning, rebound presets and smoothing.
#include <cmath>

#include "check.hpp"
#include "hydrolink/dampers/fixed_orifice.hpp"
#include "hydrolink/inputs/half_sine.hpp"
#include "hydrolink/dampers/multistage_damper.hpp"

using namespace hydrolink;

namespace {
const FluidParams kFluid{};
// IC-3's roll mode: |Q_23| = (A_1 + A_2) |z'| (thesis reading notes).
double roll_flow(double v) { return (0.00547 + 0.02473) * v; }
}  // namespace

TEST(stage_one_is_the_fixed_orifice_and_the_notes_transition_velocities) {
  const MultiStageDamper d{MultiStageParams{}};
  const FixedOrifice a1(2e-4);
  for (double v : {0.0, 0.01, 0.05, 0.089}) {
    const DamperState m = d.evaluate(roll_flow(v), kFluid), f = a1.evaluate(roll_flow(v), kFluid);
    CHECK_NEAR(m.pressure_drop, f.pressure_drop, 1e-9 * std::max(1.0, f.pressure_drop));
    CHECK(m.stage == 1);
  }
  // reading notes: p_01 = 150 kPa at about 0.09 m/s, p_02 = 156 kPa at about 0.28 m/s.
  CHECK_NEAR(a1.evaluate(roll_flow(0.09), kFluid).pressure_drop, 150e3, 0.01 * 150e3);
  const DamperState open = d.evaluate(roll_flow(0.28), kFluid);
  CHECK_NEAR(open.pressure_drop, 156e3, 0.01 * 156e3);
  CHECK(d.evaluate(roll_flow(0.15), kFluid).stage == 2);
  CHECK(d.evaluate(roll_flow(0.35), kFluid).stage == 3);
  CHECK_NEAR(d.evaluate(roll_flow(0.35), kFluid).area, 6.1e-4, 1e-18);
}

TEST(the_implicit_pressure_is_solved_to_round_off) {
  for (double smoothing : {0.0, 2000.0}) {
    MultiStageParams p;
    p.smoothing = smoothing;
    const MultiStageDamper d(p);
    for (double v = -0.6; v <= 0.6; v += 0.0137) {
      const double q = roll_flow(v);
      const DamperState s = d.evaluate(q, kFluid);
      const double a = d.area(std::fabs(s.pressure_drop), q >= 0);
      const double r = kFluid.density * q * q / (2 * kFluid.discharge_coefficient * kFluid.discharge_coefficient);
      CHECK_NEAR(std::fabs(s.pressure_drop) * a * a, r, 1e-12 * std::max(r, 1e-30));
      CHECK(s.pressure_drop * q >= 0.0);
      CHECK_NEAR(s.area, a, 1e-18);
    }
  }
}

TEST(pressure_is_continuous_monotone_and_its_slope_is_the_derivative) {
  for (double smoothing : {0.0, 2000.0}) {
    MultiStageParams p;
    p.smoothing = smoothing;
    const MultiStageDamper d(p);
    double prev = -INFINITY;
    for (double v = -0.5; v <= 0.5; v += 1e-4) {
      const double q = roll_flow(v);
      const double pd = d.evaluate(q, kFluid).pressure_drop;
      if (!(pd >= prev) || (prev > -INFINITY && pd - prev >= 2e3))
        std::printf("  v = %.6f: p = %.9g after %.9g\n", v, pd, prev);
      CHECK(pd >= prev);
      if (prev > -INFINITY) CHECK(pd - prev < 2e3);  // no jump across a stage boundary
      prev = pd;
    }
    for (double v : {0.03, 0.12, 0.2, 0.26, 0.4, -0.15}) {
      const double q = roll_flow(v), h = 1e-9;
      const double fd = (d.evaluate(q + h, kFluid).pressure_drop - d.evaluate(q - h, kFluid).pressure_drop) / (2 * h);
      CHECK_NEAR(d.evaluate(q, kFluid).slope, fd, 1e-5 * fd);
    }
  }
}

TEST(tuning_scales_both_presets_eq_5_6) {
  MultiStageParams p;
  p.tuning = 1.5;
  const MultiStageDamper d(p);
  // In stage I, p = r / a1^2: the crack is reached at sqrt(1.5) times the untuned velocity.
  const double v1 = 0.09 * std::sqrt(150e3 * 1.5 / 150.2e3);
  CHECK(d.evaluate(roll_flow(0.99 * v1), kFluid).stage == 1);
  CHECK(d.evaluate(roll_flow(1.01 * v1), kFluid).stage == 2);
  CHECK(d.evaluate(roll_flow(0.4), kFluid).pressure_drop > 1.5 * 150e3);
}

TEST(rebound_has_its_own_presets) {
  MultiStageParams p;
  p.rebound_crack_pressure = 80e3;
  p.rebound_open_pressure = 90e3;
  const MultiStageDamper d(p);
  const DamperState c = d.evaluate(roll_flow(0.08), kFluid), r = d.evaluate(-roll_flow(0.08), kFluid);
  CHECK(c.stage == 1);
  CHECK(r.stage >= 2);
  CHECK(std::fabs(r.pressure_drop) < c.pressure_drop);
}

TEST(smoothing_tends_to_the_sharp_valve) {
  MultiStageParams sharp, smooth;
  const MultiStageDamper a(sharp);
  double prev_err = INFINITY;
  for (double w : {4000.0, 1000.0, 250.0}) {
    smooth.smoothing = w;
    const MultiStageDamper b(smooth);
    double err = 0.0;
    for (double v = 0.0; v <= 0.5; v += 0.001)
      err = std::max(err, std::fabs(a.evaluate(roll_flow(v), kFluid).pressure_drop - b.evaluate(roll_flow(v), kFluid).pressure_drop));
    std::printf("  smoothing %.0f Pa: largest difference from the sharp valve %.0f Pa\n", w, err);
    // The drop moves only within a few widths of the corners: the gap shrinks like w.
    if (prev_err < INFINITY) CHECK(err < 0.3 * prev_err);
    CHECK(err < 4.0 * w);
    prev_err = err;
  }
}

TEST(bad_multistage_settings) {
  MultiStageParams p;
  p.open_area = 1e-4;
  CHECK_THROWS_WITH(MultiStageDamper{p}, std::invalid_argument, "damper.open_area");
  p = MultiStageParams{};
  p.open_pressure = 140e3;
  CHECK_THROWS_WITH(MultiStageDamper{p}, std::invalid_argument, "damper.open_pressure");
  p = MultiStageParams{};
  p.tuning = 0.0;
  CHECK_THROWS_WITH(MultiStageDamper{p}, std::invalid_argument, "damper.tuning");
}

TEST(a_multistage_ic3_runs_and_reports_its_stages) {
  Design d = preset("IC-3");
  for (auto& s : d.struts) s.orifice_area = 2e-4;
  for (auto& s : d.dampers) s.kind = DamperKind::kMultiStage;
  const VehicleModel m(build_params(d));
  Excitation ex;
  ex.roads.fill(std::make_shared<HalfSineRoad>(0.05, 0.2, 0.1, PerSide{1.0, -1.0}));
  const Result r = simulate(m, ex, check::grid(2.0, 0.001), SolverOptions{});
  CHECK(r.q.allFinite());
  CHECK(r.damper_stage.maxCoeff() == 3 && r.damper_stage.minCoeff() == 1);
}

TEST_MAIN()
