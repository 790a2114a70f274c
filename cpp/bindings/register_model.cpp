#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "hydrolink/vehicles/presets.hpp"
#include "registrars.hpp"

namespace py = pybind11;
using namespace hydrolink;

void register_model(py::module_& m) {
  py::class_<VehicleParams>(m, "VehicleParams")
      .def(py::init<>())
      .def_readwrite("sprung_mass", &VehicleParams::sprung_mass)
      .def_readwrite("unsprung_mass", &VehicleParams::unsprung_mass)
      .def_readwrite("sprung_inertia", &VehicleParams::sprung_inertia)
      .def_readwrite("unsprung_inertia", &VehicleParams::unsprung_inertia)
      .def_readwrite("tyre_stiffness", &VehicleParams::tyre_stiffness)
      .def_readwrite("tyre_damping", &VehicleParams::tyre_damping)
      .def_readwrite("strut_half_track", &VehicleParams::strut_half_track)
      .def_readwrite("tyre_half_track", &VehicleParams::tyre_half_track)
      .def_readwrite("roll_centre_height", &VehicleParams::roll_centre_height)
      .def_readwrite("struts_per_side", &VehicleParams::struts_per_side)
      .def_readwrite("gravity", &VehicleParams::gravity)
      .def_readwrite("anti_roll_stiffness", &VehicleParams::anti_roll_stiffness)
      .def_readwrite("gravity_roll_moment", &VehicleParams::gravity_roll_moment)
      .def_readwrite("tyre_lift_off", &VehicleParams::tyre_lift_off)
      .def_readwrite("tyre_contact_smoothing", &VehicleParams::tyre_contact_smoothing);
  py::class_<FluidParams>(m, "FluidParams")
      .def(py::init<>())
      .def_readwrite("density", &FluidParams::density)
      .def_readwrite("viscosity", &FluidParams::viscosity)
      .def_readwrite("discharge_coefficient", &FluidParams::discharge_coefficient)
      .def_readwrite("polytropic_index", &FluidParams::polytropic_index)
      .def_readwrite("atmospheric_pressure", &FluidParams::atmospheric_pressure);
  py::class_<StrutParams>(m, "StrutParams")
      .def(py::init<>())
      .def_readwrite("head_area", &StrutParams::head_area)
      .def_readwrite("rod_side_area", &StrutParams::rod_side_area)
      .def_readwrite("gas_volume", &StrutParams::gas_volume)
      .def_readwrite("static_pressure", &StrutParams::static_pressure)
      .def_readwrite("orifice_area", &StrutParams::orifice_area)
      .def_readwrite("bump_travel", &StrutParams::bump_travel)
      .def_readwrite("rebound_travel", &StrutParams::rebound_travel)
      .def_readwrite("stop_stiffness", &StrutParams::stop_stiffness)
      .def_readwrite("stop_cubic_stiffness", &StrutParams::stop_cubic_stiffness)
      .def_readwrite("stop_damping", &StrutParams::stop_damping);
  py::class_<PipeParams>(m, "PipeParams")
      .def(py::init<>())
      .def_readwrite("length", &PipeParams::length)
      .def_readwrite("diameter", &PipeParams::diameter);
  py::class_<MultiStageParams>(m, "MultiStageParams")
      .def(py::init<>())
      .def_readwrite("stage1_area", &MultiStageParams::stage1_area)
      .def_readwrite("open_area", &MultiStageParams::open_area)
      .def_readwrite("crack_pressure", &MultiStageParams::crack_pressure)
      .def_readwrite("open_pressure", &MultiStageParams::open_pressure)
      .def_readwrite("rebound_crack_pressure", &MultiStageParams::rebound_crack_pressure)
      .def_readwrite("rebound_open_pressure", &MultiStageParams::rebound_open_pressure)
      .def_readwrite("tuning", &MultiStageParams::tuning)
      .def_readwrite("smoothing", &MultiStageParams::smoothing);
  py::class_<TableDamperParams>(m, "TableDamperParams")
      .def(py::init<>())
      .def_readwrite("velocity", &TableDamperParams::velocity)
      .def_readwrite("force", &TableDamperParams::force)
      .def("validate", &TableDamperParams::validate, py::arg("where"));
  py::enum_<DamperKind>(m, "DamperKind")
      .value("fixed", DamperKind::kFixed)
      .value("multistage", DamperKind::kMultiStage)
      .value("table", DamperKind::kTable);
  py::class_<DamperSpec>(m, "DamperSpec")
      .def(py::init<>())
      .def_readwrite("kind", &DamperSpec::kind)
      .def_readwrite("multistage", &DamperSpec::multistage)
      .def_readwrite("table", &DamperSpec::table);
  py::enum_<Fidelity>(m, "Fidelity")
      .value("incompressible", Fidelity::kIncompressible)
      .value("compressible", Fidelity::kCompressible);
  py::enum_<GasModel>(m, "GasModel").value("polytropic", GasModel::kPolytropic).value("thermal", GasModel::kThermal);
  py::class_<CompressibleParams>(m, "CompressibleParams")
      .def(py::init<>())
      .def_readwrite("bulk_modulus", &CompressibleParams::bulk_modulus)
      .def_readwrite("wall_bulk_modulus", &CompressibleParams::wall_bulk_modulus)
      .def_readwrite("air_fraction", &CompressibleParams::air_fraction)
      .def_readwrite("air_polytropic_index", &CompressibleParams::air_polytropic_index)
      .def_readwrite("vapour_pressure", &CompressibleParams::vapour_pressure)
      .def_readwrite("head_column", &CompressibleParams::head_column)
      .def_readwrite("rod_column", &CompressibleParams::rod_column)
      .def_readwrite("head_dead_volume", &CompressibleParams::head_dead_volume)
      .def_readwrite("rod_dead_volume", &CompressibleParams::rod_dead_volume)
      .def_readwrite("orifice_transition_pressure", &CompressibleParams::orifice_transition_pressure)
      .def_readwrite("orifice_laminar_coefficient", &CompressibleParams::orifice_laminar_coefficient)
      .def_readwrite("valve_time_constant", &CompressibleParams::valve_time_constant)
      .def_readwrite("pipe_segments", &CompressibleParams::pipe_segments)
      .def_readwrite("inertance_factor", &CompressibleParams::inertance_factor)
      .def_readwrite("turbulent_friction", &CompressibleParams::turbulent_friction)
      .def_readwrite("laminar_reynolds", &CompressibleParams::laminar_reynolds)
      .def_readwrite("turbulent_reynolds", &CompressibleParams::turbulent_reynolds)
      .def_readwrite("entry_loss", &CompressibleParams::entry_loss)
      .def_readwrite("exit_loss", &CompressibleParams::exit_loss)
      .def_readwrite("gas_model", &CompressibleParams::gas_model)
      .def_readwrite("heat_capacity_ratio", &CompressibleParams::heat_capacity_ratio)
      .def_readwrite("thermal_time_constant", &CompressibleParams::thermal_time_constant)
      .def_readwrite("gas_temperature", &CompressibleParams::gas_temperature);
  py::class_<Design>(m, "Design")
      .def(py::init<>())
      .def_readwrite("name", &Design::name)
      .def_readwrite("vehicle", &Design::vehicle)
      .def_readwrite("fluid", &Design::fluid)
      .def_readwrite("struts", &Design::struts)
      .def_readwrite("pipe", &Design::pipe)
      .def_readwrite("layout", &Design::layout)
      .def_readwrite("dampers", &Design::dampers)
      .def_readwrite("compressible", &Design::compressible);
  m.def("preset", &preset, py::arg("name"));
  m.def("preset_names", &preset_names);
  m.def("layout_names", &layout_names);

  py::class_<StaticEquilibrium>(m, "StaticEquilibrium")
      .def_readonly("q", &StaticEquilibrium::q)
      .def_readonly("load", &StaticEquilibrium::load)
      .def_readonly("deflection", &StaticEquilibrium::deflection)
      .def_readonly("p1", &StaticEquilibrium::p1)
      .def_readonly("p2", &StaticEquilibrium::p2)
      .def_readonly("p3", &StaticEquilibrium::p3)
      .def_readonly("gas_volume", &StaticEquilibrium::gas_volume)
      .def_readonly("gas_pressure", &StaticEquilibrium::gas_pressure)
      .def_readonly("tyre_load", &StaticEquilibrium::tyre_load)
      .def_readonly("iterations", &StaticEquilibrium::iterations);
  py::class_<StrutState>(m, "StrutState")
      .def_readonly("force", &StrutState::force)
      .def_readonly("dforce_dz", &StrutState::dforce_dz)
      .def_readonly("dforce_dzd", &StrutState::dforce_dzd)
      .def_readonly("p1", &StrutState::p1)
      .def_readonly("p2", &StrutState::p2)
      .def_readonly("p3", &StrutState::p3)
      .def_readonly("gas_volume", &StrutState::gas_volume)
      .def_readonly("orifice_flow", &StrutState::orifice_flow)
      .def_readonly("damper_pressure", &StrutState::damper_pressure)
      .def_readonly("damper_area", &StrutState::damper_area)
      .def_readonly("damper_stage", &StrutState::damper_stage);
  py::class_<Linearization>(m, "Linearization")
      .def_readonly("mass", &Linearization::mass)
      .def_readonly("damping", &Linearization::damping)
      .def_readonly("stiffness", &Linearization::stiffness)
      .def_readonly("road_displacement", &Linearization::road_displacement)
      .def_readonly("road_rate", &Linearization::road_rate)
      .def_readonly("lateral", &Linearization::lateral);
  // The one vehicle model; RollPlaneModel(design) and FullVehicleModel(design) build it.
  py::class_<VehicleModel>(m, "VehicleModel")
      .def_property_readonly("num_axles", &VehicleModel::num_axles)
      .def_property_readonly("num_stations", &VehicleModel::num_stations)
      .def_property_readonly("equilibrium", &VehicleModel::equilibrium)
      .def_property_readonly("static_force", &VehicleModel::static_force)
      .def_property_readonly("netlist_name", [](const VehicleModel& r) { return r.params().netlist.name; })
      .def_property_readonly("num_circuits", [](const VehicleModel& r) { return r.hydraulics().num_circuits(); })
      .def_property_readonly("strut_kinematics", [](const VehicleModel& r) { return Eigen::MatrixXd(r.strut_kinematics()); })
      .def_property_readonly("tyre_kinematics", [](const VehicleModel& r) { return Eigen::MatrixXd(r.tyre_kinematics()); })
      .def(
          "chamber_empty_deflection",
          [](const VehicleModel& r) {
            const CompressibleNetwork& net = r.compressible();
            std::vector<std::pair<double, double>> out;
            for (int s = 0; s < r.num_stations(); ++s)
              out.emplace_back(net.empty_deflection(s, ChamberKind::kHead), net.empty_deflection(s, ChamberKind::kRod));
            return out;
          },
          "Per station, the deflections from design height [m] at which the compressible model's chamber II "
          "(below it) and chamber I (above it) hold no fluid; NaN for a vented chamber. ValueError if the "
          "compressible fidelity is not available for the design.")
      .def("strut_state", &VehicleModel::strut_state, py::arg("z"), py::arg("zd"),
           "Strut state at deflections z from design height and velocities zd (one strut unit per station).")
      .def("linearize", &VehicleModel::linearize, py::arg("gravity_roll_moment"))
      .def("state_size", &VehicleModel::state_size, py::arg("fidelity"))
      .def("rest_state", &VehicleModel::rest_state, py::arg("fidelity"))
      .def("state_scale", &VehicleModel::state_scale, py::arg("fidelity"))  // atol = atol * scale per state
      .def_property_readonly("hydraulic_state_names",
                             [](const VehicleModel& r) { return r.compressible().state_names(); })
      .def("jacobian",
           [](const VehicleModel& r, Fidelity fidelity, const std::vector<double>& y) {
             const int n = r.state_size(fidelity);
             if (static_cast<int>(y.size()) != n)
               throw std::invalid_argument("y: expected " + std::to_string(n) + " values, got " + std::to_string(y.size()));
             auto ws = r.make_workspace(fidelity);
             Eigen::MatrixXd j(n, n);
             if (r.jacobian(Excitation{}, ws, 0.0, y.data(), j.data()) != 0)
               throw std::domain_error("jacobian: not available (self-levelling) or the state is outside the model (a gas "
                                       "volume, chamber volume or pressure is not positive)");
             return j;
           },
           py::arg("fidelity"), py::arg("y"), "Jacobian df/dy of the state derivative (no inputs), e.g. at rest_state().")
      .def(
      "derivatives",
      [](const VehicleModel& r, Fidelity fidelity, const std::vector<double>& y) {
        const int n = r.state_size(fidelity);
        if (static_cast<int>(y.size()) != n)
          throw std::invalid_argument("y: expected " + std::to_string(n) + " values, got " + std::to_string(y.size()));
        auto ws = r.make_workspace(fidelity);
        Eigen::VectorXd ydot(n);
        if (r.derivatives(Excitation{}, ws, 0.0, y.data(), ydot.data()) != 0)
          throw std::domain_error("derivatives: the state is outside the model (a gas volume, chamber volume or "
                                  "pressure is not positive)");
        return ydot;
      },
      py::arg("fidelity"), py::arg("y"), "The state derivative dy/dt at state y with no inputs (the right-hand side).");
  m.def("RollPlaneModel", [](const Design& d) { return VehicleModel(build_params(d)); }, py::arg("design"),
        "The one-axle (roll-plane) build of the vehicle model.");
}
