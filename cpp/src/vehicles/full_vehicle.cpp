#include "hydrolink/vehicles/full_vehicle.hpp"

#include <string>

namespace hydrolink {

namespace {
const char* const kStation[4] = {"FL", "FR", "RL", "RR"};
// Every equilibrium failure names all the fields that set the loads and the springs.
const char* const kEquilibriumFields =
    " (the load: body_mass, wheelbase, cg_to_front, gravity and the axles' masses; the gas springs that carry it: "
    "static_pressure, gas_volume, head_area, rod_side_area; the gravity moments m g h that can overturn a body on "
    "soft springs: roll_centre_height, pitch_centre_height; the pitch inertia: pitch_inertia, body_length)";
std::string axle_field(int a, const char* f) { return std::string(a == 0 ? "front." : "rear.") + f; }

}  // namespace

void validate(const FullVehicleParams& p) {
  using namespace detail;
  require_positive("body_mass", p.body_mass);
  require_positive("pitch_inertia", p.pitch_inertia);
  require_positive("roll_inertia", p.roll_inertia);
  require_positive("wheelbase", p.wheelbase);
  require_finite("cg_to_front", p.cg_to_front);
  if (!(p.cg_to_front > 0.0 && p.cg_to_front < p.wheelbase))
    throw_invalid("cg_to_front", p.cg_to_front, "in (0, wheelbase = " + std::to_string(p.wheelbase) + ") m");
  require_nonnegative("roll_centre_height", p.roll_centre_height);
  require_nonnegative("pitch_centre_height", p.pitch_centre_height);
  require_positive("gravity", p.gravity);
  require_nonnegative("levelling_time_constant", p.levelling_time_constant);
  require_tyre_contact_smoothing(p.tyre_contact_smoothing);
  for (int a = 0; a < 2; ++a) {
    const AxleParams& x = p.axles[a];
    require_positive(axle_field(a, "mass"), x.mass);
    require_positive(axle_field(a, "roll_inertia"), x.roll_inertia);
    for (int s = 0; s < 2; ++s) {
      const std::string side = std::string("[") + side_name(s) + "]";
      require_positive(axle_field(a, "tyre_stiffness") + side, x.tyre_stiffness[s]);
      require_nonnegative(axle_field(a, "tyre_damping") + side, x.tyre_damping[s]);
      require_positive(axle_field(a, "strut_half_track") + side, x.strut_half_track[s]);
      require_positive(axle_field(a, "tyre_half_track") + side, x.tyre_half_track[s]);
    }
    if (x.struts_per_station < 1 || x.struts_per_station > 1000)
      throw_invalid(axle_field(a, "struts_per_station"), x.struts_per_station, "an integer in [1, 1000]");
    require_nonnegative(axle_field(a, "anti_roll_stiffness"), x.anti_roll_stiffness);
  }
  validate(p.fluid);
  if (p.struts.size() != 4) throw_invalid("struts", static_cast<double>(p.struts.size()), "4 stations (FL, FR, RL, RR)");
  for (int i = 0; i < 4; ++i) validate(p.struts[i], kStation[i], p.fluid);
}

VehicleModelParams vehicle_model_params(const FullVehicleParams& p) {
  validate(p);
  VehicleModelParams m;
  m.body_mass = p.body_mass;
  m.roll_inertia = p.roll_inertia;
  m.pitch_inertia = p.pitch_inertia;
  m.roll_centre_height = p.roll_centre_height;
  m.pitch_centre_height = p.pitch_centre_height;
  m.gravity = p.gravity;
  m.gravity_moments = p.gravity_moments;
  m.tyre_lift_off = p.tyre_lift_off;
  m.tyre_contact_smoothing = p.tyre_contact_smoothing;
  m.axles.assign(p.axles.begin(), p.axles.end());
  m.axle_position = {p.cg_to_front, -(p.wheelbase - p.cg_to_front)};
  m.fluid = p.fluid;
  m.struts = p.struts;
  m.netlist = p.netlist;
  m.compressible = p.compressible;
  m.levelling_time_constant = p.levelling_time_constant;
  m.equilibrium_fields = kEquilibriumFields;
  m.station_names.assign(kStation, kStation + 4);
  return m;
}

VehicleModel::VehicleModel(const FullVehicleParams& params) : VehicleModel(vehicle_model_params(params)) {}

}  // namespace hydrolink
