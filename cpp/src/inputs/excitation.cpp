#include "hydrolink/inputs/excitation.hpp"

#include <algorithm>
#include <cmath>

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

LateralSum::LateralSum(std::vector<std::shared_ptr<const LateralInput>> parts) : parts_(std::move(parts)) {}

double LateralSum::evaluate(double t) const {
  double a = 0.0;
  for (const auto& p : parts_) a += p->evaluate(t);
  return a;
}

void LateralSum::kinks(std::vector<double>& out) const {
  for (const auto& p : parts_) p->kinks(out);
}

double LateralSum::max_step() const { return smallest_max_step(parts_); }

std::vector<double> Excitation::kinks() const {
  std::vector<double> k;
  if (road) road->kinks(k);
  if (lateral) lateral->kinks(k);
  std::sort(k.begin(), k.end());
  k.erase(std::unique(k.begin(), k.end()), k.end());
  return k;
}

double Excitation::max_step() const {
  const double a = road ? road->max_step() : 0.0;
  const double b = lateral ? lateral->max_step() : 0.0;
  if (a > 0.0 && b > 0.0) return std::min(a, b);
  return a > 0.0 ? a : b;
}

}  // namespace hydrolink
