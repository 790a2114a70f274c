// Inputs to the vehicle model, evaluated in C++ inside the right-hand side: road
// displacements under an axle's two tyres (x_tl, x_tr and their rates, eqs 2.3-2.4) and
// body accelerations: lateral a_y makes the roll moment (eqs 4.1-4.3), longitudinal a_x the
// pitch moment. Each input names its kinks (times where it or its slope jumps) so the
// integrator stops and restarts there.
#pragma once

#include <array>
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

// An acceleration of the body [m/s^2] over time; which one (lateral, longitudinal) is the
// channel of the Excitation it is given to.
class AccelerationInput {
 public:
  virtual ~AccelerationInput() = default;
  virtual double evaluate(double t) const = 0;  // m/s^2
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

// Several acceleration inputs at once: they add.
class AccelerationSum final : public AccelerationInput {
 public:
  explicit AccelerationSum(std::vector<std::shared_ptr<const AccelerationInput>> parts);
  double evaluate(double t) const override;
  void kinks(std::vector<double>& out) const override;
  double max_step() const override;

 private:
  std::vector<std::shared_ptr<const AccelerationInput>> parts_;
};

// What one run is driven by; every part may be empty (no input). Each axle has its own
// road and delay: axle a's tyres see roads[a] at t - delays[a] (the first axle's road
// delayed by the axle's distance behind it over the speed, or the axle's own, as the FMU's
// per-wheel inputs are).
struct Excitation {
  std::array<std::shared_ptr<const RoadInput>, kMaxAxles> roads{};
  std::array<double, kMaxAxles> delays{};  // s, >= 0
  std::shared_ptr<const AccelerationInput> lateral;       // a_y, positive to the right
  std::shared_ptr<const AccelerationInput> longitudinal;  // a_x, < 0 braking (needs a pitch: 2 axles or more)
  // The usual build: `road` under the first axle; under each axle a >= 1 `rear_road` if given
  // (delayed by delays[a] - delays[1] behind the second axle), else `road` delayed by delays[a].
  static Excitation along(std::shared_ptr<const RoadInput> road, std::shared_ptr<const AccelerationInput> lateral,
                          std::shared_ptr<const AccelerationInput> longitudinal = nullptr,
                          std::shared_ptr<const RoadInput> rear_road = nullptr,
                          const std::vector<double>& axle_delays = {});
  // Road displacement and rate under axle `axle`'s tyres (left, right). Allocation-free.
  void axle_road(int axle, double t, PerSide& x, PerSide& xd) const;
  // Sorted, unique kink times of every part (each road's shifted by its delay).
  std::vector<double> kinks() const;
  // The smallest step limit of the parts (0 = none).
  double max_step() const;
  // std::invalid_argument if the parts do not fit a vehicle of num_axles axles.
  void check(int num_axles) const;
};

}  // namespace hydrolink
