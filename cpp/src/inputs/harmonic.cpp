#include "hydrolink/inputs/harmonic.hpp"

#include <cmath>

namespace hydrolink {

HarmonicRoad::HarmonicRoad(double amplitude, double frequency, double start, PerSide gain)
    : amplitude_(amplitude), frequency_(frequency), start_(start), gain_(gain) {
  detail::require_finite("amplitude", amplitude);
  detail::require_positive("frequency", frequency);
  if (frequency > 1e4) detail::throw_invalid("frequency", frequency, "<= 1e4 Hz");
  detail::require_nonnegative("start", start);
  // The road's rate amplitude * 2 pi f must be a number too, or the tyre force is inf with
  // a finite displacement (found by the sanitizer run's fuzz: amplitude 1.8e308 m at 1 Hz).
  const double rate = std::fabs(amplitude) * 2.0 * M_PI * frequency;
  if (!std::isfinite(rate))
    detail::throw_invalid("amplitude", amplitude,
                          "|amplitude| 2 pi frequency finite (its rate overflows at frequency = " +
                              std::to_string(frequency) + " Hz)");
}

void HarmonicRoad::evaluate(double t, PerSide& x, PerSide& xd) const {
  double v = 0.0, d = 0.0;
  if (t >= start_) {
    const double w = 2.0 * M_PI * frequency_;
    v = amplitude_ * std::sin(w * (t - start_));
    d = amplitude_ * w * std::cos(w * (t - start_));
  }
  for (int s = 0; s < 2; ++s) {
    x[s] = gain_[s] * v;
    xd[s] = gain_[s] * d;
  }
}

}  // namespace hydrolink
