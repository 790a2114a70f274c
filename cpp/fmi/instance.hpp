// One FMU instance of a hydrolink vehicle model, independent of the FMI version: what the
// fmi2* and fmi3* entry points (fmi2_functions.cpp, fmi3_functions.cpp) call. It owns the
// design read from resources/parameters.txt, the model built from it at the end of
// initialisation, the inputs, the state and the outputs of the last communication point.
// Every method returns a Status and never throws: a bad value or a failed run is logged
// (naming the parameter or the solver's flag) and returned as kError.
//
// Value references (hydrolink/fmi/variables.py writes the same list into modelDescription.xml):
//   0          time (the independent variable)
//   1..        inputs: the road under each station's tyre, then its rate, then the lateral
//              acceleration (and for the full vehicle the longitudinal one): roll plane 1..5
//              (stations left, right), full vehicle 1..10 (stations FL, FR, RL, RR)
//   100..      Float64 outputs: per coordinate (roll plane x_s, theta_s, x_u, theta_u; full
//              vehicle z_b, phi, theta, z_f, theta_f, z_r, theta_r) its value, rate and
//              acceleration; per station strut_deflection, strut_velocity, p1, p2, p3,
//              strut_force, tyre_force, stop_force
//   300..      integer outputs: per station damper_stage, cavitating
//   400..      Boolean outputs: per station in_contact, then `valid` (no validity finding yet)
//   1000 + i   the parameter file's i-th real-valued key (fixed, or tunable where the file's
//              `tunable` line lists it: settable after initialization, the state kept)
//   2000 + i   model exchange: the state y[i] (settable before initialization: the start
//              state, default the rest state); 3000 + i its derivative; 4000 + i the i-th
//              event indicator (get_event_indicators)
#pragma once

#include <array>
#include <functional>
#include <initializer_list>
#include <memory>
#include <string>
#include <vector>

#include "communication_input.hpp"
#include "hydrolink/runs/simulate.hpp"
#include "hydrolink/vehicles/vehicle_model.hpp"
#include "parameter_file.hpp"

namespace hydrolink::fmi {

// The same numbers as fmi2Status and fmi3Status.
enum class Status : int { kOk = 0, kWarning = 1, kDiscard = 2, kError = 3, kFatal = 4 };

constexpr unsigned kTime = 0, kInputBase = 1;
constexpr unsigned kRealOutputBase = 100, kIntegerOutputBase = 300, kBooleanOutputBase = 400, kParameterBase = 1000;
constexpr unsigned kStateBase = 2000, kDerivativeBase = 3000;  // model exchange: y[i], der(y[i])
constexpr unsigned kEventIndicatorBase = 4000;  // model exchange: the event indicators (FMI 3.0 variables)

class Instance {
 public:
  using Logger = std::function<void(Status, const std::string& category, const std::string& message)>;
  enum class Kind { kCoSimulation, kModelExchange };

  // Reads resources_dir/parameters.txt and checks the design (builds it once). Throws
  // std::invalid_argument (the caller logs it and returns no instance).
  Instance(std::string name, const std::string& resources_dir, Kind kind, Logger log);

  // The FMI state machine (FMI 2.0 sections 3.2.3 and 4.2.4; FMI 3.0's for model exchange and co-simulation),
  // one set of modes for both versions: Step Mode is FMI 2.0's stepComplete. The entry
  // points call allow() first: a call the standard forbids in the current mode returns
  // kError, naming the call and the mode, and changes nothing.
  enum class Mode { kInstantiated, kInitialization, kStep, kEvent, kContinuousTime, kTerminated };
  Status allow(const char* call, std::initializer_list<Mode> allowed);
  // f(*this) if the state machine allows `call` in the current mode (allow()), else allow()'s refusal.
  template <class F> Status when_allowed(const char* call, std::initializer_list<Mode> allowed, F&& f) {
    if (Status s = allow(call, allowed); s != Status::kOk) return s;
    return f(*this);
  }
  // The modes' short names the entry points list their calls' allowed modes with.
  static constexpr Mode kI = Mode::kInstantiated, kN = Mode::kInitialization, kS = Mode::kStep, kE = Mode::kEvent,
                        kC = Mode::kContinuousTime, kT = Mode::kTerminated;
  Mode mode() const { return mode_; }
  static const char* mode_name(Mode m);

  Status setup_experiment(bool tolerance_defined, double tolerance, double start_time, bool stop_defined = false,
                          double stop_time = 0.0);
  Status enter_initialization();
  Status exit_initialization();  // builds the model: equilibrium, outputs at the start
  Status terminate();
  Status reset();                // back to the file's parameters, instantiated

  Status set_real(unsigned vr, double value);
  Status get_real(unsigned vr, double& value);
  Status get_integer(unsigned vr, int& value);
  Status get_boolean(unsigned vr, bool& value);
  Status set_input_derivative(unsigned vr, int order, double value);

  // Co-simulation: integrate [t, t + h] with the inputs of t (interpolated when their
  // derivatives were given), outputs at t + h.
  Status do_step(double t, double h);

  // Model exchange: the state y about equilibrium (the core's order) and dy/dt.
  size_t num_states() const;
  Status set_time(double t);
  Status set_states(const double* x, size_t n);
  Status get_states(double* x, size_t n);
  Status get_derivatives(double* dx, size_t n);
  Status get_nominal_states(double* x, size_t n) const;
  // Model exchange: the importer's event mode (tunable parameters are set in it) and
  // continuous-time mode.
  void set_event_mode(bool on) {
    event_mode_ = on;
    mode_ = on ? Mode::kEvent : Mode::kContinuousTime;
  }
  // The name of value reference vr in modelDescription.xml (variables.py), for messages.
  std::string variable_name(unsigned vr) const;
  // Per station: VehicleModel::switching_functions (the tyre force F before the contact law,
  // in contact while > 0; the end stops' reach d while free, their force over the stop
  // stiffness once reached: a stop pushes while > 0), and for a
  // multistage damper |p_23| - p_01 and |p_23| - p_02 (its stage-I/II and II/III switches).
  static constexpr unsigned kIndicatorsPerStation = 4;
  size_t num_event_indicators() const { return kIndicatorsPerStation * stations_; }
  Status get_event_indicators(double* z, size_t n);
  // d der(y) / d y along `seed` (the knowns: states, value references kStateBase + i) from
  // the core's analytic Jacobian; unknowns: derivatives (kDerivativeBase + i).
  Status directional_derivative(const unsigned* unknowns, size_t nu, const unsigned* knowns, size_t nk,
                                const double* seed, double* out);

  // The FMU state (fmi2GetFMUstate / fmi3GetFMUState and their serialisation): everything
  // a run depends on (parameters, time, state, inputs, outputs, flags) as numbers.
  std::vector<double> pack() const;
  Status unpack(const std::vector<double>& data);

  double time() const { return t_; }
  const std::string& name() const { return name_; }
  const std::string& guid() const { return file_.guid; }

 private:
  template <class F> Status guard(const char* what, F&& f);
  Status error(const std::string& message) const;
  void check_design() const;
  Excitation excitation(double t0, double h) const;
  void take_outputs(const Result& r, Eigen::Index row);
  void outputs_now();
  void refresh_outputs();
  void check_validity();             // the outputs' validity findings: logged once each, valid_
  VehicleModel build_model() const;  // from the file's design (roll plane or full vehicle)
  Status rebuild(const RealField& f, double old, const std::string& value);  // after a tunable set
  void build_models();               // model_ from the design
  Status prepare();                  // model_, y_ and the outputs from the design and start states
  Status check_input(unsigned i, double value) const;  // finite and inside its physical bound
  bool is_input(unsigned vr) const { return vr >= kInputBase && vr < kInputBase + num_inputs_; }
  double* input(unsigned i);         // the i-th input's value (0-based), or its rate with rate = true
  double* input_rate(unsigned i);

  std::string name_, resources_;
  Kind kind_;
  Logger log_;
  ParameterFile file_;
  std::unique_ptr<VehicleModel> model_;
  Fidelity fidelity_{Fidelity::kIncompressible};
  SolverOptions options_;
  bool initialized_{false}, failed_{false}, stale_{false}, event_mode_{false};
  bool prepared_{false};  // initialization mode: model_ and y_ built from the design (prepare())
  Mode mode_{Mode::kInstantiated};
  bool stop_defined_{false};
  double t_{0.0}, start_{0.0}, stop_{0.0};
  std::vector<double> y_;
  std::vector<std::pair<size_t, double>> initial_state_;  // y[i] set before initialization
  // 2 (roll plane) or 4 (full vehicle) road stations; inputs 2 n + 1 (+ 1: longitudinal).
  unsigned stations_{2}, num_inputs_{5};
  std::vector<std::string> station_names_, coordinate_names_;  // as variables.py names them
  std::array<RoadSample, kMaxAxles> road_;  // per axle, front first: station s is axle s / 2, side s % 2
  double lateral_{0.0}, lateral_rate_{0.0}, longitudinal_{0.0}, longitudinal_rate_{0.0};
  std::vector<double> real_out_;
  std::vector<int> int_out_;
  std::vector<char> bool_out_;
  std::vector<char> found_;  // per validity finding (condition x station, coordinate or pipe): logged already
  // validity.py's damper_range and turbulent_pipe, which need flows that are no outputs: per
  // station the flow range its damper's law is given for (a multi-stage valve's |Q| limit, inf
  // for any other damper; a measured table's velocity samples' ends for v = -Q / A_2, +-inf for
  // none) and its orifice flow at the last outputs; per pipe its Reynolds number there.
  std::vector<double> flow_limit_, table_low_, table_high_, head_area_, orifice_flow_, pipe_reynolds_;
  bool laminar_pipes_{true};  // the pipe law is laminar: incompressible, or turbulent_friction off
  void damper_ranges();       // flow_limit_ .. laminar_pipes_ from the design
};

}  // namespace hydrolink::fmi
