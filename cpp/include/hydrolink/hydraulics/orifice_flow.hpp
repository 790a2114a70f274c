// Flow through an orifice of area a from its pressure drop, for the compressible model
// (where pressures are states and the flow follows from them). The turbulent law
// Q = C_d a sqrt(2 |dp| / rho) sgn(dp) (eq 2.44 solved for Q) has an infinite slope at
// dp = 0, which a Newton-based stiff solver cannot use; the blend
//   Q = C_d a sqrt(2/rho) dp / (dp^2 + dp_t^2)^(1/4)
// is laminar (Q proportional to dp) for |dp| << dp_t and turbulent for |dp| >> dp_t, with
// a finite slope everywhere.
//
// The width dp_t by default comes from the orifice's own laminar flow: Merritt (H. E.
// Merritt, Hydraulic Control Systems, Wiley 1967, Sec. 3.4, after Wuest) gives for a
// sharp-edged orifice at low Reynolds number C_d = delta sqrt(Re), i.e.
// Q = 2 delta^2 D a dp / mu (D the orifice's diameter, delta = 0.2 the laminar flow
// coefficient). Matching the blend's slope at dp = 0, C_d a sqrt(2/rho) / sqrt(dp_t), to it:
//   dp_t = C_d^2 mu^2 / (2 rho delta^4 D^2) = pi C_d^2 mu^2 / (8 rho delta^4 a),
// 181 Pa for the presets' 3e-4 m^2 orifice. It varies as 1/a, so for a valve whose area
// moves the derivative at fixed drop carries the width's change too.
#pragma once

#include <cmath>

namespace hydrolink {

struct OrificeFlow {
  double flow{0.0};        // m^3/s, in the direction of the drop
  double dflow_ddrop{0.0}; // m^3/(s Pa), at fixed area
  double dflow_darea{0.0}; // m/s, at fixed drop (with the derived width's own change)
};

// Pa, Merritt's laminar-turbulent width of an orifice of area a (above).
inline double laminar_transition_pressure(double area, double discharge_coefficient, double density,
                                          double viscosity, double laminar_coefficient) {
  const double d2 = laminar_coefficient * laminar_coefficient;
  return M_PI * discharge_coefficient * discharge_coefficient * viscosity * viscosity / (8.0 * density * d2 * d2 * area);
}

// transition_pressure: dp_t in Pa; > 0 a fixed width, 0 Merritt's width of this area
// (laminar_transition_pressure with the viscosity and laminar_coefficient delta).
inline OrificeFlow orifice_flow(double drop, double area, double discharge_coefficient, double density,
                                double transition_pressure, double viscosity, double laminar_coefficient) {
  const bool derived = !(transition_pressure > 0.0);
  const double dpt = derived ? laminar_transition_pressure(area, discharge_coefficient, density, viscosity,
                                                           laminar_coefficient)
                             : transition_pressure;
  const double k = discharge_coefficient * std::sqrt(2.0 / density);
  const double s2 = drop * drop + dpt * dpt;
  const double r = 1.0 / std::sqrt(std::sqrt(s2));  // (dp^2 + dp_t^2)^(-1/4): two sqrt cost a third of a pow
  const double shape = drop * r;                              // dp (dp^2 + dp_t^2)^(-1/4)
  const double dshape = (0.5 * drop * drop + dpt * dpt) * r / s2;
  // d/da of a shape(dp_t(a)) with dp_t = c / a: shape + a (-shape dp_t / (2 s2)) (-dp_t / a).
  const double darea = derived ? shape * (1.0 + 0.5 * dpt * dpt / s2) : shape;
  return OrificeFlow{k * area * shape, k * area * dshape, k * darea};
}

}  // namespace hydrolink
