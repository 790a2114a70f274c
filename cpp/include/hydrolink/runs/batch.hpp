// Many runs over a pool of C++ threads: each job its own model (either vehicle),
// excitation, grid, solver options and fidelity (each run has its own solver context). A
// failed job reports its error and the others go on.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "hydrolink/runs/simulate.hpp"

namespace hydrolink {

struct BatchJob {
  const VehicleModel* model{nullptr};  // not owned: the caller keeps it alive
  Excitation excitation;
  std::vector<double> times;
  SolverOptions options;
  std::vector<double> y0;
  Fidelity fidelity{Fidelity::kIncompressible};
  OutputSet outputs{OutputSet().set()};  // the derived arrays recorded (simulate())
};

struct BatchOutcome {
  bool ok{false};
  Result result;
  std::string error;      // message of the failure
  std::string kind;       // "SimulationError", "ValueError", "cancelled" or "error"
  double t{0.0};          // time reached (SimulationError)
  std::string flag;
  std::vector<double> state;
  // What the job cost, to read a batch's scaling on a shared machine: the CPU time of the
  // thread that ran it, over the job (CLOCK_THREAD_CPUTIME_ID: not its wall time, which
  // other processes stretch), and which of the batch's threads that was (0 = the caller).
  double cpu_time{0.0};   // s
  int worker{0};
};

// threads <= 0: all cores. `done` counts finished jobs; `cancel` stops the batch promptly
// (jobs not started are reported as "cancelled").
std::vector<BatchOutcome> simulate_batch(const std::vector<BatchJob>& jobs, int threads,
                                         std::atomic<long>* done = nullptr, const std::atomic<bool>* cancel = nullptr);

}  // namespace hydrolink
