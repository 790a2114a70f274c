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
  if (chain_length < 1) detail::throw_invalid("chain_length", chain_length, ">= 1");
  solver.validate();
  check_method(solver.method, fidelity == Fidelity::kCompressible, "the compressible fidelity");
}

ResponsePattern response_pattern(const VehicleModel& model, ResponseMode mode, double amplitude) {
  const int na = model.num_axles(), nq = model.num_coordinates();
  if (na == 1 && (mode == ResponseMode::kPitch || mode == ResponseMode::kWarp))
    throw std::invalid_argument(std::string("mode: ") + (mode == ResponseMode::kPitch ? "pitch" : "warp") +
                                " needs two axles, the vehicle has one (expected bounce or roll)");
  ResponsePattern p;
  p.road_gain.assign(2 * na, 1.0);
  p.body.assign(nq, 0.0);
  p.axles.assign(nq, 0.0);
  // Pitch and warp: the axles' road in proportion to their distance from the axles' mean
  // position, +1 under the first axle (two axles: +-1).
  const std::vector<double>& x = model.params().axle_position;
  double middle = 0.0;
  for (double xa : x) middle += xa / na;
  std::vector<double> along(na, 1.0);
  double sum_x2 = 0.0, sum_g2 = 0.0;
  for (int a = 0; a < na && na > 1; ++a) {
    along[a] = (x[a] - middle) / (x.front() - middle);
    sum_x2 += (x[a] - middle) * (x[a] - middle);
    sum_g2 += along[a] * along[a];
  }
  for (int a = 0; a < na; ++a) {
    const double side = mode == ResponseMode::kRoll || mode == ResponseMode::kWarp ? -1.0 : 1.0;
    const double axle = mode == ResponseMode::kPitch || mode == ResponseMode::kWarp ? along[a] : 1.0;
    p.road_gain[2 * a] = axle;
    p.road_gain[2 * a + 1] = axle * side;
  }
  switch (mode) {
    case ResponseMode::kBounce:
      p.body[model.body_bounce()] = 1.0;
      for (int a = 0; a < na; ++a) p.axles[model.axle_bounce(a)] = 1.0 / na;
      break;
    case ResponseMode::kRoll:
      p.body[model.body_roll()] = 1.0;
      for (int a = 0; a < na; ++a) p.axles[model.axle_roll(a)] = 1.0 / na;
      break;
    case ResponseMode::kPitch:  // the axles' pitch: the least-squares slope of their bounce along x (a
      // common bounce adds nothing: the weights sum to zero)
      p.body[model.body_pitch()] = 1.0;
      for (int a = 0; a < na; ++a) p.axles[model.axle_bounce(a)] = (x[a] - middle) / sum_x2;
      break;
    case ResponseMode::kWarp:  // the axles' roll against the pattern's
      p.body[model.body_roll()] = 1.0;
      for (int a = 0; a < na; ++a) p.axles[model.axle_roll(a)] = along[a] / sum_g2;
      break;
  }
  // The axles following the road: tyre heights x_l = z - l_wl theta, x_r = z + l_wr theta
  // at the given amplitude (so that the roll plane's reference is the thesis' 2 A / (l_wl +
  // l_wr) and A to the last bit).
  double ref = 0.0;
  for (int a = 0; a < na; ++a) {
    const PerSide& lw = model.params().axles[a].tyre_half_track;
    const double xl = amplitude * p.road_gain[2 * a], xr = amplitude * p.road_gain[2 * a + 1], track = lw[0] + lw[1];
    const double z = xl == xr ? xl : (lw[1] * xl + lw[0] * xr) / track;
    ref += p.axles[model.axle_bounce(a)] * z + p.axles[model.axle_roll(a)] * ((xr - xl) / track);
  }
  p.road_reference = std::fabs(ref);
  return p;
}

SteadyStateResponse steady_state_response(const VehicleModel& model, double frequency,
                                          const SteadyStateSettings& s, const std::atomic<bool>* cancel,
                                          const std::vector<double>* start, std::vector<double>* end) {
  SteadyStateResponse out;
  out.frequency = frequency;
  const int nq = model.num_coordinates(), ns = model.num_stations();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  out.amplitude.assign(nq, nan);
  out.rate_amplitude.assign(nq, nan);
  out.strut_velocity_amplitude.assign(ns, nan);
  out.mode_amplitude.fill(nan);
  try {
    detail::require_positive("frequency", frequency);
    const ResponsePattern pat = response_pattern(model, s.mode);
    Excitation ex;  // each axle's own harmonic road, in phase
    for (int a = 0; a < model.num_axles(); ++a)
      ex.roads[a] = std::make_shared<HarmonicRoad>(s.amplitude, frequency, 0.0,
                                                   PerSide{pat.road_gain[2 * a], pat.road_gain[2 * a + 1]});
    VehicleSystem sys(model, ex, s.fidelity);
    const SolverOptions opt = run_options(model, ex, s.solver, s.fidelity);
    std::vector<double> state = model.rest_state(s.fidelity);
    if (start && start->size() != state.size()) start = nullptr;
    if (start) state = *start;
    double* y = state.data();
    const std::unique_ptr<Stepper> integ = make_stepper(sys, opt, 0.0, y);
    const double period = 1.0 / frequency;
    // One sample: q, qd (2 nq), the strut velocities (ns), the two mode coordinates.
    constexpr int kCols = 2 * kMaxNq + kMaxStations + 2;
    const int nc = 2 * nq + ns + 2, im = 2 * nq + ns;
    const auto& J = model.strut_kinematics();
    std::deque<std::array<double, 2>> history;
    const int N = s.samples_per_cycle;
    std::vector<std::array<double, kCols>> buf(N + 1);
    for (auto& b : buf) b.fill(0.0);
    std::array<double, kCols> lo{}, hi{};
    const int max_cycles = std::min<long>(s.max_cycles, std::max<long>(s.min_cycles, std::lround(s.max_time * frequency)));
    const double floor = 1e-4 * response_pattern(model, s.mode, std::fabs(s.amplitude)).road_reference;
    // From a neighbouring frequency's steady state the transient is small: the window's
    // agreement alone decides (min_cycles guards the start from rest).
    const int min_cycles = start ? s.window : s.min_cycles;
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
        std::copy(y, y + 2 * nq, buf[k].begin());
        for (int st = 0; st < ns; ++st) {
          double zd = 0.0;  // eq (2.10)
          for (int j = 0; j < nq; ++j) zd += J(st, j) * y[nq + j];
          buf[k][2 * nq + st] = zd;
        }
        double mb = 0.0, ma = 0.0;
        for (int j = 0; j < nq; ++j) {
          mb += pat.body[j] * y[j];
          ma += pat.axles[j] * y[j];
        }
        buf[k][im] = mb;
        buf[k][im + 1] = ma;
      }
      for (int i = 0; i < nc; ++i) {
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
      for (int i = 0; i < nq; ++i) {
        out.amplitude[i] = 0.5 * (hi[i] - lo[i]);
        out.rate_amplitude[i] = 0.5 * (hi[nq + i] - lo[nq + i]);
      }
      for (int i = 0; i < ns; ++i) out.strut_velocity_amplitude[i] = 0.5 * (hi[2 * nq + i] - lo[2 * nq + i]);
      for (int i = 0; i < 2; ++i) out.mode_amplitude[i] = 0.5 * (hi[im + i] - lo[im + i]);
      out.cycles = c + 1;
      history.push_back(out.mode_amplitude);
      if (static_cast<int>(history.size()) > s.window) history.pop_front();
      if (out.cycles >= min_cycles && static_cast<int>(history.size()) == s.window) {
        bool steady = true;
        for (int j = 0; j < 2 && steady; ++j) {
          double mn = INFINITY, mx = -INFINITY;
          for (const auto& a : history) {
            mn = std::min(mn, a[j]);
            mx = std::max(mx, a[j]);
          }
          // Relative, down to 1e-4 of the road's mode amplitude: a coordinate the mode does not
          // move (the body's roll in the warp of a symmetric vehicle) settles at rounding level.
          steady = (mx - mn) <= s.tolerance * std::max(mx, floor);
        }
        if (steady) {
          out.converged = true;
          if (end) *end = state;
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
  // Sorted ascending and cut into chains of chain_length: each frequency of a chain starts
  // from the steady state of the one before it (a failed one: the next starts from rest).
  std::vector<size_t> order(freqs.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return freqs[a] < freqs[b]; });
  const size_t L = static_cast<size_t>(settings.chain_length);
  const size_t nchain = (order.size() + L - 1) / L;
  // Highest chains first: they take the most cycles, so the pool ends evenly.
  parallel_for(nchain, threads, [&](size_t k) {
    const size_t c = nchain - 1 - k;
    std::vector<double> state;
    bool warm = false;
    for (size_t j = c * L; j < std::min(order.size(), (c + 1) * L); ++j) {
      const size_t i = order[j];
      std::vector<double> next;
      out[i] = steady_state_response(model, freqs[i], settings, cancel, warm ? &state : nullptr, &next);  // never throws
      warm = out[i].converged;
      if (warm) state.swap(next);
      if (done) done->fetch_add(1);
    }
  });
  return out;
}

}  // namespace hydrolink
