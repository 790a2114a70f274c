// The effective bulk modulus of the hydraulic fluid at a pressure: oil, optional entrained
// air, and the wall/hose compliance in series; and the fluid's mass per unit of geometric
// volume, so that a chamber's fluid mass is known exactly (mass conservation is tested).
//
// Per unit mass the mixture occupies v(p) = (1 - x) exp(-phi(p)/beta_oil) + x (p_a/p)^(1/kappa)
// of the volume it had at atmospheric pressure (x: air fraction there, kappa: the bubbles'
// polytropic index), with phi(p) = (p - p_a) - p_v^2 (1/p - 1/p_a): the oil's bulk modulus
// beta_oil p^2/(p^2 + p_v^2) falls to zero as the absolute pressure p approaches zero, so no
// pressure can be driven below zero (cavitation: vapour fills the volume); at the static
// pressures of a strut it differs from beta_oil by (p_v/p)^2 ~ 1e-5. Walls stretch as
// exp((p - p_a)/beta_wall). Then 1/beta = -v'/v + 1/beta_wall and the fluid's mass in a
// geometric volume V is rho_a exp((p - p_a)/beta_wall) V / v(p).
#pragma once

#include <cmath>

#include "hydrolink/hydraulics/compressible_params.hpp"
#include "hydrolink/core/params.hpp"

namespace hydrolink {

struct FluidCompressibility {
  double bulk_modulus{0.0};   // Pa, effective beta(p)
  double dbulk_dp{0.0};       // -, d beta / dp
  double mass_density{0.0};   // kg/m^3 of geometric volume: rho(p) w(p)
  double volume_ratio{0.0};   // -, rho_a / (rho w): a mass flow / rho_a as volume at p
};

// p: absolute pressure [Pa]. Returns false if p is not > 0 or the state overflows.
inline bool fluid_compressibility(double p, const CompressibleParams& c, const FluidParams& f,
                                  FluidCompressibility& out) {
  if (!(p > 0.0) || !std::isfinite(p)) return false;
  const double pa = f.atmospheric_pressure, pv = c.vapour_pressure, bl = c.bulk_modulus;
  const double x = c.air_fraction, kappa = c.air_polytropic_index;
  const double phi = (p - pa) - pv * pv * (1.0 / p - 1.0 / pa);
  const double phi1 = 1.0 + pv * pv / (p * p);
  const double phi2 = -2.0 * pv * pv / (p * p * p);
  const double liquid = (1.0 - x) * std::exp(-phi / bl);
  const double air = x > 0.0 ? x * std::pow(pa / p, 1.0 / kappa) : 0.0;
  const double v = liquid + air;
  const double v1 = -liquid * phi1 / bl - air / (kappa * p);
  const double v2 = liquid * ((phi1 / bl) * (phi1 / bl) - phi2 / bl) + air * (1.0 / kappa) * (1.0 / kappa + 1.0) / (p * p);
  double inv_beta = -v1 / v;
  double dinv_beta = -(v2 * v - v1 * v1) / (v * v);
  double w = 1.0;
  if (c.wall_bulk_modulus > 0.0) {
    inv_beta += 1.0 / c.wall_bulk_modulus;
    w = std::exp((p - pa) / c.wall_bulk_modulus);
  }
  out.bulk_modulus = 1.0 / inv_beta;
  out.dbulk_dp = -dinv_beta / (inv_beta * inv_beta);
  out.mass_density = f.density * w / v;
  out.volume_ratio = v / w;
  return std::isfinite(out.bulk_modulus) && std::isfinite(out.dbulk_dp) && std::isfinite(out.volume_ratio) &&
         out.bulk_modulus > 0.0;
}

}  // namespace hydrolink
