#include "hydrolink/vehicles/full_vehicle_presets.hpp"

#include <stdexcept>

namespace hydrolink {

FullDesign full_preset(const std::string& name, double wheelbase) { return full_design(preset(name), wheelbase); }

FullDesign full_design(const Design& d, double wheelbase) {
  detail::require_positive("wheelbase", wheelbase);
  FullDesign f;
  f.name = d.name;
  FullVehicleParams& v = f.vehicle;
  const VehicleParams& r = d.vehicle;
  v.body_mass = r.sprung_mass;
  v.roll_inertia = r.sprung_inertia;
  v.wheelbase = wheelbase;
  v.cg_to_front = 0.5 * wheelbase;
  v.pitch_inertia = r.sprung_mass * (11.0 * 11.0) / 12.0;  // an 11 m body, uniform: our choice
  v.roll_centre_height = r.roll_centre_height;
  v.pitch_centre_height = r.roll_centre_height;
  v.gravity = r.gravity;
  v.gravity_moments = r.gravity_roll_moment;
  v.tyre_lift_off = r.tyre_lift_off;
  v.tyre_contact_smoothing = r.tyre_contact_smoothing;
  for (AxleParams& a : v.axles) {
    a.mass = 0.5 * r.unsprung_mass;
    a.roll_inertia = 0.5 * r.unsprung_inertia;
    for (int s = 0; s < 2; ++s) {
      a.tyre_stiffness[s] = 0.5 * r.tyre_stiffness[s];
      a.tyre_damping[s] = 0.5 * r.tyre_damping[s];
      a.strut_half_track[s] = r.strut_half_track[s];
      a.tyre_half_track[s] = r.tyre_half_track[s];
    }
    if (r.struts_per_side % 2 != 0)
      throw std::invalid_argument("full_preset: struts_per_side must be even to split over two axles");
    a.struts_per_station = r.struts_per_side / 2;
    a.anti_roll_stiffness = 0.5 * r.anti_roll_stiffness;
  }
  v.fluid = d.fluid;
  v.struts = {d.struts[0], d.struts[1], d.struts[0], d.struts[1]};
  v.compressible = d.compressible;
  const std::vector<GasModel>& gas = d.compressible.gas_model;  // the roll plane's accumulators, per side
  if (gas.size() == 2) v.compressible.gas_model = {gas[0], gas[1], gas[0], gas[1]};  // one circuit per station
  f.pipe = d.pipe;
  f.layout = d.layout == "roll-interconnected" ? "roll" : "unconnected";
  f.dampers = {d.dampers[0], d.dampers[1], d.dampers[0], d.dampers[1]};
  return f;
}

std::vector<std::string> full_layout_names() { return {"unconnected", "roll", "pitch", "x"}; }

std::vector<int> layout_partners(const std::string& layout, int num_axles) {
  if (layout == "unconnected") return std::vector<int>(2 * num_axles, -1);
  if (num_axles != 2)
    throw std::invalid_argument("layout: '" + layout + "' is a two-axle layout, the vehicle has " +
                                std::to_string(num_axles) + " axles (expected 'unconnected' or 'custom' with circuits)");
  if (layout == "roll") return {1, 0, 3, 2};   // FL-FR, RL-RR (Fig 2.6 on each axle)
  if (layout == "pitch") return {2, 3, 0, 1};  // FL-RL, FR-RR: front upper to rear lower, per side
  if (layout == "x") return {3, 2, 1, 0};      // FL-RR, FR-RL: diagonal
  throw std::invalid_argument("layout: expected 'unconnected', 'roll', 'pitch' or 'x', got '" + layout + "'");
}

FullVehicleParams build_full_params(const FullDesign& d) {
  FullVehicleParams p = d.vehicle;
  validate(p);
  const std::vector<std::string> station = station_names(p.axle_names);
  if (d.dampers.size() != station.size())
    detail::throw_invalid("dampers", static_cast<double>(d.dampers.size()),
                          "one per station (" + std::to_string(station.size()) + ")");
  std::vector<std::shared_ptr<const Damper>> dampers;
  for (size_t s = 0; s < station.size(); ++s) dampers.push_back(make_damper(d.dampers[s], p.struts[s], station[s]));
  if (d.layout == "custom") {  // the netlist as given: NetworkTopology rejects an invalid one with the reason
    p.netlist.name = "custom";
    p.netlist.circuits = d.circuits;
    p.netlist.dampers = dampers;
    return p;
  }
  if (!d.circuits.empty())
    throw std::invalid_argument("circuits: given for layout '" + d.layout + "', expected layout 'custom' with circuits");
  const std::vector<int> partner = layout_partners(d.layout, static_cast<int>(p.axles.size()));
  // A chamber I of zero area in the netlist is the model's error (NetworkTopology).
  if (d.layout != "unconnected") validate(d.pipe);
  p.netlist = paired_netlist(d.layout, p.struts, partner, d.pipe, dampers);
  return p;
}

}  // namespace hydrolink
