#include "hydrolink/inputs/rounded_step.hpp"

#include <cmath>

namespace hydrolink {

void rounded_step_shape(double rate, double tau, double& value, double& slope) {
  if (tau <= 0.0) {
    value = slope = 0.0;
    return;
  }
  const double rt = rate * tau;
  if (rt > 745.0) {  // exp(-rt) underflows to 0: the step is complete (and inf * 0 would be NaN)
    value = 1.0;
    slope = 0.0;
    return;
  }
  const double e = std::exp(-rt);
  value = 1.0 - (1.0 + rt) * e;
  slope = rate * rt * e;  // rate^2 tau e^{-rate tau}, without forming rate^2 (overflows first)
}

RoundedStepRoad::RoundedStepRoad(double height, double rate, double start, PerSide gain)
    : height_(height), rate_(rate), start_(start), gain_(gain) {
  detail::require_finite("height", height);
  detail::require_positive("rate", rate);
  detail::require_nonnegative("start", start);
}

void RoundedStepRoad::evaluate(double t, PerSide& x, PerSide& xd) const {
  double v, d;
  rounded_step_shape(rate_, t - start_, v, d);
  for (int s = 0; s < 2; ++s) {
    x[s] = gain_[s] * height_ * v;
    xd[s] = gain_[s] * height_ * d;
  }
}

RoundedStepLateral::RoundedStepLateral(double amplitude, double rate, double start)
    : amplitude_(amplitude), rate_(rate), start_(start) {
  detail::require_finite("amplitude", amplitude);
  detail::require_positive("rate", rate);
  detail::require_nonnegative("start", start);
}

double RoundedStepLateral::evaluate(double t) const {
  double v, d;
  rounded_step_shape(rate_, t - start_, v, d);
  return amplitude_ * v;
}

}  // namespace hydrolink
