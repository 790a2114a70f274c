// Bad input gives std::invalid_argument naming the field; failed runs a SimulationError
// with the time reached and the cause.
#include <cmath>
#include <stdexcept>

#include "check.hpp"
#include "hydrolink/core/errors.hpp"
#include "hydrolink/inputs/half_sine.hpp"
#include "hydrolink/vehicles/full_vehicle_presets.hpp"

using namespace hydrolink;

TEST(invalid_parameters_name_the_field) {
  Design d = preset("IC-3");
  d.vehicle.sprung_mass = -1.0;
  CHECK_THROWS_WITH(build_params(d), std::invalid_argument, "sprung_mass: expected > 0, got -1");
  d = preset("IC-3");
  d.struts[1].rod_side_area = 0.03;
  CHECK_THROWS_WITH(build_params(d), std::invalid_argument, "rod_side_area[right]");
  d = preset("IC-3");
  d.struts[0].gas_volume = NAN;
  CHECK_THROWS_WITH(build_params(d), std::invalid_argument, "gas_volume[left]: expected a finite number");
  d = preset("IC-3");
  d.struts[0].rod_side_area = 0.0;  // chamber I piped to the other strut: the netlist's check
  CHECK_THROWS_WITH(VehicleModel(build_params(d)), std::invalid_argument,
                    "rod_side_area[left]: expected > 0 for layout 'roll-interconnected'");
  d = preset("IC-1");
  d.pipe.diameter = 0.0;
  CHECK_THROWS_WITH(build_params(d), std::invalid_argument, "pipe_diameter");
  CHECK_THROWS_WITH(preset("IC-9"), std::invalid_argument, "IC-9");
}

TEST(static_pressure_at_or_below_atmospheric_is_rejected) {
  Design d = preset("unconnected");
  d.struts[0].static_pressure = 101300.0;
  CHECK_THROWS_WITH(build_params(d), std::invalid_argument, "static_pressure[left]: expected > atmospheric_pressure");
}

// Physically inconsistent parameters (issue 15 part 4): the bound and its reason, so the C++
// API, the Python API and an FMU refuse them alike.
TEST(inconsistent_parameters_name_the_bound_and_its_reason) {
  Design d = preset("IC-3");
  d.struts[0].orifice_area = 300.0;  // mm^2 given as m^2
  CHECK_THROWS_WITH(build_params(d), std::invalid_argument, "orifice_area[left]: expected < head_area[left]");
  d = preset("unconnected");
  d.struts[1].orifice_area = d.struts[1].head_area;
  CHECK_THROWS_WITH(build_params(d), std::invalid_argument, "as large as the piston");
  d = preset("IC-3");
  d.vehicle.strut_half_track = {700.0, 700.0};  // mm given as m
  CHECK_THROWS_WITH(build_params(d), std::invalid_argument,
                    "strut_half_track[left]: expected < tyre_half_track[left] = 1.03 m (the strut stands on the axle");
  FullDesign full = full_preset("IC-3");
  full.vehicle.axles[1].strut_half_track[1] = full.vehicle.axles[1].tyre_half_track[1];
  CHECK_THROWS_WITH(build_full_params(full), std::invalid_argument,
                    "rear.strut_half_track[right]: expected < rear.tyre_half_track[right]");
  d = preset("unconnected");
  d.vehicle.sprung_mass *= 8.0;  // the gas compressed to ~21 % of its design volume at rest
  CHECK_THROWS_WITH(VehicleModel(build_params(d)), std::invalid_argument,
                    "static equilibrium: static_pressure[left] = 700000 Pa with gas_volume[left] = 0.00672 m^3: at rest "
                    "the load compresses");
}

namespace {
// The std::invalid_argument a call throws, or "" if it throws none.
template <class F>
std::string invalid_argument_of(F&& call) {
  try {
    call();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}
}  // namespace

// Every strut and damper check lives in validate() and the netlist's topology, not in the
// presets: a model built from parameters directly fails with the preset path's message.
TEST(models_built_from_params_directly_are_checked_like_the_presets) {
  {  // the gas charged at atmospheric pressure, roll plane
    Design d = preset("unconnected");
    RollPlaneParams direct = build_params(d);
    d.struts[0].static_pressure = direct.struts[0].static_pressure = 101300.0;
    const std::string via_preset = invalid_argument_of([&] { build_params(d); });
    CHECK(via_preset.find("static_pressure[left]: expected > atmospheric_pressure = 101300") == 0);
    CHECK(via_preset.find("got 101300") != std::string::npos);
    CHECK(invalid_argument_of([&] { VehicleModel m(direct); }) == via_preset);
  }
  {  // the same on the full vehicle, named by station
    FullDesign d = full_preset("IC-3");
    FullVehicleParams direct = build_full_params(d);
    d.vehicle.struts[2].static_pressure = direct.struts[2].static_pressure = 9e4;
    const std::string via_preset = invalid_argument_of([&] { build_full_params(d); });
    CHECK(via_preset.find("static_pressure[RL]: expected > atmospheric_pressure") == 0);
    CHECK(via_preset.find("got 90000") != std::string::npos);
    CHECK(invalid_argument_of([&] { VehicleModel m(direct); }) == via_preset);
  }
  {  // a single-acting strut (A_1 = 0) whose chamber I the netlist pipes to the other strut
    Design d = preset("IC-3");
    RollPlaneParams direct = build_params(d);
    d.struts[1].rod_side_area = direct.struts[1].rod_side_area = 0.0;
    const std::string via_preset = invalid_argument_of([&] { VehicleModel m(build_params(d)); });
    CHECK(via_preset.find("rod_side_area[right]: expected > 0 for layout 'roll-interconnected'") == 0);
    CHECK(via_preset.find("got 0") != std::string::npos);
    CHECK(invalid_argument_of([&] { VehicleModel m(direct); }) == via_preset);
    FullDesign f = full_preset("IC-3");
    FullVehicleParams full = build_full_params(f);
    f.vehicle.struts[3].rod_side_area = full.struts[3].rod_side_area = 0.0;
    const std::string full_preset_path = invalid_argument_of([&] { VehicleModel m(build_full_params(f)); });
    CHECK(full_preset_path.find("rod_side_area[RR]: expected > 0 for layout 'roll'") == 0);
    CHECK(invalid_argument_of([&] { VehicleModel m(full); }) == full_preset_path);
  }
  {  // a multi-stage valve that closes as it opens: the damper's own check, by either path
    Design d = preset("IC-3");
    d.dampers[0].kind = DamperKind::kMultiStage;
    d.dampers[0].multistage.open_area = 1e-4;  // below stage1_area = 2e-4
    const std::string via_preset = invalid_argument_of([&] { build_params(d); });
    CHECK(via_preset.find("damper[left].open_area: expected > stage1_area = 0.0002") == 0);
    CHECK(via_preset.find("got 0.0001") != std::string::npos);
    CHECK(invalid_argument_of([&] { MultiStageDamper m(d.dampers[0].multistage, "damper[left]"); }) == via_preset);
    d.dampers[0].kind = static_cast<DamperKind>(7);
    CHECK_THROWS_WITH(build_params(d), std::invalid_argument, "damper[left].kind: expected 0 (fixed), 1 (multistage) or 2 (table), got 7");
  }
}

TEST(netlist_errors_are_clear) {
  Design d = preset("IC-3");
  RollPlaneParams p = build_params(d);
  p.netlist.circuits[1].nodes[1].chamber = {1, ChamberKind::kRod};  // I_r twice, I_l nowhere
  CHECK_THROWS_WITH(VehicleModel(std::move(p)), std::invalid_argument, "in two places");
  RollPlaneParams q = build_params(d);
  q.netlist.circuits.pop_back();
  CHECK_THROWS_WITH(VehicleModel(std::move(q)), std::invalid_argument, "in no circuit");
}

TEST(state_with_no_gas_volume_is_a_simulation_error) {
  // x_s - x_u = -0.3 m compresses the unconnected struts past their 0.232 m of gas.
  const VehicleModel m = check::model("unconnected");
  auto ws = m.make_workspace();
  const double y[kNy] = {-0.3, 0, 0, 0, 0, 0, 0, 0};
  double yd[kNy];
  CHECK(m.derivatives(Excitation{}, ws, 0.0, y, yd) == 1);
  CHECK(ws.hyd.collapsed_circuit == 0);
  bool caught = false;
  try {
    simulate(m, Excitation{}, {0.0, 1.0}, SolverOptions{}, std::vector<double>(y, y + kNy));
  } catch (const SimulationError& e) {
    caught = true;
    std::printf("  %s\n", e.what());
    CHECK(e.t() == 0.0);
    CHECK(std::string(e.what()).find("gas volume of the left strut") != std::string::npos);
    CHECK(e.state().size() == 8);
  }
  CHECK(caught);
}

TEST(a_one_metre_bump_ends_in_a_result_or_a_clear_error) {
  // The gas law stiffens without bound, so the struts survive; the run must then be finite.
  for (const auto& name : preset_names()) {
    const VehicleModel m = check::model(name);
    Excitation ex;
    ex.roads.fill(std::make_shared<HalfSineRoad>(1.0, 0.1, 0.1, PerSide{1.0, -1.0}));
    try {
      const Result r = simulate(m, ex, check::grid(1.0, 0.01), SolverOptions{});
      CHECK(r.q.allFinite() && r.p2.allFinite() && r.qdd.allFinite());
      CHECK((r.gas_volume.array() > 0.0).all());
    } catch (const SimulationError& e) {
      CHECK(e.t() > 0.0 && !e.flag().empty());
    }
  }
}

TEST(too_much_work_names_the_flag) {
  const VehicleModel m = check::model("IC-3");
  Excitation ex;
  ex.roads.fill(std::make_shared<HalfSineRoad>(0.05, 0.2, 0.0, PerSide{1.0, -1.0}));
  SolverOptions o;
  o.method = Method::kAdams;  // CVODE's flag (the default method's is RK_TOO_MUCH_WORK: test_runge_kutta)
  o.max_steps = 5;
  CHECK_THROWS_WITH(simulate(m, ex, {0.0, 0.15}, o), SimulationError, "CV_TOO_MUCH_WORK");
}

TEST(bad_solver_options_and_grids) {
  const VehicleModel m = check::model("IC-3");
  SolverOptions o;
  o.rtol = -1;
  CHECK_THROWS_WITH(simulate(m, Excitation{}, {0.0, 1.0}, o), std::invalid_argument, "rtol");
  CHECK_THROWS_WITH(simulate(m, Excitation{}, {0.0, 1.0, 0.5}, SolverOptions{}), std::invalid_argument, "t[2]");
  CHECK_THROWS_WITH(simulate(m, Excitation{}, {0.0, NAN}, SolverOptions{}), std::invalid_argument, "t[1]");
}

TEST_MAIN()
