#include "hydrolink/batch.hpp"

#include <algorithm>
#include <stdexcept>
#include <thread>

#include "hydrolink/errors.hpp"

namespace hydrolink {

std::vector<BatchOutcome> simulate_batch(const std::vector<BatchJob>& jobs, int threads, std::atomic<long>* done,
                                         const std::atomic<bool>* cancel) {
  std::vector<BatchOutcome> out(jobs.size());
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::max(1, std::min<int>(threads, static_cast<int>(std::max<size_t>(1, jobs.size()))));
  std::atomic<size_t> next{0};
  auto worker = [&]() {
    for (size_t i; (i = next.fetch_add(1)) < jobs.size();) {
      BatchOutcome& o = out[i];
      if (cancel && cancel->load()) {
        o.kind = "cancelled";
        o.error = "cancelled before it started";
      } else if (!jobs[i].model) {
        o.kind = "ValueError";
        o.error = "job " + std::to_string(i) + ": no model";
      } else {
        try {
          o.result = simulate(*jobs[i].model, jobs[i].excitation, jobs[i].times, jobs[i].options, jobs[i].y0);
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
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
  return out;
}

}  // namespace hydrolink
