// The FMI 2.0 entry points (co-simulation and model exchange) over Instance. Every
// function catches what Instance does not (it never throws) and returns its status; an
// fmi2Component is a Component: the instance and the importer's callbacks.
#include <cstdarg>
#include <cstring>
#include <exception>
#include <initializer_list>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "fmi2Functions.h"
#include "fmu_state.hpp"
#include "instance.hpp"
#include "resource_location.hpp"

using hydrolink::fmi::Instance;
using hydrolink::fmi::Status;
namespace fmu_state = hydrolink::fmi::fmu_state;

namespace {

struct Component {
  fmi2CallbackFunctions callbacks;
  std::string name;
  bool logging{false};
  std::unique_ptr<Instance> instance;
};

std::string escape_percent(const std::string& s) {
  std::string out;
  for (char c : s) {
    out += c;
    if (c == '%') out += '%';
  }
  return out;
}

void log_message(const fmi2CallbackFunctions* cb, const std::string& name, bool logging, Status status,
                 const std::string& category, const std::string& message) {
  // Errors are always reported (FMI 2.0 2.1.5); the rest only with logging on.
  if (!cb || !cb->logger || (!logging && status != Status::kError && status != Status::kFatal)) return;
  // The message as the format, '%' escaped: importers that ignore the varargs (FMPy) still
  // print it whole.
  cb->logger(cb->componentEnvironment, name.c_str(), static_cast<fmi2Status>(status), category.c_str(),
             escape_percent(message).c_str());
}

Component* as(fmi2Component c) { return static_cast<Component*>(c); }

fmi2Status st(Status s) { return static_cast<fmi2Status>(s); }

template <class F> fmi2Status call(fmi2Component c, F&& f) {
  if (!c) return fmi2Error;
  Component* comp = as(c);
  try {
    return st(f(*comp->instance));
  } catch (const std::exception& e) {
    log_message(&comp->callbacks, comp->name, comp->logging, Status::kError, "logStatusError", e.what());
  } catch (...) {
    log_message(&comp->callbacks, comp->name, comp->logging, Status::kError, "logStatusError", "unknown error");
  }
  return fmi2Error;
}

// A call the FMI 2.0 state machine (sections 3.2.3, 4.2.4) allows only in `modes`: refused
// (fmi2Error, the call and the current mode logged) anywhere else, the instance unchanged.
using Mode = Instance::Mode;
template <class F> fmi2Status checked(fmi2Component c, const char* what, std::initializer_list<Mode> modes, F&& f) {
  return call(c, [&](Instance& i) { return i.when_allowed(what, modes, f); });
}
constexpr Mode kI = Instance::kI, kN = Instance::kN, kS = Instance::kS, kE = Instance::kE, kC = Instance::kC,
               kT = Instance::kT;

fmi2Status unsupported(fmi2Component c, const char* what) {
  if (c) log_message(&as(c)->callbacks, as(c)->name, as(c)->logging, Status::kError, "logStatusError",
                     std::string(what) + " is not supported by this FMU");
  return fmi2Error;
}

}  // namespace

extern "C" {

const char* fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char* fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t, const fmi2String[]) {
  if (!c) return fmi2Error;
  as(c)->logging = loggingOn == fmi2True;
  return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions* functions,
                              fmi2Boolean, fmi2Boolean loggingOn) {
  const std::string name = instanceName ? instanceName : "";
  try {
    if (!functions || !functions->logger) return nullptr;
    auto comp = std::make_unique<Component>();
    comp->callbacks = *functions;
    comp->name = name;
    comp->logging = loggingOn == fmi2True;
    if (!fmuResourceLocation) throw std::invalid_argument("no resource location given");
    Component* raw = comp.get();
    Instance::Logger log = [raw](Status s, const std::string& cat, const std::string& msg) {
      log_message(&raw->callbacks, raw->name, raw->logging, s, cat, msg);
    };
    const Instance::Kind kind = fmuType == fmi2ModelExchange ? Instance::Kind::kModelExchange
                                                             : Instance::Kind::kCoSimulation;
    comp->instance = std::make_unique<Instance>(name, hydrolink::fmi::resource_path(fmuResourceLocation), kind, log);
    if (fmuGUID && comp->instance->guid() != fmuGUID)
      throw std::invalid_argument(std::string("GUID ") + fmuGUID + " does not match the FMU's " + comp->instance->guid());
    return comp.release();
  } catch (const std::exception& e) {
    if (functions && functions->logger)
      functions->logger(functions->componentEnvironment, name.c_str(), fmi2Error, "logStatusError",
                        escape_percent(e.what()).c_str());
  } catch (...) {
  }
  return nullptr;
}

void fmi2FreeInstance(fmi2Component c) { delete as(c); }

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
  return checked(c, "fmi2SetupExperiment", {kI}, [&](Instance& i) {
    return i.setup_experiment(toleranceDefined == fmi2True, tolerance, startTime, stopTimeDefined == fmi2True, stopTime);
  });
}
fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
  return checked(c, "fmi2EnterInitializationMode", {kI}, [](Instance& i) { return i.enter_initialization(); });
}
fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
  return checked(c, "fmi2ExitInitializationMode", {kN}, [](Instance& i) { return i.exit_initialization(); });
}
fmi2Status fmi2Terminate(fmi2Component c) {
  return checked(c, "fmi2Terminate", {kS, kE, kC}, [](Instance& i) { return i.terminate(); });
}
fmi2Status fmi2Reset(fmi2Component c) { return call(c, [](Instance& i) { return i.reset(); }); }

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
  return call(c, [&](Instance& in) {
    for (size_t k = 0; k < nvr; ++k)
      if (Status s = in.get_real(vr[k], value[k]); s != Status::kOk) return s;
    return Status::kOk;
  });
}
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[]) {
  return call(c, [&](Instance& in) {
    for (size_t k = 0; k < nvr; ++k) {
      int v = 0;
      if (Status s = in.get_integer(vr[k], v); s != Status::kOk) return s;
      value[k] = v;
    }
    return Status::kOk;
  });
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[]) {
  return call(c, [&](Instance& in) {
    for (size_t k = 0; k < nvr; ++k) {
      bool v = false;
      if (Status s = in.get_boolean(vr[k], v); s != Status::kOk) return s;
      value[k] = v ? fmi2True : fmi2False;
    }
    return Status::kOk;
  });
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference[], size_t nvr, fmi2String[]) {
  return nvr == 0 ? fmi2OK : unsupported(c, "fmi2GetString (the FMU has no String variables)");
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
  return checked(c, "fmi2SetReal", {kI, kN, kS, kE, kC}, [&](Instance& in) {
    for (size_t k = 0; k < nvr; ++k)
      if (Status s = in.set_real(vr[k], value[k]); s != Status::kOk) return s;
    return Status::kOk;
  });
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference[], size_t nvr, const fmi2Integer[]) {
  return nvr == 0 ? fmi2OK : unsupported(c, "fmi2SetInteger (the FMU's integers are outputs)");
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference[], size_t nvr, const fmi2Boolean[]) {
  return nvr == 0 ? fmi2OK : unsupported(c, "fmi2SetBoolean (the FMU's Booleans are outputs)");
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference[], size_t nvr, const fmi2String[]) {
  return nvr == 0 ? fmi2OK : unsupported(c, "fmi2SetString (the FMU has no String variables)");
}

// The FMU state: fmu_state.cpp, shared with FMI 3.0.
fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate* state) {
  return call(c, [&](Instance& in) { return fmu_state::get(in, state); });
}
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate state) {
  return call(c, [&](Instance& in) { return fmu_state::set(in, state); });
}
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate* state) {
  if (!c) return fmi2Error;
  fmu_state::release(state);
  return fmi2OK;
}
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate state, size_t* size) {
  return c ? st(fmu_state::serialized_size(state, size)) : fmi2Error;
}
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate state, fmi2Byte bytes[], size_t size) {
  return call(c, [&](Instance&) { return fmu_state::serialize(state, bytes, size, "fmi2SerializeFMUstate"); });
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte bytes[], size_t size, fmi2FMUstate* state) {
  return call(c, [&](Instance&) { return fmu_state::deserialize(bytes, size, state, "fmi2DeSerializeFMUstate"); });
}
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference unknowns[], size_t nu,
                                        const fmi2ValueReference knowns[], size_t nk, const fmi2Real seed[],
                                        fmi2Real out[]) {
  return checked(c, "fmi2GetDirectionalDerivative", {kN, kE, kC, kT},
                 [&](Instance& in) { return in.directional_derivative(unknowns, nu, knowns, nk, seed, out); });
}

// Model exchange. The event indicators (Instance::get_event_indicators) mark where the
// model switches; it is continuous there (C1-smoothed or a kink), so an event changes no
// state and needs no discrete update.
fmi2Status fmi2EnterEventMode(fmi2Component c) {
  return checked(c, "fmi2EnterEventMode", {kC}, [](Instance& i) {
    i.set_event_mode(true);
    return Status::kOk;
  });
}
fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo* info) {
  if (!c || !info) return fmi2Error;
  if (checked(c, "fmi2NewDiscreteStates", {kE}, [](Instance&) { return Status::kOk; }) != fmi2OK) return fmi2Error;
  info->newDiscreteStatesNeeded = fmi2False;
  info->terminateSimulation = fmi2False;
  info->nominalsOfContinuousStatesChanged = fmi2False;
  info->valuesOfContinuousStatesChanged = fmi2False;
  info->nextEventTimeDefined = fmi2False;
  info->nextEventTime = 0.0;
  return fmi2OK;
}
fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) {
  return checked(c, "fmi2EnterContinuousTimeMode", {kE}, [](Instance& i) {
    i.set_event_mode(false);
    return Status::kOk;
  });
}
fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean, fmi2Boolean* enterEventMode,
                                       fmi2Boolean* terminateSimulation) {
  if (!c) return fmi2Error;
  if (checked(c, "fmi2CompletedIntegratorStep", {kC}, [](Instance&) { return Status::kOk; }) != fmi2OK) return fmi2Error;
  if (enterEventMode) *enterEventMode = fmi2False;
  if (terminateSimulation) *terminateSimulation = fmi2False;
  return fmi2OK;
}
fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time) {
  return checked(c, "fmi2SetTime", {kE, kC}, [&](Instance& i) { return i.set_time(time); });
}
fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx) {
  return checked(c, "fmi2SetContinuousStates", {kC}, [&](Instance& i) { return i.set_states(x, nx); });
}
// The getters of model exchange: in initialization mode too (FMI 2.0 3.2.3), of the start state.
fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real derivatives[], size_t nx) {
  return checked(c, "fmi2GetDerivatives", {kN, kE, kC, kT}, [&](Instance& i) { return i.get_derivatives(derivatives, nx); });
}
fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real indicators[], size_t ni) {
  return checked(c, "fmi2GetEventIndicators", {kN, kE, kC, kT},
                 [&](Instance& i) { return i.get_event_indicators(indicators, ni); });
}
fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx) {
  return checked(c, "fmi2GetContinuousStates", {kN, kE, kC, kT}, [&](Instance& i) { return i.get_states(x, nx); });
}
fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x_nominal[], size_t nx) {
  return checked(c, "fmi2GetNominalsOfContinuousStates", {kN, kE, kC, kT},
                 [&](Instance& i) { return i.get_nominal_states(x_nominal, nx); });
}

// Co-simulation.
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[]) {
  return checked(c, "fmi2SetRealInputDerivatives", {kN, kS}, [&](Instance& in) {
    for (size_t k = 0; k < nvr; ++k)
      if (Status s = in.set_input_derivative(vr[k], order[k], value[k]); s != Status::kOk) return s;
    return Status::kOk;
  });
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference[], size_t,
                                        const fmi2Integer[], fmi2Real[]) {
  return unsupported(c, "fmi2GetRealOutputDerivatives");
}
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean) {
  return checked(c, "fmi2DoStep", {kS}, [&](Instance& i) { return i.do_step(currentCommunicationPoint, communicationStepSize); });
}
fmi2Status fmi2CancelStep(fmi2Component c) { return unsupported(c, "fmi2CancelStep (doStep is synchronous)"); }
fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind, fmi2Status*) { return unsupported(c, "fmi2GetStatus"); }
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real* value) {
  if (!c || !value || s != fmi2LastSuccessfulTime) return unsupported(c, "fmi2GetRealStatus of this kind");
  *value = as(c)->instance->time();
  return fmi2OK;
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind, fmi2Integer*) {
  return unsupported(c, "fmi2GetIntegerStatus");
}
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind, fmi2Boolean*) {
  return unsupported(c, "fmi2GetBooleanStatus");
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind, fmi2String*) {
  return unsupported(c, "fmi2GetStringStatus");
}

}  // extern "C"
