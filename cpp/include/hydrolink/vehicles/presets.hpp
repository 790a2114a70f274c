// A suspension design as plain data (what a user edits) and the five configurations of
// Table 3.2 on the bus of Table 3.1. build_params() turns a design into model parameters,
// its layout into a netlist.
#pragma once

#include <string>
#include <vector>

#include "hydrolink/dampers/damper_spec.hpp"
#include "hydrolink/vehicles/vehicle.hpp"

namespace hydrolink {

struct Design {
  std::string name;
  VehicleParams vehicle;
  FluidParams fluid;
  std::array<StrutParams, 2> struts;
  PipeParams pipe;
  std::string layout{"unconnected"};  // "unconnected" | "roll-interconnected"
  std::array<DamperSpec, 2> dampers;
  CompressibleParams compressible;  // the compressible fidelity's parameters
};

// "unconnected", "anti-roll-bar", "IC-1", "IC-2", "IC-3" (Table 3.2, reading notes item 2):
// the vehicle files python/hydrolink/vehicles/<name>.toml, compiled in at build time
// (cpp/tools/generate_presets.py, preset_table.hpp). Throws std::invalid_argument.
Design preset(const std::string& name);
std::vector<std::string> preset_names();
std::vector<std::string> layout_names();

// Validates the design and builds its netlist. Throws std::invalid_argument.
RollPlaneParams build_params(const Design& design);

}  // namespace hydrolink
