// The step loops allocate nothing: every heap allocation of this binary is counted (the
// global operator new is replaced, which is why `make valgrind` leaves this binary out:
// valgrind substitutes its own operator new and reports the pairs as mismatched).
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "check.hpp"
#include "hydrolink/inputs/rounded_step.hpp"
#include "hydrolink/solvers/rosenbrock.hpp"
#include "hydrolink/solvers/runge_kutta.hpp"
#include "hydrolink/runs/vehicle_system.hpp"
#include "hydrolink/vehicles/full_vehicle_presets.hpp"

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

TEST(the_rodas5p_step_loop_allocates_nothing_on_the_compressible_model) {
  // As above at the compressible fidelity, with the analytic Jacobian and the LU each step.
  const VehicleModel m = check::model("IC-3");
  const Excitation ex = check::bump(0.05, {1.0, -1.0});
  VehicleSystem sys(m, ex, Fidelity::kCompressible);
  std::vector<double> y = m.rest_state(Fidelity::kCompressible);
  SolverOptions o;
  o.method = Method::kRodas5p;
  o.max_step = ex.max_step();
  Rodas5P rs(sys, o, 0.0, y.data());
  double t = 0.0;
  const long before = g_allocations.load();
  for (int k = 1; k <= 500; ++k) {
    const double tout = 1e-3 * k;
    const double stop = tout <= 0.1 ? 0.1 : tout <= 0.3 ? 0.3 : INFINITY;
    if (rs.advance(tout, stop, y.data(), t)) {
      rs.reinit(t, y.data());
      if (t < tout) rs.advance(tout, INFINITY, y.data(), t);
    }
  }
  const long allocations = g_allocations.load() - before;
  std::printf("  %ld allocations in %ld steps, %ld restarts\n", allocations, rs.stats().steps, rs.stats().restarts);
  CHECK(allocations == 0);
  CHECK(rs.stats().steps > 50 && rs.stats().restarts == 2);
}

TEST(the_right_hand_side_allocates_nothing_in_either_build_at_either_fidelity) {
  // The one model's derivatives() and (incompressible) jacobian(), one axle and two, off
  // equilibrium under a road and a lateral input.
  const VehicleModel roll_plane = check::model("IC-3");
  const VehicleModel full(build_full_params(full_preset("IC-3")));
  Excitation ex = check::bump(0.05, {1.0, -1.0});
  ex.lateral = std::make_shared<RoundedStepLateral>(2.0, 5.0, 0.0);
  for (const VehicleModel* m : {&roll_plane, &full}) {
    for (Fidelity f : {Fidelity::kIncompressible, Fidelity::kCompressible}) {
      auto ws = m->make_workspace(f);
      std::vector<double> y = m->rest_state(f), yd(y.size()), jac(y.size() * y.size());
      for (int i = 0; i < m->mechanical_states(); ++i) y[i] = 1e-3 * (1 + i % 3);
      const long before = g_allocations.load();
      int bad = 0;
      for (int k = 0; k < 100; ++k) {
        bad += m->derivatives(ex, ws, 0.15 + 1e-4 * k, y.data(), yd.data());
        if (f == Fidelity::kIncompressible) bad += m->jacobian(ex, ws, 0.15, y.data(), jac.data());
      }
      const long allocations = g_allocations.load() - before;
      std::printf("  %d axle(s), %s: %ld allocations in 100 calls\n", m->num_axles(),
                  f == Fidelity::kCompressible ? "compressible" : "incompressible", allocations);
      CHECK(bad == 0);
      CHECK(allocations == 0);
    }
  }
}

TEST_MAIN()
