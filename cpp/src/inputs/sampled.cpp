#include "hydrolink/inputs/sampled.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace hydrolink {

SampledRoad::SampledRoad(const std::vector<double>& t, const std::vector<double>& left, const std::vector<double>& right)
    : left_(t, left, "t", "left"), right_(t, right, "t", "right") {}

void SampledRoad::evaluate(double t, PerSide& x, PerSide& xd) const {
  left_.evaluate(t, x[kLeft], xd[kLeft]);
  right_.evaluate(t, x[kRight], xd[kRight]);
}

void SampledRoad::kinks(std::vector<double>& out) const {
  out.push_back(left_.front());
  out.push_back(left_.back());
}

SampledLateral::SampledLateral(const std::vector<double>& t, const std::vector<double>& ay) : ay_(t, ay, "t", "ay") {}

double SampledLateral::evaluate(double t) const {
  double a, ad;
  ay_.evaluate(t, a, ad);
  return a;
}

void SampledLateral::kinks(std::vector<double>& out) const {
  out.push_back(ay_.front());
  out.push_back(ay_.back());
}

}  // namespace hydrolink
