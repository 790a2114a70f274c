#include "hydrolink/vehicles/vehicle.hpp"

namespace hydrolink {

VehicleModelParams vehicle_model_params(const RollPlaneParams& p) {
  validate(p.vehicle);
  validate(p.fluid);
  for (int s = 0; s < 2; ++s) validate(p.struts[s], side_name(s), p.fluid);
  const VehicleParams& v = p.vehicle;
  VehicleModelParams m;
  m.body_mass = v.sprung_mass;
  m.roll_inertia = v.sprung_inertia;
  m.roll_centre_height = v.roll_centre_height;
  m.gravity = v.gravity;
  m.gravity_moments = v.gravity_roll_moment;
  m.tyre_lift_off = v.tyre_lift_off;
  m.tyre_contact_smoothing = v.tyre_contact_smoothing;
  AxleParams axle;
  axle.mass = v.unsprung_mass;
  axle.roll_inertia = v.unsprung_inertia;
  axle.tyre_stiffness = v.tyre_stiffness;
  axle.tyre_damping = v.tyre_damping;
  axle.strut_half_track = v.strut_half_track;
  axle.tyre_half_track = v.tyre_half_track;
  axle.struts_per_station = v.struts_per_side;
  axle.anti_roll_stiffness = v.anti_roll_stiffness;
  m.axles = {axle};
  m.axle_position = {0.0};
  m.fluid = p.fluid;
  m.struts.assign(p.struts.begin(), p.struts.end());
  m.netlist = p.netlist;
  m.compressible = p.compressible;
  // Every static-equilibrium failure is a mismatch between the load and the gas springs:
  // name all the fields that set them, so the message points at whichever was changed.
  m.equilibrium_fields =
      " (the static load comes from sprung_mass, unsprung_mass, gravity, strut_half_track, tyre_half_track and "
      "struts_per_side, with the gravity roll moment of roll_centre_height and the bar's anti_roll_stiffness; the "
      "gas springs that carry it from static_pressure, gas_volume, head_area, rod_side_area, polytropic_index and "
      "atmospheric_pressure)";
  m.station_names = {side_name(kLeft), side_name(kRight)};
  return m;
}

VehicleModel::VehicleModel(const RollPlaneParams& params) : VehicleModel(vehicle_model_params(params)) {}

}  // namespace hydrolink
