// Rounded step a(t) = A [1 - (1 + g tau) e^(-g tau)], tau = t - t0 >= 0 (0 before): C^1 at
// t0, 1 - 5e^-4 of the way (99.9 %) at g tau = 9.2. The steady-turn lateral acceleration
// (Fig 4.1) and the rounded step displacement under a tyre (Fig 4.5); both figures are
// lost, so the rate g is a parameter (reading notes, "What the figures showed").
#pragma once

#include "hydrolink/inputs/excitation.hpp"

namespace hydrolink {

// Shape of the rounded step and its rate at tau = t - start.
void rounded_step_shape(double rate, double tau, double& value, double& slope);

class RoundedStepRoad final : public RoadInput {
 public:
  RoundedStepRoad(double height, double rate, double start, PerSide gain);
  void evaluate(double t, PerSide& x, PerSide& xd) const override;
  void kinks(std::vector<double>& out) const override { out.push_back(start_); }

 private:
  double height_, rate_, start_;
  PerSide gain_;
};

class RoundedStepLateral final : public AccelerationInput {
 public:
  RoundedStepLateral(double amplitude, double rate, double start);
  double evaluate(double t) const override;
  void kinks(std::vector<double>& out) const override { out.push_back(start_); }

 private:
  double amplitude_, rate_, start_;
};

}  // namespace hydrolink
