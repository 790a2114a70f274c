// Flow through an orifice of area a from its pressure drop, for the compressible model
// (where pressures are states and the flow follows from them). The turbulent law
// Q = C_d a sqrt(2 |dp| / rho) sgn(dp) (eq 2.44 solved for Q) has an infinite slope at
// dp = 0, which a Newton-based stiff solver cannot use; the blend
//   Q = C_d a sqrt(2/rho) dp / (dp^2 + dp_t^2)^(1/4)
// is laminar (Q proportional to dp) for |dp| << dp_t and turbulent for |dp| >> dp_t, with
// a finite slope everywhere.
#pragma once

#include <cmath>

namespace hydrolink {

struct OrificeFlow {
  double flow{0.0};        // m^3/s, in the direction of the drop
  double dflow_ddrop{0.0}; // m^3/(s Pa), at fixed area
  double dflow_darea{0.0}; // m/s, at fixed drop
};

inline OrificeFlow orifice_flow(double drop, double area, double discharge_coefficient, double density,
                                double transition_pressure) {
  const double k = discharge_coefficient * std::sqrt(2.0 / density);
  const double s2 = drop * drop + transition_pressure * transition_pressure;
  const double r = std::pow(s2, -0.25);
  const double shape = drop * r;                              // dp (dp^2 + dp_t^2)^(-1/4)
  const double dshape = (0.5 * drop * drop + transition_pressure * transition_pressure) * r / s2;
  return OrificeFlow{k * area * shape, k * area * dshape, k * shape};
}

}  // namespace hydrolink
