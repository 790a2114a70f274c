#include "hydrolink/runs/batch.hpp"

#include <algorithm>
#include <ctime>
#include <mutex>
#include <stdexcept>
#include <thread>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "hydrolink/core/errors.hpp"
#include "hydrolink/core/thread_pool.hpp"

namespace hydrolink {

namespace {

// Result buffers reused across batches instead of mapped fresh for every run. A run's
// arrays (160 kB each for 10001 samples, 3.3 MB in all) are above glibc's mmap threshold:
// each is a fresh mapping whose pages fault in, are cleared and charged one by one, and
// unmapped when freed; two threads doing that contend for the kernel's mm lock, and a
// batch of short runs spent 30 % of its time there (docs/performance.md). From the arenas
// (threshold raised to glibc's 32 MB maximum), grown 128 MB at a time (top pad: virtual
// only until touched) and kept when freed (trim threshold 512 MB), the buffers of results
// already dropped are reused, already faulted in. Process-wide and once: the cost is that
// up to 512 MB freed stays with the process.
void reuse_result_buffers() {
#if defined(__GLIBC__)
  static std::once_flag once;
  std::call_once(once, [] {
    mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
    mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
    mallopt(M_TOP_PAD, 128 * 1024 * 1024);
  });
#endif
}

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

std::vector<BatchOutcome> simulate_batch(const std::vector<BatchJob>& jobs, int threads, std::atomic<long>* done,
                                         const std::atomic<bool>* cancel) {
  reuse_result_buffers();
  std::vector<BatchOutcome> out(jobs.size());
  std::mutex workers_mutex;
  std::vector<std::thread::id> workers{std::this_thread::get_id()};  // the caller is worker 0
  parallel_for(jobs.size(), threads, [&](size_t i) {
      BatchOutcome& o = out[i];
      {
        std::lock_guard<std::mutex> lock(workers_mutex);
        const auto id = std::this_thread::get_id();
        const auto it = std::find(workers.begin(), workers.end(), id);
        o.worker = static_cast<int>(it - workers.begin());
        if (it == workers.end()) workers.push_back(id);
      }
      const double cpu0 = thread_cpu_seconds();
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
      o.cpu_time = thread_cpu_seconds() - cpu0;
      if (done) done->fetch_add(1);
  });
  return out;
}

}  // namespace hydrolink
