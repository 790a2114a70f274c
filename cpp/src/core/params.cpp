#include "hydrolink/core/params.hpp"
#include "hydrolink/hydraulics/compressible_params.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace hydrolink {
namespace detail {

void throw_invalid(const std::string& field, double value, const std::string& range) {
  std::ostringstream os;
  os.precision(12);
  os << field << ": expected " << range << ", got " << value;
  throw std::invalid_argument(os.str());
}

void require_finite(const std::string& field, double value) {
  if (!std::isfinite(value)) throw_invalid(field, value, "a finite number");
}

void require_positive(const std::string& field, double value) {
  require_finite(field, value);
  if (!(value > 0.0)) throw_invalid(field, value, "> 0");
}

void require_nonnegative(const std::string& field, double value) {
  require_finite(field, value);
  if (!(value >= 0.0)) throw_invalid(field, value, ">= 0");
}

void require_inboard(const std::string& strut_field, double strut_half_track, const std::string& tyre_field,
                     double tyre_half_track) {
  // The strut stands on the beam axle between the body and the wheel: at or beyond the
  // tyre's half track it would be inside (or outside) the wheel (700 given in mm is 680 m
  // outside it).
  if (!(strut_half_track < tyre_half_track)) {
    std::ostringstream range;
    range.precision(12);
    range << "< " << tyre_field << " = " << tyre_half_track
          << " m (the strut stands on the axle inboard of its wheel)";
    throw_invalid(strut_field, strut_half_track, range.str());
  }
}

void require_tyre_contact_smoothing(double value) {
  require_nonnegative("tyre_contact_smoothing", value);
  if (!(value <= 1.0)) throw_invalid("tyre_contact_smoothing", value, "in [0, 1] (a share of the static tyre load)");
}

}  // namespace detail

using detail::require_finite;
using detail::require_inboard;
using detail::require_tyre_contact_smoothing;
using detail::require_nonnegative;
using detail::require_positive;
using detail::throw_invalid;

static std::string sided(const char* name, int s) { return std::string(name) + "[" + side_name(s) + "]"; }

void validate(const VehicleParams& v) {
  require_positive("sprung_mass", v.sprung_mass);
  require_positive("unsprung_mass", v.unsprung_mass);
  require_positive("sprung_inertia", v.sprung_inertia);
  require_positive("unsprung_inertia", v.unsprung_inertia);
  for (int s = 0; s < 2; ++s) {
    require_positive(sided("tyre_stiffness", s), v.tyre_stiffness[s]);
    require_nonnegative(sided("tyre_damping", s), v.tyre_damping[s]);
    require_positive(sided("strut_half_track", s), v.strut_half_track[s]);
    require_positive(sided("tyre_half_track", s), v.tyre_half_track[s]);
  }
  for (int s = 0; s < 2; ++s) require_inboard(sided("strut_half_track", s), v.strut_half_track[s],
                                              sided("tyre_half_track", s), v.tyre_half_track[s]);
  require_nonnegative("roll_centre_height", v.roll_centre_height);
  if (v.struts_per_side < 1 || v.struts_per_side > 1000)
    throw_invalid("struts_per_side", v.struts_per_side, "an integer in [1, 1000]");
  require_positive("gravity", v.gravity);
  require_nonnegative("anti_roll_stiffness", v.anti_roll_stiffness);
  require_tyre_contact_smoothing(v.tyre_contact_smoothing);
}

void validate(const FluidParams& f) {
  require_positive("density", f.density);
  require_positive("viscosity", f.viscosity);
  require_positive("discharge_coefficient", f.discharge_coefficient);
  if (f.discharge_coefficient > 1.0) throw_invalid("discharge_coefficient", f.discharge_coefficient, "in (0, 1]");
  require_positive("polytropic_index", f.polytropic_index);
  if (f.polytropic_index < 1.0 || f.polytropic_index > 1.7)
    throw_invalid("polytropic_index", f.polytropic_index, "in [1, 1.7] (isothermal to beyond adiabatic)");
  require_positive("atmospheric_pressure", f.atmospheric_pressure);
}

void validate(const StrutParams& s, const std::string& name, const FluidParams& fluid) {
  auto field = [&](const char* f) { return std::string(f) + "[" + name + "]"; };
  require_positive(field("head_area"), s.head_area);
  require_nonnegative(field("rod_side_area"), s.rod_side_area);
  if (!(s.rod_side_area < s.head_area)) {
    std::ostringstream range;
    range.precision(12);
    range << "< head_area[" << name << "] = " << s.head_area;
    throw_invalid(field("rod_side_area"), s.rod_side_area, range.str());
  }
  require_positive(field("gas_volume"), s.gas_volume);
  require_positive(field("static_pressure"), s.static_pressure);
  if (!(s.static_pressure > fluid.atmospheric_pressure))
    throw_invalid(field("static_pressure"), s.static_pressure,
                  "> atmospheric_pressure = " + std::to_string(fluid.atmospheric_pressure) + " Pa");
  require_positive(field("orifice_area"), s.orifice_area);
  // The orifice is a passage in the strut's valve block between chamber II and the
  // accumulator: it cannot be as large as the piston whose flow it throttles (300 given as
  // mm^2 is 10 000 piston areas).
  if (!(s.orifice_area < s.head_area)) {
    std::ostringstream range;
    range.precision(12);
    range << "< head_area[" << name << "] = " << s.head_area
          << " m^2 (the damper orifice is a passage inside the strut: it cannot be as large as the piston)";
    throw_invalid(field("orifice_area"), s.orifice_area, range.str());
  }
  for (const auto& [f, v] : {std::pair<const char*, double>{"bump_travel", s.bump_travel}, {"rebound_travel", s.rebound_travel}})
    if (!(v > 0.0)) throw_invalid(field(f), v, "> 0 m (inf: no stop)");  // NaN fails too
  require_nonnegative(field("stop_stiffness"), s.stop_stiffness);
  require_nonnegative(field("stop_cubic_stiffness"), s.stop_cubic_stiffness);
  require_nonnegative(field("stop_damping"), s.stop_damping);
}

void validate(const PipeParams& p) {
  require_positive("pipe_length", p.length);
  require_positive("pipe_diameter", p.diameter);
}

}  // namespace hydrolink

namespace hydrolink {

void validate(const CompressibleParams& c) {
  require_positive("bulk_modulus", c.bulk_modulus);
  require_nonnegative("wall_bulk_modulus", c.wall_bulk_modulus);
  require_nonnegative("air_fraction", c.air_fraction);
  if (!(c.air_fraction < 1.0)) throw_invalid("air_fraction", c.air_fraction, "in [0, 1)");
  if (!(c.air_polytropic_index >= 1.0 && c.air_polytropic_index <= 1.7))
    throw_invalid("air_polytropic_index", c.air_polytropic_index, "in [1, 1.7]");
  require_positive("vapour_pressure", c.vapour_pressure);
  require_nonnegative("head_column", c.head_column);
  require_nonnegative("rod_column", c.rod_column);
  require_nonnegative("head_dead_volume", c.head_dead_volume);
  require_nonnegative("rod_dead_volume", c.rod_dead_volume);
  require_nonnegative("orifice_transition_pressure", c.orifice_transition_pressure);  // 0 = derived
  require_positive("orifice_laminar_coefficient", c.orifice_laminar_coefficient);
  require_nonnegative("valve_time_constant", c.valve_time_constant);
  if (c.pipe_segments < 1 || c.pipe_segments > 100)
    throw_invalid("pipe_segments", c.pipe_segments, "an integer in [1, 100]");
  require_positive("inertance_factor", c.inertance_factor);
  require_positive("laminar_reynolds", c.laminar_reynolds);
  require_finite("turbulent_reynolds", c.turbulent_reynolds);
  if (!(c.turbulent_reynolds > c.laminar_reynolds))
    throw_invalid("turbulent_reynolds", c.turbulent_reynolds, "> laminar_reynolds = " + std::to_string(c.laminar_reynolds));
  require_nonnegative("entry_loss", c.entry_loss);
  require_nonnegative("exit_loss", c.exit_loss);
  if (!(c.heat_capacity_ratio > 1.0 && c.heat_capacity_ratio <= 1.7))
    throw_invalid("heat_capacity_ratio", c.heat_capacity_ratio, "in (1, 1.7]");
  require_positive("thermal_time_constant", c.thermal_time_constant);
  if (c.gas_model.empty()) throw_invalid("gas_model (entries)", 0, ">= 1: one for every accumulator or one per circuit");
  for (size_t i = 0; i < c.gas_model.size(); ++i)
    if (c.gas_model[i] != GasModel::kPolytropic && c.gas_model[i] != GasModel::kThermal)
      throw_invalid("gas_model[" + std::to_string(i) + "]", static_cast<int>(c.gas_model[i]),
                    "0 (polytropic) or 1 (thermal)");
  require_positive("gas_temperature", c.gas_temperature);
}

}  // namespace hydrolink
