// Frequency response by time integration to steady state (Sec. 4.5): a harmonic road
// input in one of the vehicle's modes is run cycle by cycle until the response amplitude
// stops changing; sweeps run frequencies in parallel C++ threads. Either vehicle of the one
// VehicleModel: the roll plane (bounce, roll: both tyres in phase or out of phase) or the
// full vehicle (heave = bounce: all wheels in phase; roll: left against right; pitch: front
// against rear; warp: diagonal, FL and RR against FR and RL).
#pragma once

#include <array>
#include <atomic>
#include <string>
#include <vector>

#include "hydrolink/solvers/stepper.hpp"
#include "hydrolink/vehicles/vehicle_model.hpp"

namespace hydrolink {

enum class ResponseMode : int { kBounce = 0, kRoll = 1, kPitch = 2, kWarp = 3 };

// A mode as the sweep drives and reads it: the road displacement under each tyre per unit
// road amplitude, and the mode's coordinate of the body and of the axles as rows c (nq) of
// c . q. One axle: bounce x_s, x_u; roll theta_s, theta_u. Two axles: heave z_b and
// (z_f + z_r) / 2; roll theta and (theta_f + theta_r) / 2; pitch phi and (z_f - z_r) / l
// (l the wheelbase); warp: the body's roll theta (a rigid body has no warp: what of the
// road's warp reaches it) and the axles' warp (theta_f - theta_r) / 2.
struct ResponsePattern {
  std::vector<double> road_gain;   // (nstation) -, station order (left, right per axle)
  std::vector<double> body, axles;  // (nq) rows of the mode coordinates
  // The axles' mode coordinate with every axle following the road (the tyres' heights at
  // the given road amplitude A): the reference of a transmissibility (A for bounce; 2 A /
  // (l_wl + l_wr) rad for the roll plane's roll, Theta_e of Sec. 4.2.2; averaged over the axles).
  double road_reference{1.0};
};
// std::invalid_argument for pitch or warp of a one-axle vehicle.
ResponsePattern response_pattern(const VehicleModel& model, ResponseMode mode, double amplitude = 1.0);

struct SteadyStateSettings {
  ResponseMode mode{ResponseMode::kBounce};
  double amplitude{0.01};      // m, road amplitude at each tyre (Sec. 4.2.2)
  double tolerance{1e-3};      // -, steady when the cycle amplitudes of `window` cycles agree this well
  int window{5};               // cycles compared
  int min_cycles{8};
  int max_cycles{4000};
  double max_time{400.0};      // s of simulated time per frequency
  int samples_per_cycle{32};   // samples a cycle; extrema refined by a parabola through the largest and its neighbours
  // A sweep runs its frequencies (sorted) in chains of this many, each from the steady state
  // the previous one ended in (at the road's phase 0, where every cycle ends) instead of from
  // rest: a shorter transient, so min_cycles does not apply to it (window does). 1 = every
  // frequency from rest. Fixed chains, so the numbers do
  // not depend on the thread count.
  int chain_length{1};
  SolverOptions solver{};
  Fidelity fidelity{Fidelity::kIncompressible};
  void validate() const;       // std::invalid_argument naming the field
};

struct SteadyStateResponse {
  double frequency{0.0};                // Hz
  std::vector<double> amplitude;        // (nq) half peak-to-peak of each coordinate q, last cycle
  std::vector<double> rate_amplitude;   // (nq) the same of their rates
  std::vector<double> strut_velocity_amplitude;  // (nstation) m/s, of the strut velocities z' (Fig 5.7)
  std::array<double, 2> mode_amplitude{};  // of the pattern's body and axle coordinates (what converges)
  int cycles{0};                        // cycles run
  bool converged{false};
  std::string error;                    // non-empty if the run failed or was cancelled
};

// One frequency of either vehicle. Never throws for a solver failure:
// the error is in the result. `start`: the state to start from (nullptr: rest); `end`: if
// given, receives the state at the end of the last cycle (a whole number of periods).
SteadyStateResponse steady_state_response(const VehicleModel& model, double frequency,
                                          const SteadyStateSettings& settings,
                                          const std::atomic<bool>* cancel = nullptr,
                                          const std::vector<double>* start = nullptr,
                                          std::vector<double>* end = nullptr);

// Many frequencies over `threads` threads (<= 0: all cores). `done` counts finished
// frequencies (for a progress bar); setting `cancel` stops the sweep promptly.
std::vector<SteadyStateResponse> frequency_sweep(const VehicleModel& model, const std::vector<double>& frequencies,
                                                 const SteadyStateSettings& settings, int threads,
                                                 std::atomic<long>* done = nullptr,
                                                 const std::atomic<bool>* cancel = nullptr);

}  // namespace hydrolink
