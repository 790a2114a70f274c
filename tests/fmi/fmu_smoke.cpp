// The FMU library through its FMI 2.0 and 3.0 entry points alone, for `make valgrind`: many
// instances in one process, each initialised, stepped, reset, re-run and freed, bad values
// refused, a missing resource folder refused. Exit 1 on any unexpected status; valgrind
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

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: fmu_smoke RESOURCES_DIR\n");
    return 2;
  }
  const std::string resources = argv[1], uri = "file://" + resources, guid = guid_of(resources);
  fmi2CallbackFunctions cb{logger2, nullptr, nullptr, nullptr, nullptr};
  const fmi2ValueReference road[2] = {1, 2}, roll = 101, mass = 1000;  // road.left/right, q.theta_s, the first parameter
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
        check(fmi2DoStep(c, 5.0, 1e-3, fmi2True) == fmi2Error, "doStep at the wrong time is an error");
        check(fmi2Terminate(c) == fmi2OK && fmi2Reset(c) == fmi2OK, "terminate, reset");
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
    const fmi3ValueReference y1 = 2001;
    const double start = 0.01;
    check(fmi3SetFloat64(m, &y1, 1, &start, 1) == fmi3OK, "start state");
    check(fmi3EnterInitializationMode(m, fmi3False, 0.0, 0.0, fmi3False, 0.0) == fmi3OK &&
              fmi3ExitInitializationMode(m) == fmi3OK, "fmi3 init");
    size_t n = 0;
    check(fmi3GetNumberOfContinuousStates(m, &n) == fmi3OK && n > 0, "number of states");
    std::vector<double> y(n), dy(n);
    check(fmi3GetContinuousStates(m, y.data(), n) == fmi3OK && y[1] == start, "states");
    check(fmi3GetContinuousStateDerivatives(m, dy.data(), n) == fmi3OK && dy[n / 2 + 1] != 0.0, "derivatives");
    fmi3FreeInstance(m);
  }
  std::printf("fmu_smoke: %d failures\n", failures);
  return failures ? 1 : 0;
}
