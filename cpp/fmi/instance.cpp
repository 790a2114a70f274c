#include "instance.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <sstream>
#include <stdexcept>

#include "hydrolink/core/errors.hpp"
#include "input_bounds.hpp"
#include "hydrolink/runs/derived_outputs.hpp"
#include "hydrolink/runs/validity_bounds.hpp"
#include "hydrolink/runs/vehicle_system.hpp"
#include "hydrolink/vehicles/full_vehicle.hpp"
#include "hydrolink/vehicles/vehicle.hpp"

namespace hydrolink::fmi {

namespace {
constexpr int kRealPerCoordinate = 3, kRealPerStation = 8, kIntPerStation = 2, kBoolPerStation = 1;
constexpr double kStateMagic = 18508.0, kStateVersion = 1.0;  // "HL", the layout of pack()
// The coordinates (variables.py's COORDINATES, FULL_COORDINATES) and which are angles.
bool is_angle(const std::string& c) { return c.rfind("theta", 0) == 0 || c == "phi"; }
// The validity conditions the FMU finds per station (validity.py's CONDITIONS; large_angle
// per coordinate and turbulent_pipe per pipe besides; input_coverage is the importer's: it
// gives every input at every step).
enum Condition : int { kCavitation = 0, kTyreLiftOff = 1, kEndStop = 2, kDamperRange = 3, kConditionsPerStation = 4 };
// Bit k of the `findings` output is validity.py's CONDITIONS[k] (variables.py describes it
// from there; test_fmi checks the bits against it).
constexpr int kCavitationBit = 1 << 0, kLargeAngleBit = 1 << 1, kTyreLiftOffBit = 1 << 2, kEndStopBit = 1 << 3,
              kTurbulentPipeBit = 1 << 4, kDamperRangeBit = 1 << 5;

// The shortest of 15 or 17 significant digits that reads back as v (1e+300, not 1.0000000000000001e+300).
std::string number(double v) {
  for (int digits : {15, 17}) {
    std::ostringstream os;
    os.precision(digits);
    os << v;
    if (digits == 17 || !std::isfinite(v) || std::strtod(os.str().c_str(), nullptr) == v) return os.str();
  }
  return {};
}
// Four significant digits, for the findings' values.
std::string short_number(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}
}  // namespace

const char* Instance::mode_name(Mode m) {
  switch (m) {
    case Mode::kInstantiated: return "Instantiated";
    case Mode::kInitialization: return "Initialization Mode";
    case Mode::kStep: return "Step Mode";
    case Mode::kEvent: return "Event Mode";
    case Mode::kContinuousTime: return "Continuous-Time Mode";
    case Mode::kTerminated: return "Terminated";
  }
  return "?";
}

Status Instance::allow(const char* call, std::initializer_list<Mode> allowed) {
  for (Mode m : allowed)
    if (m == mode_) return Status::kOk;
  std::string where;
  for (Mode m : allowed) where += (where.empty() ? "" : ", ") + std::string(mode_name(m));
  return error(std::string(call) + " is not allowed in " + mode_name(mode_) +
               (where.empty() ? std::string(" (allowed in no mode of this FMU)") : " (allowed in: " + where + ")"));
}

std::string Instance::variable_name(unsigned vr) const {
  const std::vector<std::string>& st = station_names_;
  if (vr == kTime) return "time";
  if (is_input(vr)) {
    const unsigned i = vr - kInputBase;
    if (i < stations_) return std::string("road.") + st[i];
    if (i < 2 * stations_) return std::string("road_rate.") + st[i - stations_];
    return i == 2 * stations_ ? "lateral" : "longitudinal";
  }
  if (vr >= kParameterBase && vr < kParameterBase + file_.reals.size()) return file_.reals[vr - kParameterBase].key;
  const unsigned nq = static_cast<unsigned>(coordinate_names_.size());  // variables.py's outputs(): per coordinate, then per station
  const std::vector<std::string>& co = coordinate_names_;
  if (vr >= kRealOutputBase && vr < kRealOutputBase + kRealPerCoordinate * nq + kRealPerStation * stations_) {
    const unsigned i = vr - kRealOutputBase;
    static const char* const kinds[] = {"q.", "qd.", "qdd."};
    static const char* const per_station[] = {"z.", "zd.", "p1.", "p2.", "p3.", "strut_force.", "tyre_force.",
                                              "stop_force."};
    if (i < kRealPerCoordinate * nq) return std::string(kinds[i % kRealPerCoordinate]) + co[i / kRealPerCoordinate];
    const unsigned j = i - kRealPerCoordinate * nq;
    return std::string(per_station[j % kRealPerStation]) + st[j / kRealPerStation];
  }
  if (vr >= kStateBase && vr < kDerivativeBase) return "y[" + std::to_string(vr - kStateBase) + "]";
  if (vr >= kDerivativeBase && vr < kEventIndicatorBase) return "der(y[" + std::to_string(vr - kDerivativeBase) + "])";
  if (vr >= kEventIndicatorBase && vr < kEventIndicatorBase + kIndicatorsPerStation * stations_) {
    static const char* const kinds[] = {"tyre_contact", "end_stop", "damper_crack", "damper_open"};  // EVENT_INDICATORS
    const unsigned i = vr - kEventIndicatorBase;
    return std::string("event.") + kinds[i % kIndicatorsPerStation] + "." + st[i / kIndicatorsPerStation];
  }
  return "value reference " + std::to_string(vr);
}

// Input i (0-based): finite and within its bound (input_bounds.hpp).
Status Instance::check_input(unsigned i, double value) const {
  const std::string name = variable_name(kInputBase + i);
  if (!std::isfinite(value)) return error(name + " = " + number(value) + ": expected a finite number");
  const double bound = i < stations_ ? kRoadHeightBound : i < 2 * stations_ ? kRoadRateBound : kAccelerationBound;
  const char* unit = i < stations_ ? "m" : i < 2 * stations_ ? "m/s" : "m/s^2";
  if (std::fabs(value) > bound)
    return error(name + " = " + number(value) + " " + unit + " refused: outside its physical bound |" + name +
                 "| <= " + number(bound) + " " + unit);
  return Status::kOk;
}

Instance::Instance(std::string name, const std::string& resources_dir, Kind kind, Logger log)
    : name_(std::move(name)), resources_(resources_dir), kind_(kind), log_(std::move(log)) {
  read_parameter_file(resources_ + "/parameters.txt", file_);
  check_design();
  if (file_.model == "full-vehicle") {
    station_names_ = station_names(file_.full.vehicle.axle_names);
    coordinate_names_ = coordinate_names(static_cast<int>(file_.full.vehicle.axles.size()));
  } else {
    station_names_ = {"left", "right"};
    coordinate_names_ = coordinate_names(1);
  }
  stations_ = static_cast<unsigned>(station_names_.size());
  num_inputs_ = 2 * stations_ + (stations_ > 2 ? 2 : 1);  // road and road_rate per wheel, lateral (, longitudinal)
  fidelity_ = file_.fidelity == "compressible" ? Fidelity::kCompressible : Fidelity::kIncompressible;
}

template <class F> Status Instance::guard(const char* what, F&& f) {
  try {
    return f();
  } catch (const std::exception& e) {
    return error(std::string(what) + ": " + e.what());
  } catch (...) {
    return error(std::string(what) + ": unknown error");
  }
}

Status Instance::error(const std::string& message) const {
  if (log_) log_(Status::kError, "logStatusError", message);
  return Status::kError;
}

// The design's own validation (std::invalid_argument naming the field): what a set value
// must pass before it is kept.
void Instance::check_design() const {
  if (file_.model == "full-vehicle") (void)vehicle_model_params(build_full_params(file_.full));
  else (void)build_params(file_.design);
}

VehicleModel Instance::build_model() const {
  if (file_.model == "full-vehicle") return VehicleModel(build_full_params(file_.full));
  return VehicleModel(build_params(file_.design));
}

void Instance::build_models() {
  auto model = std::make_unique<VehicleModel>(build_model());
  if (fidelity_ == Fidelity::kCompressible) (void)model->compressible();  // throws if outside that model
  model_ = std::move(model);
}

// A tunable parameter set after initialization: the model rebuilt from the new design, the
// state kept. Refused (the old value and model kept) if the design is invalid or the new
// model's rest state differs from the old one's (the state would change its meaning).
Status Instance::rebuild(const RealField& f, double old, const std::string& value) {
  std::unique_ptr<VehicleModel> keep = std::move(model_);
  std::string why;
  try {
    build_models();
    if (model_->rest_state(fidelity_) != keep->rest_state(fidelity_)) why = "it moves the rest state";
  } catch (const std::exception& e) {
    why = e.what();
  }
  if (why.empty()) {
    outputs_now();
    return Status::kOk;
  }
  *f.value = old;
  model_ = std::move(keep);
  return error(f.key + " = " + value + " refused: " + why);
}

// Input i (0-based): station i's road, station i - n's road rate, then a_y, a_x.
double* Instance::input(unsigned i) {
  if (i < stations_) return &road_[i / 2].x[i % 2];
  if (i < 2 * stations_) return &road_[(i - stations_) / 2].xd[(i - stations_) % 2];
  return i == 2 * stations_ ? &lateral_ : &longitudinal_;
}

double* Instance::input_rate(unsigned i) {
  if (i < stations_) return &road_[i / 2].dx[i % 2];
  if (i < 2 * stations_) return &road_[(i - stations_) / 2].dxd[(i - stations_) % 2];
  return i == 2 * stations_ ? &lateral_rate_ : &longitudinal_rate_;
}

Status Instance::setup_experiment(bool tolerance_defined, double tolerance, double start_time, bool stop_defined,
                                  double stop_time) {
  return guard("setup experiment", [&] {
    // All checked before any is kept: a refused call changes nothing.
    SolverOptions o = options_;
    if (tolerance_defined) {
      if (!(tolerance > 0.0) || !std::isfinite(tolerance)) return error("tolerance = " + number(tolerance) + ": expected > 0");
      o.rtol = tolerance;
      o.atol = 1e-2 * tolerance;  // the core's default ratio (rtol 1e-8, atol 1e-10)
      try {
        o.validate();  // refused here, not at the end of initialization
      } catch (const std::exception& e) {
        return error("tolerance = " + number(tolerance) + " refused: " + e.what());
      }
    }
    if (!std::isfinite(start_time)) return error("start time = " + number(start_time) + ": expected a finite number");
    if (stop_defined && !(std::isfinite(stop_time) && stop_time >= start_time))
      return error("stop time = " + number(stop_time) + ": expected a finite number >= the start time " + number(start_time));
    options_ = o;
    start_ = t_ = start_time;
    stop_defined_ = stop_defined;
    stop_ = stop_time;
    return Status::kOk;
  });
}

Status Instance::enter_initialization() {
  mode_ = Mode::kInitialization;
  prepared_ = false;
  return Status::kOk;
}

// The model, the start state and the outputs' arrays from the design and the start states
// set: at the end of initialization, and in it for what model exchange may ask there
// (derivatives, event indicators, states). A set parameter or start state redoes it.
Status Instance::prepare() {
  if (prepared_) return Status::kOk;
  build_models();
  y_ = model_->rest_state(fidelity_);
  for (const auto& [i, v] : initial_state_) {
    if (i >= y_.size()) return error("y[" + std::to_string(i) + "]: the model has " + std::to_string(y_.size()) + " states");
    y_[i] = v;
  }
  t_ = start_;
  real_out_.assign(model_->num_coordinates() * kRealPerCoordinate + model_->num_stations() * kRealPerStation, 0.0);
  int_out_.assign(model_->num_stations() * kIntPerStation + 1, 0);  // + findings
  bool_out_.assign(model_->num_stations() * kBoolPerStation + 1, 0);
  bool_out_.back() = 1;  // valid
  damper_ranges();
  found_.assign(model_->num_stations() * kConditionsPerStation + model_->num_coordinates() + pipe_reynolds_.size(), 0);
  prepared_ = true;
  return Status::kOk;
}

Status Instance::terminate() {
  mode_ = Mode::kTerminated;
  return Status::kOk;
}

Status Instance::exit_initialization() {
  return guard("exit initialization", [&] {
    if (Status s = prepare(); s != Status::kOk) return s;
    initialized_ = true;
    event_mode_ = kind_ == Kind::kModelExchange;  // FMI: event mode follows initialization
    mode_ = kind_ == Kind::kModelExchange ? Mode::kEvent : Mode::kStep;
    failed_ = false;
    outputs_now();
    return Status::kOk;
  });
}

Status Instance::reset() {
  return guard("reset", [&] {
    read_parameter_file(resources_ + "/parameters.txt", file_);
    model_.reset();
    initialized_ = failed_ = event_mode_ = prepared_ = stop_defined_ = false;
    mode_ = Mode::kInstantiated;
    road_ = {};
    initial_state_.clear();
    lateral_ = lateral_rate_ = longitudinal_ = longitudinal_rate_ = 0.0;
    t_ = start_;
    return Status::kOk;
  });
}

Status Instance::set_real(unsigned vr, double value) {
  return guard("set real", [&] {
    if (is_input(vr)) {
      if (Status s = check_input(vr - kInputBase, value); s != Status::kOk) return s;
      *input(vr - kInputBase) = value;
      stale_ = true;
      return Status::kOk;
    }
    if (vr >= kParameterBase && vr < kParameterBase + file_.reals.size()) {
      const RealField& f = file_.reals[vr - kParameterBase];
      if (initialized_ && !f.tunable) return error(f.key + ": a fixed parameter, set before initialization (or after reset)");
      if (initialized_ && kind_ == Kind::kModelExchange && !event_mode_)
        return error(f.key + ": a tunable parameter of model exchange is set in event mode");
      std::ostringstream os;
      os.precision(17);
      os << value;
      if (!std::isfinite(value)) return error(f.key + " = " + os.str() + ": expected a finite number");
      const double old = *f.value;
      *f.value = value;
      try {
        check_design();
      } catch (const std::exception& e) {
        *f.value = old;  // the instance keeps a valid design
        return error(f.key + " = " + os.str() + " refused: " + e.what());
      }
      if (initialized_) return rebuild(f, old, os.str());
      prepared_ = false;  // initialization mode: the model is rebuilt with it when next asked
      return Status::kOk;
    }
    if (vr >= kStateBase && vr < kDerivativeBase) {
      if (initialized_) return error("y[" + std::to_string(vr - kStateBase) + "]: the start state is set before initialization");
      if (!std::isfinite(value)) return error("y[" + std::to_string(vr - kStateBase) + "]: expected a finite number");
      initial_state_.emplace_back(vr - kStateBase, value);
      prepared_ = false;
      return Status::kOk;
    }
    return error(variable_name(vr) + " is not a settable Float64 variable");
  });
}

Status Instance::get_real(unsigned vr, double& value) {
  return guard("get real", [&] {
    if (vr == kTime) {
      value = t_;
      return Status::kOk;
    }
    if (is_input(vr)) {
      value = *input(vr - kInputBase);
      return Status::kOk;
    }
    if (vr >= kParameterBase && vr < kParameterBase + file_.reals.size()) {
      value = *file_.reals[vr - kParameterBase].value;
      return Status::kOk;
    }
    if (vr >= kRealOutputBase && vr < kRealOutputBase + real_out_.size()) {
      refresh_outputs();
      value = real_out_[vr - kRealOutputBase];
      return Status::kOk;
    }
    // Initialization Mode: the start state's states, derivatives and indicators (the
    // model built from the design so far); before it there are none.
    if (kind_ == Kind::kModelExchange && vr >= kStateBase &&
        vr < kEventIndicatorBase + kIndicatorsPerStation * stations_ && !prepared_) {
      if (mode_ != Mode::kInitialization)
        return error(variable_name(vr) + " is not available in " + mode_name(mode_) + " (from Initialization Mode on)");
      if (Status s = prepare(); s != Status::kOk) return s;
    }
    if (prepared_ && vr >= kStateBase && vr < kStateBase + y_.size()) {
      value = y_[vr - kStateBase];
      return Status::kOk;
    }
    if (prepared_ && vr >= kDerivativeBase && vr < kDerivativeBase + y_.size()) {
      std::vector<double> dy(y_.size());
      if (Status s = get_derivatives(dy.data(), dy.size()); s != Status::kOk) return s;
      value = dy[vr - kDerivativeBase];
      return Status::kOk;
    }
    if (prepared_ && vr >= kEventIndicatorBase && vr < kEventIndicatorBase + num_event_indicators()) {
      std::vector<double> e(num_event_indicators());
      if (Status s = get_event_indicators(e.data(), e.size()); s != Status::kOk) return s;
      value = e[vr - kEventIndicatorBase];
      return Status::kOk;
    }
    if (!initialized_ && vr >= kRealOutputBase && vr < kIntegerOutputBase) {
      value = 0.0;  // before initialization the outputs are not computed yet
      return Status::kOk;
    }
    return error(variable_name(vr) + " is not a Float64 variable");
  });
}

Status Instance::get_integer(unsigned vr, int& value) {
  return guard("get integer", [&] {
    if (vr >= kIntegerOutputBase && vr < kIntegerOutputBase + int_out_.size()) {
      refresh_outputs();
      value = int_out_[vr - kIntegerOutputBase];
      return Status::kOk;
    }
    if (!initialized_ && vr >= kIntegerOutputBase && vr < kBooleanOutputBase) {
      value = 0;
      return Status::kOk;
    }
    return error("value reference " + std::to_string(vr) + " is not an integer variable");
  });
}

Status Instance::get_boolean(unsigned vr, bool& value) {
  return guard("get boolean", [&] {
    if (vr >= kBooleanOutputBase && vr < kBooleanOutputBase + bool_out_.size()) {
      refresh_outputs();
      value = bool_out_[vr - kBooleanOutputBase] != 0;
      return Status::kOk;
    }
    if (!initialized_ && vr >= kBooleanOutputBase && vr < kParameterBase) {
      value = false;
      return Status::kOk;
    }
    return error("value reference " + std::to_string(vr) + " is not a Boolean variable");
  });
}

Status Instance::set_input_derivative(unsigned vr, int order, double value) {
  return guard("set input derivative", [&] {
    if (order != 1) return error("input derivative of order " + std::to_string(order) + ": only order 1 is supported");
    if (!is_input(vr)) return error(variable_name(vr) + " is not an input (input derivative)");
    if (!std::isfinite(value)) return error("the derivative of " + variable_name(vr) + " = " + number(value) + ": expected a finite number");
    const unsigned i = vr - kInputBase;
    *input_rate(i) = value;
    if (i < 2 * stations_) road_[(i % stations_) / 2].interpolate = true;
    return Status::kOk;
  });
}

Excitation Instance::excitation(double t0, double h) const {
  Excitation ex;  // every axle its own road, undelayed: the master gives each wheel's
  for (unsigned a = 0; a < stations_ / 2; ++a) ex.roads[a] = std::make_shared<CommunicationRoad>(road_[a], t0, h);
  ex.lateral = std::make_shared<CommunicationAcceleration>(lateral_, lateral_rate_, t0);
  if (stations_ > 2)
    ex.longitudinal = std::make_shared<CommunicationAcceleration>(longitudinal_, longitudinal_rate_, t0);
  return ex;
}

void Instance::damper_ranges() {
  const bool full = file_.model == "full-vehicle";
  const int ns = model_->num_stations();
  flow_limit_.assign(ns, INFINITY), table_low_.assign(ns, -INFINITY), table_high_.assign(ns, INFINITY);
  head_area_.assign(ns, 0.0), orifice_flow_.assign(ns, 0.0);
  for (int s = 0; s < ns; ++s) {
    const DamperSpec& d = full ? file_.full.dampers[s] : file_.design.dampers[s];
    const StrutParams& st = full ? file_.full.vehicle.struts[s] : file_.design.struts[s];
    head_area_[s] = st.head_area;
    if (d.kind == DamperKind::kMultiStage) flow_limit_[s] = (st.head_area + st.rod_side_area) * kDamperVelocityRange;
    if (d.kind == DamperKind::kTable && !d.table.velocity.empty())
      table_low_[s] = d.table.velocity.front(), table_high_[s] = d.table.velocity.back();
  }
  pipe_reynolds_.assign(derived_columns(*model_, fidelity_, Width::kPipes), 0.0);
  laminar_pipes_ = fidelity_ == Fidelity::kIncompressible ||
                   !(full ? file_.full.vehicle.compressible : file_.design.compressible).turbulent_friction;
}

void Instance::take_outputs(const Result& r, Eigen::Index row) {
  const int nq = model_->num_coordinates(), ns = model_->num_stations();
  double* o = real_out_.data();
  for (int i = 0; i < nq; ++i) {
    o[kRealPerCoordinate * i] = r.q(row, i);
    o[kRealPerCoordinate * i + 1] = r.qd(row, i);
    o[kRealPerCoordinate * i + 2] = r.qdd(row, i);
  }
  o += kRealPerCoordinate * nq;
  for (int s = 0; s < ns; ++s) {
    const double v[kRealPerStation] = {r.z(row, s),  r.zd(row, s),          r.p1(row, s),        r.p2(row, s),
                                       r.p3(row, s), r.strut_force(row, s), r.tyre_force(row, s), r.stop_force(row, s)};
    for (int k = 0; k < kRealPerStation; ++k) o[kRealPerStation * s + k] = v[k];
    int_out_[kIntPerStation * s] = r.damper_stage(row, s);
    int_out_[kIntPerStation * s + 1] = r.cavitating(row, s);
    bool_out_[kBoolPerStation * s] = static_cast<char>(r.in_contact(row, s) != 0);
    orifice_flow_[s] = r.orifice_flow(row, s);
  }
  for (size_t k = 0; k < pipe_reynolds_.size(); ++k) pipe_reynolds_[k] = r.pipe_reynolds(row, static_cast<Eigen::Index>(k));
}

// The outputs at (t_, y_): the first row of a run that starts there (simulate() records
// its start before it steps), so the outputs are the core's own, as hl.simulate's.
// Model exchange: the importer moved (t, y) or the inputs since the outputs were computed.
void Instance::refresh_outputs() {
  if (stale_ && initialized_ && kind_ == Kind::kModelExchange) outputs_now();
  stale_ = false;
}

void Instance::outputs_now() {
  const double h = 1e-6 * std::max(1.0, std::fabs(t_));
  const Result r = simulate(*model_, excitation(t_, 0.0), {t_, t_ + h}, options_, y_, OnError::kRaise, fidelity_);
  take_outputs(r, 0);
  if (initialized_) check_validity();
}

// validity.py's detectors on the outputs at this point (co-simulation: every
// communication point; model exchange: wherever the outputs are computed): a finding is
// logged once (a warning, per condition and station or angle) and `valid` stays false
// from then on, until reset.
void Instance::check_validity() {
  const int nq = model_->num_coordinates(), ns = model_->num_stations();
  const size_t np = pipe_reynolds_.size();
  if (found_.size() != static_cast<size_t>(ns * kConditionsPerStation + nq) + np || bool_out_.empty() ||
      int_out_.empty() || orifice_flow_.size() != static_cast<size_t>(ns))
    return;
  const std::vector<std::string>& st = station_names_;
  const std::vector<std::string>& co = coordinate_names_;
  auto finding = [&](size_t k, int bit, const std::string& message) {
    bool_out_.back() = 0;
    int_out_.back() |= bit;
    if (found_[k]) return;
    found_[k] = 1;
    if (log_) log_(Status::kWarning, "logStatusWarning", "model validity at t = " + short_number(t_) + ": " + message);
  };
  const double* o = real_out_.data() + kRealPerCoordinate * nq;
  for (int s = 0; s < ns; ++s) {
    const double* v = o + kRealPerStation * s;  // z, zd, p1, p2, p3, strut, tyre, stop force
    if (fidelity_ == Fidelity::kIncompressible && int_out_[kIntPerStation * s + 1] != 0)
      finding(kConditionsPerStation * s + kCavitation, kCavitationBit,
              std::string("cavitation: a chamber at ") + st[s] + " below the vapour pressure (p1." + st[s] + " = " +
                  short_number(v[2]) + " Pa, p2." + st[s] + " = " + short_number(v[3]) +
                  " Pa abs); the thesis model has no cavitation: use fidelity='compressible'");
    if (bool_out_[kBoolPerStation * s] == 0)
      finding(kConditionsPerStation * s + kTyreLiftOff, kTyreLiftOffBit, std::string("tyre_lift_off: tyre ") + st[s] +
                                                            " off the ground (in_contact." + st[s] + " = false)");
    if (v[7] != 0.0)
      finding(kConditionsPerStation * s + kEndStop, kEndStopBit, std::string("end_stop: strut at ") + st[s] + " on its " +
                                                        (v[7] > 0 ? "bump" : "rebound") + " stop (stop_force." +
                                                        st[s] + " = " + short_number(v[7]) + " N)");
    const double q = orifice_flow_[s], velocity = -q / head_area_[s];
    if (std::fabs(q) > flow_limit_[s])
      finding(kConditionsPerStation * s + kDamperRange, kDamperRangeBit,
              "damper_range: multi-stage damper flow at " + st[s] + " beyond the range its characteristic is given for (|Q| = " +
                  short_number(std::fabs(q)) + " m^3/s > (A_1 + A_2) x " + short_number(kDamperVelocityRange) + " m/s = " +
                  short_number(flow_limit_[s]) + " m^3/s; Sec. 5.2): the fully open valve is extrapolated there");
    if (velocity < table_low_[s] || velocity > table_high_[s])
      finding(kConditionsPerStation * s + kDamperRange, kDamperRangeBit,
              "damper_range: measured damper table at " + st[s] + " run beyond its samples (v = -Q_23 / A_2 = " +
                  short_number(velocity) + " m/s outside [" + short_number(table_low_[s]) + ", " +
                  short_number(table_high_[s]) + "] m/s): the curve is continued linearly there");
  }
  if (laminar_pipes_)
    for (size_t k = 0; k < np; ++k)
      if (std::fabs(pipe_reynolds_[k]) > kLaminarReynolds)
        finding(ns * kConditionsPerStation + nq + k, kTurbulentPipeBit,
                "turbulent_pipe: Reynolds number in pipe " + std::to_string(k) + " " + short_number(std::fabs(pipe_reynolds_[k])) +
                    " above " + short_number(kLaminarReynolds) + ", the laminar limit of the pipe law (eq 2.38): it "
                    "underestimates the drop; use fidelity='compressible' (turbulent friction) or a wider pipe");
  for (int i = 0; i < nq; ++i) {
    const double a = real_out_[kRealPerCoordinate * i];
    if (is_angle(co[i]) && std::fabs(a) > kSmallAngleBound)
      finding(ns * kConditionsPerStation + i, kLargeAngleBit, std::string("large_angle: q.") + co[i] + " = " + short_number(a) +
                                                  " rad beyond the small-angle range " + short_number(kSmallAngleBound) +
                                                  " rad: the equations are linear in the angles");
  }
}

Status Instance::do_step(double t, double h) {
  return guard("do step", [&] {
    if (!initialized_) return error("doStep before initialization");
    if (failed_) return error("doStep after a failed step: reset the instance");
    if (!(h > 0.0) || !std::isfinite(h)) return error("communication step size = " + number(h) + ": expected > 0");
    if (std::fabs(t - t_) > 1e-9 * std::max(1.0, std::fabs(t_)))
      return error("doStep at t = " + number(t) + " but the instance is at t = " + number(t_));
    // FMI 2.0 and 3.0: no step past a defined stop time (the stopTime of setupExperiment /
    // fmi3EnterInitializationMode; rounding allowed).
    if (stop_defined_ && t + h > stop_ + 1e-9 * std::max({1.0, std::fabs(stop_), h}))
      return error("doStep to t = " + number(t + h) + " is past the stop time " + number(stop_) +
                   " (setupExperiment / enterInitializationMode)");
    // The inputs at the step's end, from their derivatives, inside their bounds too.
    for (unsigned i = 0; i < num_inputs_; ++i)
      if (*input_rate(i) != 0.0)
        if (Status s = check_input(i, *input(i) + *input_rate(i) * h); s != Status::kOk)
          return error("doStep: " + variable_name(kInputBase + i) + " at the step's end (t = " + number(t + h) +
                       ", from its input derivative) is outside its bound");
    // A failed step leaves the outputs of t (the state of t is replaced only on success).
    const std::vector<double> real_before = real_out_;
    const std::vector<int> int_before = int_out_;
    const std::vector<char> bool_before = bool_out_;
    try {
      const Result r = simulate(*model_, excitation(t, h), {t, t + h}, options_, y_, OnError::kRaise, fidelity_);
      // The step must reach t + h with a finite state and finite outputs, or it failed.
      if (r.t.size() != 2 || !r.complete || r.t(1) != t + h)
        throw std::runtime_error("the run stopped at t = " + number(r.t.size() ? r.t(r.t.size() - 1) : t) +
                                 " before the step's end t + h = " + number(t + h));
      std::vector<double> y(y_.size());
      const int nq = model_->num_coordinates();
      size_t k = 0;
      for (int i = 0; i < nq; ++i) y[k++] = r.q(1, i);
      for (int i = 0; i < nq; ++i) y[k++] = r.qd(1, i);
      for (Eigen::Index i = 0; i < r.hydraulic_state.cols(); ++i) y[k++] = r.hydraulic_state(1, i);
      for (Eigen::Index i = 0; i < r.levelled_volume.cols(); ++i) y[k++] = r.levelled_volume(1, i);
      if (k != y.size()) throw std::runtime_error("the run returned " + std::to_string(k) + " states, the model has " +
                                                  std::to_string(y.size()));
      for (size_t i = 0; i < k; ++i)
        if (!std::isfinite(y[i])) throw std::runtime_error("y[" + std::to_string(i) + "] is not finite at t + h = " + number(t + h));
      take_outputs(r, 1);
      for (size_t i = 0; i < real_out_.size(); ++i)
        if (!std::isfinite(real_out_[i]))
          throw std::runtime_error(variable_name(kRealOutputBase + static_cast<unsigned>(i)) +
                                   " is not finite at t + h = " + number(t + h));
      y_ = std::move(y);
    } catch (...) {
      failed_ = true;
      real_out_ = real_before, int_out_ = int_before, bool_out_ = bool_before;
      throw;
    }
    t_ = t + h;
    check_validity();  // at t + h
    for (RoadSample& r : road_) {  // derivatives hold for one step (FMI 2.0, 4.2.1)
      r.dx = r.dxd = PerSide{{0.0, 0.0}};
      r.interpolate = false;
    }
    lateral_rate_ = longitudinal_rate_ = 0.0;
    return Status::kOk;
  });
}

size_t Instance::num_states() const {
  if (!model_) {
    const VehicleModel m(build_model());
    return static_cast<size_t>(m.state_size(fidelity_));
  }
  return y_.size();
}

Status Instance::set_time(double t) {
  if (!std::isfinite(t)) return error("time: expected a finite number");
  t_ = t;
  stale_ = true;
  return Status::kOk;
}

Status Instance::set_states(const double* x, size_t n) {
  if (!initialized_ || n != y_.size())
    return error("set continuous states: nx = " + std::to_string(n) + ", the model has " + std::to_string(y_.size()) + " states");
  for (size_t i = 0; i < n; ++i)
    if (!std::isfinite(x[i])) return error("y[" + std::to_string(i) + "] = " + number(x[i]) + ": expected a finite number");
  for (size_t i = 0; i < n; ++i) y_[i] = x[i];
  stale_ = true;
  return Status::kOk;
}

Status Instance::get_states(double* x, size_t n) {
  if (Status s = guard("get continuous states", [&] { return prepare(); }); s != Status::kOk) return s;
  if (n != y_.size())
    return error("get continuous states: nx = " + std::to_string(n) + ", the model has " + std::to_string(y_.size()) + " states");
  for (size_t i = 0; i < n; ++i) x[i] = y_[i];
  return Status::kOk;
}

Status Instance::get_nominal_states(double* x, size_t n) const {
  if (!model_ || n != y_.size()) {
    for (size_t i = 0; i < n; ++i) x[i] = 1.0;
    return Status::kOk;
  }
  const std::vector<double> scale = model_->state_scale(fidelity_);
  for (size_t i = 0; i < n; ++i) x[i] = scale[i];
  return Status::kOk;
}

Status Instance::get_derivatives(double* dx, size_t n) {
  return guard("get derivatives", [&] {
    if (Status s = prepare(); s != Status::kOk) return s;  // initialization mode: the start state's
    if (n != y_.size())
      return error("get derivatives: nx = " + std::to_string(n) + ", the model has " + std::to_string(y_.size()) + " states");
    const Excitation ex = excitation(t_, 0.0);
    VehicleSystem sys(*model_, ex, fidelity_);
    const int rc = sys.rhs(t_, y_.data(), dx);
    if (rc != 0) {
      if (log_) log_(Status::kDiscard, "logStatusDiscard", "state outside the model at t = " + std::to_string(t_) + ": " + sys.failure_cause());
      return Status::kDiscard;
    }
    return Status::kOk;
  });
}

Status Instance::get_event_indicators(double* z, size_t n) {
  return guard("get event indicators", [&] {
    if (Status s = prepare(); s != Status::kOk) return s;  // initialization mode: the start state's
    if (n != num_event_indicators())
      return error("get event indicators: ni = " + std::to_string(n) + ", the model has " +
                   std::to_string(num_event_indicators()));
    const Excitation ex = excitation(t_, 0.0);
    VehicleSystem sys(*model_, ex, fidelity_);
    std::vector<double> dy(y_.size());
    if (sys.rhs(t_, y_.data(), dy.data()) != 0) {
      if (log_) log_(Status::kDiscard, "logStatusDiscard", "state outside the model at t = " + std::to_string(t_) + ": " + sys.failure_cause());
      return Status::kDiscard;
    }
    VehicleModel::Workspace& ws = sys.workspace();
    const int ns = model_->num_stations();
    // The tyre's and the end stop's switches: the core's, as the solvers land on them.
    double g[VehicleModel::kSwitchesPerStation * kMaxStations];
    model_->switching_functions(ex, ws, t_, y_.data(), g);
    for (int s = 0; s < ns; ++s) {
      double* e = z + kIndicatorsPerStation * s;
      e[0] = g[VehicleModel::kSwitchesPerStation * s];
      e[1] = g[VehicleModel::kSwitchesPerStation * s + 1];
      e[2] = e[3] = 1.0;  // no multistage damper at the station: never switches
      const DamperSpec& d = file_.model == "full-vehicle" ? file_.full.dampers[s] : file_.design.dampers[s];
      if (d.kind != DamperKind::kMultiStage) continue;
      double drop = 0.0;
      if (fidelity_ == Fidelity::kCompressible) {
        const int b = model_->compressible().strut_damper_branch(s);
        if (b < 0) continue;
        drop = ws.comp.branch_drop[b];
      } else {
        const int node = model_->hydraulics().strut_damper_node(s);
        if (node < 0) continue;
        drop = model_->hydraulics().damper_state(ws.hyd, node).pressure_drop;
      }
      // The thresholds of MultiStageDamper (eq 5.6): compression for drop >= 0, rebound else.
      const MultiStageParams& m = d.multistage;
      const bool rebound = drop < 0.0;
      const double p01 = m.tuning * (rebound && m.rebound_crack_pressure > 0 ? m.rebound_crack_pressure : m.crack_pressure);
      const double p02 = m.tuning * (rebound && m.rebound_open_pressure > 0 ? m.rebound_open_pressure : m.open_pressure);
      e[2] = std::fabs(drop) - p01;
      e[3] = std::fabs(drop) - p02;
    }
    return Status::kOk;
  });
}

Status Instance::directional_derivative(const unsigned* unknowns, size_t nu, const unsigned* knowns, size_t nk,
                                        const double* seed, double* out) {
  return guard("get directional derivative", [&] {
    if (Status s = prepare(); s != Status::kOk) return s;
    if (!model_->has_jacobian()) return error("directional derivative: this model (self-levelling) has no analytic Jacobian");
    const size_t n = y_.size();
    std::vector<double> v(n, 0.0);
    for (size_t k = 0; k < nk; ++k) {
      if (knowns[k] < kStateBase || knowns[k] >= kStateBase + n)
        return error("directional derivative: known " + variable_name(knowns[k]) +
                     " is not a continuous state (value references " + std::to_string(kStateBase) + ".." +
                     std::to_string(kStateBase + n - 1) + ")");
      v[knowns[k] - kStateBase] += seed[k];
    }
    const Excitation ex = excitation(t_, 0.0);
    VehicleSystem sys(*model_, ex, fidelity_);
    std::vector<double> jac(n * n);
    if (sys.jacobian(t_, y_.data(), jac.data()) != 0) {
      if (log_) log_(Status::kDiscard, "logStatusDiscard", "state outside the model at t = " + std::to_string(t_) + ": " + sys.failure_cause());
      return Status::kDiscard;
    }
    for (size_t k = 0; k < nu; ++k) {
      if (unknowns[k] < kDerivativeBase || unknowns[k] >= kDerivativeBase + n)
        return error("directional derivative: unknown " + variable_name(unknowns[k]) + " is not a state derivative");
      const size_t i = unknowns[k] - kDerivativeBase;
      double sum = 0.0;
      for (size_t j = 0; j < n; ++j) sum += jac[i + j * n] * v[j];  // column-major
      out[k] = sum;
    }
    return Status::kOk;
  });
}

// pack(): magic, version, then counted blocks: the parameters, the flags and times, the
// options, y, the start states set, the inputs and their rates, the outputs.
std::vector<double> Instance::pack() const {
  std::vector<double> d{kStateMagic, kStateVersion, static_cast<double>(file_.reals.size())};
  for (const RealField& f : file_.reals) d.push_back(*f.value);
  d.insert(d.end(), {double(initialized_), double(failed_), double(event_mode_), t_, start_, options_.rtol, options_.atol,
                     static_cast<double>(y_.size())});
  d.insert(d.end(), y_.begin(), y_.end());
  d.push_back(static_cast<double>(initial_state_.size()));
  for (const auto& [i, v] : initial_state_) d.insert(d.end(), {static_cast<double>(i), v});
  for (const RoadSample& r : road_)
    d.insert(d.end(), {r.x[0], r.x[1], r.xd[0], r.xd[1], r.dx[0], r.dx[1], r.dxd[0], r.dxd[1], double(r.interpolate)});
  d.insert(d.end(), {lateral_, lateral_rate_, longitudinal_, longitudinal_rate_, static_cast<double>(real_out_.size())});
  d.insert(d.end(), real_out_.begin(), real_out_.end());
  d.push_back(static_cast<double>(int_out_.size()));
  d.insert(d.end(), int_out_.begin(), int_out_.end());
  d.push_back(static_cast<double>(bool_out_.size()));
  d.insert(d.end(), bool_out_.begin(), bool_out_.end());
  return d;
}

Status Instance::unpack(const std::vector<double>& d) {
  return guard("set FMU state", [&] {
    size_t k = 0;
    bool ok = true;
    auto take = [&]() { return k < d.size() ? d[k++] : (ok = false, 0.0); };
    auto count = [&](size_t limit) {
      const double c = take();
      if (!(c >= 0 && c <= static_cast<double>(limit) && c == std::floor(c))) ok = false;
      return ok ? static_cast<size_t>(c) : size_t{0};
    };
    if (take() != kStateMagic || take() != kStateVersion || count(file_.reals.size()) != file_.reals.size())
      return error("set FMU state: not a state of this FMU");
    const size_t limit = d.size();
    std::vector<double> params(file_.reals.size());
    for (double& p : params) p = take();
    const bool initialized = take() != 0, failed = take() != 0, event_mode = take() != 0;
    const double t = take(), start = take(), rtol = take(), atol = take();
    std::vector<double> y(count(limit));
    for (double& v : y) v = take();
    std::vector<std::pair<size_t, double>> initial(count(limit));
    for (auto& [i, v] : initial) i = static_cast<size_t>(take()), v = take();
    decltype(road_) road;
    for (RoadSample& r : road) {
      for (double* x : {&r.x[0], &r.x[1], &r.xd[0], &r.xd[1], &r.dx[0], &r.dx[1], &r.dxd[0], &r.dxd[1]}) *x = take();
      r.interpolate = take() != 0;
    }
    const double lateral = take(), lateral_rate = take(), longitudinal = take(), longitudinal_rate = take();
    std::vector<double> real_out(count(limit));
    for (double& v : real_out) v = take();
    std::vector<int> int_out(count(limit));
    for (int& v : int_out) v = static_cast<int>(take());
    std::vector<char> bool_out(count(limit));
    for (char& v : bool_out) v = static_cast<char>(take() != 0);
    if (!ok || k != d.size()) return error("set FMU state: a truncated or malformed state");
    std::vector<double> old(file_.reals.size());
    bool changed = !model_;
    for (size_t i = 0; i < params.size(); ++i) {
      old[i] = *file_.reals[i].value;
      changed = changed || old[i] != params[i];
      *file_.reals[i].value = params[i];
    }
    if (initialized && changed) {
      try {
        build_models();
      } catch (...) {
        for (size_t i = 0; i < params.size(); ++i) *file_.reals[i].value = old[i];
        throw;
      }
    }
    if (!initialized) model_.reset();
    if (initialized && y.size() != static_cast<size_t>(model_->state_size(fidelity_)))
      return error("set FMU state: the state has " + std::to_string(y.size()) + " values, the model " +
                   std::to_string(model_->state_size(fidelity_)));
    // The mode is the importer's (the state machine's), not part of the FMU state: the
    // saved event_mode flag gives way to the current mode.
    (void)event_mode;
    initialized_ = initialized, failed_ = failed, event_mode_ = mode_ == Mode::kEvent;
    prepared_ = initialized;
    t_ = t, start_ = start, options_.rtol = rtol, options_.atol = atol;
    y_ = std::move(y), initial_state_ = std::move(initial), road_ = road;
    lateral_ = lateral, lateral_rate_ = lateral_rate, longitudinal_ = longitudinal, longitudinal_rate_ = longitudinal_rate;
    real_out_ = std::move(real_out), int_out_ = std::move(int_out), bool_out_ = std::move(bool_out);
    stale_ = false;
    return Status::kOk;
  });
}

}  // namespace hydrolink::fmi
