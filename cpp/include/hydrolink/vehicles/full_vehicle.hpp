// The full vehicle (thesis Sec. 6.4's future work): a rigid body with bounce, pitch and roll
// on 2 to kMaxAxles beam axles (bounce and roll each) with two wheel stations each, every
// station a group of identical struts, and a hydraulic netlist joining their chambers
// (unconnected, roll-, pitch- or X-coupled on two axles, or any valid netlist of any
// stations), at either fidelity: the multi-axle build of the vehicle model (vehicle_model.hpp).
//
// q = [z_b, phi, theta, then each axle's bounce and roll, front to rear]: body bounce [m],
// pitch [rad, positive lifts the front], roll [rad, positive lifts the right side], about
// static equilibrium. Stations axle by axle, left then right (two axles: 0 FL, 1 FR, 2 RL,
// 3 RR), at x from the body's c.g. (front axle +a, the others behind it) and y = -l (left)
// or +l (right). A station's deflection (positive = extension) is z_i = (z_b + x_i phi +
// y_i theta) - (z_axle + y_i theta_axle), the roll-plane model's eq (2.16) per axle; its tyre
// acts at y = -l_w, +l_w of its axle. With identical axles under the same input the model is
// copies of the roll plane.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "hydrolink/core/params.hpp"
#include "hydrolink/hydraulics/circuit.hpp"
#include "hydrolink/hydraulics/compressible_params.hpp"
#include "hydrolink/vehicles/vehicle_model.hpp"

namespace hydrolink {

constexpr int kFullNq = 7;  // two axles
constexpr int kFullNy = 14;
enum FullState : int { kZb = 0, kPhi, kTheta, kZf, kThetaF, kZr, kThetaR };

struct FullVehicleParams {
  double body_mass{14110.0};        // kg
  double pitch_inertia{1.42e5};     // kg m^2 (about m L^2 / 12 for an 11 m bus body)
  double roll_inertia{19300.0};     // kg m^2
  double wheelbase{6.0};            // m, first axle to last
  double cg_to_front{3.0};          // m, a: the c.g. behind the first axle
  double roll_centre_height{0.62};  // m, c.g. above the roll axis (roll moment m h (a_y + g theta))
  double pitch_centre_height{0.62}; // m, c.g. above the pitch axis (pitch moment m h (a_x + g phi))
  double gravity{9.81};             // m/s^2
  bool gravity_moments{true};       // m g h theta and m g h phi terms
  bool tyre_lift_off{true};         // the tyres can only push (VehicleParams::tyre_lift_off)
  double tyre_contact_smoothing{0.01};  // -, share of the static tyre load (VehicleParams)
  std::vector<AxleParams> axles = std::vector<AxleParams>(2);  // front first, 2 to kMaxAxles
  // The axles' names, front first: they name the axles' fields in messages and the stations
  // (the name's initial, upper case, and L or R: front -> FL, FR), so their initials differ.
  std::vector<std::string> axle_names{"front", "rear"};
  // m behind the first axle, of each axle between the first and the last (one per middle
  // axle, increasing, inside the wheelbase); the first is at 0 and the last at wheelbase.
  std::vector<double> axle_distance;
  FluidParams fluid;
  std::vector<StrutParams> struts;  // one per station, axle by axle, left then right
  Netlist netlist;
  CompressibleParams compressible;
  // Self-levelling: a valve per circuit pumps fluid in (out) while the circuit's strut sits
  // below (above) design height, dV/dt = -A_2 z / tau: the height error decays with tau.
  double levelling_time_constant{0.0};  // s; 0 = no levelling
};

// The stations' names (FL, FR, RL, RR on two axles named front and rear), axle by axle.
std::vector<std::string> station_names(const std::vector<std::string>& axle_names);

// Throws std::invalid_argument naming the field, its value and the allowed range.
void validate(const FullVehicleParams& p);

// Validates and maps the full vehicle onto the one model: the first axle at x = a, the
// others behind it.
VehicleModelParams vehicle_model_params(const FullVehicleParams& p);

}  // namespace hydrolink
