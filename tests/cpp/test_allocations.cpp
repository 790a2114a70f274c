// The step loops allocate nothing: every heap allocation of this binary is counted (the
// global operator new is replaced, which is why `make valgrind` leaves this binary out:
// valgrind substitutes its own operator new and reports the pairs as mismatched).
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "check.hpp"
#include "hydrolink/solvers/runge_kutta.hpp"
#include "hydrolink/runs/vehicle_system.hpp"

static std::atomic<long> g_allocations{0};
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

using namespace hydrolink;

TEST(the_dopri5_step_loop_allocates_nothing) {
  // 2 s of IC-3 over the out-of-phase bump, output every 1 ms, stopping and restarting at
  // the bump's kinks as simulate() does.
  const VehicleModel m = check::model("IC-3");
  const Excitation ex = check::bump(0.05, {1.0, -1.0});
  VehicleSystem sys(m, ex, Fidelity::kIncompressible);
  std::vector<double> y = m.rest_state(Fidelity::kIncompressible);
  SolverOptions o;
  o.method = Method::kDopri5;
  o.max_step = ex.max_step();
  DormandPrince rk(sys, o, 0.0, y.data());
  double t = 0.0;
  const long before = g_allocations.load();
  for (int k = 1; k <= 2000; ++k) {
    const double tout = 1e-3 * k;
    const double stop = tout <= 0.1 ? 0.1 : tout <= 0.3 ? 0.3 : INFINITY;
    if (rk.advance(tout, stop, y.data(), t)) {
      rk.reinit(t, y.data());
      if (t < tout) rk.advance(tout, INFINITY, y.data(), t);
    }
  }
  const long allocations = g_allocations.load() - before;
  std::printf("  %ld allocations in %ld steps, %ld restarts\n", allocations, rk.stats().steps, rk.stats().restarts);
  CHECK(allocations == 0);
  CHECK(rk.stats().steps > 100 && rk.stats().restarts == 2);
}

TEST_MAIN()
