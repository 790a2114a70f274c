// The FMU library through its FMI 2.0 and 3.0 entry points alone, for `make valgrind`: many
// instances in one process, each initialised, stepped, reset, re-run and freed, bad values
// refused, a missing resource folder refused; FMU states saved, serialised, restored and
// freed, tunable parameters set (and refused); model exchange's event indicators and
// directional derivatives. Exit 1 on any unexpected status; valgrind
// reports any leak or invalid access. argv[1]: an FMU's unzipped resources folder (its
// parameters.txt carries the GUID, read back here).
#include <cstdarg>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "fmi2Functions.h"
#include "fmi3Functions.h"

namespace {

int failures = 0;

void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "FAILED: %s\n", what);
    ++failures;
  }
}

void logger2(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String message, ...) {
  std::fprintf(stderr, "  [fmi2 log] %s\n", message);
}

void logger3(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String message) {
  std::fprintf(stderr, "  [fmi3 log] %s\n", message);
}

std::string guid_of(const std::string& resources) {
  std::ifstream in(resources + "/parameters.txt");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("guid = ", 0) == 0) return line.substr(7);
  return "";
}

// The value reference of a parameter: kParameterBase + its index among the real-valued
// lines (cpp/fmi/instance.hpp): the file's lines in order, the header's keys not counted.
fmi2ValueReference vr_of(const std::string& resources, const std::string& key) {
  std::ifstream in(resources + "/parameters.txt");
  std::string line;
  fmi2ValueReference vr = 1000;
  const std::string text_keys[] = {"model", "fidelity", "guid", "name", "layout", "tunable"};
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const std::string k = line.substr(0, line.find(" = "));
    if (k == key) return vr;
    bool text = false;
    for (const std::string& t : text_keys) text = text || k == t;
    const std::string v = line.substr(line.find(" = ") + 3);
    // Python writes a real as repr(float): with a '.' or an exponent; an integer without.
    const bool real = v.find_first_not_of("0123456789.e+-") == std::string::npos && v.find_first_of(".e") != std::string::npos;
    if (!text && real) ++vr;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: fmu_smoke RESOURCES_DIR\n");
    return 2;
  }
  const std::string resources = argv[1], uri = "file://" + resources, guid = guid_of(resources);
  fmi2CallbackFunctions cb{logger2, nullptr, nullptr, nullptr, nullptr};
  const fmi2ValueReference road[2] = {1, 2}, roll = 101, mass = 1000;  // road.left/right, q.theta_s, the first parameter
  fmi2ValueReference orifice = vr_of(resources, "struts[left].orifice_area");  // a tunable parameter
  if (orifice == 0) orifice = vr_of(resources, "vehicle.struts[FL].orifice_area");  // the full vehicle's
  check(orifice != 0, "a strut's orifice_area (tunable) in the file");
  for (int round = 0; round < 2; ++round) {
    std::vector<fmi2Component> all;
    for (int k = 0; k < 6; ++k) {
      fmi2Component c = fmi2Instantiate(("i" + std::to_string(k)).c_str(), fmi2CoSimulation, guid.c_str(),
                                        uri.c_str(), &cb, fmi2False, fmi2False);
      check(c != nullptr, "fmi2Instantiate");
      if (c) all.push_back(c);
    }
    for (fmi2Component c : all) {
      for (int run = 0; run < 2; ++run) {
        check(fmi2SetupExperiment(c, fmi2True, 1e-8, 0.0, fmi2False, 0.0) == fmi2OK, "setup");
        const double bad = -1.0;
        check(fmi2SetReal(c, &mass, 1, &bad) == fmi2Error, "a bad parameter is an error");
        check(fmi2EnterInitializationMode(c) == fmi2OK && fmi2ExitInitializationMode(c) == fmi2OK, "init");
        const double x[2] = {0.01, -0.01}, dx[2] = {0.1, -0.1};
        const fmi2Integer order[2] = {1, 1};
        double t = 0.0, value = 0.0;
        for (int i = 0; i < 50; ++i, t += 1e-3) {
          check(fmi2SetReal(c, road, 2, x) == fmi2OK, "set inputs");
          check(fmi2SetRealInputDerivatives(c, road, 2, order, dx) == fmi2OK, "set input derivatives");
          check(fmi2DoStep(c, t, 1e-3, fmi2True) == fmi2OK, "doStep");
        }
        check(fmi2GetReal(c, &roll, 1, &value) == fmi2OK && value != 0.0, "roll after the road");
        // The FMU state: saved, serialised, a tunable set (and a bad one refused), restored
        // from the copy and from the bytes, freed; the importer's state reused once.
        fmi2FMUstate state = nullptr, copy = nullptr;
        check(fmi2GetFMUstate(c, &state) == fmi2OK && state, "get FMU state");
        check(fmi2GetFMUstate(c, &state) == fmi2OK, "get FMU state into the same one");
        size_t size = 0;
        check(fmi2SerializedFMUstateSize(c, state, &size) == fmi2OK && size > 0, "serialized size");
        std::vector<fmi2Byte> bytes(size);
        check(fmi2SerializeFMUstate(c, state, bytes.data(), size) == fmi2OK, "serialize");
        const double area = 1.5e-4, bad_area = -1.0;
        check(fmi2SetReal(c, &orifice, 1, &area) == fmi2OK, "a tunable set after initialization");
        check(fmi2SetReal(c, &orifice, 1, &bad_area) == fmi2Error, "a bad tunable value is an error");
        check(fmi2SetReal(c, &mass, 1, &area) == fmi2Error, "a fixed parameter after initialization is an error");
        check(fmi2DoStep(c, t, 1e-3, fmi2True) == fmi2OK, "doStep after the tunable set");
        double after = 0.0, restored = 0.0;
        check(fmi2GetReal(c, &roll, 1, &after) == fmi2OK, "roll after the set");
        check(fmi2SetFMUstate(c, state) == fmi2OK, "set FMU state");
        check(fmi2DeSerializeFMUstate(c, bytes.data(), size, &copy) == fmi2OK && copy, "deserialize");
        check(fmi2SetFMUstate(c, copy) == fmi2OK, "set the deserialized state");
        check(fmi2DeSerializeFMUstate(c, bytes.data(), 3, &copy) == fmi2Error, "a truncated state is refused");
        check(fmi2DoStep(c, t, 1e-3, fmi2True) == fmi2OK, "doStep after the restore");
        check(fmi2GetReal(c, &roll, 1, &restored) == fmi2OK && restored != after, "the restored parameters act");
        check(fmi2FreeFMUstate(c, &state) == fmi2OK && !state, "free FMU state");
        check(fmi2FreeFMUstate(c, &copy) == fmi2OK && !copy, "free the deserialized state");
        t += 1e-3;
        check(fmi2DoStep(c, 5.0, 1e-3, fmi2True) == fmi2Error, "doStep at the wrong time is an error");
        const double huge = 1e300;
        check(fmi2SetReal(c, road, 1, &huge) == fmi2Error, "a road of 1e300 m is refused (its bound)");
        check(fmi2ExitInitializationMode(c) == fmi2Error, "exitInitializationMode twice is an error");
        check(fmi2Terminate(c) == fmi2OK, "terminate");
        check(fmi2DoStep(c, t, 1e-3, fmi2True) == fmi2Error, "doStep after terminate is an error");
        check(fmi2Terminate(c) == fmi2Error, "terminate twice is an error");
        check(fmi2Reset(c) == fmi2OK, "reset");
      }
      fmi2FreeInstance(c);
    }
  }
  check(fmi2Instantiate("x", fmi2CoSimulation, guid.c_str(), "file:///nonexistent", &cb, fmi2False, fmi2False) ==
            nullptr, "a missing resource folder is refused");
  check(fmi2Instantiate("x", fmi2CoSimulation, "{wrong}", uri.c_str(), &cb, fmi2False, fmi2False) == nullptr,
        "a wrong GUID is refused");
  // FMI 3.0: model exchange, states and derivatives.
  fmi3Instance m = fmi3InstantiateModelExchange("me", guid.c_str(), resources.c_str(), fmi3False, fmi3False, nullptr,
                                                logger3);
  check(m != nullptr, "fmi3InstantiateModelExchange");
  if (m) {
    check(fmi3Terminate(m) == fmi3Error && fmi3ExitInitializationMode(m) == fmi3Error,
          "fmi3 terminate, exitInitializationMode before initialization are errors");
    const fmi3ValueReference y1 = 2001;
    const double start = 0.01;
    check(fmi3SetFloat64(m, &y1, 1, &start, 1) == fmi3OK, "start state");
    check(fmi3EnterInitializationMode(m, fmi3False, 0.0, 0.0, fmi3False, 0.0) == fmi3OK, "fmi3 enter init");
    check(fmi3EnterInitializationMode(m, fmi3False, 0.0, 0.0, fmi3False, 0.0) == fmi3Error,
          "fmi3 enterInitializationMode twice is an error");
    check(fmi3ExitInitializationMode(m) == fmi3OK, "fmi3 init");
    size_t n = 0;
    check(fmi3GetNumberOfContinuousStates(m, &n) == fmi3OK && n > 0, "number of states");
    std::vector<double> y(n), dy(n);
    check(fmi3GetContinuousStates(m, y.data(), n) == fmi3OK && y[1] == start, "states");
    check(fmi3GetContinuousStateDerivatives(m, dy.data(), n) == fmi3OK && dy[n / 2 + 1] != 0.0, "derivatives");
    size_t ne = 0;
    check(fmi3GetNumberOfEventIndicators(m, &ne) == fmi3OK && ne > 0 && ne % 4 == 0, "number of event indicators: 4 per station");
    std::vector<double> e(ne);
    check(fmi3GetEventIndicators(m, e.data(), ne) == fmi3OK && e[0] > 0.0, "event indicators: the tyres touch");
    const fmi3ValueReference der1 = 3000 + static_cast<fmi3ValueReference>(n / 2 + 1), known = 2001;
    const double seed = 1.0;
    double dd = 0.0;
    check(fmi3GetDirectionalDerivative(m, &der1, 1, &known, 1, &seed, 1, &dd, 1) == fmi3OK && dd != 0.0,
          "directional derivative");
    fmi3FMUState state = nullptr;
    check(fmi3GetFMUState(m, &state) == fmi3OK && state, "fmi3 get FMU state");
    const double area = 1.5e-4;
    const fmi3ValueReference orifice3 = orifice;
    check(fmi3SetFloat64(m, &orifice3, 1, &area, 1) == fmi3OK, "a tunable set in event mode");
    check(fmi3EnterContinuousTimeMode(m) == fmi3OK, "continuous-time mode");
    check(fmi3SetFloat64(m, &orifice3, 1, &area, 1) == fmi3Error, "a tunable set outside event mode is refused");
    check(fmi3SetFMUState(m, state) == fmi3OK, "fmi3 set FMU state");
    size_t size = 0;
    check(fmi3SerializedFMUStateSize(m, state, &size) == fmi3OK, "fmi3 serialized size");
    std::vector<fmi3Byte> bytes(size);
    fmi3FMUState copy = nullptr;
    check(fmi3SerializeFMUState(m, state, bytes.data(), size) == fmi3OK &&
              fmi3DeserializeFMUState(m, bytes.data(), size, &copy) == fmi3OK && fmi3SetFMUState(m, copy) == fmi3OK,
          "fmi3 serialize, deserialize, set");
    check(fmi3FreeFMUState(m, &state) == fmi3OK && fmi3FreeFMUState(m, &copy) == fmi3OK, "fmi3 free FMU states");
    fmi3FreeInstance(m);
  }
  std::printf("fmu_smoke: %d failures\n", failures);
  return failures ? 1 : 0;
}
