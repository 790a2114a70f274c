// Monotone piecewise-cubic Hermite interpolation (Fritsch-Carlson PCHIP) of samples y(t):
// C^1 and without overshoot between samples, so a force or a road built on it has a
// continuous rate (and a continuous Jacobian). Used by the sampled inputs (inputs/sampled.hpp)
// and the measured damper table (dampers/table_damper.hpp).
#pragma once

#include <string>
#include <vector>

namespace hydrolink {

class Pchip {
 public:
  // Outside the samples: kHold keeps the first/last value (rate 0; a recorded input ends);
  // kLinear continues with the end slopes, which are then the end secants (> 0 for strictly
  // increasing samples, so a monotone curve stays strictly monotone and invertible).
  enum class Ends { kHold, kLinear };
  // t_name, y_name: the parameters, for error messages. t strictly increasing, finite;
  // y finite, as many as t.
  Pchip(std::vector<double> t, std::vector<double> y, const std::string& t_name, const std::string& y_name,
        Ends ends = Ends::kHold);
  void evaluate(double t, double& y, double& yd) const;  // O(log n), allocation-free
  double front() const { return t_.front(); }
  double back() const { return t_.back(); }
  double min_spacing() const { return min_dt_; }
  const std::vector<double>& knots() const { return t_; }
  const std::vector<double>& values() const { return y_; }

 private:
  std::vector<double> t_, y_, m_;
  double min_dt_;
  Ends ends_;
};

}  // namespace hydrolink
