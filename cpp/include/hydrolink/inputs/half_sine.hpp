// Half-sine displacement bump at the tyre-terrain interface (Fig 4.4):
// x(t) = h sin(pi (t - t0) / d) for t0 <= t <= t0 + d, else 0, scaled per tyre
// ("both" = (1, 1), "left" = (1, 0), "right" = (0, 1), "out-of-phase" = (1, -1)).
#pragma once

#include "hydrolink/inputs/excitation.hpp"

namespace hydrolink {

class HalfSineRoad final : public RoadInput {
 public:
  // Throws std::invalid_argument for a non-finite height, duration <= 0 or start < 0.
  HalfSineRoad(double height, double duration, double start, PerSide gain);
  void evaluate(double t, PerSide& x, PerSide& xd) const override;
  void kinks(std::vector<double>& out) const override;
  double max_step() const override { return duration_ / 8.0; }

 private:
  double height_, duration_, start_;
  PerSide gain_;
};

}  // namespace hydrolink
