#include "hydrolink/vehicles/presets.hpp"

#include "hydrolink/vehicles/preset_table.hpp"

#include <stdexcept>

namespace hydrolink {

std::vector<std::string> preset_names() {
  std::vector<std::string> names;
  for (const Design& d : detail::preset_designs()) names.push_back(d.name);
  return names;
}
std::vector<std::string> layout_names() { return {"unconnected", "roll-interconnected"}; }

// The numbers are the vehicle files' (python/hydrolink/vehicles/<name>.toml, Table 3.2 on
// the bus of Table 3.1), compiled in by cpp/tools/generate_presets.py: preset_table.hpp.
Design preset(const std::string& name) {
  std::string names;
  for (Design& d : detail::preset_designs()) {
    if (d.name == name) return d;
    names += (names.empty() ? "" : ", ") + ("'" + d.name + "'");
  }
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
