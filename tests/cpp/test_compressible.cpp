// The compressible fidelity: rest stays rest, the analytic Jacobian matches central
// differences, fluid mass is conserved in every circuit, and the model converges to the
// thesis' incompressible one as the bulk modulus grows and the pipe inertance vanishes.
#include <algorithm>
#include <cmath>

#include "check.hpp"
#include "hydrolink/inputs/half_sine.hpp"
#include "hydrolink/inputs/lane_change.hpp"
#include "hydrolink/vehicles/full_vehicle_presets.hpp"

using namespace hydrolink;

namespace {
Design design(const std::string& preset_name) {
  Design d = preset(preset_name);
  return d;
}
// Every optional part switched on: thermal gas on one side, multi-stage valves with
// opening dynamics, three pipe segments, air, compliant walls, turbulent friction.
Design everything() {
  Design d = preset("IC-3");
  for (auto& dm : d.dampers) dm.kind = DamperKind::kMultiStage;
  d.compressible.gas_model = {GasModel::kThermal, GasModel::kPolytropic};
  d.compressible.valve_time_constant = 0.005;
  d.compressible.pipe_segments = 3;
  d.compressible.air_fraction = 0.01;
  d.compressible.wall_bulk_modulus = 5e9;
  d.fluid.viscosity = 0.02;  // so that the pipes reach turbulence
  return d;
}
Excitation bump(double h) {
  Excitation ex;
  ex.roads.fill(std::make_shared<HalfSineRoad>(h, 0.2, 0.1, PerSide{1.0, -1.0}));
  return ex;
}
SolverOptions bdf(double rtol = 1e-8) {
  SolverOptions o;
  o.rtol = rtol;
  o.atol = 1e-10;
  o.method = Method::kBdf;
  return o;
}
double max_abs_diff(const RowMatrix& a, const RowMatrix& b) { return (a - b).cwiseAbs().maxCoeff(); }
}  // namespace

TEST(rest_state_has_zero_derivatives) {
  for (const Design& d : {design("unconnected"), design("IC-3"), everything()}) {
    const VehicleModel m(build_params(d));
    auto ws = m.make_workspace(Fidelity::kCompressible);
    std::vector<double> y = m.rest_state(Fidelity::kCompressible), ydot(y.size());
    CHECK(m.derivatives(Excitation{}, ws, 0.0, y.data(), ydot.data()) == 0);
    const std::vector<double> scale = m.state_scale(Fidelity::kCompressible);
    double worst = 0.0;
    // Pressure rates relative to the pressure, others in their own scale.
    for (size_t i = 0; i < y.size(); ++i) worst = std::max(worst, std::fabs(ydot[i]) / std::max(1.0, std::fabs(y[i])));
    CHECK(worst < 1e-9);
    CHECK(m.state_size(Fidelity::kCompressible) > kNy);
  }
}

TEST(analytic_jacobian_matches_central_differences) {
  for (const Design& d : {design("unconnected"), design("IC-3"), everything()}) {
    const VehicleModel m(build_params(d));
    const int n = m.state_size(Fidelity::kCompressible);
    auto ws = m.make_workspace(Fidelity::kCompressible);
    std::vector<double> y = m.rest_state(Fidelity::kCompressible);
    // A state away from rest: moving, deflected, with pressure differences and flows.
    const double dq[8] = {0.01, 0.004, -0.003, 0.002, 0.3, -0.2, 0.1, 0.4};
    for (int i = 0; i < 8; ++i) y[i] = dq[i];
    for (int i = kNy; i < n; ++i) {
      const double s = m.state_scale(Fidelity::kCompressible)[i];
      y[i] += (s > 1e3 ? 3e4 : 0.05 * y[i]) * std::sin(1.0 + i);  // pressures +-30 kPa, others +-5 %
      if (y[i] == 0.0) y[i] = 1e-3 * std::cos(1.0 + i);           // pipe flows at rest are zero
    }
    Eigen::MatrixXd ja(n, n), jn(n, n);
    CHECK(m.jacobian(Excitation{}, ws, 0.0, y.data(), ja.data()) == 0);
    std::vector<double> yp(y), ym(y), fp(n), fm(n);
    for (int k = 0; k < n; ++k) {
      const double h = 1e-6 * std::max(std::fabs(y[k]), k < kNy ? 1e-2 : 1e-6);
      yp = y;
      ym = y;
      yp[k] += h;
      ym[k] -= h;
      m.derivatives(Excitation{}, ws, 0.0, yp.data(), fp.data());
      m.derivatives(Excitation{}, ws, 0.0, ym.data(), fm.data());
      for (int i = 0; i < n; ++i) jn(i, k) = (fp[i] - fm[i]) / (2 * h);
    }
    // Column by column, relative to the column's size.
    double worst = 0.0;
    int worst_col = -1;
    for (int k = 0; k < n; ++k) {
      const double e = (ja.col(k) - jn.col(k)).cwiseAbs().maxCoeff() / std::max(1e-300, jn.col(k).cwiseAbs().maxCoeff());
      if (jn.col(k).cwiseAbs().maxCoeff() > 0 && e > worst) { worst = e; worst_col = k; }
    }
    if (worst > 1e-5) std::printf("  worst column %d (%s): %.3g\n", worst_col,
                                  worst_col >= kNy ? m.compressible().state_names()[worst_col - kNy].c_str() : "q",
                                  worst);
    CHECK(worst < 1e-5);
  }
}

TEST(fluid_mass_is_conserved_in_every_circuit) {
  // Inputs that keep every pressure above the vapour pressure (cavitation: see below).
  for (const Design& d : {design("IC-3"), everything()}) {
    const VehicleModel m(build_params(d));
    Excitation ex = bump(0.02);
    ex.lateral = std::make_shared<LaneChangeLateral>(3.0, 0.5, 1.0, 0.0);
    const Result r = simulate(m, ex, check::grid(3.0, 1e-3), bdf(1e-9), {}, OnError::kRaise, Fidelity::kCompressible);
    for (Eigen::Index c = 0; c < r.fluid_mass.cols(); ++c) {
      const double m0 = r.fluid_mass(0, c);
      const double drift = (r.fluid_mass.col(c).array() - m0).abs().maxCoeff() / m0;
      // The flow through the circuit over the run, for scale: the mass moved, not kept.
      std::printf("  circuit %ld: mass %.6g kg, largest relative drift %.2e\n", static_cast<long>(c), m0, drift);
      CHECK(drift < 1e-9);
    }
  }
}

TEST(cavitation_keeps_pressures_positive_and_is_flagged) {
  // A 50 mm out-of-phase bump with a lane change drives the thesis model's chambers to
  // -232 kPa absolute; the compressible fluid cavitates instead, and says so. With the
  // thesis' tyre that can pull: with lift-off the wheel leaves the ground and the chambers
  // are spared (the fluid is what is tested here).
  Design d = design("IC-3");
  d.vehicle.tyre_lift_off = false;
  const VehicleModel m(build_params(d));
  Excitation ex = bump(0.05);
  ex.lateral = std::make_shared<LaneChangeLateral>(3.0, 0.5, 1.0, 0.0);
  const std::vector<double> t = check::grid(3.0, 1e-3);
  const Result ri = simulate(m, ex, t, bdf());
  CHECK(std::min(ri.p1.minCoeff(), ri.p2.minCoeff()) < 0.0);
  CHECK(ri.cavitating.maxCoeff() == 1);
  double previous = INFINITY;
  for (double rtol : {1e-7, 1e-9}) {
    SolverOptions o = bdf(rtol);
    o.atol = 1e-13;
    const Result rc = simulate(m, ex, t, o, {}, OnError::kRaise, Fidelity::kCompressible);
    CHECK(std::min(rc.p1.minCoeff(), rc.p2.minCoeff()) > 0.0);
    CHECK(rc.cavitating.maxCoeff() == 1);
    CHECK(rc.cavitating.minCoeff() == 0);
    // Mass is still conserved, to a drift that shrinks with the tolerances.
    const double drift = (rc.fluid_mass.col(0).array() - rc.fluid_mass(0, 0)).abs().maxCoeff() / rc.fluid_mass(0, 0);
    std::printf("  cavitating run, rtol %g: mass drift %.2e, min pressure %.3g Pa\n", rtol, drift,
                std::min(rc.p1.minCoeff(), rc.p2.minCoeff()));
    CHECK(drift < previous / 5.0);
    previous = drift;
  }
}

TEST(converges_to_the_incompressible_model) {
  // Pure laminar pipes without minor losses and a small orifice blend: what remains is the
  // fluid's compressibility and the pipe's inertance, both scaled towards zero.
  for (const bool lane_change : {false, true}) {
    Design d = preset("IC-3");
    d.compressible.turbulent_friction = false;
    d.compressible.entry_loss = d.compressible.exit_loss = 0.0;
    d.compressible.orifice_transition_pressure = 10.0;
    Excitation ex;
    if (lane_change) ex.lateral = std::make_shared<LaneChangeLateral>(0.3 * 9.81, 0.3, 1.0, 0.2);
    else ex = bump(0.02);
    const std::vector<double> t = check::grid(lane_change ? 4.0 : 1.0, 2e-3);
    const VehicleModel mi(build_params(d));
    const Result ri = simulate(mi, ex, t, bdf(1e-9));
    const double scale = ri.q.col(lane_change ? 1 : 0).cwiseAbs().maxCoeff();
    double previous = INFINITY;
    for (double factor : {10.0, 100.0, 1000.0}) {
      Design df = d;
      df.compressible.bulk_modulus *= factor;
      df.compressible.inertance_factor = 1.0 / factor;
      const VehicleModel mc(build_params(df));
      const Result rc = simulate(mc, ex, t, bdf(1e-9), {}, OnError::kRaise, Fidelity::kCompressible);
      const double diff = max_abs_diff(rc.q, ri.q) / scale;
      std::printf("  %s, bulk modulus x%g: max |q_c - q_i| / max |q_i| = %.3e\n", lane_change ? "lane change" : "bump",
                  factor, diff);
      CHECK(diff < previous / 3.0);
      previous = diff;
    }
    CHECK(previous < 2e-3);
  }
}

TEST(invalid_compressible_parameters_are_named) {
  Design d = preset("IC-3");
  d.compressible.bulk_modulus = -1.0;
  CHECK_THROWS_WITH(VehicleModel(build_params(d)), std::invalid_argument, "bulk_modulus");
  d = preset("IC-3");
  d.compressible.pipe_segments = 0;
  CHECK_THROWS_WITH(VehicleModel(build_params(d)), std::invalid_argument, "pipe_segments");
  d = preset("IC-3");
  d.compressible.turbulent_reynolds = 1000.0;
  CHECK_THROWS_WITH(VehicleModel(build_params(d)), std::invalid_argument, "turbulent_reynolds");
}

TEST(a_design_outside_the_compressible_model_still_runs_incompressible) {
  Design d = preset("unconnected");
  d.vehicle.sprung_mass = 104259.6;  // sits 0.16 m down: chamber II would hold negative volume
  const VehicleModel m(build_params(d));
  CHECK(m.state_size(Fidelity::kIncompressible) == kNy);
  CHECK_THROWS_WITH(m.state_size(Fidelity::kCompressible), std::invalid_argument, "head_column");
  CHECK_THROWS_WITH(simulate(m, Excitation{}, check::grid(0.1, 0.01), bdf(), {}, OnError::kRaise, Fidelity::kCompressible),
                    std::invalid_argument, "fidelity 'compressible'");
}

TEST(the_gas_model_is_chosen_per_accumulator) {
  // One thermal accumulator of four: only circuit 1 gets a temperature state.
  FullDesign f = full_preset("IC-3");
  f.vehicle.compressible.gas_model = {GasModel::kPolytropic, GasModel::kThermal, GasModel::kPolytropic,
                                      GasModel::kPolytropic};
  const VehicleModel one(build_full_params(f));
  int thermal = 0;
  for (const std::string& n : one.compressible().state_names())
    if (n.rfind("T_gas", 0) == 0) {
      ++thermal;
      CHECK(n == "T_gas[circuit 1]");
    }
  CHECK(thermal == 1);
  // A roll-plane design's (left, right) pair becomes the four stations' accumulators.
  Design d = preset("IC-3");
  d.compressible.gas_model = {GasModel::kThermal, GasModel::kPolytropic};
  const VehicleModel sides(build_full_params(full_design(d)));
  std::vector<std::string> temperatures;
  for (const std::string& n : sides.compressible().state_names())
    if (n.rfind("T_gas", 0) == 0) temperatures.push_back(n);
  CHECK(temperatures == std::vector<std::string>({"T_gas[circuit 0]", "T_gas[circuit 2]"}));
  // Three models for four accumulators: the compressible fidelity names the field.
  f.vehicle.compressible.gas_model.pop_back();
  const VehicleModel bad(build_full_params(f));
  CHECK_THROWS_WITH(bad.compressible(), std::invalid_argument, "gas_model (entries): expected 1 (every accumulator) or 4");
}

TEST_MAIN()
