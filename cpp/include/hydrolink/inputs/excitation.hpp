// Inputs to the roll-plane model, evaluated in C++ inside the right-hand side: road
// displacements under the two tyres (x_tl, x_tr and their rates, eqs 2.3-2.4) and the
// lateral acceleration a_y that makes the roll moment (eqs 4.1-4.3). Each input names its
// kinks (times where it or its slope jumps) so the integrator stops and restarts there.
#pragma once

#include <memory>
#include <vector>

#include "hydrolink/core/params.hpp"

namespace hydrolink {

class RoadInput {
 public:
  virtual ~RoadInput() = default;
  // x: displacement [m] (upwards), xd: its rate [m/s], per tyre. Allocation-free.
  virtual void evaluate(double t, PerSide& x, PerSide& xd) const = 0;
  virtual void kinks(std::vector<double>& out) const { (void)out; }
  // Largest step the integrator may take without missing a feature (0 = no limit).
  virtual double max_step() const { return 0.0; }
};

class LateralInput {
 public:
  virtual ~LateralInput() = default;
  virtual double evaluate(double t) const = 0;  // a_y [m/s^2]
  virtual void kinks(std::vector<double>& out) const { (void)out; }
  virtual double max_step() const { return 0.0; }
};

// Several road inputs at once: displacements add.
class RoadSum final : public RoadInput {
 public:
  explicit RoadSum(std::vector<std::shared_ptr<const RoadInput>> parts);
  void evaluate(double t, PerSide& x, PerSide& xd) const override;
  void kinks(std::vector<double>& out) const override;
  double max_step() const override;
  const std::vector<std::shared_ptr<const RoadInput>>& parts() const { return parts_; }

 private:
  std::vector<std::shared_ptr<const RoadInput>> parts_;
};

class LateralSum final : public LateralInput {
 public:
  explicit LateralSum(std::vector<std::shared_ptr<const LateralInput>> parts);
  double evaluate(double t) const override;
  void kinks(std::vector<double>& out) const override;
  double max_step() const override;

 private:
  std::vector<std::shared_ptr<const LateralInput>> parts_;
};

// What one run is driven by; either part may be empty (no input).
struct Excitation {
  std::shared_ptr<const RoadInput> road;
  std::shared_ptr<const LateralInput> lateral;
  // Sorted, unique kink times of both parts.
  std::vector<double> kinks() const;
  double max_step() const;
};

}  // namespace hydrolink
