#include "hydrolink/vehicles/presets.hpp"

#include <stdexcept>

namespace hydrolink {

namespace {
Design with_struts(const std::string& name, double v0, double p0, double a2, double a1, const char* layout) {
  Design d;
  d.name = name;
  d.layout = layout;
  for (auto& s : d.struts) {
    s.gas_volume = v0;
    s.static_pressure = p0;
    s.head_area = a2;
    s.rod_side_area = a1;
    s.orifice_area = 3e-4;
  }
  return d;
}
}  // namespace

std::vector<std::string> preset_names() { return {"unconnected", "anti-roll-bar", "IC-1", "IC-2", "IC-3"}; }
std::vector<std::string> layout_names() { return {"unconnected", "roll-interconnected"}; }

Design preset(const std::string& name) {
  // Table 3.2; IC-1's A_1 is 0.00361 m^2 (printed "6.00361", reading notes item 2).
  if (name == "unconnected") return with_struts(name, 0.00672, 7e5, 0.0289, 0.0, "unconnected");
  if (name == "anti-roll-bar") {
    Design d = with_struts(name, 0.00672, 7e5, 0.0289, 0.0, "unconnected");
    d.vehicle.anti_roll_stiffness = 264.6e3;
    return d;
  }
  if (name == "IC-1") return with_struts(name, 0.00672, 7e5, 0.03251, 0.00361, "roll-interconnected");
  if (name == "IC-2") return with_struts(name, 0.00427, 1e6, 0.02166, 0.0024, "roll-interconnected");
  if (name == "IC-3") return with_struts(name, 0.00672, 1e6, 0.02473, 0.00547, "roll-interconnected");
  std::string names;
  for (const auto& n : preset_names()) names += (names.empty() ? "" : ", ") + ("'" + n + "'");
  throw std::invalid_argument("preset: expected one of " + names + ", got '" + name + "'");
}

RollPlaneParams build_params(const Design& d) {
  RollPlaneParams p;
  p.vehicle = d.vehicle;
  p.fluid = d.fluid;
  p.struts = d.struts;
  p.compressible = d.compressible;
  validate(p.vehicle);
  validate(p.fluid);
  for (int s = 0; s < 2; ++s) validate(p.struts[s], side_name(s), p.fluid);
  StrutDampers dampers;
  for (int s = 0; s < 2; ++s) dampers[s] = make_damper(d.dampers[s], d.struts[s], side_name(s));
  if (d.layout == "unconnected") {
    p.netlist = unconnected_netlist(d.struts, dampers);
  } else if (d.layout == "roll-interconnected") {
    validate(d.pipe);  // a chamber I of zero area in the netlist is the model's error (NetworkTopology)
    p.netlist = roll_interconnected_netlist(d.struts, d.pipe, dampers);
  } else {
    throw std::invalid_argument("layout: expected 'unconnected' or 'roll-interconnected', got '" + d.layout + "'");
  }
  return p;
}

}  // namespace hydrolink
