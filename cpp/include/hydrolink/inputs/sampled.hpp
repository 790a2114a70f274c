// Inputs given as samples (measured road profiles, recorded lateral acceleration).
// Interpolated by monotone piecewise-cubic Hermite (core/pchip.hpp): C^1, so the tyre
// damping force c_t xd_t stays continuous, and no overshoot between samples. Outside the
// record the first/last value is held (rate 0).
#pragma once

#include <string>
#include <vector>

#include "hydrolink/core/pchip.hpp"
#include "hydrolink/inputs/excitation.hpp"

namespace hydrolink {

class SampledRoad final : public RoadInput {
 public:
  SampledRoad(const std::vector<double>& t, const std::vector<double>& left, const std::vector<double>& right);
  void evaluate(double t, PerSide& x, PerSide& xd) const override;
  void kinks(std::vector<double>& out) const override;
  double max_step() const override { return left_.min_spacing(); }

 private:
  Pchip left_, right_;
};

class SampledLateral final : public AccelerationInput {
 public:
  SampledLateral(const std::vector<double>& t, const std::vector<double>& ay);
  double evaluate(double t) const override;
  void kinks(std::vector<double>& out) const override;
  double max_step() const override { return ay_.min_spacing(); }

 private:
  Pchip ay_;
};

}  // namespace hydrolink
