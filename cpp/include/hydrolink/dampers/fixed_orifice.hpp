// Fixed-area turbulent orifice (eqs 2.11, 2.37, 2.44).
#pragma once

#include <cmath>
#include <string>

#include "hydrolink/dampers/damper.hpp"

namespace hydrolink {

class FixedOrifice final : public Damper {
 public:
  // Throws std::invalid_argument naming `field` unless area > 0 and finite.
  explicit FixedOrifice(double area, const std::string& field = "orifice_area") : area_(area) {
    detail::require_positive(field, area);
  }
  double area() const { return area_; }

  // g = rho / (2 C_d^2 a^2) [Pa s^2/m^6] of eq (2.44): constant for a fluid, so a network
  // computes it once (incompressible_network.cpp) and calls law() in its right-hand side.
  double coefficient(const FluidParams& fluid) const {
    return fluid.density / (2.0 * fluid.discharge_coefficient * fluid.discharge_coefficient * area_ * area_);
  }
  // eq (2.44): p_23 = g Q_23 |Q_23| = (rho/2) (Q_23 / (C_d a))^2 sgn(Q_23), slope 2 g |Q_23|.
  // C^1 in Q: slope 0 at Q = 0.
  static void law(double g, double flow, double& drop, double& slope) {
    drop = g * flow * std::fabs(flow);
    slope = 2.0 * g * std::fabs(flow);
  }
  DamperState evaluate(double flow, const FluidParams& fluid) const override {
    DamperState d{0.0, 0.0, 1, area_};
    law(coefficient(fluid), flow, d.pressure_drop, d.slope);
    return d;
  }
  double area_at(double, double* slope) const override {
    if (slope) *slope = 0.0;
    return area_;
  }

 private:
  double area_;  // m^2
};

}  // namespace hydrolink
