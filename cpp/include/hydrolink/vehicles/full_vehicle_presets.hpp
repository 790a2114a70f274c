// Full-vehicle designs as plain data and the thesis bus on two axles: the roll-plane
// presets of Table 3.2 split evenly over a front and a rear axle (half the struts, unsprung
// mass, axle roll inertia and tyre rates each), so that with both axles under the same input
// the full vehicle is the roll-plane model twice. Layouts are netlists of the four stations.
#pragma once

#include <string>
#include <vector>

#include "hydrolink/vehicles/full_vehicle.hpp"
#include "hydrolink/vehicles/presets.hpp"

namespace hydrolink {

struct FullDesign {
  std::string name;
  FullVehicleParams vehicle;       // everything but the netlist
  PipeParams pipe;
  std::string layout{"unconnected"};  // "unconnected" | "roll" | "pitch" | "x" | "custom"
  std::vector<DamperSpec> dampers = std::vector<DamperSpec>(4);  // one per station (FL, FR, RL, RR on two axles)
  // For layout "custom": any netlist of the stations (a vehicle file's circuits); an orifice
  // link's damper index is the station (two axles: 0 FL .. 3 RR) whose damper it is.
  std::vector<Circuit> circuits;
};

// A roll-plane design on two axles with the given wheelbase, and a preset's.
FullDesign full_design(const Design& roll_plane, double wheelbase = 6.0);
FullDesign full_preset(const std::string& name, double wheelbase = 6.0);
std::vector<std::string> full_layout_names();  // the named layouts ("custom" aside)
// Station partners of a layout: partner[s] >= 0 pipes chamber I of that station to chamber II of s.
std::vector<int> layout_partners(const std::string& layout, int num_axles = 2);
FullVehicleParams build_full_params(const FullDesign& design);

}  // namespace hydrolink
