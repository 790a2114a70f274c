// The FMU's resources/parameters.txt: one `key = value` line per field of the roll plane's
// Design (presets.hpp) or the full vehicle's FullDesign (full_vehicle_presets.hpp), keys mirroring the C++ struct paths ("vehicle.sprung_mass",
// "struts[left].head_area", "dampers[right].multistage.crack_pressure"). Written by
// hydrolink.fmi (Python) from the Config; read here into the Design the model is built
// from. The real-valued keys, in file order, are the FMU's parameters (value references
// kParameterBase + index), so the file fixes both the values and the variable list.
#pragma once

#include <string>
#include <vector>

#include "hydrolink/vehicles/full_vehicle_presets.hpp"
#include "hydrolink/vehicles/presets.hpp"

namespace hydrolink::fmi {

// A real-valued field of the design, settable through the FMU.
struct RealField {
  std::string key;
  double* value;
  bool tunable{false};  // listed on the file's `tunable` line
};

struct ParameterFile {
  Design design;                 // model "roll-plane"
  FullDesign full;               // model "full-vehicle"
  std::string model;             // "roll-plane" | "full-vehicle"
  std::string guid;              // the modelDescription's guid (FMI 2.0) / instantiationToken (3.0)
  std::string fidelity;          // "incompressible" | "compressible"
  std::string tunable;           // the tunable keys, comma-separated (hydrolink/fmi/variables.py decides them)
  std::vector<RealField> reals;  // pointers into design, in file order
};

// Reads `path` into `out` (out.reals point into out.design or out.full: do not copy, move the struct
// only as a whole object that owns its design: see Instance). Throws std::invalid_argument
// naming the file, the line and the key for a malformed line, an unknown or repeated key,
// a value that does not parse, or a key the file lacks.
void read_parameter_file(const std::string& path, ParameterFile& out);

}  // namespace hydrolink::fmi
