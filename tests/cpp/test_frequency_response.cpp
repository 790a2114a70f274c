// Steady-state frequency response: the linear limit against the analytic FRF of the
// linearised model, thread independence, and cancellation.
#include <complex>
#include <thread>

#include "check.hpp"
#include "hydrolink/runs/frequency_response.hpp"

using namespace hydrolink;

namespace {
// IC-3 with a small pipe and a wide orifice: damping dominated by laminar pipe flow, so
// linear (Sec. 3.5.2), and well damped, so steady state comes in a few cycles.
VehicleModel linear_damped_ic3() {
  Design d = preset("IC-3");
  d.pipe.diameter = 0.018;
  for (auto& s : d.struts) s.orifice_area = 3e-3;
  return VehicleModel(build_params(d));
}

std::array<double, 4> analytic(const VehicleModel& m, double f, ResponseMode mode, double amp) {
  const Linearization lin = m.linearize(m.params().gravity_moments);
  const double w = 2 * M_PI * f;
  using C = std::complex<double>;
  Eigen::Matrix4cd a = lin.stiffness.cast<C>() - w * w * lin.mass.cast<C>() + C(0, w) * lin.damping.cast<C>();
  const Eigen::Vector2cd g = mode == ResponseMode::kBounce ? Eigen::Vector2cd(1, 1) : Eigen::Vector2cd(1, -1);
  const Eigen::Vector4cd b = (lin.road_displacement.cast<C>() + C(0, w) * lin.road_rate.cast<C>()) * g * amp;
  const Eigen::Vector4cd q = a.partialPivLu().solve(b);
  return {std::abs(q[0]), std::abs(q[1]), std::abs(q[2]), std::abs(q[3])};
}
}  // namespace

TEST(linear_limit_matches_the_analytic_frequency_response) {
  const VehicleModel m = linear_damped_ic3();
  for (ResponseMode mode : {ResponseMode::kBounce, ResponseMode::kRoll}) {
    SteadyStateSettings s;
    s.mode = mode;
    s.amplitude = 1e-6;
    s.tolerance = 1e-5;
    s.solver.rtol = 1e-10;
    s.solver.atol = 1e-18;
    const std::vector<double> freqs = {0.3, 0.8, 1.0, 1.3, 2.5, 5.0, 7.4, 12.0};
    const auto r = frequency_sweep(m, freqs, s, 2);
    const int a = mode == ResponseMode::kBounce ? 0 : 1, b = mode == ResponseMode::kBounce ? 2 : 3;
    for (const auto& x : r) {
      const auto ref = analytic(m, x.frequency, mode, 1e-6);
      std::printf("  %s %5.2f Hz: sprung %.5g vs %.5g, unsprung %.5g vs %.5g, %d cycles\n",
                  mode == ResponseMode::kBounce ? "bounce" : "roll  ", x.frequency, x.amplitude[a], ref[a],
                  x.amplitude[b], ref[b], x.cycles);
      CHECK(x.converged);
      CHECK_NEAR(x.amplitude[a] / ref[a], 1.0, 0.01);
      CHECK_NEAR(x.amplitude[b] / ref[b], 1.0, 0.01);
    }
  }
}

TEST(sweeps_give_the_same_numbers_on_one_or_two_threads) {
  const VehicleModel m = check::model("IC-2");
  SteadyStateSettings s;
  s.mode = ResponseMode::kRoll;
  const std::vector<double> freqs = {0.5, 1.0, 2.0, 4.0, 8.0};
  const auto one = frequency_sweep(m, freqs, s, 1);
  const auto two = frequency_sweep(m, freqs, s, 2);
  for (size_t i = 0; i < freqs.size(); ++i) {
    CHECK(one[i].frequency == freqs[i]);
    CHECK(one[i].cycles == two[i].cycles);
    for (int k = 0; k < 4; ++k) CHECK(one[i].amplitude[k] == two[i].amplitude[k]);
  }
}

TEST(a_sweep_can_be_cancelled) {
  const VehicleModel m = check::model("IC-3");
  SteadyStateSettings s;
  s.tolerance = 1e-12;  // never steady: only cancel ends it early
  std::atomic<bool> cancel{false};
  std::atomic<long> done{0};
  std::thread stopper([&] { std::this_thread::sleep_for(std::chrono::milliseconds(50)); cancel = true; });
  const auto r = frequency_sweep(m, {1.0, 2.0, 3.0}, s, 2, &done, &cancel);
  stopper.join();
  CHECK(done.load() == 3);
  for (const auto& x : r) CHECK(x.error == "cancelled" && !x.converged);
}

TEST(bad_settings_are_rejected) {
  const VehicleModel m = check::model("IC-3");
  SteadyStateSettings s;
  s.samples_per_cycle = 2;
  CHECK_THROWS_WITH(frequency_sweep(m, {1.0}, s, 1), std::invalid_argument, "samples_per_cycle");
  CHECK_THROWS_WITH(frequency_sweep(m, {1.0, -2.0}, SteadyStateSettings{}, 1), std::invalid_argument, "freqs[1]");
}


TEST(pitch_and_warp_need_two_axles) {
  const VehicleModel m = check::model("IC-2");
  CHECK_THROWS_WITH(response_pattern(m, ResponseMode::kPitch), std::invalid_argument, "two axles");
  // The thesis' Theta_e = 2 A / (l_wl + l_wr) and X_e = A, to the last bit.
  const PerSide& lw = m.params().axles[0].tyre_half_track;
  CHECK(response_pattern(m, ResponseMode::kRoll, 0.01).road_reference == 2.0 * 0.01 / (lw[0] + lw[1]));
  CHECK(response_pattern(m, ResponseMode::kBounce, 0.01).road_reference == 0.01);
  SteadyStateSettings s;
  s.mode = ResponseMode::kWarp;
  const auto r = steady_state_response(m, 1.0, s);  // never throws: the reason is in the result
  CHECK(!r.converged);
  CHECK(r.error.find("two axles") != std::string::npos);
}

TEST_MAIN()
