#include "parameter_file.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>

namespace hydrolink::fmi {

namespace {

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

double parse_real(const std::string& text, const std::string& where) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
    throw std::invalid_argument(where + ": expected a finite number, got '" + text + "'");
  return v;
}

// One settable field: how its text becomes the value, and (reals) where it lives.
struct Field {
  std::function<void(const std::string&, const std::string&)> parse;
  double* real{nullptr};
};

void add_real(std::map<std::string, Field>& t, const std::string& key, double* v) {
  t[key] = Field{[v](const std::string& s, const std::string& w) { *v = parse_real(s, w); }, v};
}

void add_int(std::map<std::string, Field>& t, const std::string& key, int* v) {
  t[key] = Field{[v](const std::string& s, const std::string& w) {
                   const double x = parse_real(s, w);
                   if (x != std::floor(x) || std::fabs(x) > 1e9)
                     throw std::invalid_argument(w + ": expected an integer, got '" + s + "'");
                   *v = static_cast<int>(x);
                 },
                 nullptr};
}

void add_bool(std::map<std::string, Field>& t, const std::string& key, bool* v) {
  t[key] = Field{[v](const std::string& s, const std::string& w) {
                   if (s != "true" && s != "false")
                     throw std::invalid_argument(w + ": expected true or false, got '" + s + "'");
                   *v = s == "true";
                 },
                 nullptr};
}

void add_string(std::map<std::string, Field>& t, const std::string& key, std::string* v) {
  t[key] = Field{[v](const std::string& s, const std::string&) { *v = s; }, nullptr};
}

// Every field of the file, by key: the one list of the Design's fields on the C++ side.
std::map<std::string, Field> field_table(ParameterFile& f) {
  std::map<std::string, Field> t;
  Design& d = f.design;
  add_string(t, "model", &f.model);
  add_string(t, "fidelity", &f.fidelity);
  add_string(t, "guid", &f.guid);
  add_string(t, "name", &d.name);
  add_string(t, "layout", &d.layout);
  VehicleParams& v = d.vehicle;
  for (auto [k, p] : {std::pair{"sprung_mass", &v.sprung_mass}, {"unsprung_mass", &v.unsprung_mass},
                      {"sprung_inertia", &v.sprung_inertia}, {"unsprung_inertia", &v.unsprung_inertia},
                      {"roll_centre_height", &v.roll_centre_height}, {"gravity", &v.gravity},
                      {"anti_roll_stiffness", &v.anti_roll_stiffness}})
    add_real(t, std::string("vehicle.") + k, p);
  for (int s = 0; s < 2; ++s) {
    const std::string side = std::string("[") + side_name(s) + "]";
    for (auto [k, p] : {std::pair{"tyre_stiffness", &v.tyre_stiffness}, {"tyre_damping", &v.tyre_damping},
                        {"strut_half_track", &v.strut_half_track}, {"tyre_half_track", &v.tyre_half_track}})
      add_real(t, std::string("vehicle.") + k + side, &(*p)[s]);
    StrutParams& st = d.struts[s];
    for (auto [k, p] : {std::pair{"head_area", &st.head_area}, {"rod_side_area", &st.rod_side_area},
                        {"gas_volume", &st.gas_volume}, {"static_pressure", &st.static_pressure},
                        {"orifice_area", &st.orifice_area}})
      add_real(t, "struts" + side + "." + k, p);
    DamperSpec& ds = d.dampers[s];
    t["dampers" + side + ".kind"] = Field{[&ds](const std::string& x, const std::string& w) {
                                            if (x == "fixed") ds.kind = DamperKind::kFixed;
                                            else if (x == "multistage") ds.kind = DamperKind::kMultiStage;
                                            else throw std::invalid_argument(w + ": expected fixed or multistage, got '" + x + "'");
                                          },
                                          nullptr};
    MultiStageParams& m = ds.multistage;
    for (auto [k, p] : {std::pair{"stage1_area", &m.stage1_area}, {"open_area", &m.open_area},
                        {"crack_pressure", &m.crack_pressure}, {"open_pressure", &m.open_pressure},
                        {"rebound_crack_pressure", &m.rebound_crack_pressure},
                        {"rebound_open_pressure", &m.rebound_open_pressure}, {"tuning", &m.tuning},
                        {"smoothing", &m.smoothing}})
      add_real(t, "dampers" + side + ".multistage." + k, p);
  }
  add_int(t, "vehicle.struts_per_side", &v.struts_per_side);
  add_bool(t, "vehicle.gravity_roll_moment", &v.gravity_roll_moment);
  FluidParams& fl = d.fluid;
  for (auto [k, p] : {std::pair{"density", &fl.density}, {"viscosity", &fl.viscosity},
                      {"discharge_coefficient", &fl.discharge_coefficient},
                      {"polytropic_index", &fl.polytropic_index}, {"atmospheric_pressure", &fl.atmospheric_pressure}})
    add_real(t, std::string("fluid.") + k, p);
  add_real(t, "pipe.length", &d.pipe.length);
  add_real(t, "pipe.diameter", &d.pipe.diameter);
  CompressibleParams& c = d.compressible;
  for (auto [k, p] : {std::pair{"bulk_modulus", &c.bulk_modulus}, {"wall_bulk_modulus", &c.wall_bulk_modulus},
                      {"air_fraction", &c.air_fraction}, {"air_polytropic_index", &c.air_polytropic_index},
                      {"vapour_pressure", &c.vapour_pressure}, {"head_column", &c.head_column},
                      {"rod_column", &c.rod_column}, {"head_dead_volume", &c.head_dead_volume},
                      {"rod_dead_volume", &c.rod_dead_volume},
                      {"orifice_transition_pressure", &c.orifice_transition_pressure},
                      {"valve_time_constant", &c.valve_time_constant}, {"inertance_factor", &c.inertance_factor},
                      {"laminar_reynolds", &c.laminar_reynolds}, {"turbulent_reynolds", &c.turbulent_reynolds},
                      {"entry_loss", &c.entry_loss}, {"exit_loss", &c.exit_loss},
                      {"heat_capacity_ratio", &c.heat_capacity_ratio},
                      {"thermal_time_constant", &c.thermal_time_constant}, {"gas_temperature", &c.gas_temperature}})
    add_real(t, std::string("compressible.") + k, p);
  add_int(t, "compressible.pipe_segments", &c.pipe_segments);
  add_bool(t, "compressible.turbulent_friction", &c.turbulent_friction);
  // gas_model: one name per accumulator, comma-separated ("polytropic", "thermal").
  t["compressible.gas_model"] = Field{[&c](const std::string& x, const std::string& w) {
                                        c.gas_model.clear();
                                        std::stringstream ss(x);
                                        std::string item;
                                        while (std::getline(ss, item, ',')) {
                                          item = trim(item);
                                          if (item == "polytropic") c.gas_model.push_back(GasModel::kPolytropic);
                                          else if (item == "thermal") c.gas_model.push_back(GasModel::kThermal);
                                          else throw std::invalid_argument(w + ": expected polytropic or thermal, got '" + item + "'");
                                        }
                                      },
                                      nullptr};
  return t;
}

}  // namespace

void read_parameter_file(const std::string& path, ParameterFile& out) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("parameter file " + path + ": cannot be opened");
  std::map<std::string, Field> table = field_table(out);
  std::map<std::string, int> seen;
  std::string line;
  int lineno = 0;
  out.reals.clear();
  while (std::getline(in, line)) {
    ++lineno;
    const std::string text = trim(line);
    if (text.empty() || text[0] == '#') continue;
    const std::string where = path + ":" + std::to_string(lineno);
    const size_t eq = text.find('=');
    if (eq == std::string::npos) throw std::invalid_argument(where + ": expected 'key = value', got '" + text + "'");
    const std::string key = trim(text.substr(0, eq)), value = trim(text.substr(eq + 1));
    const auto it = table.find(key);
    if (it == table.end()) throw std::invalid_argument(where + ": unknown key '" + key + "'");
    if (seen.count(key)) throw std::invalid_argument(where + ": key '" + key + "' repeats line " + std::to_string(seen[key]));
    seen[key] = lineno;
    it->second.parse(value, where + " (" + key + ")");
    if (it->second.real) out.reals.push_back(RealField{key, it->second.real});
  }
  for (const auto& [key, field] : table)
    if (!seen.count(key)) throw std::invalid_argument("parameter file " + path + ": key '" + key + "' is missing");
  if (out.model != "roll-plane") throw std::invalid_argument("parameter file " + path + ": model '" + out.model + "': expected roll-plane");
  if (out.fidelity != "incompressible" && out.fidelity != "compressible")
    throw std::invalid_argument("parameter file " + path + ": fidelity '" + out.fidelity +
                                "': expected incompressible or compressible");
}

}  // namespace hydrolink::fmi
