// Harmonic road input x = A sin(2 pi f (t - t0)) for t >= t0 (0 before), per-tyre gains:
// "both" in phase (bounce transmissibility), "out-of-phase" (roll), Sec. 4.2.2.
#pragma once

#include "hydrolink/inputs/excitation.hpp"

namespace hydrolink {

class HarmonicRoad final : public RoadInput {
 public:
  HarmonicRoad(double amplitude, double frequency, double start, PerSide gain);
  void evaluate(double t, PerSide& x, PerSide& xd) const override;
  void kinks(std::vector<double>& out) const override { out.push_back(start_); }
  double max_step() const override { return 0.05 / frequency_; }  // resolve every cycle

 private:
  double amplitude_, frequency_, start_;
  PerSide gain_;
};

}  // namespace hydrolink
