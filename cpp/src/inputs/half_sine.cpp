#include "hydrolink/inputs/half_sine.hpp"

#include <cmath>

namespace hydrolink {

HalfSineRoad::HalfSineRoad(double height, double duration, double start, PerSide gain)
    : height_(height), duration_(duration), start_(start), gain_(gain) {
  detail::require_finite("height", height);
  detail::require_positive("duration", duration);
  detail::require_nonnegative("start", start);
  for (int s = 0; s < 2; ++s) detail::require_finite("wheel gain", gain[s]);
}

void HalfSineRoad::evaluate(double t, PerSide& x, PerSide& xd) const {
  double v = 0.0, vd = 0.0;
  const double tau = t - start_;
  if (tau >= 0.0 && tau <= duration_) {
    const double w = M_PI / duration_;
    v = height_ * std::sin(w * tau);
    vd = height_ * w * std::cos(w * tau);
  }
  for (int s = 0; s < 2; ++s) {
    x[s] = gain_[s] * v;
    xd[s] = gain_[s] * vd;
  }
}

void HalfSineRoad::kinks(std::vector<double>& out) const {
  out.push_back(start_);
  out.push_back(start_ + duration_);
}

}  // namespace hydrolink
