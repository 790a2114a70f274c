// The thesis presets as data, generated at build time from the vehicle files the Python
// package ships (python/hydrolink/vehicles/<name>.toml, the one source of their numbers) by
// cpp/tools/generate_presets.py (CMakeLists.txt). preset() and preset_names() (presets.hpp)
// read this table.
#pragma once

#include <vector>

#include "hydrolink/vehicles/presets.hpp"

namespace hydrolink {
namespace detail {

// Every preset, in the order of preset_names(); a preset's name is its file's.
std::vector<Design> preset_designs();

}  // namespace detail
}  // namespace hydrolink
