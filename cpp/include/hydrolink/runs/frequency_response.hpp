// Frequency response by time integration to steady state (Sec. 4.5): a harmonic road
// input in phase (bounce) or out of phase (roll) is run cycle by cycle until the response
// amplitude stops changing; sweeps run frequencies in parallel C++ threads.
#pragma once

#include <array>
#include <atomic>
#include <string>
#include <vector>

#include "hydrolink/solvers/stepper.hpp"
#include "hydrolink/vehicles/vehicle_model.hpp"

namespace hydrolink {

enum class ResponseMode : int { kBounce = 0, kRoll = 1 };

struct SteadyStateSettings {
  ResponseMode mode{ResponseMode::kBounce};
  double amplitude{0.01};      // m, road amplitude at each tyre (Sec. 4.2.2)
  double tolerance{1e-3};      // -, steady when the cycle amplitudes of `window` cycles agree this well
  int window{5};               // cycles compared
  int min_cycles{8};
  int max_cycles{4000};
  double max_time{400.0};      // s of simulated time per frequency
  int samples_per_cycle{32};   // samples a cycle; extrema refined by a parabola through the largest and its neighbours
  SolverOptions solver{};
  Fidelity fidelity{Fidelity::kIncompressible};
  void validate() const;       // std::invalid_argument naming the field
};

struct SteadyStateResponse {
  double frequency{0.0};                // Hz
  std::array<double, 4> amplitude{};    // half peak-to-peak of x_s, theta_s, x_u, theta_u, last cycle
  std::array<double, 4> rate_amplitude{};   // the same of their rates
  std::array<double, 2> strut_velocity_amplitude{};  // m/s, half peak-to-peak of z'_l, z'_r (Fig 5.7)
  int cycles{0};                        // cycles run
  bool converged{false};
  std::string error;                    // non-empty if the run failed or was cancelled
};

// One frequency of the one-axle (roll-plane) vehicle. Never throws for a solver failure:
// the error is in the result.
SteadyStateResponse steady_state_response(const VehicleModel& model, double frequency,
                                          const SteadyStateSettings& settings,
                                          const std::atomic<bool>* cancel = nullptr);

// Many frequencies over `threads` threads (<= 0: all cores). `done` counts finished
// frequencies (for a progress bar); setting `cancel` stops the sweep promptly.
std::vector<SteadyStateResponse> frequency_sweep(const VehicleModel& model, const std::vector<double>& frequencies,
                                                 const SteadyStateSettings& settings, int threads,
                                                 std::atomic<long>* done = nullptr,
                                                 const std::atomic<bool>* cancel = nullptr);

}  // namespace hydrolink
