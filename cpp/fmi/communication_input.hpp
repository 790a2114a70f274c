// The inputs an importer sets, as the core's RoadInput / AccelerationInput over one
// communication step [t0, t0 + h] (co-simulation) or at one instant (model exchange).
// Road: the elevation x and rate xd under each tyre at t0. With their input derivatives
// (FMI 2.0 fmi2SetRealInputDerivatives, first order: the slopes of the master's linear
// interpolation), the step's end values x1 = x0 + dx h, xd1 = xd0 + dxd h are known and the
// road is the cubic Hermite through (x0, xd0) and (x1, xd1): C^1, and its rate is the
// derivative of its elevation, as the tyre damping force needs. Without derivatives both
// are held at their t0 values. Accelerations: a0 + da (t - t0) (held when da = 0).
#pragma once

#include "hydrolink/inputs/excitation.hpp"

namespace hydrolink::fmi {

struct RoadSample {
  PerSide x{{0.0, 0.0}}, xd{{0.0, 0.0}};    // m, m/s at t0
  PerSide dx{{0.0, 0.0}}, dxd{{0.0, 0.0}};  // their input derivatives (m/s, m/s^2)
  bool interpolate{false};                  // the master gave derivatives for this step
};

class CommunicationRoad final : public RoadInput {
 public:
  CommunicationRoad(const RoadSample& sample, double t0, double h) : s_(sample), t0_(t0), h_(h) {}
  void evaluate(double t, PerSide& x, PerSide& xd) const override {
    if (!s_.interpolate || h_ <= 0.0) {
      x = s_.x;
      xd = s_.xd;
      return;
    }
    const double u = (t - t0_) / h_, u2 = u * u, u3 = u2 * u;
    for (int i = 0; i < 2; ++i) {
      const double x0 = s_.x[i], r0 = s_.xd[i], x1 = x0 + s_.dx[i] * h_, r1 = s_.xd[i] + s_.dxd[i] * h_;
      x[i] = (2 * u3 - 3 * u2 + 1) * x0 + (u3 - 2 * u2 + u) * h_ * r0 + (-2 * u3 + 3 * u2) * x1 + (u3 - u2) * h_ * r1;
      xd[i] = (6 * u2 - 6 * u) / h_ * x0 + (3 * u2 - 4 * u + 1) * r0 + (6 * u - 6 * u2) / h_ * x1 + (3 * u2 - 2 * u) * r1;
    }
  }

 private:
  RoadSample s_;
  double t0_, h_;
};

class CommunicationAcceleration final : public AccelerationInput {
 public:
  CommunicationAcceleration(double a0, double da, double t0) : a0_(a0), da_(da), t0_(t0) {}
  double evaluate(double t) const override { return a0_ + da_ * (t - t0_); }

 private:
  double a0_, da_, t0_;
};

}  // namespace hydrolink::fmi
