#include "hydrolink/runs/batch.hpp"

#include <algorithm>
#include <stdexcept>
#include <thread>

#include "hydrolink/core/errors.hpp"
#include "hydrolink/core/thread_pool.hpp"

namespace hydrolink {

std::vector<BatchOutcome> simulate_batch(const std::vector<BatchJob>& jobs, int threads, std::atomic<long>* done,
                                         const std::atomic<bool>* cancel) {
  std::vector<BatchOutcome> out(jobs.size());
  parallel_for(jobs.size(), threads, [&](size_t i) {
      BatchOutcome& o = out[i];
      if (cancel && cancel->load()) {
        o.kind = "cancelled";
        o.error = "cancelled before it started";
      } else if (!jobs[i].model) {
        o.kind = "ValueError";
        o.error = "job " + std::to_string(i) + ": no model";
      } else {
        try {
          o.result = simulate(*jobs[i].model, jobs[i].excitation, jobs[i].times, jobs[i].options, jobs[i].y0, OnError::kRaise,
                            jobs[i].fidelity, jobs[i].outputs);
          o.ok = true;
        } catch (const SimulationError& e) {
          o.kind = "SimulationError";
          o.error = e.what();
          o.t = e.t();
          o.flag = e.flag();
          o.state = e.state();
        } catch (const std::invalid_argument& e) {
          o.kind = "ValueError";
          o.error = e.what();
        } catch (const std::exception& e) {
          o.kind = "error";
          o.error = e.what();
        }
      }
      if (done) done->fetch_add(1);
  });
  return out;
}

}  // namespace hydrolink
