// Inputs given as samples (measured road profiles, recorded lateral acceleration).
// Interpolated by monotone piecewise-cubic Hermite (Fritsch-Carlson PCHIP): C^1, so the
// tyre damping force c_t xd_t stays continuous, and no overshoot between samples.
// Outside the record the first/last value is held (rate 0).
#pragma once

#include <string>
#include <vector>

#include "hydrolink/inputs/excitation.hpp"

namespace hydrolink {

class Pchip {
 public:
  // t_name, y_name: the parameters, for error messages. t strictly increasing, finite;
  // y finite, as many as t.
  Pchip(std::vector<double> t, std::vector<double> y, const std::string& t_name, const std::string& y_name);
  void evaluate(double t, double& y, double& yd) const;  // O(log n), allocation-free
  double front() const { return t_.front(); }
  double back() const { return t_.back(); }
  double min_spacing() const { return min_dt_; }

 private:
  std::vector<double> t_, y_, m_;
  double min_dt_;
};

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
