#include "hydrolink/runs/frequency_response.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <memory>
#include <stdexcept>
#include <thread>

#include "hydrolink/inputs/harmonic.hpp"
#include "hydrolink/runs/simulate.hpp"
#include "hydrolink/core/thread_pool.hpp"
#include "hydrolink/runs/vehicle_system.hpp"
#include "hydrolink/vehicles/vehicle.hpp"

namespace hydrolink {

void SteadyStateSettings::validate() const {
  detail::require_finite("amplitude", amplitude);
  if (amplitude == 0.0) detail::throw_invalid("amplitude", amplitude, "!= 0");
  detail::require_positive("tolerance", tolerance);
  if (window < 2) detail::throw_invalid("window", window, ">= 2");
  if (min_cycles < window) detail::throw_invalid("min_cycles", min_cycles, ">= window = " + std::to_string(window));
  if (max_cycles < min_cycles) detail::throw_invalid("max_cycles", max_cycles, ">= min_cycles = " + std::to_string(min_cycles));
  detail::require_positive("max_time", max_time);
  if (samples_per_cycle < 8) detail::throw_invalid("samples_per_cycle", samples_per_cycle, ">= 8");
  solver.validate();
  check_method(solver.method, fidelity == Fidelity::kCompressible, "the compressible fidelity");
}

SteadyStateResponse steady_state_response(const VehicleModel& model, double frequency,
                                          const SteadyStateSettings& s, const std::atomic<bool>* cancel) {
  SteadyStateResponse out;
  out.frequency = frequency;
  out.amplitude.fill(std::numeric_limits<double>::quiet_NaN());
  out.rate_amplitude.fill(std::numeric_limits<double>::quiet_NaN());
  out.strut_velocity_amplitude.fill(std::numeric_limits<double>::quiet_NaN());
  try {
    detail::require_positive("frequency", frequency);
    if (model.num_axles() != 1)
      throw std::invalid_argument("steady-state response: the one-axle (roll-plane) vehicle only, got " +
                                  std::to_string(model.num_axles()) + " axles");
    const PerSide gain = s.mode == ResponseMode::kBounce ? PerSide{1.0, 1.0} : PerSide{1.0, -1.0};
    Excitation ex;
    ex.road = std::make_shared<HarmonicRoad>(s.amplitude, frequency, 0.0, gain);
    VehicleSystem sys(model, ex, s.fidelity);
    const SolverOptions opt = run_options(model, ex, s.solver, s.fidelity);
    std::vector<double> state = model.rest_state(s.fidelity);
    double* y = state.data();
    const std::unique_ptr<Stepper> integ = make_stepper(sys, opt, 0.0, y);
    const double period = 1.0 / frequency;
    const int watched[2] = {s.mode == ResponseMode::kBounce ? kXs : kThetaS, s.mode == ResponseMode::kBounce ? kXu : kThetaU};
    std::deque<std::array<double, 2>> history;
    const int N = s.samples_per_cycle;
    std::vector<std::array<double, 10>> buf(N + 1);
    for (auto& b : buf) b.fill(0.0);
    const int max_cycles = std::min<long>(s.max_cycles, std::max<long>(s.min_cycles, std::lround(s.max_time * frequency)));
    for (int c = 0; c < max_cycles; ++c) {
      if (cancel && cancel->load()) {
        out.error = "cancelled";
        return out;
      }
      // buf[0] is the previous cycle's last sample; buf[1..N] this cycle's.
      buf[0] = buf[N];
      for (int k = 1; k <= N; ++k) {
        const double tout = (c + static_cast<double>(k) / N) * period;
        double reached;
        integ->advance(tout, std::numeric_limits<double>::infinity(), y, reached);
        std::copy(y, y + kNy, buf[k].begin());
        for (int k2 = 0; k2 < 2; ++k2) {
          double zd = 0.0;  // eq (2.10)
          for (int j = 0; j < kNq; ++j) zd += model.strut_kinematics()(k2, j) * y[kNq + j];
          buf[k][8 + k2] = zd;
        }
      }
      std::array<double, 10> lo, hi;  // q, qd, z'
      for (int i = 0; i < 10; ++i) {
        int imax = 1, imin = 1;
        for (int k = 2; k <= N; ++k) {
          if (buf[k][i] > buf[imax][i]) imax = k;
          if (buf[k][i] < buf[imin][i]) imin = k;
        }
        // The extremum between samples: the parabola through the extreme sample and its
        // neighbours (the next cycle's first sample is this one's, by periodicity).
        auto vertex = [&](int k) {
          const double y0 = buf[k - 1][i], y1 = buf[k][i], y2 = buf[k < N ? k + 1 : 1][i];
          const double curv = y2 - 2.0 * y1 + y0;
          return curv != 0.0 ? y1 - (y2 - y0) * (y2 - y0) / (8.0 * curv) : y1;
        };
        hi[i] = c > 0 ? std::max(buf[imax][i], vertex(imax)) : buf[imax][i];
        lo[i] = c > 0 ? std::min(buf[imin][i], vertex(imin)) : buf[imin][i];
      }
      for (int i = 0; i < 4; ++i) {
        out.amplitude[i] = 0.5 * (hi[i] - lo[i]);
        out.rate_amplitude[i] = 0.5 * (hi[4 + i] - lo[4 + i]);
      }
      for (int i = 0; i < 2; ++i) out.strut_velocity_amplitude[i] = 0.5 * (hi[8 + i] - lo[8 + i]);
      out.cycles = c + 1;
      history.push_back({out.amplitude[watched[0]], out.amplitude[watched[1]]});
      if (static_cast<int>(history.size()) > s.window) history.pop_front();
      if (out.cycles >= s.min_cycles && static_cast<int>(history.size()) == s.window) {
        bool steady = true;
        for (int j = 0; j < 2 && steady; ++j) {
          double mn = INFINITY, mx = -INFINITY;
          for (const auto& a : history) {
            mn = std::min(mn, a[j]);
            mx = std::max(mx, a[j]);
          }
          steady = (mx - mn) <= s.tolerance * mx;
        }
        if (steady) {
          out.converged = true;
          return out;
        }
      }
    }
    out.error = "not steady after " + std::to_string(out.cycles) + " cycles";
  } catch (const std::exception& e) {
    out.error = e.what();
  }
  return out;
}

std::vector<SteadyStateResponse> frequency_sweep(const VehicleModel& model, const std::vector<double>& freqs,
                                                 const SteadyStateSettings& settings, int threads,
                                                 std::atomic<long>* done, const std::atomic<bool>* cancel) {
  settings.validate();
  for (size_t i = 0; i < freqs.size(); ++i) detail::require_positive("freqs[" + std::to_string(i) + "]", freqs[i]);
  std::vector<SteadyStateResponse> out(freqs.size());
  // Highest frequencies first: they take the most cycles, so the pool ends evenly.
  std::vector<size_t> order(freqs.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return freqs[a] > freqs[b]; });
  parallel_for(order.size(), threads, [&](size_t k) {
    const size_t i = order[k];
    out[i] = steady_state_response(model, freqs[i], settings, cancel);  // never throws
    if (done) done->fetch_add(1);
  });
  return out;
}

}  // namespace hydrolink
