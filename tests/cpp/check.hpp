// A minimal test harness: each test binary runs its checks, prints a line per failure and
// a "N passed, N failed" summary, and exits non-zero on any failure (ctest reads the code).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "hydrolink/inputs/half_sine.hpp"
#include "hydrolink/vehicles/presets.hpp"
#include "hydrolink/runs/simulate.hpp"

namespace check {

inline int& failures() { static int f = 0; return f; }
inline int& passes() { static int p = 0; return p; }

inline void expect(bool ok, const std::string& what, const char* file, int line) {
  if (ok) { ++passes(); return; }
  ++failures();
  std::printf("FAIL %s:%d: %s\n", file, line, what.c_str());
}

inline std::string near_msg(double a, double b, double tol, const char* ea, const char* eb) {
  char buf[512];
  std::snprintf(buf, sizeof buf, "%s = %.15g vs %s = %.15g (|diff| = %.3g > %.3g)", ea, a, eb, b, std::fabs(a - b), tol);
  return buf;
}

struct Registry {
  std::vector<std::pair<std::string, std::function<void()>>> tests;
  static Registry& get() { static Registry r; return r; }
};
struct Register {
  Register(const char* name, std::function<void()> f) { Registry::get().tests.emplace_back(name, std::move(f)); }
};

inline int run_all() {
  for (auto& [name, f] : Registry::get().tests) {
    const int before = failures();
    try {
      f();
    } catch (const std::exception& e) {
      ++failures();
      std::printf("FAIL %s: unexpected exception: %s\n", name.c_str(), e.what());
    }
    std::printf("%s %s\n", failures() == before ? "ok  " : "FAIL", name.c_str());
  }
  std::printf("%d passed, %d failed\n", passes(), failures());
  return failures() ? 1 : 0;
}

}  // namespace check

#define CHECK(cond) ::check::expect((cond), #cond, __FILE__, __LINE__)
#define CHECK_NEAR(a, b, tol) \
  ::check::expect(std::fabs((a) - (b)) <= (tol), ::check::near_msg((a), (b), (tol), #a, #b), __FILE__, __LINE__)
#define CHECK_THROWS_WITH(stmt, Exc, fragment)                                                     \
  do {                                                                                             \
    bool thrown_ = false;                                                                          \
    try { stmt; } catch (const Exc& e_) {                                                          \
      thrown_ = std::string(e_.what()).find(fragment) != std::string::npos;                        \
      if (!thrown_) std::printf("  message was: %s\n", e_.what());                                 \
    }                                                                                              \
    ::check::expect(thrown_, #stmt " throws " #Exc " containing '" fragment "'", __FILE__, __LINE__); \
  } while (0)
#define TEST(name) \
  static void name(); \
  static ::check::Register reg_##name(#name, name); \
  static void name()
#define TEST_MAIN() int main() { return ::check::run_all(); }

namespace check {
// Central differences of the model's right-hand side against its analytic Jacobian at y.
inline void jacobian_matches_differences(const hydrolink::VehicleModel& m, hydrolink::Fidelity f,
                                         const hydrolink::Excitation& ex, double t, const std::vector<double>& y) {
  const int n = static_cast<int>(y.size());
  auto ws = m.make_workspace(f);
  std::vector<double> jac(n * n), yp(y), ym(y), fp(n), fm(n);
  CHECK(m.jacobian(ex, ws, t, y.data(), jac.data()) == 0);
  const std::vector<double> scale = m.state_scale(f);
  double worst = 0.0;
  for (int j = 0; j < n; ++j) {
    yp = y;
    ym = y;
    const double h = 1e-7 * std::max(scale[j], std::fabs(y[j]));
    yp[j] += h;
    ym[j] -= h;
    CHECK(m.derivatives(ex, ws, t, yp.data(), fp.data()) == 0);
    CHECK(m.derivatives(ex, ws, t, ym.data(), fm.data()) == 0);
    for (int i = 0; i < n; ++i) {
      const double fd = (fp[i] - fm[i]) / (2 * h), an = jac[j * n + i];
      const double err = std::fabs(an - fd) / std::max(1.0, std::fabs(fd));
      worst = std::max(worst, err);
      if (err > 1e-5) std::printf("  d f[%d] / d y[%d]: analytic %.9g, differences %.9g\n", i, j, an, fd);
    }
  }
  CHECK(worst < 1e-5);
}

inline hydrolink::VehicleModel model(const std::string& preset) {
  return hydrolink::VehicleModel(hydrolink::build_params(hydrolink::preset(preset)));
}
// A half-sine bump of height h [m] under the tyres (gain per side) from `start` [s].
inline hydrolink::Excitation bump(double h, hydrolink::PerSide gain, double start = 0.1, double duration = 0.2) {
  hydrolink::Excitation ex;
  ex.roads.fill(std::make_shared<hydrolink::HalfSineRoad>(h, duration, start, gain));
  return ex;
}
// A rotation at a varying rate with a known solution, for the explicit steppers' tests:
// y0' = -w y1, y1' = w y0 with w = 1 + 0.5 cos t is solved by y = (cos phi, sin phi),
// phi = t + 0.5 sin t.
class Rotation final : public hydrolink::OdeSystem {
 public:
  int size() const override { return 2; }
  int rhs(double t, const double* y, double* ydot) override {
    const double w = 1.0 + 0.5 * std::cos(t);
    ydot[0] = -w * y[1];
    ydot[1] = w * y[0];
    return 0;
  }
  int jacobian(double, const double*, double*) override { return 0; }
  bool has_jacobian() const override { return false; }
  static double phase(double t) { return t + 0.5 * std::sin(t); }
};
inline std::vector<double> grid(double t_end, double dt) {
  std::vector<double> t;
  const long n = std::lround(t_end / dt);
  for (long i = 0; i <= n; ++i) t.push_back(i * dt);
  return t;
}
}  // namespace check
