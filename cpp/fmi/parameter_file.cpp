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

// A measured curve: comma-separated reals (not FMU parameters: the table's length is fixed
// by the file, and a variable per sample would make no sense to an importer).
void add_real_list(std::map<std::string, Field>& t, const std::string& key, std::vector<double>* v) {
  t[key] = Field{[v](const std::string& s, const std::string& w) {
                   v->clear();
                   std::stringstream in(s);
                   std::string item;
                   while (std::getline(in, item, ','))
                     v->push_back(parse_real(trim(item), w + "[" + std::to_string(v->size()) + "]"));
                 },
                 nullptr};
}

void add_string(std::map<std::string, Field>& t, const std::string& key, std::string* v) {
  t[key] = Field{[v](const std::string& s, const std::string&) { *v = s; }, nullptr};
}

void add_enum_kind(std::map<std::string, Field>& t, const std::string& key, DamperKind* k) {
  t[key] = Field{[k](const std::string& x, const std::string& w) {
                   if (x == "fixed") *k = DamperKind::kFixed;
                   else if (x == "multistage") *k = DamperKind::kMultiStage;
                   else if (x == "table") *k = DamperKind::kTable;
                   else throw std::invalid_argument(w + ": expected fixed, multistage or table, got '" + x + "'");
                 },
                 nullptr};
}

// The struct groups both models share, under a key prefix ("struts[left].", "vehicle.fluid.").
void add_strut(std::map<std::string, Field>& t, const std::string& pre, StrutParams& st) {
  for (auto [k, p] : {std::pair{"head_area", &st.head_area}, {"rod_side_area", &st.rod_side_area},
                      {"gas_volume", &st.gas_volume}, {"static_pressure", &st.static_pressure},
                      {"orifice_area", &st.orifice_area}, {"bump_travel", &st.bump_travel},
                      {"rebound_travel", &st.rebound_travel}, {"stop_stiffness", &st.stop_stiffness},
                      {"stop_cubic_stiffness", &st.stop_cubic_stiffness}, {"stop_damping", &st.stop_damping}})
    add_real(t, pre + k, p);
}

void add_damper(std::map<std::string, Field>& t, const std::string& pre, DamperSpec& ds) {
  add_enum_kind(t, pre + "kind", &ds.kind);
  MultiStageParams& m = ds.multistage;
  for (auto [k, p] : {std::pair{"stage1_area", &m.stage1_area}, {"open_area", &m.open_area},
                      {"crack_pressure", &m.crack_pressure}, {"open_pressure", &m.open_pressure},
                      {"rebound_crack_pressure", &m.rebound_crack_pressure},
                      {"rebound_open_pressure", &m.rebound_open_pressure}, {"tuning", &m.tuning},
                      {"smoothing", &m.smoothing}})
    add_real(t, pre + "multistage." + k, p);
  add_real_list(t, pre + "table.velocity", &ds.table.velocity);
  add_real_list(t, pre + "table.force", &ds.table.force);
}

void add_fluid(std::map<std::string, Field>& t, const std::string& pre, FluidParams& fl) {
  for (auto [k, p] : {std::pair{"density", &fl.density}, {"viscosity", &fl.viscosity},
                      {"discharge_coefficient", &fl.discharge_coefficient},
                      {"polytropic_index", &fl.polytropic_index}, {"atmospheric_pressure", &fl.atmospheric_pressure}})
    add_real(t, pre + k, p);
}

void add_pipe(std::map<std::string, Field>& t, const std::string& pre, PipeParams& p) {
  add_real(t, pre + "length", &p.length);
  add_real(t, pre + "diameter", &p.diameter);
}

void add_compressible(std::map<std::string, Field>& t, const std::string& pre, CompressibleParams& c) {
  for (auto [k, p] : {std::pair{"bulk_modulus", &c.bulk_modulus}, {"wall_bulk_modulus", &c.wall_bulk_modulus},
                      {"air_fraction", &c.air_fraction}, {"air_polytropic_index", &c.air_polytropic_index},
                      {"vapour_pressure", &c.vapour_pressure}, {"head_column", &c.head_column},
                      {"rod_column", &c.rod_column}, {"head_dead_volume", &c.head_dead_volume},
                      {"rod_dead_volume", &c.rod_dead_volume},
                      {"orifice_transition_pressure", &c.orifice_transition_pressure},
                      {"orifice_laminar_coefficient", &c.orifice_laminar_coefficient},
                      {"valve_time_constant", &c.valve_time_constant}, {"inertance_factor", &c.inertance_factor},
                      {"laminar_reynolds", &c.laminar_reynolds}, {"turbulent_reynolds", &c.turbulent_reynolds},
                      {"entry_loss", &c.entry_loss}, {"exit_loss", &c.exit_loss},
                      {"heat_capacity_ratio", &c.heat_capacity_ratio},
                      {"thermal_time_constant", &c.thermal_time_constant}, {"gas_temperature", &c.gas_temperature}})
    add_real(t, pre + k, p);
  add_int(t, pre + "pipe_segments", &c.pipe_segments);
  add_bool(t, pre + "turbulent_friction", &c.turbulent_friction);
  // gas_model: one name per accumulator, comma-separated ("polytropic", "thermal").
  t[pre + "gas_model"] = Field{[&c](const std::string& x, const std::string& w) {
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
}

void add_header(std::map<std::string, Field>& t, ParameterFile& f, std::string& name, std::string& layout) {
  add_string(t, "model", &f.model);
  add_string(t, "fidelity", &f.fidelity);
  add_string(t, "guid", &f.guid);
  add_string(t, "tunable", &f.tunable);
  add_string(t, "name", &name);
  add_string(t, "layout", &layout);
}

// Every field of the roll plane's file, by key: the one list of the Design's fields on the C++ side.
std::map<std::string, Field> roll_plane_table(ParameterFile& f) {
  std::map<std::string, Field> t;
  Design& d = f.design;
  add_header(t, f, d.name, d.layout);
  VehicleParams& v = d.vehicle;
  for (auto [k, p] : {std::pair{"sprung_mass", &v.sprung_mass}, {"unsprung_mass", &v.unsprung_mass},
                      {"sprung_inertia", &v.sprung_inertia}, {"unsprung_inertia", &v.unsprung_inertia},
                      {"roll_centre_height", &v.roll_centre_height}, {"gravity", &v.gravity},
                      {"anti_roll_stiffness", &v.anti_roll_stiffness},
                      {"tyre_contact_smoothing", &v.tyre_contact_smoothing}})
    add_real(t, std::string("vehicle.") + k, p);
  for (int s = 0; s < 2; ++s) {
    const std::string side = std::string("[") + side_name(s) + "]";
    for (auto [k, p] : {std::pair{"tyre_stiffness", &v.tyre_stiffness}, {"tyre_damping", &v.tyre_damping},
                        {"strut_half_track", &v.strut_half_track}, {"tyre_half_track", &v.tyre_half_track}})
      add_real(t, std::string("vehicle.") + k + side, &(*p)[s]);
    add_strut(t, "struts" + side + ".", d.struts[s]);
    add_damper(t, "dampers" + side + ".", d.dampers[s]);
  }
  add_int(t, "vehicle.struts_per_side", &v.struts_per_side);
  add_bool(t, "vehicle.gravity_roll_moment", &v.gravity_roll_moment);
  add_bool(t, "vehicle.tyre_lift_off", &v.tyre_lift_off);
  add_fluid(t, "fluid.", d.fluid);
  add_pipe(t, "pipe.", d.pipe);
  add_compressible(t, "compressible.", d.compressible);
  return t;
}

constexpr size_t kMaxListSize = 64;  // circuits, nodes per circuit: a bound on a bad file's allocation

// The full vehicle's file (FullDesign, full_vehicle_presets.hpp): keys are its struct paths
// ("vehicle.axles[front].tyre_stiffness[left]", "vehicle.struts[RL].head_area",
// "circuits[0].nodes[1].link.pipe.length"). The axles' names ("vehicle.axle_names = front,
// rear") and the lists' sizes ("circuits.size", "circuits[i].nodes.size") are read first
// (read_parameter_file) and fix the keys.
std::map<std::string, Field> full_vehicle_table(ParameterFile& f) {
  std::map<std::string, Field> t;
  FullDesign& d = f.full;
  add_header(t, f, d.name, d.layout);
  FullVehicleParams& v = d.vehicle;
  for (auto [k, p] : {std::pair{"body_mass", &v.body_mass}, {"pitch_inertia", &v.pitch_inertia},
                      {"roll_inertia", &v.roll_inertia}, {"wheelbase", &v.wheelbase}, {"cg_to_front", &v.cg_to_front},
                      {"roll_centre_height", &v.roll_centre_height}, {"pitch_centre_height", &v.pitch_centre_height},
                      {"gravity", &v.gravity}, {"levelling_time_constant", &v.levelling_time_constant},
                      {"tyre_contact_smoothing", &v.tyre_contact_smoothing}})
    add_real(t, std::string("vehicle.") + k, p);
  add_bool(t, "vehicle.gravity_moments", &v.gravity_moments);
  add_bool(t, "vehicle.tyre_lift_off", &v.tyre_lift_off);
  const auto read_first = [](const std::string&, const std::string&) {};  // read before the table was built
  t["vehicle.axle_names"] = Field{read_first, nullptr};
  const size_t na = v.axles.size();
  for (size_t a = 1; a + 1 < na; ++a)
    add_real(t, "vehicle.axle_distance[" + v.axle_names[a] + "]", &v.axle_distance[a - 1]);
  for (size_t a = 0; a < na; ++a) {
    AxleParams& ax = v.axles[a];
    const std::string pre = "vehicle.axles[" + v.axle_names[a] + "].";
    for (auto [k, p] : {std::pair{"mass", &ax.mass}, {"roll_inertia", &ax.roll_inertia},
                        {"anti_roll_stiffness", &ax.anti_roll_stiffness}})
      add_real(t, pre + k, p);
    for (int s = 0; s < 2; ++s) {
      const std::string side = std::string("[") + side_name(s) + "]";
      for (auto [k, p] : {std::pair{"tyre_stiffness", &ax.tyre_stiffness}, {"tyre_damping", &ax.tyre_damping},
                          {"strut_half_track", &ax.strut_half_track}, {"tyre_half_track", &ax.tyre_half_track}})
        add_real(t, pre + k + side, &(*p)[s]);
    }
    add_int(t, pre + "struts_per_station", &ax.struts_per_station);
  }
  const std::vector<std::string> stations = station_names(v.axle_names);
  v.struts.resize(stations.size());
  d.dampers.resize(stations.size());
  for (size_t s = 0; s < stations.size(); ++s) {
    add_strut(t, "vehicle.struts[" + stations[s] + "].", v.struts[s]);
    add_damper(t, "dampers[" + stations[s] + "].", d.dampers[s]);
  }
  add_fluid(t, "vehicle.fluid.", v.fluid);
  add_compressible(t, "vehicle.compressible.", v.compressible);
  add_pipe(t, "pipe.", d.pipe);
  const auto& sized = read_first;
  t["circuits.size"] = Field{sized, nullptr};
  for (size_t i = 0; i < d.circuits.size(); ++i) {
    Circuit& c = d.circuits[i];
    const std::string pre = "circuits[" + std::to_string(i) + "].";
    add_real(t, pre + "gas_volume", &c.gas_volume);
    add_real(t, pre + "gas_pressure", &c.gas_pressure);
    t[pre + "nodes.size"] = Field{sized, nullptr};
    for (size_t j = 0; j < c.nodes.size(); ++j) {
      CircuitNode& n = c.nodes[j];
      const std::string np = pre + "nodes[" + std::to_string(j) + "].";
      add_int(t, np + "chamber.strut", &n.chamber.strut);
      t[np + "chamber.kind"] = Field{[&n](const std::string& x, const std::string& w) {
                                       if (x == "head") n.chamber.kind = ChamberKind::kHead;
                                       else if (x == "rod") n.chamber.kind = ChamberKind::kRod;
                                       else throw std::invalid_argument(w + ": expected head or rod, got '" + x + "'");
                                     },
                                     nullptr};
      add_int(t, np + "parent", &n.parent);
      t[np + "link.kind"] = Field{[&n](const std::string& x, const std::string& w) {
                                    if (x == "orifice") n.link.kind = LinkKind::kOrifice;
                                    else if (x == "pipe") n.link.kind = LinkKind::kPipe;
                                    else throw std::invalid_argument(w + ": expected orifice or pipe, got '" + x + "'");
                                  },
                                  nullptr};
      add_int(t, np + "link.damper", &n.link.damper);
      add_pipe(t, np + "link.pipe.", n.link.pipe);
    }
  }
  return t;
}

struct RawLine {
  std::string key, value, where;
  int lineno;
};

// A list's size from its ".size" line (0 when the file has none: the key check names it).
size_t list_size(const std::vector<RawLine>& lines, const std::string& key) {
  for (const RawLine& l : lines)
    if (l.key == key) {
      const double x = parse_real(l.value, l.where + " (" + key + ")");
      if (x != std::floor(x) || x < 0 || x > static_cast<double>(kMaxListSize))
        throw std::invalid_argument(l.where + " (" + key + "): expected an integer in [0, " + std::to_string(kMaxListSize) +
                                    "], got '" + l.value + "'");
      return static_cast<size_t>(x);
    }
  return 0;
}

}  // namespace

void read_parameter_file(const std::string& path, ParameterFile& out) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("parameter file " + path + ": cannot be opened");
  std::vector<RawLine> lines;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    const std::string text = trim(line);
    if (text.empty() || text[0] == '#') continue;
    const std::string where = path + ":" + std::to_string(lineno);
    const size_t eq = text.find('=');
    if (eq == std::string::npos) throw std::invalid_argument(where + ": expected 'key = value', got '" + text + "'");
    lines.push_back(RawLine{trim(text.substr(0, eq)), trim(text.substr(eq + 1)), where, lineno});
  }
  std::string model;
  for (const RawLine& l : lines)
    if (l.key == "model") model = l.value;
  if (model != "roll-plane" && model != "full-vehicle")
    throw std::invalid_argument("parameter file " + path + ": model '" + model + "': expected roll-plane or full-vehicle");
  if (model == "full-vehicle") {
    FullVehicleParams& v = out.full.vehicle;
    v.axle_names.clear();
    for (const RawLine& l : lines)
      if (l.key == "vehicle.axle_names") {
        std::stringstream names(l.value);
        for (std::string n; std::getline(names, n, ',');) v.axle_names.push_back(trim(n));
        if (v.axle_names.size() < 2 || v.axle_names.size() > static_cast<size_t>(kMaxAxles))
          throw std::invalid_argument(l.where + " (vehicle.axle_names): expected 2 to " + std::to_string(kMaxAxles) +
                                      " comma-separated names, got '" + l.value + "'");
      }
    if (v.axle_names.empty()) v.axle_names = {"front", "rear"};  // the key check names the missing line
    v.axles.assign(v.axle_names.size(), AxleParams{});
    v.axle_distance.assign(v.axle_names.size() - 2, 0.0);
    out.full.circuits.assign(list_size(lines, "circuits.size"), Circuit{});
    for (size_t i = 0; i < out.full.circuits.size(); ++i)
      out.full.circuits[i].nodes.assign(list_size(lines, "circuits[" + std::to_string(i) + "].nodes.size"), CircuitNode{});
  }
  std::map<std::string, Field> table = model == "roll-plane" ? roll_plane_table(out) : full_vehicle_table(out);
  std::map<std::string, int> seen;
  out.reals.clear();
  for (const RawLine& l : lines) {
    const auto it = table.find(l.key);
    if (it == table.end()) throw std::invalid_argument(l.where + ": unknown key '" + l.key + "'");
    if (seen.count(l.key)) throw std::invalid_argument(l.where + ": key '" + l.key + "' repeats line " + std::to_string(seen[l.key]));
    seen[l.key] = l.lineno;
    it->second.parse(l.value, l.where + " (" + l.key + ")");
    if (it->second.real) out.reals.push_back(RealField{l.key, it->second.real});
  }
  std::stringstream keys(out.tunable);
  for (std::string key; std::getline(keys, key, ',');) {
    key = trim(key);
    if (key.empty()) continue;
    bool found = false;
    for (RealField& f : out.reals)
      if (f.key == key) f.tunable = found = true;
    if (!found) throw std::invalid_argument("parameter file " + path + ": tunable key '" + key + "' is not a real-valued key");
  }
  for (const auto& [key, field] : table)
    if (!seen.count(key)) throw std::invalid_argument("parameter file " + path + ": key '" + key + "' is missing");
  if (out.fidelity != "incompressible" && out.fidelity != "compressible")
    throw std::invalid_argument("parameter file " + path + ": fidelity '" + out.fidelity +
                                "': expected incompressible or compressible");
}

}  // namespace hydrolink::fmi
