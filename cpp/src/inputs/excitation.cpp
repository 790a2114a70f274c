#include "hydrolink/inputs/excitation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hydrolink {

namespace {
template <class P>
double smallest_max_step(const std::vector<std::shared_ptr<const P>>& parts) {
  double h = 0.0;
  for (const auto& p : parts) {
    const double hp = p->max_step();
    if (hp > 0.0 && (h == 0.0 || hp < h)) h = hp;
  }
  return h;
}
}  // namespace

RoadSum::RoadSum(std::vector<std::shared_ptr<const RoadInput>> parts) : parts_(std::move(parts)) {}

void RoadSum::evaluate(double t, PerSide& x, PerSide& xd) const {
  x = {0.0, 0.0};
  xd = {0.0, 0.0};
  for (const auto& p : parts_) {
    PerSide xi, xdi;
    p->evaluate(t, xi, xdi);
    for (int s = 0; s < 2; ++s) {
      x[s] += xi[s];
      xd[s] += xdi[s];
    }
  }
}

void RoadSum::kinks(std::vector<double>& out) const {
  for (const auto& p : parts_) p->kinks(out);
}

double RoadSum::max_step() const { return smallest_max_step(parts_); }

AccelerationSum::AccelerationSum(std::vector<std::shared_ptr<const AccelerationInput>> parts)
    : parts_(std::move(parts)) {}

double AccelerationSum::evaluate(double t) const {
  double a = 0.0;
  for (const auto& p : parts_) a += p->evaluate(t);
  return a;
}

void AccelerationSum::kinks(std::vector<double>& out) const {
  for (const auto& p : parts_) p->kinks(out);
}

double AccelerationSum::max_step() const { return smallest_max_step(parts_); }

Excitation Excitation::along(std::shared_ptr<const RoadInput> road, std::shared_ptr<const AccelerationInput> lateral,
                              std::shared_ptr<const AccelerationInput> longitudinal,
                              std::shared_ptr<const RoadInput> rear_road, const std::vector<double>& axle_delays) {
  if (axle_delays.size() > static_cast<size_t>(kMaxAxles))
    detail::throw_invalid("axle_delays", static_cast<double>(axle_delays.size()),
                          "one per axle, at most " + std::to_string(kMaxAxles));
  Excitation ex;
  ex.lateral = std::move(lateral);
  ex.longitudinal = std::move(longitudinal);
  const double second = axle_delays.size() > 1 ? axle_delays[1] : 0.0;
  for (int a = 0; a < kMaxAxles; ++a) {
    // an axle past the delays given (the vehicle has fewer axles than kMaxAxles) repeats the
    // last one, so that its unused road is a valid copy rather than a failed check
    const double d = axle_delays.empty() ? 0.0 : axle_delays[std::min(a, static_cast<int>(axle_delays.size()) - 1)];
    if (!(d >= 0.0) || !std::isfinite(d)) detail::throw_invalid("axle_delays[" + std::to_string(a) + "]", d, ">= 0 s");
    if (a > 0 && rear_road) {
      ex.roads[a] = rear_road;
      ex.delays[a] = d - second;
      if (!(ex.delays[a] >= 0.0))
        detail::throw_invalid("axle_delays[" + std::to_string(a) + "]", d, ">= axle_delays[1] (axles front to rear)");
    } else {
      ex.roads[a] = road;
      ex.delays[a] = d;
    }
  }
  return ex;
}

void Excitation::axle_road(int axle, double t, PerSide& x, PerSide& xd) const {
  x = {0.0, 0.0};
  xd = {0.0, 0.0};
  if (roads[axle]) roads[axle]->evaluate(t - delays[axle], x, xd);
}

std::vector<double> Excitation::kinks() const {
  std::vector<double> k, part;
  for (int a = 0; a < kMaxAxles; ++a) {
    if (!roads[a]) continue;
    part.clear();
    roads[a]->kinks(part);
    for (double x : part) k.push_back(x + delays[a]);
  }
  if (lateral) lateral->kinks(k);
  if (longitudinal) longitudinal->kinks(k);
  std::sort(k.begin(), k.end());
  k.erase(std::unique(k.begin(), k.end()), k.end());
  return k;
}

double Excitation::max_step() const {
  double h = 0.0;
  const auto take = [&h](double x) {
    if (x > 0.0 && (h == 0.0 || x < h)) h = x;
  };
  for (const auto& r : roads)
    if (r) take(r->max_step());
  if (lateral) take(lateral->max_step());
  if (longitudinal) take(longitudinal->max_step());
  return h;
}

void Excitation::check(int num_axles) const {
  for (int a = 0; a < kMaxAxles; ++a)
    if (!(delays[a] >= 0.0) || !std::isfinite(delays[a]))
      detail::throw_invalid("delays[" + std::to_string(a) + "]", delays[a], ">= 0 s (distance behind the first axle / speed)");
  if (num_axles < 2 && longitudinal)
    throw std::invalid_argument("longitudinal: the one-axle (roll-plane) vehicle has no pitch for a_x to act on");
}

}  // namespace hydrolink
