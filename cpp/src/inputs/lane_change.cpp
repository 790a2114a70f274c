#include "hydrolink/inputs/lane_change.hpp"

#include <cmath>

namespace hydrolink {

LaneChangeLateral::LaneChangeLateral(double amplitude, double frequency, double cycles, double start)
    : amplitude_(amplitude), frequency_(frequency), cycles_(cycles), start_(start) {
  detail::require_finite("amplitude", amplitude);
  detail::require_positive("frequency", frequency);
  detail::require_positive("cycles", cycles);
  if (cycles > 1e4) detail::throw_invalid("cycles", cycles, "<= 1e4");
  detail::require_nonnegative("start", start);
}

double LaneChangeLateral::evaluate(double t) const {
  const double tau = t - start_;
  if (tau < 0.0 || tau > cycles_ / frequency_) return 0.0;
  return amplitude_ * std::sin(2.0 * M_PI * frequency_ * tau);
}

void LaneChangeLateral::kinks(std::vector<double>& out) const {
  out.push_back(start_);
  out.push_back(start_ + cycles_ / frequency_);
}

}  // namespace hydrolink
