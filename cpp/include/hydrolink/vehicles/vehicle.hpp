// The thesis' 4-DOF roll-plane vehicle (eqs 2.1-2.4, 2.26-2.33) on a hydraulic netlist: the
// one-axle build of the vehicle model (vehicle_model.hpp). q = [x_s, theta_s, x_u, theta_u]
// about static equilibrium; positive roll lifts the right side; strut deflection z positive
// in extension (the reading notes' conventions). Stations: 0 left, 1 right.
#pragma once

#include <array>

#include "hydrolink/core/params.hpp"
#include "hydrolink/hydraulics/circuit.hpp"
#include "hydrolink/hydraulics/compressible_params.hpp"
#include "hydrolink/vehicles/vehicle_model.hpp"

namespace hydrolink {

// The roll-plane build's coordinates and first-order state (the model's q, qd order).
enum State : int { kXs = 0, kThetaS, kXu, kThetaU, kXsDot, kThetaSDot, kXuDot, kThetaUDot };
constexpr int kNq = 4;   // generalised coordinates
constexpr int kNy = 8;   // first-order state of the mechanics; the compressible model appends its hydraulic states

struct RollPlaneParams {
  VehicleParams vehicle;
  FluidParams fluid;
  std::array<StrutParams, 2> struts;
  Netlist netlist;  // e.g. unconnected_netlist(struts) or roll_interconnected_netlist(...)
  CompressibleParams compressible;  // used by Fidelity::kCompressible only
};

// Validates every field (std::invalid_argument naming it) and maps the roll plane onto the
// one model: the sprung mass is the body, the unsprung mass its one axle under the c.g.,
// N_u struts per station (eq 2.19).
VehicleModelParams vehicle_model_params(const RollPlaneParams& p);

}  // namespace hydrolink
