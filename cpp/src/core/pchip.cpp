#include "hydrolink/core/pchip.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "hydrolink/core/params.hpp"

namespace hydrolink {

Pchip::Pchip(std::vector<double> t, std::vector<double> y, const std::string& t_name,
             const std::string& y_name, Ends ends)
    : t_(std::move(t)), y_(std::move(y)), ends_(ends) {
  if (t_.size() < 2) throw std::invalid_argument(t_name + ": expected at least 2 samples, got " + std::to_string(t_.size()));
  if (t_.size() != y_.size()) {
    std::ostringstream os;
    os << y_name << ": expected as many values as " << t_name << " (" << t_.size() << "), got " << y_.size();
    throw std::invalid_argument(os.str());
  }
  const size_t n = t_.size();
  min_dt_ = INFINITY;
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(t_[i])) detail::throw_invalid(t_name + "[" + std::to_string(i) + "]", t_[i], "a finite number");
    if (!std::isfinite(y_[i])) detail::throw_invalid(y_name + "[" + std::to_string(i) + "]", y_[i], "a finite number");
    if (i > 0) {
      if (!(t_[i] > t_[i - 1])) {
        std::ostringstream range;
        range.precision(12);
        range << "> " << t_name << "[" << i - 1 << "] = " << t_[i - 1] << " (strictly increasing)";
        detail::throw_invalid(t_name + "[" + std::to_string(i) + "]", t_[i], range.str());
      }
      // The integrator's step is limited to the sample spacing: a spacing below what a
      // double resolves at that time (t = [0, 5e-324]) would stall CVODE (t + h == t), and
      // a record spanning beyond the double range has an infinite one.
      const double dt = t_[i] - t_[i - 1];
      const double resolvable = 1e-13 * std::max({1.0, std::fabs(t_[i]), std::fabs(t_[i - 1])});
      if (!(dt >= resolvable) || !std::isfinite(dt)) {
        std::ostringstream range;
        range.precision(17);
        range << ">= " << t_name << "[" << i - 1 << "] + " << resolvable << " and finitely far from it ("
              << t_name << "[" << i - 1 << "] = " << t_[i - 1] << ": samples closer than 1e-13 max(1, |"
              << t_name << "|) cannot be resolved)";
        detail::throw_invalid(t_name + "[" + std::to_string(i) + "]", t_[i], range.str());
      }
      min_dt_ = std::min(min_dt_, dt);
    }
  }
  // Fritsch-Carlson slopes: harmonic mean of the secant slopes, 0 at an extremum.
  std::vector<double> h(n - 1), d(n - 1);
  for (size_t i = 0; i + 1 < n; ++i) {
    h[i] = t_[i + 1] - t_[i];
    d[i] = (y_[i + 1] - y_[i]) / h[i];
  }
  m_.assign(n, 0.0);
  if (n == 2) {
    m_[0] = m_[1] = d[0];
    return;
  }
  for (size_t i = 1; i + 1 < n; ++i) {
    if (d[i - 1] * d[i] > 0.0) {
      const double w1 = 2.0 * h[i] + h[i - 1], w2 = h[i] + 2.0 * h[i - 1];
      m_[i] = (w1 + w2) / (w1 / d[i - 1] + w2 / d[i]);
    }
  }
  auto end_slope = [](double h0, double h1, double d0, double d1) {
    double m = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
    if (m * d0 <= 0.0) return 0.0;
    if (d0 * d1 <= 0.0 && std::fabs(m) > std::fabs(3.0 * d0)) return 3.0 * d0;
    return m;
  };
  if (ends_ == Ends::kLinear) {
    // The end secants: inside Fritsch-Carlson's monotonicity region (alpha = 1), and the
    // linear continuation keeps the curve's sign of slope beyond the samples.
    m_[0] = d[0];
    m_[n - 1] = d[n - 2];
    return;
  }
  m_[0] = end_slope(h[0], h[1], d[0], d[1]);
  m_[n - 1] = end_slope(h[n - 2], h[n - 3], d[n - 2], d[n - 3]);
}

void Pchip::evaluate(double t, double& y, double& yd) const {
  if (t <= t_.front() || t >= t_.back()) {
    const bool lo = t <= t_.front();
    const double t0 = lo ? t_.front() : t_.back(), y0 = lo ? y_.front() : y_.back();
    if (ends_ == Ends::kHold) {
      y = y0;
      yd = 0.0;
    } else {
      yd = lo ? m_.front() : m_.back();
      y = y0 + yd * (t - t0);
    }
    return;
  }
  const size_t i = static_cast<size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1;
  const double h = t_[i + 1] - t_[i];
  const double s = (t - t_[i]) / h;
  const double s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  y = h00 * y_[i] + h10 * h * m_[i] + h01 * y_[i + 1] + h11 * h * m_[i + 1];
  const double d00 = 6 * s2 - 6 * s, d10 = 3 * s2 - 4 * s + 1, d01 = -6 * s2 + 6 * s, d11 = 3 * s2 - 2 * s;
  yd = (d00 * y_[i] + d01 * y_[i + 1]) / h + d10 * m_[i] + d11 * m_[i + 1];
}

}  // namespace hydrolink
