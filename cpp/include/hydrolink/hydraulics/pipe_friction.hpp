// Pressure lost along a pipe carrying a flow q: wall friction (Darcy) plus entry and exit
// losses. Writing the Darcy factor f = phi(Re)/Re, the friction drop is
//   dp_f = phi(Re) mu L v / (2 D^2),  v = q / A,  Re = rho |v| D / mu,
// with phi = 64 in laminar flow (the thesis' 128 mu L q / (pi D^4), eq 2.38) and
// phi = 0.3164 Re^0.75 (Blasius) in turbulent flow, blended by a smoothstep between the
// laminar and turbulent Reynolds numbers so that the drop and its slope are continuous.
// Minor losses K rho v |v| / 2 (K = entry + exit).
#pragma once

#include <cmath>

namespace hydrolink {

struct PipeLoss {
  double drop{0.0};       // Pa, same sign as q
  double slope{0.0};      // Pa s/m^3, d drop / d q
  double reynolds{0.0};   // -, >= 0
};

inline PipeLoss pipe_loss(double q, double length, double diameter, double minor_loss, double density,
                          double viscosity, bool turbulent, double re_laminar, double re_turbulent) {
  const double area = 0.25 * M_PI * diameter * diameter;
  const double v = q / area;
  const double re = density * std::fabs(v) * diameter / viscosity;
  double phi = 64.0, dphi = 0.0;
  if (turbulent && re > re_laminar) {
    const double blasius = 0.3164 * std::pow(re, 0.75), dblasius = 0.75 * blasius / re;
    if (re >= re_turbulent) {
      phi = blasius;
      dphi = dblasius;
    } else {
      const double w = re_turbulent - re_laminar, u = (re - re_laminar) / w;
      const double s = u * u * (3.0 - 2.0 * u), ds = 6.0 * u * (1.0 - u) / w;
      phi = (1.0 - s) * 64.0 + s * blasius;
      dphi = (blasius - 64.0) * ds + s * dblasius;
    }
  }
  const double c = viscosity * length / (2.0 * diameter * diameter);
  PipeLoss out;
  out.reynolds = re;
  out.drop = phi * c * v + 0.5 * minor_loss * density * v * std::fabs(v);
  // d(phi v)/dq = (phi + Re phi') / A, since Re is proportional to |v|.
  out.slope = c * (phi + re * dphi) / area + minor_loss * density * std::fabs(v) / area;
  return out;
}

}  // namespace hydrolink
