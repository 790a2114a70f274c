#include "hydrolink/dampers/table_damper.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "hydrolink/core/safeguarded_newton.hpp"

namespace hydrolink {

void TableDamperParams::validate(const std::string& where) const {
  const std::string wv = where + ".velocity", wf = where + ".force";
  if (velocity.size() < 2) detail::throw_invalid(wv + " (number of samples)", static_cast<double>(velocity.size()), ">= 2");
  if (force.size() != velocity.size())
    detail::throw_invalid(wf + " (number of samples)", static_cast<double>(force.size()),
                          "as many as " + wv + " (" + std::to_string(velocity.size()) + ")");
  const size_t n = velocity.size();
  for (size_t i = 0; i < n; ++i) {
    const std::string iv = wv + "[" + std::to_string(i) + "]", jf = wf + "[" + std::to_string(i) + "]";
    detail::require_finite(iv, velocity[i]);
    detail::require_finite(jf, force[i]);
    if (i == 0) continue;
    std::ostringstream rv, rf;
    rv.precision(12);
    rf.precision(12);
    rv << "> " << wv << "[" << i - 1 << "] = " << velocity[i - 1] << " (strictly increasing)";
    rf << "> " << wf << "[" << i - 1 << "] = " << force[i - 1]
       << " (strictly increasing: the compressible model inverts F(v))";
    if (!(velocity[i] > velocity[i - 1])) detail::throw_invalid(iv, velocity[i], rv.str());
    if (!(force[i] > force[i - 1])) detail::throw_invalid(jf, force[i], rf.str());
  }
  if (!(velocity.front() < 0.0))
    detail::throw_invalid(wv + "[0]", velocity.front(), "< 0 (the table must reach compression, v < 0)");
  if (!(velocity.back() > 0.0))
    detail::throw_invalid(wv + "[" + std::to_string(n - 1) + "]", velocity.back(),
                          "> 0 (the table must reach rebound, v > 0)");
}

namespace {
const TableDamperParams& validated(const TableDamperParams& p, double head_area, const std::string& where) {
  p.validate(where);
  detail::require_positive(where + ".head_area", head_area);
  return p;
}
}  // namespace

TableDamper::TableDamper(const TableDamperParams& p, double head_area, const std::string& where)
    : p_(validated(p, head_area, where)),
      area_(head_area),
      curve_(p.velocity, p.force, where + ".velocity", where + ".force", Pchip::Ends::kLinear) {
  double d;
  curve_.evaluate(0.0, f0_, d);
}

double TableDamper::force(double velocity, double* slope) const {
  double f, d;
  curve_.evaluate(velocity, f, d);
  if (slope) *slope = d;
  return f - f0_;
}

double TableDamper::velocity_at(double g, double* slope) const {
  const std::vector<double>& v = curve_.knots();
  const std::vector<double>& y = curve_.values();
  const double target = g + f0_;  // F(v) = target
  double x;
  if (target <= y.front() || target >= y.back()) {
    // Linear beyond the table: F = y_end + m_end (v - v_end).
    const bool lo = target <= y.front();
    double f, m;
    curve_.evaluate(lo ? v.front() - 1.0 : v.back() + 1.0, f, m);
    x = (lo ? v.front() : v.back()) + (target - (lo ? y.front() : y.back())) / m;
  } else {
    // Samples are strictly increasing in F too: bracket, then safeguarded Newton (rtsafe)
    // on the monotone cubic of that interval.
    const size_t i = static_cast<size_t>(std::upper_bound(y.begin(), y.end(), target) - y.begin()) - 1;
    double x0 = v[i], x1 = v[i + 1];
    x = x0 + (x1 - x0) * (target - y[i]) / (y[i + 1] - y[i]);
    x = safeguarded_newton(
        [&](double at, double& f, double& df) {
          curve_.evaluate(at, f, df);
          f -= target;
        },
        x0, x1, x, 100);
  }
  if (slope) {
    double f, d;
    curve_.evaluate(x, f, d);
    *slope = 1.0 / d;
  }
  return x;
}

namespace {
// The turbulent orifice that would pass `flow` at `drop` (eq 2.44 solved for a): reported
// as the damper's area for comparison with the orifice dampers; 0 at rest (its limit).
double equivalent_area(double flow, double drop, const FluidParams& fluid) {
  if (flow == 0.0 || drop == 0.0) return 0.0;
  return std::fabs(flow) / (fluid.discharge_coefficient * std::sqrt(2.0 * std::fabs(drop) / fluid.density));
}
}  // namespace

DamperState TableDamper::evaluate(double flow, const FluidParams& fluid) const {
  double dg;
  const double g = force(-flow / area_, &dg);  // v = -Q_23 / A_2
  const double drop = -g / area_;              // p_23 = -G / A_2
  return DamperState{drop, dg / (area_ * area_), 1, equivalent_area(flow, drop, fluid)};
}

double TableDamper::area_at(double, double* slope) const {
  if (slope) *slope = 0.0;
  return 0.0;
}

bool TableDamper::flow_at(double pressure_drop, const FluidParams& fluid, double& flow, double& slope,
                          double& area) const {
  double dv;
  const double v = velocity_at(-pressure_drop * area_, &dv);  // G(v) = -A_2 p_23
  flow = -area_ * v;                                          // Q_23 = -A_2 v
  slope = area_ * area_ * dv;                                 // dQ/dp = A_2^2 / G'(v)
  area = equivalent_area(flow, pressure_drop, fluid);
  return true;
}

}  // namespace hydrolink
