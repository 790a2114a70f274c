// Excitations: values, rates against differences, kinks, interpolation, sums.
#include <cmath>
#include <memory>
#include <stdexcept>

#include "check.hpp"
#include "hydrolink/inputs/excitation.hpp"
#include "hydrolink/inputs/half_sine.hpp"
#include "hydrolink/inputs/sampled.hpp"

using namespace hydrolink;

TEST(half_sine_shape_rate_and_kinks) {
  const HalfSineRoad b(0.05, 0.2, 0.1, {1.0, -1.0});
  PerSide x, xd;
  b.evaluate(0.2, x, xd);  // the crest
  CHECK_NEAR(x[0], 0.05, 1e-15);
  CHECK_NEAR(x[1], -0.05, 1e-15);
  CHECK_NEAR(xd[0], 0.0, 1e-12);
  b.evaluate(0.05, x, xd);
  CHECK(x[0] == 0.0 && xd[0] == 0.0);
  b.evaluate(0.35, x, xd);
  CHECK(x[0] == 0.0 && xd[0] == 0.0);
  for (double t : {0.12, 0.17, 0.26}) {
    PerSide xp, xm, d;
    b.evaluate(t + 1e-6, xp, d);
    b.evaluate(t - 1e-6, xm, d);
    b.evaluate(t, x, xd);
    CHECK_NEAR(xd[0], (xp[0] - xm[0]) / 2e-6, 1e-6);
  }
  std::vector<double> k;
  b.kinks(k);
  CHECK(k.size() == 2 && std::fabs(k[0] - 0.1) < 1e-15 && std::fabs(k[1] - 0.3) < 1e-15);
}

TEST(pchip_interpolates_is_monotone_and_c1) {
  const std::vector<double> t = {0.0, 0.1, 0.3, 0.4, 0.8, 1.0};
  const std::vector<double> y = {0.0, 0.01, 0.01, 0.03, -0.02, -0.02};
  const Pchip p(t, y, "t", "y");
  double v, vd;
  for (size_t i = 0; i < t.size(); ++i) {
    p.evaluate(t[i], v, vd);
    CHECK_NEAR(v, y[i], 1e-15);
  }
  for (double s = 0.4; s <= 0.8; s += 0.01) {  // falling data: no overshoot below -0.02
    p.evaluate(s, v, vd);
    CHECK(v >= -0.02 - 1e-15 && v <= 0.03 + 1e-15);
  }
  for (double knot : {0.1, 0.3, 0.4}) {  // slope continuous across the knots
    double a, ad, b, bd;
    p.evaluate(knot - 1e-9, a, ad);
    p.evaluate(knot + 1e-9, b, bd);
    CHECK_NEAR(ad, bd, 1e-6);
  }
  p.evaluate(2.0, v, vd);
  CHECK(v == -0.02 && vd == 0.0);
}

TEST(sampled_inputs_reject_bad_arrays) {
  CHECK_THROWS_WITH(SampledRoad({0.0, 0.2, 0.1}, {0, 0, 0}, {0, 0, 0}), std::invalid_argument, "t[2]");
  CHECK_THROWS_WITH(SampledRoad({0.0, 0.1, 0.2}, {0, NAN, 0}, {0, 0, 0}), std::invalid_argument, "left[1]");
  CHECK_THROWS_WITH(SampledRoad({0.0, 0.1}, {0, 0}, {0, 0, 0}), std::invalid_argument, "right");
  CHECK_THROWS_WITH(SampledLateral({0.0}, {0.0}), std::invalid_argument, "at least 2");
  CHECK_THROWS_WITH(HalfSineRoad(0.05, -0.2, 0.1, {1, 1}), std::invalid_argument, "duration");
}

TEST(sums_add_and_collect_kinks) {
  auto a = std::make_shared<HalfSineRoad>(0.05, 0.2, 0.1, PerSide{1.0, 0.0});
  auto b = std::make_shared<HalfSineRoad>(0.02, 0.1, 0.5, PerSide{0.0, 1.0});
  const RoadSum s({a, b});
  PerSide x, xd;
  s.evaluate(0.2, x, xd);
  CHECK_NEAR(x[0], 0.05, 1e-15);
  s.evaluate(0.55, x, xd);
  CHECK_NEAR(x[1], 0.02, 1e-15);
  Excitation ex;
  ex.roads.fill(std::make_shared<RoadSum>(std::vector<std::shared_ptr<const RoadInput>>{a, b}));
  CHECK(ex.kinks().size() == 4);
}

TEST_MAIN()

TEST(along_delays_each_axle_and_puts_the_rear_road_behind_the_second) {
  const auto front = std::make_shared<HalfSineRoad>(0.05, 0.2, 0.1, PerSide{1.0, 1.0});
  const auto rear = std::make_shared<HalfSineRoad>(0.02, 0.2, 0.1, PerSide{1.0, 1.0});
  // three axles' delays given; the fourth (absent) axle repeats the last
  const Excitation ex = Excitation::along(front, nullptr, nullptr, rear, {0.0, 0.3, 0.45});
  CHECK(ex.roads[0] == front && ex.roads[1] == rear && ex.roads[2] == rear && ex.roads[3] == rear);
  CHECK(ex.delays[0] == 0.0 && ex.delays[1] == 0.0);
  CHECK_NEAR(ex.delays[2], 0.15, 1e-15);
  CHECK_NEAR(ex.delays[3], 0.15, 1e-15);
  const Excitation plain = Excitation::along(front, nullptr, nullptr, nullptr, {0.0, 0.3});
  CHECK(plain.roads[3] == front && plain.delays[1] == 0.3 && plain.delays[3] == 0.3);
  bool refused = false;
  try {
    (void)Excitation::along(front, nullptr, nullptr, rear, {0.0, 0.3, 0.2});  // third ahead of the second
  } catch (const std::invalid_argument&) {
    refused = true;
  }
  CHECK(refused);
}
