// Integrates an OdeSystem over a caller's output grid, stopping and restarting the solver
// at the excitation's kinks (where an input's slope jumps the multistep history is
// invalid), and hands each output row to a callback. Shared by the model runs.
#pragma once

#include <functional>
#include <vector>

#include "hydrolink/solvers/stepper.hpp"

namespace hydrolink {

// times: checked by the caller; y: the initial state, then the stepper's work vector;
// record(k, t, y) is called for every output k = 0 .. times.size() - 1 in order, except,
// when `rows` is given, the outputs a step covers: the stepper writes those (finite) states
// into `rows` at once (Stepper::dense_outputs, bit for bit what advance() returns) and
// written(k0, k1) is called for outputs k0 .. k1 - 1 instead (in order with record). The
// stepper is the one options.method names (make_stepper). stats: the stepper's counters,
// also when the run fails: SimulationError from the stepper or a callback is rethrown after
// they are set.
void run_on_grid(OdeSystem& system, const SolverOptions& options, const std::vector<double>& times,
                 const std::vector<double>& kinks, std::vector<double>& y,
                 const std::function<void(size_t, double, const double*)>& record, SolverStats& stats,
                 const OutputRows* rows = nullptr, const std::function<void(size_t, size_t)>& written = {});

// Checks an output grid: at least 2 times, finite, strictly increasing, resolvable
// spacing (std::invalid_argument naming t[i]).
void check_output_times(const std::vector<double>& times);

// Overwrites the start of the rest state y with y0: n_mechanical values (q, qd; the rest at
// rest) or all of y. std::invalid_argument naming "initial state[i]" otherwise.
void set_initial_state(std::vector<double>& y, const std::vector<double>& y0, int n_mechanical);
// The excitation's own step limit, if finite and tighter than the caller's.
void limit_max_step(SolverOptions& options, double excitation_max_step);

}  // namespace hydrolink
