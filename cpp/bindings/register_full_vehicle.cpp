#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "hydrolink/vehicles/full_vehicle_presets.hpp"
#include "registrars.hpp"

namespace py = pybind11;
using namespace hydrolink;

void register_full_vehicle(py::module_& m) {
  py::class_<AxleParams>(m, "AxleParams")
      .def(py::init<>())
      .def_readwrite("mass", &AxleParams::mass)
      .def_readwrite("roll_inertia", &AxleParams::roll_inertia)
      .def_readwrite("tyre_stiffness", &AxleParams::tyre_stiffness)
      .def_readwrite("tyre_damping", &AxleParams::tyre_damping)
      .def_readwrite("strut_half_track", &AxleParams::strut_half_track)
      .def_readwrite("tyre_half_track", &AxleParams::tyre_half_track)
      .def_readwrite("struts_per_station", &AxleParams::struts_per_station)
      .def_readwrite("anti_roll_stiffness", &AxleParams::anti_roll_stiffness);
  py::class_<FullVehicleParams>(m, "FullVehicleParams")
      .def(py::init<>())
      .def_readwrite("body_mass", &FullVehicleParams::body_mass)
      .def_readwrite("pitch_inertia", &FullVehicleParams::pitch_inertia)
      .def_readwrite("roll_inertia", &FullVehicleParams::roll_inertia)
      .def_readwrite("wheelbase", &FullVehicleParams::wheelbase)
      .def_readwrite("cg_to_front", &FullVehicleParams::cg_to_front)
      .def_readwrite("roll_centre_height", &FullVehicleParams::roll_centre_height)
      .def_readwrite("pitch_centre_height", &FullVehicleParams::pitch_centre_height)
      .def_readwrite("gravity", &FullVehicleParams::gravity)
      .def_readwrite("gravity_moments", &FullVehicleParams::gravity_moments)
      .def_readwrite("axles", &FullVehicleParams::axles)
      .def_readwrite("fluid", &FullVehicleParams::fluid)
      .def_readwrite("struts", &FullVehicleParams::struts)
      .def_readwrite("compressible", &FullVehicleParams::compressible)
      .def_readwrite("levelling_time_constant", &FullVehicleParams::levelling_time_constant);
  py::class_<FullDesign>(m, "FullDesign")
      .def(py::init<>())
      .def_readwrite("name", &FullDesign::name)
      .def_readwrite("vehicle", &FullDesign::vehicle)
      .def_readwrite("pipe", &FullDesign::pipe)
      .def_readwrite("layout", &FullDesign::layout)
      .def_readwrite("dampers", &FullDesign::dampers);
  m.def("full_design", &full_design, py::arg("roll_plane"), py::arg("wheelbase") = 6.0);
  m.def("full_layout_names", &full_layout_names);
  py::class_<FullEquilibrium>(m, "FullEquilibrium")
      .def_readonly("q", &FullEquilibrium::q)
      .def_readonly("deflection", &FullEquilibrium::deflection)
      .def_readonly("load", &FullEquilibrium::load)
      .def_readonly("gas_volume", &FullEquilibrium::gas_volume)
      .def_readonly("gas_pressure", &FullEquilibrium::gas_pressure)
      .def_readonly("tyre_load", &FullEquilibrium::tyre_load)
      .def_readonly("iterations", &FullEquilibrium::iterations);
  py::class_<FullVehicleModel>(m, "FullVehicleModel")
      .def(py::init([](const FullDesign& d) { return FullVehicleModel(build_full_params(d)); }), py::arg("design"))
      .def_property_readonly("equilibrium", &FullVehicleModel::equilibrium)
      .def_property_readonly("netlist_name", [](const FullVehicleModel& r) { return r.params().netlist.name; })
      .def_property_readonly("num_circuits", [](const FullVehicleModel& r) { return r.hydraulics().num_circuits(); })
      .def_property_readonly("strut_kinematics", &FullVehicleModel::strut_kinematics)
      .def_property_readonly("tyre_kinematics", &FullVehicleModel::tyre_kinematics)
      .def_property_readonly("hydraulic_state_names",
                             [](const FullVehicleModel& r) { return r.compressible().state_names(); })
      .def("state_size", &FullVehicleModel::state_size, py::arg("fidelity"))
      .def("rest_state", &FullVehicleModel::rest_state, py::arg("fidelity"))
      .def("strut_forces",
           [](const FullVehicleModel& r, const std::vector<double>& z, const std::vector<double>& zd) {
             if (z.size() != 4 || zd.size() != 4) throw std::invalid_argument("z, zd: expected 4 values each");
             Eigen::Vector4d f;
             Eigen::Matrix4d k, c;
             r.strut_forces(z.data(), zd.data(), f, k, c);
             return py::make_tuple(f, k, c);
           },
           py::arg("z"), py::arg("zd"), "One strut unit's forces and their derivatives at z (from design height), zd.")
      .def("jacobian",
           [](const FullVehicleModel& r, Fidelity fidelity, const std::vector<double>& y) {
             const int n = r.state_size(fidelity);
             if (static_cast<int>(y.size()) != n) throw std::invalid_argument("y: expected " + std::to_string(n) + " values");
             auto ws = r.make_workspace(fidelity);
             Eigen::MatrixXd j(n, n);
             if (r.jacobian(FullExcitation{}, ws, 0.0, y.data(), j.data()) != 0)
               throw std::domain_error("jacobian: not available (self-levelling) or the state is outside the model");
             return j;
           },
           py::arg("fidelity"), py::arg("y"));
  py::class_<FullResult>(m, "FullResult")
      .def_readonly("t", &FullResult::t)
      .def_readonly("q", &FullResult::q)
      .def_readonly("qd", &FullResult::qd)
      .def_readonly("qdd", &FullResult::qdd)
      .def_readonly("z", &FullResult::z)
      .def_readonly("zd", &FullResult::zd)
      .def_readonly("p1", &FullResult::p1)
      .def_readonly("p2", &FullResult::p2)
      .def_readonly("p3", &FullResult::p3)
      .def_readonly("gas_volume", &FullResult::gas_volume)
      .def_readonly("strut_force", &FullResult::strut_force)
      .def_readonly("tyre_force", &FullResult::tyre_force)
      .def_readonly("road", &FullResult::road)
      .def_readonly("damper_stage", &FullResult::damper_stage)
      .def_readonly("cavitating", &FullResult::cavitating)
      .def_readonly("levelled_volume", &FullResult::levelled_volume)
      .def_readonly("lateral", &FullResult::lateral)
      .def_readonly("longitudinal", &FullResult::longitudinal)
      .def_readonly("stats", &FullResult::stats);
  m.def("simulate_full",
        [](const FullVehicleModel& model, std::shared_ptr<RoadInput> front, std::shared_ptr<RoadInput> rear,
           double rear_delay, std::shared_ptr<LateralInput> lateral, std::shared_ptr<LateralInput> longitudinal,
           const std::vector<double>& times, const SolverOptions& options, const std::vector<double>& y0,
           Fidelity fidelity) {
          FullExcitation ex{front, rear, rear_delay, lateral, longitudinal};
          py::gil_scoped_release release;
          return simulate_full(model, ex, times, options, y0, fidelity);
        },
        py::arg("model"), py::arg("front"), py::arg("rear"), py::arg("rear_delay"), py::arg("lateral"),
        py::arg("longitudinal"), py::arg("times"), py::arg("options"), py::arg("y0") = std::vector<double>{},
        py::arg("fidelity") = Fidelity::kIncompressible);
}
