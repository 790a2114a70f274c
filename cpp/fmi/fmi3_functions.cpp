// The FMI 3.0 entry points (co-simulation and model exchange) over Instance. FMI 3.0 has
// no input derivatives: in co-simulation the inputs are held over each step. The Float64
// variables are scalars (nValues = nValueReferences).
#include <exception>
#include <initializer_list>
#include <memory>
#include <cstring>
#include <string>
#include <vector>

#include "fmi3Functions.h"
#include "fmu_state.hpp"
#include "instance.hpp"
#include "resource_location.hpp"

using hydrolink::fmi::Instance;
using hydrolink::fmi::Status;
namespace fmu_state = hydrolink::fmi::fmu_state;

namespace {

struct Component {
  fmi3InstanceEnvironment environment{nullptr};
  fmi3LogMessageCallback log{nullptr};
  std::string name;
  bool logging{false};
  std::unique_ptr<Instance> instance;
};

void log_message(const Component& c, Status status, const std::string& category, const std::string& message) {
  if (!c.log || (!c.logging && status != Status::kError && status != Status::kFatal)) return;
  c.log(c.environment, static_cast<fmi3Status>(status), category.c_str(), message.c_str());
}

Component* as(fmi3Instance c) { return static_cast<Component*>(c); }

template <class F> fmi3Status call(fmi3Instance c, F&& f) {
  if (!c) return fmi3Error;
  Component* comp = as(c);
  try {
    return static_cast<fmi3Status>(f(*comp->instance));
  } catch (const std::exception& e) {
    log_message(*comp, Status::kError, "logStatusError", e.what());
  } catch (...) {
    log_message(*comp, Status::kError, "logStatusError", "unknown error");
  }
  return fmi3Error;
}

// A call the FMI 3.0 state machine (model exchange, co-simulation) allows only in `modes`: refused
// (fmi3Error, the call and the current mode logged) anywhere else, the instance unchanged.
using Mode = Instance::Mode;
template <class F> fmi3Status checked(fmi3Instance c, const char* what, std::initializer_list<Mode> modes, F&& f) {
  return call(c, [&](Instance& i) { return i.when_allowed(what, modes, f); });
}
constexpr Mode kI = Instance::kI, kN = Instance::kN, kS = Instance::kS, kE = Instance::kE, kC = Instance::kC,
               kT = Instance::kT;

fmi3Status unsupported(fmi3Instance c, const char* what) {
  if (c) log_message(*as(c), Status::kError, "logStatusError", std::string(what) + " is not supported by this FMU");
  return fmi3Error;
}

fmi3Instance instantiate(fmi3String instanceName, fmi3String token, fmi3String resourcePath, fmi3Boolean loggingOn,
                         fmi3InstanceEnvironment env, fmi3LogMessageCallback log, Instance::Kind kind) {
  const std::string name = instanceName ? instanceName : "";
  try {
    auto comp = std::make_unique<Component>();
    comp->environment = env;
    comp->log = log;
    comp->name = name;
    comp->logging = loggingOn;
    if (!resourcePath) throw std::invalid_argument("no resource path given");
    Component* raw = comp.get();
    Instance::Logger logger = [raw](Status s, const std::string& cat, const std::string& msg) {
      log_message(*raw, s, cat, msg);
    };
    comp->instance = std::make_unique<Instance>(name, hydrolink::fmi::resource_path(resourcePath), kind, logger);
    if (token && comp->instance->guid() != token)
      throw std::invalid_argument(std::string("instantiation token ") + token + " does not match the FMU's " +
                                  comp->instance->guid());
    return comp.release();
  } catch (const std::exception& e) {
    if (log) log(env, fmi3Error, "logStatusError", e.what());
  } catch (...) {
  }
  return nullptr;
}

}  // namespace

extern "C" {

const char* fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t, const fmi3String[]) {
  if (!instance) return fmi3Error;
  as(instance)->logging = loggingOn;
  return fmi3OK;
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean, fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logMessage) {
  return instantiate(instanceName, instantiationToken, resourcePath, loggingOn, instanceEnvironment, logMessage,
                     Instance::Kind::kModelExchange);
}

fmi3Instance fmi3InstantiateCoSimulation(fmi3String instanceName, fmi3String instantiationToken,
                                         fmi3String resourcePath, fmi3Boolean, fmi3Boolean loggingOn,
                                         fmi3Boolean, fmi3Boolean, const fmi3ValueReference[], size_t,
                                         fmi3InstanceEnvironment instanceEnvironment,
                                         fmi3LogMessageCallback logMessage, fmi3IntermediateUpdateCallback) {
  return instantiate(instanceName, instantiationToken, resourcePath, loggingOn, instanceEnvironment, logMessage,
                     Instance::Kind::kCoSimulation);
}

fmi3Instance fmi3InstantiateScheduledExecution(fmi3String, fmi3String, fmi3String, fmi3Boolean, fmi3Boolean,
                                               fmi3InstanceEnvironment instanceEnvironment,
                                               fmi3LogMessageCallback logMessage, fmi3ClockUpdateCallback,
                                               fmi3LockPreemptionCallback, fmi3UnlockPreemptionCallback) {
  if (logMessage) logMessage(instanceEnvironment, fmi3Error, "logStatusError", "scheduled execution is not supported");
  return nullptr;
}

void fmi3FreeInstance(fmi3Instance instance) { delete as(instance); }

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined, fmi3Float64 tolerance,
                                       fmi3Float64 startTime, fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {
  return checked(instance, "fmi3EnterInitializationMode", {kI}, [&](Instance& i) {
    if (Status s = i.setup_experiment(toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime); s != Status::kOk)
      return s;
    return i.enter_initialization();
  });
}
fmi3Status fmi3ExitInitializationMode(fmi3Instance instance) {
  return checked(instance, "fmi3ExitInitializationMode", {kN}, [](Instance& i) { return i.exit_initialization(); });
}
// Model exchange only: this co-simulation FMU does not use event mode (eventModeUsed).
fmi3Status fmi3EnterEventMode(fmi3Instance instance) {
  return checked(instance, "fmi3EnterEventMode", {kC}, [](Instance& i) {
    i.set_event_mode(true);
    return Status::kOk;
  });
}
fmi3Status fmi3Terminate(fmi3Instance instance) {
  return checked(instance, "fmi3Terminate", {kS, kE, kC}, [](Instance& i) { return i.terminate(); });
}
fmi3Status fmi3Reset(fmi3Instance instance) { return call(instance, [](Instance& i) { return i.reset(); }); }

fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                          fmi3Float64 values[], size_t nValues) {
  return call(instance, [&](Instance& in) {
    if (nValues != nValueReferences) return Status::kError;
    for (size_t k = 0; k < nValueReferences; ++k)
      if (Status s = in.get_real(valueReferences[k], values[k]); s != Status::kOk) return s;
    return Status::kOk;
  });
}
fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                          const fmi3Float64 values[], size_t nValues) {
  return checked(instance, "fmi3SetFloat64", {kI, kN, kS, kE, kC}, [&](Instance& in) {
    if (nValues != nValueReferences) return Status::kError;
    for (size_t k = 0; k < nValueReferences; ++k)
      if (Status s = in.set_real(valueReferences[k], values[k]); s != Status::kOk) return s;
    return Status::kOk;
  });
}
fmi3Status fmi3GetInt32(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                        fmi3Int32 values[], size_t nValues) {
  return call(instance, [&](Instance& in) {
    if (nValues != nValueReferences) return Status::kError;
    for (size_t k = 0; k < nValueReferences; ++k) {
      int v = 0;
      if (Status s = in.get_integer(valueReferences[k], v); s != Status::kOk) return s;
      values[k] = v;
    }
    return Status::kOk;
  });
}

// Model exchange: the event indicators mark the switches (Instance::get_event_indicators);
// the model is continuous there, so an event updates nothing.
fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance instance) {
  return checked(instance, "fmi3EvaluateDiscreteStates", {kN, kE, kC}, [](Instance&) { return Status::kOk; });
}
fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean* discreteStatesNeedUpdate,
                                    fmi3Boolean* terminateSimulation, fmi3Boolean* nominalsOfContinuousStatesChanged,
                                    fmi3Boolean* valuesOfContinuousStatesChanged, fmi3Boolean* nextEventTimeDefined,
                                    fmi3Float64* nextEventTime) {
  if (!instance) return fmi3Error;
  if (checked(instance, "fmi3UpdateDiscreteStates", {kE}, [](Instance&) { return Status::kOk; }) != fmi3OK)
    return fmi3Error;
  for (fmi3Boolean* b : {discreteStatesNeedUpdate, terminateSimulation, nominalsOfContinuousStatesChanged,
                         valuesOfContinuousStatesChanged, nextEventTimeDefined})
    if (b) *b = fmi3False;
  if (nextEventTime) *nextEventTime = 0.0;
  return fmi3OK;
}
fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance) {
  return checked(instance, "fmi3EnterContinuousTimeMode", {kE}, [](Instance& i) {
    i.set_event_mode(false);
    return Status::kOk;
  });
}
fmi3Status fmi3CompletedIntegratorStep(fmi3Instance instance, fmi3Boolean, fmi3Boolean* enterEventMode,
                                       fmi3Boolean* terminateSimulation) {
  if (!instance) return fmi3Error;
  if (checked(instance, "fmi3CompletedIntegratorStep", {kC}, [](Instance&) { return Status::kOk; }) != fmi3OK)
    return fmi3Error;
  if (enterEventMode) *enterEventMode = fmi3False;
  if (terminateSimulation) *terminateSimulation = fmi3False;
  return fmi3OK;
}
fmi3Status fmi3SetTime(fmi3Instance instance, fmi3Float64 time) {
  return checked(instance, "fmi3SetTime", {kE, kC}, [&](Instance& i) { return i.set_time(time); });
}
fmi3Status fmi3SetContinuousStates(fmi3Instance instance, const fmi3Float64 continuousStates[], size_t n) {
  return checked(instance, "fmi3SetContinuousStates", {kC}, [&](Instance& i) { return i.set_states(continuousStates, n); });
}
// The getters of model exchange: in initialization mode too (FMI 3.0 allows them there), of the start state.
fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance instance, fmi3Float64 derivatives[], size_t n) {
  return checked(instance, "fmi3GetContinuousStateDerivatives", {kN, kE, kC, kT},
                 [&](Instance& i) { return i.get_derivatives(derivatives, n); });
}
fmi3Status fmi3GetEventIndicators(fmi3Instance instance, fmi3Float64 indicators[], size_t n) {
  return checked(instance, "fmi3GetEventIndicators", {kN, kE, kC, kT},
                 [&](Instance& i) { return i.get_event_indicators(indicators, n); });
}
fmi3Status fmi3GetContinuousStates(fmi3Instance instance, fmi3Float64 continuousStates[], size_t n) {
  return checked(instance, "fmi3GetContinuousStates", {kN, kE, kC, kT},
                 [&](Instance& i) { return i.get_states(continuousStates, n); });
}
fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance instance, fmi3Float64 nominals[], size_t n) {
  return checked(instance, "fmi3GetNominalsOfContinuousStates", {kN, kE, kC, kT},
                 [&](Instance& i) { return i.get_nominal_states(nominals, n); });
}
fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance instance, size_t* nEventIndicators) {
  if (!instance || !nEventIndicators) return fmi3Error;
  return call(instance, [&](Instance& i) {
    *nEventIndicators = i.num_event_indicators();
    return Status::kOk;
  });
}
fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance instance, size_t* nContinuousStates) {
  if (!nContinuousStates) return fmi3Error;
  return call(instance, [&](Instance& i) {
    *nContinuousStates = i.num_states();
    return Status::kOk;
  });
}

fmi3Status fmi3GetBoolean(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                          fmi3Boolean values[], size_t nValues) {
  return call(instance, [&](Instance& in) {
    if (nValues != nValueReferences) return Status::kError;
    for (size_t k = 0; k < nValueReferences; ++k) {
      bool v = false;
      if (Status s = in.get_boolean(valueReferences[k], v); s != Status::kOk) return s;
      values[k] = v;
    }
    return Status::kOk;
  });
}

// The FMU state: fmu_state.cpp, shared with FMI 2.0.
fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState* state) {
  return call(instance, [&](Instance& in) { return fmu_state::get(in, state); });
}
fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState state) {
  return call(instance, [&](Instance& in) { return fmu_state::set(in, state); });
}
fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState* state) {
  if (!instance) return fmi3Error;
  fmu_state::release(state);
  return fmi3OK;
}
fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState state, size_t* size) {
  return instance ? static_cast<fmi3Status>(fmu_state::serialized_size(state, size)) : fmi3Error;
}
fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState state, fmi3Byte bytes[], size_t size) {
  return call(instance, [&](Instance&) { return fmu_state::serialize(state, bytes, size, "fmi3SerializeFMUState"); });
}
fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte bytes[], size_t size, fmi3FMUState* state) {
  return call(instance, [&](Instance&) { return fmu_state::deserialize(bytes, size, state, "fmi3DeserializeFMUState"); });
}
fmi3Status fmi3GetDirectionalDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[], size_t nUnknowns,
                                        const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[],
                                        size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity) {
  return checked(instance, "fmi3GetDirectionalDerivative", {kN, kE, kC, kT}, [&](Instance& in) {
    if (nSeed != nKnowns || nSensitivity != nUnknowns) return Status::kError;
    return in.directional_derivative(unknowns, nUnknowns, knowns, nKnowns, seed, sensitivity);
  });
}

// Co-simulation.
// From event mode only, which this co-simulation FMU does not use (eventModeUsed): never allowed.
fmi3Status fmi3EnterStepMode(fmi3Instance instance) {
  return checked(instance, "fmi3EnterStepMode (this FMU has no co-simulation event mode)", {}, [](Instance&) {
    return Status::kOk;
  });
}
fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint, fmi3Float64 communicationStepSize,
                      fmi3Boolean, fmi3Boolean* eventHandlingNeeded, fmi3Boolean* terminateSimulation,
                      fmi3Boolean* earlyReturn, fmi3Float64* lastSuccessfulTime) {
  const fmi3Status s = checked(instance, "fmi3DoStep", {kS},
                               [&](Instance& i) { return i.do_step(currentCommunicationPoint, communicationStepSize); });
  if (eventHandlingNeeded) *eventHandlingNeeded = fmi3False;
  if (terminateSimulation) *terminateSimulation = fmi3False;
  if (earlyReturn) *earlyReturn = fmi3False;
  if (lastSuccessfulTime && instance) *lastSuccessfulTime = as(instance)->instance->time();
  return s;
}

// Not supported: the other variable types (the FMU has Float64, Int32 and Boolean variables
// only), adjoint derivatives, clocks.
fmi3Status fmi3GetFloat32(fmi3Instance instance, const fmi3ValueReference[], size_t, fmi3Float32[], size_t) { return unsupported(instance, "fmi3GetFloat32"); }
fmi3Status fmi3GetInt8(fmi3Instance instance, const fmi3ValueReference[], size_t, fmi3Int8[], size_t) { return unsupported(instance, "fmi3GetInt8"); }
fmi3Status fmi3GetUInt8(fmi3Instance instance, const fmi3ValueReference[], size_t, fmi3UInt8[], size_t) { return unsupported(instance, "fmi3GetUInt8"); }
fmi3Status fmi3GetInt16(fmi3Instance instance, const fmi3ValueReference[], size_t, fmi3Int16[], size_t) { return unsupported(instance, "fmi3GetInt16"); }
fmi3Status fmi3GetUInt16(fmi3Instance instance, const fmi3ValueReference[], size_t, fmi3UInt16[], size_t) { return unsupported(instance, "fmi3GetUInt16"); }
fmi3Status fmi3GetUInt32(fmi3Instance instance, const fmi3ValueReference[], size_t, fmi3UInt32[], size_t) { return unsupported(instance, "fmi3GetUInt32"); }
fmi3Status fmi3GetInt64(fmi3Instance instance, const fmi3ValueReference[], size_t, fmi3Int64[], size_t) { return unsupported(instance, "fmi3GetInt64"); }
fmi3Status fmi3GetUInt64(fmi3Instance instance, const fmi3ValueReference[], size_t, fmi3UInt64[], size_t) { return unsupported(instance, "fmi3GetUInt64"); }
fmi3Status fmi3GetString(fmi3Instance instance, const fmi3ValueReference[], size_t, fmi3String[], size_t) { return unsupported(instance, "fmi3GetString"); }
fmi3Status fmi3GetBinary(fmi3Instance instance, const fmi3ValueReference[], size_t, size_t[], fmi3Binary[], size_t) { return unsupported(instance, "fmi3GetBinary"); }
fmi3Status fmi3GetClock(fmi3Instance instance, const fmi3ValueReference[], size_t, fmi3Clock[]) { return unsupported(instance, "fmi3GetClock"); }
fmi3Status fmi3SetFloat32(fmi3Instance instance, const fmi3ValueReference[], size_t, const fmi3Float32[], size_t) { return unsupported(instance, "fmi3SetFloat32"); }
fmi3Status fmi3SetInt8(fmi3Instance instance, const fmi3ValueReference[], size_t, const fmi3Int8[], size_t) { return unsupported(instance, "fmi3SetInt8"); }
fmi3Status fmi3SetUInt8(fmi3Instance instance, const fmi3ValueReference[], size_t, const fmi3UInt8[], size_t) { return unsupported(instance, "fmi3SetUInt8"); }
fmi3Status fmi3SetInt16(fmi3Instance instance, const fmi3ValueReference[], size_t, const fmi3Int16[], size_t) { return unsupported(instance, "fmi3SetInt16"); }
fmi3Status fmi3SetUInt16(fmi3Instance instance, const fmi3ValueReference[], size_t, const fmi3UInt16[], size_t) { return unsupported(instance, "fmi3SetUInt16"); }
fmi3Status fmi3SetInt32(fmi3Instance instance, const fmi3ValueReference[], size_t, const fmi3Int32[], size_t) { return unsupported(instance, "fmi3SetInt32"); }
fmi3Status fmi3SetUInt32(fmi3Instance instance, const fmi3ValueReference[], size_t, const fmi3UInt32[], size_t) { return unsupported(instance, "fmi3SetUInt32"); }
fmi3Status fmi3SetInt64(fmi3Instance instance, const fmi3ValueReference[], size_t, const fmi3Int64[], size_t) { return unsupported(instance, "fmi3SetInt64"); }
fmi3Status fmi3SetUInt64(fmi3Instance instance, const fmi3ValueReference[], size_t, const fmi3UInt64[], size_t) { return unsupported(instance, "fmi3SetUInt64"); }
fmi3Status fmi3SetBoolean(fmi3Instance instance, const fmi3ValueReference[], size_t, const fmi3Boolean[], size_t) { return unsupported(instance, "fmi3SetBoolean"); }
fmi3Status fmi3SetString(fmi3Instance instance, const fmi3ValueReference[], size_t, const fmi3String[], size_t) { return unsupported(instance, "fmi3SetString"); }
fmi3Status fmi3SetBinary(fmi3Instance instance, const fmi3ValueReference[], size_t, const size_t[], const fmi3Binary[], size_t) { return unsupported(instance, "fmi3SetBinary"); }
fmi3Status fmi3SetClock(fmi3Instance instance, const fmi3ValueReference[], size_t, const fmi3Clock[]) { return unsupported(instance, "fmi3SetClock"); }
fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance instance, fmi3ValueReference, size_t*) { return unsupported(instance, "fmi3GetNumberOfVariableDependencies"); }
fmi3Status fmi3GetVariableDependencies(fmi3Instance instance, fmi3ValueReference, size_t[], fmi3ValueReference[], size_t[], fmi3DependencyKind[], size_t) { return unsupported(instance, "fmi3GetVariableDependencies"); }
fmi3Status fmi3GetAdjointDerivative(fmi3Instance instance, const fmi3ValueReference[], size_t, const fmi3ValueReference[], size_t, const fmi3Float64[], size_t, fmi3Float64[], size_t) { return unsupported(instance, "fmi3GetAdjointDerivative"); }
fmi3Status fmi3EnterConfigurationMode(fmi3Instance instance) { return unsupported(instance, "fmi3EnterConfigurationMode"); }
fmi3Status fmi3ExitConfigurationMode(fmi3Instance instance) { return unsupported(instance, "fmi3ExitConfigurationMode"); }
fmi3Status fmi3GetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference[], size_t, fmi3Float64[], fmi3IntervalQualifier[]) { return unsupported(instance, "fmi3GetIntervalDecimal"); }
fmi3Status fmi3GetIntervalFraction(fmi3Instance instance, const fmi3ValueReference[], size_t, fmi3UInt64[], fmi3UInt64[], fmi3IntervalQualifier[]) { return unsupported(instance, "fmi3GetIntervalFraction"); }
fmi3Status fmi3GetShiftDecimal(fmi3Instance instance, const fmi3ValueReference[], size_t, fmi3Float64[]) { return unsupported(instance, "fmi3GetShiftDecimal"); }
fmi3Status fmi3GetShiftFraction(fmi3Instance instance, const fmi3ValueReference[], size_t, fmi3UInt64[], fmi3UInt64[]) { return unsupported(instance, "fmi3GetShiftFraction"); }
fmi3Status fmi3SetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference[], size_t, const fmi3Float64[]) { return unsupported(instance, "fmi3SetIntervalDecimal"); }
fmi3Status fmi3SetIntervalFraction(fmi3Instance instance, const fmi3ValueReference[], size_t, const fmi3UInt64[], const fmi3UInt64[]) { return unsupported(instance, "fmi3SetIntervalFraction"); }
fmi3Status fmi3SetShiftDecimal(fmi3Instance instance, const fmi3ValueReference[], size_t, const fmi3Float64[]) { return unsupported(instance, "fmi3SetShiftDecimal"); }
fmi3Status fmi3SetShiftFraction(fmi3Instance instance, const fmi3ValueReference[], size_t, const fmi3UInt64[], const fmi3UInt64[]) { return unsupported(instance, "fmi3SetShiftFraction"); }
fmi3Status fmi3GetOutputDerivatives(fmi3Instance instance, const fmi3ValueReference[], size_t, const fmi3Int32[], fmi3Float64[], size_t) { return unsupported(instance, "fmi3GetOutputDerivatives"); }
fmi3Status fmi3ActivateModelPartition(fmi3Instance instance, fmi3ValueReference, fmi3Float64) { return unsupported(instance, "fmi3ActivateModelPartition"); }

}  // extern "C"
