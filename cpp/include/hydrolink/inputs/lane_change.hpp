// Lane change lateral acceleration (Fig 4.2, lost): modelled as whole or half sine cycles
// a(t) = A sin(2 pi f (t - t0)) for t0 <= t <= t0 + cycles / f, 0 otherwise. The thesis
// states a peak of about 0.3 g at about 0.3 Hz (110 km/h); a measured record can be given
// instead as a SampledLateral.
#pragma once

#include "hydrolink/inputs/excitation.hpp"

namespace hydrolink {

class LaneChangeLateral final : public AccelerationInput {
 public:
  LaneChangeLateral(double amplitude, double frequency, double cycles, double start);
  double evaluate(double t) const override;
  void kinks(std::vector<double>& out) const override;
  double max_step() const override { return 0.05 / frequency_; }

 private:
  double amplitude_, frequency_, cycles_, start_;
};

}  // namespace hydrolink
