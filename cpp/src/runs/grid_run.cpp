#include "hydrolink/runs/grid_run.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "hydrolink/core/params.hpp"

namespace hydrolink {

namespace {
// check_output_times' tests sample by sample, with the message for the first bad one.
void check_each_output_time(const std::vector<double>& times) {
  for (size_t i = 0; i < times.size(); ++i) {
    // The name is built only for a bad value: 10^4 strings a run cost more than the check.
    if (!std::isfinite(times[i])) detail::require_finite("t[" + std::to_string(i) + "]", times[i]);
    if (i > 0 && !(times[i] > times[i - 1])) {
      std::ostringstream r;
      r.precision(12);
      r << "> t[" << i - 1 << "] = " << times[i - 1] << " (strictly increasing)";
      detail::throw_invalid("t[" + std::to_string(i) + "]", times[i], r.str());
    }
    // CVODE cannot return at an output closer to the last than round-off ("tout too close
    // to t0", "tout too far back", both CV_ILL_INPUT): require a resolvable spacing, the
    // same 1e-13 max(1, |t|) s as for sampled inputs.
    if (i > 0) {
      const double resolvable = 1e-13 * std::max({1.0, std::fabs(times[i]), std::fabs(times[i - 1])});
      if (!(times[i] - times[i - 1] >= resolvable)) {
        std::ostringstream r;
        r.precision(17);
        r << ">= t[" << i - 1 << "] + " << resolvable << " (t[" << i - 1 << "] = " << times[i - 1]
          << "; output times closer than 1e-13 max(1, |t|) s cannot be resolved)";
        detail::throw_invalid("t[" + std::to_string(i) + "]", times[i], r.str());
      }
    }
  }
}
}  // namespace

void check_output_times(const std::vector<double>& times) {
  if (times.size() < 2) throw std::invalid_argument("t: expected at least 2 output times, got " + std::to_string(times.size()));
  // One pass with the resolvable-spacing test alone, which implies the others: a spacing
  // >= 1e-13 max(1, |t|) > 0 is increasing, fails for a NaN (every comparison false) and
  // for an infinity anywhere but at the ends (inf - inf, or a finite minus an infinite),
  // so only the ends' finiteness is left. Only when a test fails are the samples checked
  // one by one for the message (the three tests per sample cost 32 instructions an output).
  // (Without an early exit, so that the loop is one vectorised pass.)
  const double* t = times.data();
  bool bad = false;
  for (size_t i = 1; i < times.size(); ++i)
    bad |= !(t[i] - t[i - 1] >= 1e-13 * std::max(1.0, std::max(std::fabs(t[i]), std::fabs(t[i - 1]))));
  if (bad || !std::isfinite(times.front()) || !std::isfinite(times.back())) check_each_output_time(times);
}

void set_initial_state(std::vector<double>& y, const std::vector<double>& y0, int n_mechanical) {
  if (y0.empty()) return;
  const size_t n = y.size();
  if (y0.size() != static_cast<size_t>(n_mechanical) && y0.size() != n)
    throw std::invalid_argument("initial state: expected " + std::to_string(n_mechanical) + " values (q, qd) or " +
                                std::to_string(n) + " (q, qd and the hydraulic states), got " + std::to_string(y0.size()));
  for (size_t i = 0; i < y0.size(); ++i) {
    detail::require_finite("initial state[" + std::to_string(i) + "]", y0[i]);
    y[i] = y0[i];
  }
}

void limit_max_step(SolverOptions& opt, double hx) {
  // Only a finite limit: a record spanning more than the double range has infinite spacing.
  if (hx > 0.0 && std::isfinite(hx) && (opt.max_step == 0.0 || hx < opt.max_step)) opt.max_step = hx;
}

void run_on_grid(OdeSystem& system, const SolverOptions& opt, const std::vector<double>& times,
                 const std::vector<double>& all_kinks, std::vector<double>& y,
                 const std::function<void(size_t, double, const double*)>& record, SolverStats& stats,
                 const OutputRows* rows, const std::function<void(size_t, size_t)>& written) {
  const double t0 = times.front();
  record(0, t0, y.data());
  std::vector<double> kinks;
  for (double k : all_kinks)
    if (k > t0 && k <= times.back()) kinks.push_back(k);
  size_t ki = 0;
  // The round-off within which a kink is at a time (see the loop below).
  const auto near = [](double t) { return 1e-12 * std::max(1.0, std::fabs(t)); };
  // Output j (> 0) is one the loop below reaches exactly as the last output's step left it
  // when the next kink is neither skipped after times[j - 1], nor moved onto times[j], nor
  // before it: then advance() would return it from the dense output without a stop. Output
  // k, just advanced to, and those after it up to the first that is not go to
  // Stepper::dense_outputs at once (which writes those inside the step, as advance() would).
  const auto reached_as_is = [&](size_t j) {
    if (ki >= kinks.size()) return true;
    const double kink = kinks[ki];
    return times[j] < kink && kink - times[j] > near(times[j]) && kink - times[j - 1] > near(times[j - 1]);
  };
  size_t batch_end = 0, batch_kink = kinks.size() + 1;  // the first output not reached as is, for kink batch_kink
  std::unique_ptr<Stepper> step = make_stepper(system, opt, t0, y.data());
  try {
    double t = t0;
    for (size_t k = 1; k < times.size(); ++k) {
      const double tout = times[k];
      while (t < tout) {
        // A kink within round-off of the current time is already reached: CVODE cannot stop
        // there (a stop 5e-324 s ahead is "behind" it, CV_ILL_INPUT), nor need any stepper.
        while (ki < kinks.size() && kinks[ki] - t <= near(t)) ++ki;
        double tstop = ki < kinks.size() ? kinks[ki] : std::numeric_limits<double>::infinity();
        // A kink within round-off of an output time is that output time: CVODE then returns
        // at it as a stop (and disarms the stop) instead of stepping onto it unnoticed.
        if (std::fabs(tstop - tout) <= near(tout)) tstop = tout;
        double reached = t;
        const bool at_kink = step->advance(tout, tstop, y.data(), reached);
        t = reached;
        if (at_kink) {
          step->reinit(t, y.data());  // the input's slope jumps here: restart the history
          ++ki;
        } else {
          t = tout;
        }
      }
      // Output k and those after it that the step just taken also covers, all at once from
      // its dense output (per output, the advance() and callback chain cost more than the
      // dense output itself: docs/performance.md); else (no rows, right after a restart, a
      // dense output that might not be finite) output k from y, checked by the callback.
      size_t m = 0;
      if (rows) {
        if (batch_kink != ki) {
          batch_kink = ki;
          batch_end = k + 1;
          while (batch_end < times.size() && reached_as_is(batch_end)) ++batch_end;
        }
        m = step->dense_outputs(times.data(), k, std::max(batch_end, k + 1), *rows);
      }
      if (m == 0) {
        record(k, tout, y.data());
        continue;
      }
      written(k, k + m);
      k += m - 1;
      t = times[k];
    }
  } catch (...) {
    stats = step->stats();
    throw;
  }
  stats = step->stats();
}

}  // namespace hydrolink
