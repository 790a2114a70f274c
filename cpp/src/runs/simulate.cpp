#include "hydrolink/runs/simulate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>
#include <sstream>
#include <stdexcept>

#include "hydrolink/core/errors.hpp"
#include "hydrolink/runs/derived_outputs.hpp"
#include "hydrolink/runs/grid_run.hpp"
#include "hydrolink/runs/vehicle_system.hpp"

namespace hydrolink {

namespace {

// The states' arrays of n rows (every run records them; the derived arrays are the
// DerivedRecorder's).
void allocate_states(const VehicleModel& model, Fidelity fidelity, Result& r, Eigen::Index n) {
  r.fidelity = fidelity;
  r.t.resize(n);
  const bool comp = fidelity == Fidelity::kCompressible;
  r.q.resize(n, model.num_coordinates());
  r.qd.resize(n, model.num_coordinates());
  r.hydraulic_state.resize(n, comp ? model.compressible().num_states() : 0);
  r.levelled_volume.resize(n, comp ? 0 : model.levelling_states());
}

// The state y at t into row `row`: q, qd and the rest (hydraulic states or levelled volumes),
// the rows of row-major arrays written through pointers (per output, this and the check
// below were a third of a states-only run's work beside the steps: docs/performance.md).
void record_states(const VehicleModel& model, double t, const double* y, Result& r, Eigen::Index row) {
  const int nq = model.num_coordinates(), nm = model.mechanical_states();
  r.t[row] = t;
  double* q = r.q.data() + row * nq;
  double* qd = r.qd.data() + row * nq;
  for (int i = 0; i < nq; ++i) {
    q[i] = y[i];
    qd[i] = y[nq + i];
  }
  const Eigen::Index nh = r.hydraulic_state.cols(), nl = r.levelled_volume.cols();
  double* h = r.hydraulic_state.data() + row * nh;
  for (Eigen::Index c = 0; c < nh; ++c) h[c] = y[nm + c];
  double* l = r.levelled_volume.data() + row * nl;
  for (Eigen::Index c = 0; c < nl; ++c) l[c] = y[nm + c];
}

// Never a silent NaN in the states either (the derived arrays are DerivedRecorder's to check).
void check_states(double t, const double* y, int n) {
  // One product a value finds any inf or NaN (x * 0 is NaN for both); two sums halve the chain.
  double probe0 = 0.0, probe1 = 0.0;
  int i = 0;
  for (; i + 1 < n; i += 2) {
    probe0 += y[i] * 0.0;
    probe1 += y[i + 1] * 0.0;
  }
  if (i < n) probe0 += y[i] * 0.0;
  if (probe0 + probe1 == 0.0) return;
  std::ostringstream os;
  os.precision(10);
  for (int k = 0; k < n && os.tellp() == 0; ++k)
    if (!std::isfinite(y[k])) os << "state[" << k << "] = " << y[k];
  os << " is not finite (the inputs or parameters drive the model beyond floating-point range)";
  detail::throw_run_failure("NON_FINITE_OUTPUT", t, y, n, nullptr, os.str(), "");
}

// Keeps the first n rows of every array (a failed run's prefix).
void truncate(Result& r, Eigen::Index n) {
  r.t.conservativeResize(n);
  for (RowMatrix* m : {&r.q, &r.qd, &r.hydraulic_state, &r.levelled_volume}) m->conservativeResize(n, Eigen::NoChange);
  const std::vector<DerivedArray>& table = derived_arrays();
  for (size_t i = 0; i < table.size(); ++i) {
    if (!r.derived[i]) continue;
    if (table[i].real) (r.*table[i].real).conservativeResize(n, Eigen::NoChange);
    else (r.*table[i].integer).conservativeResize(n, Eigen::NoChange);
  }
}

}  // namespace

Result simulate(const VehicleModel& model, const Excitation& excitation, const std::vector<double>& times,
                const SolverOptions& options, const std::vector<double>& y0_in, OnError on_error, Fidelity fidelity,
                const OutputSet& outputs) {
  const auto start = std::chrono::steady_clock::now();
  check_output_times(times);
  const SolverOptions opt = run_options(model, excitation, options, fidelity);
  std::vector<double> y = model.rest_state(fidelity);
  set_initial_state(y, y0_in, model.mechanical_states());  // q, qd set the mechanics, the hydraulics start at rest

  VehicleSystem sys(model, excitation, fidelity);
  DerivedRecorder derived(model, excitation, sys, outputs);
  Result res;
  const auto n = static_cast<Eigen::Index>(times.size());
  allocate_states(model, fidelity, res, n);
  derived.allocate(res, n);
  Eigen::Index recorded = 0;  // rows filled so far: the prefix a failed run keeps
  long record_evals = 0;      // the derived outputs' own right-hand-side evaluations
  // The rows a stepper writes the states into itself (the outputs inside a step after its first).
  OutputRows rows;
  rows.t = res.t.data();
  const int nq = model.num_coordinates(), nm = model.mechanical_states();
  rows.add(0, nq, res.q.data());
  rows.add(nq, nq, res.qd.data());
  rows.add(nm, static_cast<int>(res.hydraulic_state.cols()), res.hydraulic_state.data());
  rows.add(nm, static_cast<int>(res.levelled_volume.cols()), res.levelled_volume.data());
  const bool whole = nm + res.hydraulic_state.cols() + res.levelled_volume.cols() == sys.size();
  std::vector<double> yrow(y.size());
  try {
    run_on_grid(
        sys, opt, times, excitation.kinks(), y,
        [&](size_t k, double t, const double* yy) {
          const auto row = static_cast<Eigen::Index>(k);
          check_states(t, yy, sys.size());
          record_states(model, t, yy, res, row);
          if (!derived.empty()) {
            ++record_evals;
            derived.record(t, yy, res, row);
          } else if (k == 0) {
            // The first sample is kept only where the model can be evaluated, as when its
            // outputs are recorded: a partial result is the same prefix either way (an
            // initial state that collapses a gas volume gives no sample, not one whose
            // derived arrays then fail on access).
            ++record_evals;
            if (sys.rhs(t, yy, yrow.data()) != 0)
              detail::throw_run_failure("RHS_DOMAIN", t, yy, sys.size(), nullptr, sys.failure_cause(), "");
          }
          recorded = row + 1;
        },
        res.stats, whole ? &rows : nullptr,
        [&](size_t k0, size_t k1) {  // rows k0 .. k1 - 1 hold their (finite) states
          if (!derived.empty()) {
            for (size_t k = k0; k < k1; ++k) {
              const auto row = static_cast<Eigen::Index>(k);
              rows.gather(k, yrow.data());
              ++record_evals;
              derived.record(times[k], yrow.data(), res, row);
              recorded = row + 1;
            }
          }
          recorded = static_cast<Eigen::Index>(k1);
        });
    // The derived values' finiteness, over every row at once: the first row with a value
    // that is not finite ends the run there, as a failure at its time.
    const Eigen::Index bad = derived.first_non_finite(res, recorded);
    if (bad >= 0) {
      recorded = bad;
      throw derived.non_finite_error(res, res, bad);
    }
  } catch (const SimulationError& failed) {
    SimulationError e = failed;
    if (failed.flag() != "NON_FINITE_OUTPUT") {  // an earlier row's value that is not finite fails first
      const Eigen::Index bad = derived.first_non_finite(res, recorded);
      if (bad >= 0) {
        recorded = bad;
        e = derived.non_finite_error(res, res, bad);
      }
    }
    const std::string note = model.range_note(fidelity, e.state());
    if (!note.empty()) e = SimulationError(e.what() + note, e.t(), e.flag(), e.state());
    if (on_error == OnError::kRaise) throw e;
    res.complete = false;
    res.failure = Result::Failure{e.what(), e.t(), e.flag(), e.state()};
    truncate(res, recorded);
  }
  res.stats.rhs_evals += record_evals;
  res.stats.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

}  // namespace hydrolink
