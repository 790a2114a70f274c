#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "hydrolink/runs/batch.hpp"
#include "hydrolink/runs/derived_outputs.hpp"
#include "hydrolink/core/errors.hpp"
#include "hydrolink/runs/frequency_response.hpp"
#include "hydrolink/runs/simulate.hpp"
#include <atomic>
#include <chrono>
#include <optional>

#include "registrars.hpp"

namespace py = pybind11;
using namespace hydrolink;

namespace {
// An output grid from numpy in one copy of its buffer: the list caster would make and read
// a Python float per sample (about 0.3 ms for 10001 of them, a tenth of a dopri5 run).
using Grid = py::array_t<double, py::array::c_style | py::array::forcecast>;

// A run's inputs on `model`: Excitation::along, refusing what the vehicle cannot take.
Excitation run_excitation(const VehicleModel& model, std::shared_ptr<RoadInput> road,
                          std::shared_ptr<AccelerationInput> lateral, std::shared_ptr<AccelerationInput> longitudinal,
                          std::shared_ptr<RoadInput> rear_road, const std::vector<double>& axle_delays) {
  if (model.num_axles() < 2 && rear_road)
    throw std::invalid_argument("rear_road: the one-axle (roll-plane) vehicle has no rear axle");
  if (!axle_delays.empty() && static_cast<int>(axle_delays.size()) != model.num_axles())
    throw std::invalid_argument("axle_delays: " + std::to_string(axle_delays.size()) + " values for a vehicle of " +
                                std::to_string(model.num_axles()) + " axles (expected one per axle)");
  return Excitation::along(road, lateral, longitudinal, rear_road, axle_delays);
}
// A read-only numpy view of an Eigen array owned by `base` (1-D for a column).
template <class M>
py::array view(const M& m, py::handle base, bool flat = false) {
  using T = typename M::Scalar;
  const auto rows = static_cast<py::ssize_t>(m.rows()), cols = static_cast<py::ssize_t>(m.cols());
  const auto size = static_cast<py::ssize_t>(sizeof(T));
  py::array a = flat ? py::array(py::dtype::of<T>(), {rows}, {size}, m.data(), base)
                     : py::array(py::dtype::of<T>(), {rows, cols}, {cols * size, size}, m.data(), base);
  a.attr("flags").attr("writeable") = false;
  return a;
}

// outputs: None (every derived array) or the names to record during the run.
OutputSet outputs_of(const std::optional<std::vector<std::string>>& names) {
  return names ? output_set(*names) : OutputSet().set();
}

std::vector<double> grid_values(const Grid& t) {
  if (t.ndim() != 1) throw std::invalid_argument("t: expected a 1-D array of output times, got " +
                                                 std::to_string(t.ndim()) + " dimensions");
  return std::vector<double>(t.data(), t.data() + t.size());
}
}  // namespace

void register_simulate(py::module_& m) {
  py::enum_<Method>(m, "Method").value("bdf", Method::kBdf).value("adams", Method::kAdams).value("dopri5", Method::kDopri5).value("tsit5", Method::kTsit5)
      .value("rodas5p", Method::kRodas5p)
      .value("arkode_dirk", Method::kArkodeDirk)
      .value("default", Method::kDefault);
  m.def("default_method", [](bool stiff) { return std::string(method_name(default_method(stiff))); }, py::arg("stiff"),
        "The name of the method a run takes when none is asked for: the stiff (compressible) or non-stiff one.");
  py::enum_<JacobianKind>(m, "JacobianKind")
      .value("analytic", JacobianKind::kAnalytic)
      .value("finite_difference", JacobianKind::kFiniteDifference);
  py::class_<SolverOptions>(m, "SolverOptions")
      .def(py::init<>())
      .def_readwrite("rtol", &SolverOptions::rtol)
      .def_readwrite("atol", &SolverOptions::atol)
      .def_readwrite("method", &SolverOptions::method)
      .def_readwrite("jacobian", &SolverOptions::jacobian)
      .def_readwrite("max_steps", &SolverOptions::max_steps)
      .def_readwrite("max_step", &SolverOptions::max_step);
  py::class_<SolverStats>(m, "SolverStats")
      .def_readonly("steps", &SolverStats::steps)
      .def_readonly("rhs_evals", &SolverStats::rhs_evals)
      .def_readonly("jac_evals", &SolverStats::jac_evals)
      .def_readonly("linear_setups", &SolverStats::linear_setups)
      .def_readonly("nonlinear_iterations", &SolverStats::nonlinear_iterations)
      .def_readonly("nonlinear_failures", &SolverStats::nonlinear_failures)
      .def_readonly("error_test_failures", &SolverStats::error_test_failures)
      .def_readonly("restarts", &SolverStats::restarts)
      .def_readonly("wall_time", &SolverStats::wall_time);
  m.def("derived_output_names", [] {
    std::vector<std::string> names;
    for (const DerivedArray& a : derived_arrays()) names.emplace_back(a.name);
    return names;
  }, "The arrays a Result derives from its states, in a fixed order.");
  m.def("state_output_names", &state_names, "The arrays every Result holds: t and the states.");
  py::class_<Result>(m, "Result")
      // The arrays it holds (the states and the derived arrays derived so far) as read-only
      // numpy views of its own buffers, no copy (each view keeps the Result alive); the
      // 0/1 flags as a bool copy.
      .def("arrays",
           [](py::object self) {
             const Result& r = self.cast<const Result&>();
             py::dict d;
             d["t"] = view(r.t, self, true);
             d["q"] = view(r.q, self);
             d["qd"] = view(r.qd, self);
             d["hydraulic_state"] = view(r.hydraulic_state, self);
             d["levelled_volume"] = view(r.levelled_volume, self);
             const std::vector<DerivedArray>& table = derived_arrays();
             for (size_t i = 0; i < table.size(); ++i) {
               if (!r.derived[i]) continue;
               const DerivedArray& a = table[i];
               if (a.real) d[a.name] = view(r.*a.real, self, a.width == Width::kOne);
               else if (a.boolean) d[a.name] = view(r.*a.integer, self).attr("astype")("bool");
               else d[a.name] = view(r.*a.integer, self);
             }
             return d;
           })
      // Derives the named arrays (derive_outputs) from the states, for all samples, in C++
      // with the GIL released; the inputs must be the run's.
      .def("derive",
           [](Result& r, const VehicleModel& model, const std::vector<std::string>& names,
              std::shared_ptr<RoadInput> road, std::shared_ptr<AccelerationInput> lateral,
              std::shared_ptr<AccelerationInput> longitudinal, std::shared_ptr<RoadInput> rear_road,
              const std::vector<double>& axle_delays) {
             const OutputSet which = output_set(names);
             const Excitation ex = run_excitation(model, road, lateral, longitudinal, rear_road, axle_delays);
             py::gil_scoped_release release;
             derive_outputs(model, ex, r, which);
           },
           py::arg("model"), py::arg("names"), py::arg("road"), py::arg("lateral"), py::arg("longitudinal") = nullptr,
           py::arg("rear_road") = nullptr, py::arg("axle_delays") = std::vector<double>{})
      .def_readonly("stats", &Result::stats)
      .def_readonly("complete", &Result::complete)
      .def_property_readonly("failure_message", [](const Result& r) { return r.failure.message; })
      .def_property_readonly("failure_t", [](const Result& r) { return r.failure.t; })
      .def_property_readonly("failure_flag", [](const Result& r) { return r.failure.flag; })
      .def_property_readonly("failure_state", [](const Result& r) { return r.failure.state; });
  py::enum_<OnError>(m, "OnError").value("raise_", OnError::kRaise).value("partial", OnError::kPartial);

  // SimulationError carries t, flag and state as attributes (a RuntimeError subclass).
  // Leaked on purpose: a static py::object would be released after the interpreter is gone.
  static py::handle exc = py::exception<SimulationError>(m, "SimulationError", PyExc_RuntimeError).release();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const SimulationError& e) {
      py::object inst = py::reinterpret_borrow<py::object>(exc)(e.what());
      inst.attr("t") = e.t();
      inst.attr("flag") = e.flag();
      inst.attr("state") = e.state();
      PyErr_SetObject(exc.ptr(), inst.ptr());
    }
  });

  py::enum_<ResponseMode>(m, "ResponseMode")
      .value("bounce", ResponseMode::kBounce)
      .value("roll", ResponseMode::kRoll)
      .value("pitch", ResponseMode::kPitch)
      .value("warp", ResponseMode::kWarp);
  py::class_<ResponsePattern>(m, "ResponsePattern")
      .def_readonly("road_gain", &ResponsePattern::road_gain)
      .def_readonly("body", &ResponsePattern::body)
      .def_readonly("axles", &ResponsePattern::axles)
      .def_readonly("road_reference", &ResponsePattern::road_reference);
  m.def("response_pattern", &response_pattern, py::arg("model"), py::arg("mode"), py::arg("amplitude") = 1.0);
  py::class_<SteadyStateSettings>(m, "SteadyStateSettings")
      .def(py::init<>())
      .def_readwrite("mode", &SteadyStateSettings::mode)
      .def_readwrite("amplitude", &SteadyStateSettings::amplitude)
      .def_readwrite("tolerance", &SteadyStateSettings::tolerance)
      .def_readwrite("window", &SteadyStateSettings::window)
      .def_readwrite("min_cycles", &SteadyStateSettings::min_cycles)
      .def_readwrite("max_cycles", &SteadyStateSettings::max_cycles)
      .def_readwrite("max_time", &SteadyStateSettings::max_time)
      .def_readwrite("samples_per_cycle", &SteadyStateSettings::samples_per_cycle)
      .def_readwrite("chain_length", &SteadyStateSettings::chain_length)
      .def_readwrite("solver", &SteadyStateSettings::solver)
      .def_readwrite("fidelity", &SteadyStateSettings::fidelity);
  py::class_<SteadyStateResponse>(m, "SteadyStateResponse")
      .def_readonly("frequency", &SteadyStateResponse::frequency)
      .def_readonly("amplitude", &SteadyStateResponse::amplitude)
      .def_readonly("rate_amplitude", &SteadyStateResponse::rate_amplitude)
      .def_readonly("strut_velocity_amplitude", &SteadyStateResponse::strut_velocity_amplitude)
      .def_readonly("mode_amplitude", &SteadyStateResponse::mode_amplitude)
      .def_readonly("cycles", &SteadyStateResponse::cycles)
      .def_readonly("converged", &SteadyStateResponse::converged)
      .def_readonly("error", &SteadyStateResponse::error);
  // Progress and cancellation shared between a running sweep and the Python thread watching it.
  struct SweepControl {
    std::atomic<long> done{0};
    std::atomic<bool> cancel{false};
  };
  py::class_<SweepControl>(m, "SweepControl")
      .def(py::init<>())
      .def_property_readonly("done", [](const SweepControl& c) { return c.done.load(); })
      .def("cancel", [](SweepControl& c) { c.cancel = true; });
  m.def("frequency_sweep",
        [](const VehicleModel& model, const std::vector<double>& freqs, const SteadyStateSettings& settings,
           int threads, SweepControl* control) {
          py::gil_scoped_release release;
          return frequency_sweep(model, freqs, settings, threads, control ? &control->done : nullptr,
                                 control ? &control->cancel : nullptr);
        },
        py::arg("model"), py::arg("freqs"), py::arg("settings"), py::arg("threads") = 0,
        py::arg("control") = nullptr);

  py::class_<BatchOutcome>(m, "BatchOutcome")
      .def_readonly("cpu_time", &BatchOutcome::cpu_time)
      .def_readonly("worker", &BatchOutcome::worker)
      .def_readonly("ok", &BatchOutcome::ok)
      .def_property_readonly("result", [](BatchOutcome& o) -> Result& { return o.result; },
                             py::return_value_policy::reference_internal)
      .def_readonly("error", &BatchOutcome::error)
      .def_readonly("kind", &BatchOutcome::kind)
      .def_readonly("t", &BatchOutcome::t)
      .def_readonly("flag", &BatchOutcome::flag)
      .def_readonly("state", &BatchOutcome::state);
  // jobs: (model, road, lateral, times, options, y0, fidelity, outputs, longitudinal,
  // rear_road, axle_delays) tuples, all eleven given (the fidelity is never guessed; outputs
  // None: all; the last three as hl.simulate's, None and [] for a roll plane); the models
  // stay referenced by the list for the whole call.
  m.def("simulate_batch",
        [](const std::vector<py::tuple>& jobs, int threads, SweepControl* control) {
          std::vector<BatchJob> cjobs;
          cjobs.reserve(jobs.size());
          auto road_of = [](const py::handle& h) {
            return h.is_none() ? nullptr : h.cast<std::shared_ptr<RoadInput>>();
          };
          auto acceleration_of = [](const py::handle& h) {
            return h.is_none() ? nullptr : h.cast<std::shared_ptr<AccelerationInput>>();
          };
          for (size_t i = 0; i < jobs.size(); ++i) {
            const py::tuple& j = jobs[i];
            if (j.size() != 11)
              throw std::invalid_argument("jobs[" + std::to_string(i) + "]: expected 11 entries (model, road, lateral, "
                                          "times, options, y0, fidelity, outputs, longitudinal, rear_road, "
                                          "axle_delays), got " + std::to_string(j.size()));
            BatchJob b;
            b.model = j[0].cast<const VehicleModel*>();
            b.excitation = run_excitation(*b.model, road_of(j[1]), acceleration_of(j[2]), acceleration_of(j[8]),
                                          road_of(j[9]), j[10].cast<std::vector<double>>());
            b.times = grid_values(j[3].cast<Grid>());
            b.options = j[4].cast<SolverOptions>();
            b.y0 = j[5].cast<std::vector<double>>();
            b.fidelity = j[6].cast<Fidelity>();
            b.outputs = outputs_of(j[7].cast<std::optional<std::vector<std::string>>>());
            cjobs.push_back(std::move(b));
          }
          py::gil_scoped_release release;
          return simulate_batch(cjobs, threads, control ? &control->done : nullptr,
                                control ? &control->cancel : nullptr);
        },
        py::arg("jobs"), py::arg("threads") = 0, py::arg("control") = nullptr);

  // Benchmark support: seconds per right-hand-side evaluation (the floor a run cannot beat).
  m.def("rhs_cost",
        [](const VehicleModel& model, std::shared_ptr<RoadInput> road, std::shared_ptr<AccelerationInput> lateral,
           long n) {
          const Excitation ex = Excitation::along(road, lateral);
          double sink = 0.0, dt = 0.0;
          {
            py::gil_scoped_release release;  // released only while C++ runs: Python objects need it back
            auto ws = model.make_workspace();
            // A state off equilibrium (the first eight values are the roll plane's reference state).
            const double y8[8] = {0.01, 0.005, 0.002, 0.001, 0.05, 0.02, 0.1, 0.05};
            double y[2 * kMaxNq], yd[2 * kMaxNq];
            for (int i = 0; i < model.mechanical_states(); ++i) y[i] = i < 8 ? y8[i] : 0.01;
            const auto t0 = std::chrono::steady_clock::now();
            for (long i = 0; i < n; ++i) {
              y[0] = 0.01 + 1e-9 * static_cast<double>(i % 7);  // defeat hoisting
              model.derivatives(ex, ws, 0.15 + 1e-7 * static_cast<double>(i % 13), y, yd);
              sink += yd[model.num_coordinates() + 1];
            }
            dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          }
          return py::make_tuple(dt / static_cast<double>(std::max(1L, n)), sink);
        },
        py::arg("model"), py::arg("road"), py::arg("lateral"), py::arg("n") = 1000000);

  // One run of any vehicle. The axles behind the first get rear_road (delayed behind the
  // second axle) or the first axle's road, delayed by axle_delays [s] (one per axle, the first
  // 0); longitudinal (a_x) needs a pitch.
  m.def("simulate",
        [](const VehicleModel& model, std::shared_ptr<RoadInput> road, std::shared_ptr<AccelerationInput> lateral,
           const Grid& t, const SolverOptions& options, const std::vector<double>& y0, OnError on_error,
           Fidelity fidelity, std::shared_ptr<AccelerationInput> longitudinal, std::shared_ptr<RoadInput> rear_road,
           const std::vector<double>& axle_delays, const std::optional<std::vector<std::string>>& outputs) {
          const Excitation ex = run_excitation(model, road, lateral, longitudinal, rear_road, axle_delays);
          const std::vector<double> times = grid_values(t);
          const OutputSet which = outputs_of(outputs);
          py::gil_scoped_release release;  // the whole run in C++, other Python threads go on
          return simulate(model, ex, times, options, y0, on_error, fidelity, which);
        },
        py::arg("model"), py::arg("road"), py::arg("lateral"), py::arg("times"), py::arg("options"),
        py::arg("y0") = std::vector<double>{}, py::arg("on_error") = OnError::kRaise,
        py::arg("fidelity") = Fidelity::kIncompressible, py::arg("longitudinal") = nullptr,
        py::arg("rear_road") = nullptr, py::arg("axle_delays") = std::vector<double>{}, py::arg("outputs") = py::none());
}
