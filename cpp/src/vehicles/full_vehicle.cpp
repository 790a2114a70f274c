#include "hydrolink/vehicles/full_vehicle.hpp"

#include <cctype>
#include <string>

namespace hydrolink {

namespace {
// Every equilibrium failure names all the fields that set the loads and the springs.
const char* const kEquilibriumFields =
    " (the load: body_mass, wheelbase, cg_to_front, gravity and the axles' masses on their tyre_stiffness; the gas springs that carry it: "
    "static_pressure, gas_volume, head_area, rod_side_area; the gravity moments m g h that can overturn a body on "
    "soft springs: roll_centre_height, pitch_centre_height; the pitch inertia: pitch_inertia, body_length)";
}  // namespace

std::vector<std::string> station_names(const std::vector<std::string>& axle_names) {
  std::vector<std::string> out;
  for (const std::string& a : axle_names) {
    const char initial = a.empty() ? '?' : static_cast<char>(std::toupper(static_cast<unsigned char>(a[0])));
    out.push_back(std::string(1, initial) + "L");
    out.push_back(std::string(1, initial) + "R");
  }
  return out;
}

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
  const int na = static_cast<int>(p.axles.size());
  if (na < 2 || na > kMaxAxles)
    throw_invalid("axles", static_cast<double>(na), "2 to " + std::to_string(kMaxAxles) + " axles");
  if (static_cast<int>(p.axle_names.size()) != na)
    throw_invalid("axle_names", static_cast<double>(p.axle_names.size()), "one name per axle");
  const std::vector<std::string> station = station_names(p.axle_names);
  for (int a = 0; a < na; ++a)
    for (int b = 0; b < a; ++b)
      if (station[2 * a] == station[2 * b])
        throw std::invalid_argument("axle_names: '" + p.axle_names[b] + "' and '" + p.axle_names[a] +
                                    "' name the same stations (" + station[2 * a] + ", " + station[2 * a + 1] +
                                    "): expected axle names with different initials");
  if (static_cast<int>(p.axle_distance.size()) != na - 2)
    throw_invalid("axle_distance", static_cast<double>(p.axle_distance.size()),
                  "one per axle between the first and the last (" + std::to_string(na - 2) + ")");
  double previous = 0.0;
  for (int a = 1; a + 1 < na; ++a) {
    const double d = p.axle_distance[a - 1];
    const std::string field = p.axle_names[a] + ".position";
    require_finite(field, d);
    if (!(d > previous && d < p.wheelbase))
      throw_invalid(field, d, "behind the axle ahead (" + std::to_string(previous) + " m) and ahead of the last (wheelbase = " +
                                  std::to_string(p.wheelbase) + " m), in m from the first axle");
    previous = d;
  }
  const auto axle_field = [&](int a, const char* f) { return p.axle_names[a] + "." + f; };
  for (int a = 0; a < na; ++a) {
    const AxleParams& x = p.axles[a];
    require_positive(axle_field(a, "mass"), x.mass);
    require_positive(axle_field(a, "roll_inertia"), x.roll_inertia);
    for (int s = 0; s < 2; ++s) {
      const std::string side = std::string("[") + side_name(s) + "]";
      require_positive(axle_field(a, "tyre_stiffness") + side, x.tyre_stiffness[s]);
      require_nonnegative(axle_field(a, "tyre_damping") + side, x.tyre_damping[s]);
      require_positive(axle_field(a, "strut_half_track") + side, x.strut_half_track[s]);
      require_positive(axle_field(a, "tyre_half_track") + side, x.tyre_half_track[s]);
      require_inboard(axle_field(a, "strut_half_track") + side, x.strut_half_track[s],
                      axle_field(a, "tyre_half_track") + side, x.tyre_half_track[s]);
    }
    if (x.struts_per_station < 1 || x.struts_per_station > 1000)
      throw_invalid(axle_field(a, "struts_per_station"), x.struts_per_station, "an integer in [1, 1000]");
    require_nonnegative(axle_field(a, "anti_roll_stiffness"), x.anti_roll_stiffness);
  }
  validate(p.fluid);
  if (p.struts.size() != station.size())
    throw_invalid("struts", static_cast<double>(p.struts.size()),
                  "one per station (" + std::to_string(station.size()) + ": 2 per axle)");
  for (size_t i = 0; i < station.size(); ++i) validate(p.struts[i], station[i], p.fluid);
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
  m.axle_position.push_back(p.cg_to_front);
  for (double d : p.axle_distance) m.axle_position.push_back(p.cg_to_front - d);
  m.axle_position.push_back(p.cg_to_front - p.wheelbase);
  m.fluid = p.fluid;
  m.struts = p.struts;
  m.netlist = p.netlist;
  m.compressible = p.compressible;
  m.levelling_time_constant = p.levelling_time_constant;
  m.equilibrium_fields = kEquilibriumFields;
  m.station_names = station_names(p.axle_names);
  m.axle_names = p.axle_names;
  return m;
}

VehicleModel::VehicleModel(const FullVehicleParams& params) : VehicleModel(vehicle_model_params(params)) {}

}  // namespace hydrolink
