#include "hydrolink/dampers/multistage_damper.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "hydrolink/core/safeguarded_newton.hpp"

namespace hydrolink {

void MultiStageParams::validate(const char* where) const {
  const std::string w = std::string(where) + ".";
  detail::require_positive(w + "stage1_area", stage1_area);
  detail::require_positive(w + "open_area", open_area);
  if (!(open_area > stage1_area))
    detail::throw_invalid(w + "open_area", open_area, "> stage1_area = " + std::to_string(stage1_area));
  detail::require_positive(w + "crack_pressure", crack_pressure);
  detail::require_positive(w + "open_pressure", open_pressure);
  if (!(open_pressure > crack_pressure))
    detail::throw_invalid(w + "open_pressure", open_pressure, "> crack_pressure = " + std::to_string(crack_pressure));
  detail::require_nonnegative(w + "rebound_crack_pressure", rebound_crack_pressure);
  detail::require_nonnegative(w + "rebound_open_pressure", rebound_open_pressure);
  const double rc = rebound_crack_pressure > 0 ? rebound_crack_pressure : crack_pressure;
  const double ro = rebound_open_pressure > 0 ? rebound_open_pressure : open_pressure;
  if (!(ro > rc)) detail::throw_invalid(w + "rebound_open_pressure", ro, "> rebound crack pressure = " + std::to_string(rc));
  detail::require_positive(w + "tuning", tuning);
  detail::require_nonnegative(w + "smoothing", smoothing);
}

MultiStageDamper::MultiStageDamper(const MultiStageParams& p, const std::string& where) : p_(p) {
  p_.validate(where.c_str());
  c01_ = p_.tuning * p_.crack_pressure;  // eq (5.6)
  c02_ = p_.tuning * p_.open_pressure;
  r01_ = p_.tuning * (p_.rebound_crack_pressure > 0 ? p_.rebound_crack_pressure : p_.crack_pressure);
  r02_ = p_.tuning * (p_.rebound_open_pressure > 0 ? p_.rebound_open_pressure : p_.open_pressure);
}

namespace {
// ln(1 + e^x) without overflow, and its derivative (the logistic function).
double softplus(double x) { return x > 30.0 ? x : (x < -30.0 ? std::exp(x) : std::log1p(std::exp(x))); }
double logistic(double x) { return x > 30.0 ? 1.0 : (x < -30.0 ? std::exp(x) : 1.0 / (1.0 + std::exp(-x))); }
}  // namespace

double MultiStageDamper::area(double p, bool compression, double* slope) const {
  const double lo = p01(compression), hi = p02(compression);
  const double a1 = p_.stage1_area, a2 = p_.open_area, k = (a2 - a1) / (hi - lo);  // Fig 5.5
  if (p_.smoothing > 0.0) {
    // ramp(p) = w [softplus((p - lo)/w) - softplus((p - hi)/w)]: the linear ramp with its
    // corners rounded over about w; monotone, C-infinity, exact far from the corners.
    const double w = p_.smoothing;
    const double ramp = w * (softplus((p - lo) / w) - softplus((p - hi) / w));
    if (slope) *slope = k * (logistic((p - lo) / w) - logistic((p - hi) / w));
    return a1 + k * ramp;
  }
  if (p <= lo) {
    if (slope) *slope = 0.0;
    return a1;
  }
  if (p >= hi) {
    if (slope) *slope = 0.0;
    return a2;
  }
  if (slope) *slope = k;
  return a1 + k * (p - lo);
}

double MultiStageDamper::area_at(double pressure_drop, double* slope) const {
  const bool compression = pressure_drop >= 0.0;
  double s = 0.0;
  const double a = area(std::fabs(pressure_drop), compression, &s);
  if (slope) *slope = compression ? s : -s;  // d a / d drop = a'(|drop|) sgn(drop)
  return a;
}

int MultiStageDamper::stage_at(double pressure_drop) const {
  const bool compression = pressure_drop >= 0.0;
  const double p = std::fabs(pressure_drop);
  return p <= p01(compression) ? 1 : (p < p02(compression) ? 2 : 3);
}

DamperState MultiStageDamper::evaluate(double flow, const FluidParams& fluid) const {
  const bool compression = flow >= 0.0;
  const double cd = fluid.discharge_coefficient;
  const double r = fluid.density * flow * flow / (2.0 * cd * cd);  // p a(p)^2 = r
  const double dr = fluid.density * std::fabs(flow) / (cd * cd);    // dr/d|Q|
  const double a1 = p_.stage1_area, a2 = p_.open_area;
  const double lo = p01(compression), hi = p02(compression);
  double p;
  if (p_.smoothing == 0.0 && r <= lo * a1 * a1) {
    p = r / (a1 * a1);  // stage I: the fixed orifice alone
  } else if (p_.smoothing == 0.0 && r >= hi * a2 * a2) {
    p = r / (a2 * a2);  // stage III: fully open
  } else {
    // a1 <= a(p) <= a2 brackets the root in [r / a2^2, r / a1^2] (in stage II of the sharp
    // valve also in [p_01, p_02]). Safeguarded Newton (safeguarded_newton.hpp): near the
    // valve's corners plain Newton ping-pongs between the stage I and stage III slopes.
    double x0 = r / (a2 * a2), x1 = r / (a1 * a1);
    if (p_.smoothing == 0.0) {
      x0 = std::max(x0, lo);
      x1 = std::min(x1, hi);
    }
    auto g_and_dg = [&](double x, double& g, double& dg) {
      double da;
      const double a = area(x, compression, &da);
      g = x * a * a - r;
      dg = a * a + 2.0 * x * a * da;
    };
    p = safeguarded_newton(g_and_dg, x0, x1, 0.5 * (x0 + x1), 200);  // p >= 0: |p| = p in its stop test
  }
  double da;
  const double a = area(p, compression, &da);
  // d p / d|Q| from d(p a^2) = dr: (a^2 + 2 p a a') dp = dr.
  const double slope = dr / (a * a + 2.0 * p * a * da);
  const int stage = p <= lo ? 1 : (p < hi ? 2 : 3);
  return DamperState{compression ? p : -p, slope, stage, a};
}

}  // namespace hydrolink
