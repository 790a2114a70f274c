#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "hydrolink/runs/validity_bounds.hpp"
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
      .def_readwrite("tyre_lift_off", &FullVehicleParams::tyre_lift_off)
      .def_readwrite("tyre_contact_smoothing", &FullVehicleParams::tyre_contact_smoothing)
      .def_readwrite("axles", &FullVehicleParams::axles)
      .def_readwrite("axle_names", &FullVehicleParams::axle_names)
      .def_readwrite("axle_distance", &FullVehicleParams::axle_distance)
      .def_readwrite("fluid", &FullVehicleParams::fluid)
      .def_readwrite("struts", &FullVehicleParams::struts)
      .def_readwrite("compressible", &FullVehicleParams::compressible)
      .def_readwrite("levelling_time_constant", &FullVehicleParams::levelling_time_constant);
  // A netlist as data (hydraulics/circuit.hpp), for FullDesign.circuits (layout "custom").
  py::enum_<ChamberKind>(m, "ChamberKind").value("head", ChamberKind::kHead).value("rod", ChamberKind::kRod);
  py::enum_<LinkKind>(m, "LinkKind").value("orifice", LinkKind::kOrifice).value("pipe", LinkKind::kPipe);
  py::class_<ChamberRef>(m, "ChamberRef")
      .def(py::init<>())
      .def_readwrite("strut", &ChamberRef::strut)
      .def_readwrite("kind", &ChamberRef::kind);
  py::class_<Link>(m, "Link")
      .def(py::init<>())
      .def_readwrite("kind", &Link::kind)
      .def_readwrite("damper", &Link::damper)
      .def_readwrite("pipe", &Link::pipe);
  py::class_<CircuitNode>(m, "CircuitNode")
      .def(py::init<>())
      .def_readwrite("chamber", &CircuitNode::chamber)
      .def_readwrite("parent", &CircuitNode::parent)
      .def_readwrite("link", &CircuitNode::link);
  py::class_<Circuit>(m, "Circuit")
      .def(py::init<>())
      .def_readwrite("gas_volume", &Circuit::gas_volume)
      .def_readwrite("gas_pressure", &Circuit::gas_pressure)
      .def_readwrite("nodes", &Circuit::nodes);
  py::class_<FullDesign>(m, "FullDesign")
      .def(py::init<>())
      .def_readwrite("name", &FullDesign::name)
      .def_readwrite("vehicle", &FullDesign::vehicle)
      .def_readwrite("pipe", &FullDesign::pipe)
      .def_readwrite("layout", &FullDesign::layout)
      .def_readwrite("dampers", &FullDesign::dampers)
      .def_readwrite("circuits", &FullDesign::circuits);
  m.def("full_layout_names", &full_layout_names);
  m.def("station_names", &station_names, py::arg("axle_names"));
  m.def("coordinate_names", &coordinate_names, py::arg("num_axles"));
  m.attr("MAX_AXLES") = kMaxAxles;
  // The validity findings' bounds (runs/validity_bounds.hpp), read by hydrolink.validity.
  m.attr("SMALL_ANGLE_BOUND") = kSmallAngleBound;
  m.attr("LAMINAR_REYNOLDS") = kLaminarReynolds;
  m.attr("DAMPER_VELOCITY_RANGE") = kDamperVelocityRange;
  m.def("FullVehicleModel", [](const FullDesign& d) { return VehicleModel(build_full_params(d)); }, py::arg("design"),
        "The multi-axle (full-vehicle) build of the vehicle model.");
}
