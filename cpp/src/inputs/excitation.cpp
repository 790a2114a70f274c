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

void Excitation::axle_road(int axle, double t, PerSide& x, PerSide& xd) const {
  x = {0.0, 0.0};
  xd = {0.0, 0.0};
  if (axle == 0 || rear_road == nullptr) {
    if (road) road->evaluate(axle == 0 ? t : t - rear_delay, x, xd);  // the rear wheels follow the front ones
  } else {
    rear_road->evaluate(t, x, xd);
  }
}

std::vector<double> Excitation::kinks() const {
  std::vector<double> k, front;
  if (road) road->kinks(front);
  k = front;
  if (rear_road) rear_road->kinks(k);
  else if (rear_delay > 0.0)
    for (double x : front) k.push_back(x + rear_delay);
  if (lateral) lateral->kinks(k);
  if (longitudinal) longitudinal->kinks(k);
  std::sort(k.begin(), k.end());
  k.erase(std::unique(k.begin(), k.end()), k.end());
  return k;
}

double Excitation::max_step() const {
  double h = 0.0;
  for (double x : {road ? road->max_step() : 0.0, rear_road ? rear_road->max_step() : 0.0,
                   lateral ? lateral->max_step() : 0.0, longitudinal ? longitudinal->max_step() : 0.0})
    if (x > 0.0 && (h == 0.0 || x < h)) h = x;
  return h;
}

void Excitation::check(int num_axles) const {
  if (!(rear_delay >= 0.0) || !std::isfinite(rear_delay))
    detail::throw_invalid("rear_delay", rear_delay, ">= 0 s (wheelbase / speed)");
  if (num_axles < 2 && rear_road)
    throw std::invalid_argument("rear_road: the one-axle (roll-plane) vehicle has no rear axle");
  if (num_axles < 2 && longitudinal)
    throw std::invalid_argument("longitudinal: the one-axle (roll-plane) vehicle has no pitch for a_x to act on");
}

}  // namespace hydrolink
