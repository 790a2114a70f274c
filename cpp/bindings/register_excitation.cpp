#include <pybind11/stl.h>

#include "hydrolink/inputs/half_sine.hpp"
#include "hydrolink/inputs/harmonic.hpp"
#include "hydrolink/inputs/lane_change.hpp"
#include "hydrolink/inputs/rounded_step.hpp"
#include "hydrolink/inputs/sampled.hpp"
#include "registrars.hpp"

namespace py = pybind11;
using namespace hydrolink;

void register_excitation(py::module_& m) {
  py::class_<RoadInput, std::shared_ptr<RoadInput>>(m, "RoadInput", py::dynamic_attr())
      .def("__call__", [](const RoadInput& r, double t) {
        PerSide x, xd;
        r.evaluate(t, x, xd);
        return py::make_tuple(x, xd);
      }, py::arg("t"), "(x, xd) per tyre at time t")
      .def("kinks", [](const RoadInput& r) { std::vector<double> k; r.kinks(k); return k; })
      .def("__add__", [](std::shared_ptr<RoadInput> a, std::shared_ptr<RoadInput> b) {
        return std::make_shared<RoadSum>(std::vector<std::shared_ptr<const RoadInput>>{a, b});
      }, py::is_operator());
  py::class_<AccelerationInput, std::shared_ptr<AccelerationInput>>(m, "AccelerationInput", py::dynamic_attr())
      .def("__call__", &AccelerationInput::evaluate, py::arg("t"))
      .def("kinks", [](const AccelerationInput& r) { std::vector<double> k; r.kinks(k); return k; })
      .def("__add__", [](std::shared_ptr<AccelerationInput> a, std::shared_ptr<AccelerationInput> b) {
        return std::make_shared<AccelerationSum>(std::vector<std::shared_ptr<const AccelerationInput>>{a, b});
      }, py::is_operator());
  py::class_<HalfSineRoad, RoadInput, std::shared_ptr<HalfSineRoad>>(m, "HalfSineRoad", py::dynamic_attr())
      .def(py::init<double, double, double, PerSide>(), py::arg("height"), py::arg("duration"), py::arg("start"),
           py::arg("gain"));
  py::class_<RoundedStepRoad, RoadInput, std::shared_ptr<RoundedStepRoad>>(m, "RoundedStepRoad", py::dynamic_attr())
      .def(py::init<double, double, double, PerSide>(), py::arg("height"), py::arg("rate"), py::arg("start"),
           py::arg("gain"));
  py::class_<HarmonicRoad, RoadInput, std::shared_ptr<HarmonicRoad>>(m, "HarmonicRoad", py::dynamic_attr())
      .def(py::init<double, double, double, PerSide>(), py::arg("amplitude"), py::arg("frequency"), py::arg("start"),
           py::arg("gain"));
  py::class_<RoundedStepLateral, AccelerationInput, std::shared_ptr<RoundedStepLateral>>(m, "RoundedStepLateral", py::dynamic_attr())
      .def(py::init<double, double, double>(), py::arg("amplitude"), py::arg("rate"), py::arg("start"));
  py::class_<LaneChangeLateral, AccelerationInput, std::shared_ptr<LaneChangeLateral>>(m, "LaneChangeLateral", py::dynamic_attr())
      .def(py::init<double, double, double, double>(), py::arg("amplitude"), py::arg("frequency"), py::arg("cycles"),
           py::arg("start"));
  py::class_<SampledRoad, RoadInput, std::shared_ptr<SampledRoad>>(m, "SampledRoad", py::dynamic_attr())
      .def(py::init<const std::vector<double>&, const std::vector<double>&, const std::vector<double>&>(),
           py::arg("t"), py::arg("left"), py::arg("right"));
  py::class_<SampledLateral, AccelerationInput, std::shared_ptr<SampledLateral>>(m, "SampledLateral", py::dynamic_attr())
      .def(py::init<const std::vector<double>&, const std::vector<double>&>(), py::arg("t"), py::arg("ay"));
  py::class_<RoadSum, RoadInput, std::shared_ptr<RoadSum>>(m, "RoadSum", py::dynamic_attr())
      .def(py::init([](const std::vector<std::shared_ptr<RoadInput>>& parts) {
        return std::make_shared<RoadSum>(std::vector<std::shared_ptr<const RoadInput>>(parts.begin(), parts.end()));
      }), py::arg("parts"));
  py::class_<AccelerationSum, AccelerationInput, std::shared_ptr<AccelerationSum>>(m, "AccelerationSum", py::dynamic_attr())
      .def(py::init([](const std::vector<std::shared_ptr<AccelerationInput>>& parts) {
        return std::make_shared<AccelerationSum>(std::vector<std::shared_ptr<const AccelerationInput>>(parts.begin(), parts.end()));
      }), py::arg("parts"));
}
