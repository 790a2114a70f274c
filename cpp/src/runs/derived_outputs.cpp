#include "hydrolink/runs/derived_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "hydrolink/core/errors.hpp"

namespace hydrolink {

// Every derived array once. Adding one: its member in Result (simulate.hpp), its line here
// and its value in derive_row() below; the binding, Python's Result and FullResult, the
// allocation, the non-finite check and truncation follow from this table.
const std::vector<DerivedArray>& derived_arrays() {
  static const std::vector<DerivedArray> table = {
      {"qdd", Width::kCoordinates, &Result::qdd},
      {"z", Width::kStations, &Result::z},
      {"zd", Width::kStations, &Result::zd},
      {"p1", Width::kStations, &Result::p1},
      {"p2", Width::kStations, &Result::p2},
      {"p3", Width::kStations, &Result::p3},
      {"gas_volume", Width::kStations, &Result::gas_volume},
      {"orifice_flow", Width::kStations, &Result::orifice_flow},
      {"strut_force", Width::kStations, &Result::strut_force},
      {"stop_force", Width::kStations, &Result::stop_force},
      {"tyre_force", Width::kStations, &Result::tyre_force},
      {"road", Width::kStations, &Result::road},
      {"pipe_flow", Width::kPipes, &Result::pipe_flow},
      {"pipe_reynolds", Width::kPipes, &Result::pipe_reynolds},
      {"gas_temperature", Width::kStations, &Result::gas_temperature},
      {"fluid_mass", Width::kCircuits, &Result::fluid_mass},
      {"lateral", Width::kOne, &Result::lateral},
      {"longitudinal", Width::kOne, &Result::longitudinal},
      {"damper_stage", Width::kStations, &Result::damper_stage},
      {"cavitating", Width::kStations, &Result::cavitating, true},
      {"in_contact", Width::kStations, &Result::in_contact, true},
  };
  return table;
}

const std::vector<std::string>& state_names() {
  static const std::vector<std::string> names = {"t", "q", "qd", "hydraulic_state", "levelled_volume"};
  return names;
}

OutputSet output_set(const std::vector<std::string>& names) {
  const std::vector<DerivedArray>& table = derived_arrays();
  OutputSet set;
  for (const std::string& name : names) {
    if (std::find(state_names().begin(), state_names().end(), name) != state_names().end()) continue;
    const auto it = std::find_if(table.begin(), table.end(), [&](const DerivedArray& a) { return name == a.name; });
    if (it == table.end()) {
      std::string known;
      for (const DerivedArray& a : table) known += std::string(known.empty() ? "" : ", ") + a.name;
      for (const std::string& s : state_names()) known += ", " + s;
      throw std::invalid_argument("outputs: unknown output '" + name + "' (known: " + known + ")");
    }
    set.set(static_cast<size_t>(it - table.begin()));
  }
  return set;
}

int derived_columns(const VehicleModel& model, Fidelity fidelity, Width width) {
  const bool comp = fidelity == Fidelity::kCompressible;
  switch (width) {
    case Width::kCoordinates: return model.num_coordinates();
    case Width::kStations: return model.num_stations();
    case Width::kPipes:
      return comp ? static_cast<int>(model.compressible().pipe_branches().size())
                  : static_cast<int>(model.hydraulics().pipe_nodes().size());
    case Width::kCircuits: return comp ? model.compressible().num_circuits() : 0;
    case Width::kOne: return 1;
  }
  return 0;
}

namespace {

// Pressures, gas, damper and pipe outputs of one row from the incompressible network.
void record_incompressible(const VehicleModel& model, const VehicleModel::Workspace& ws, Result& r, Eigen::Index row) {
  const IncompressibleNetwork& net = model.hydraulics();
  const StaticEquilibrium& eq = model.equilibrium();
  const CompressibleParams& cp = model.params().compressible;
  const FluidParams& fl = model.params().fluid;
  for (int s = 0; s < model.num_stations(); ++s) {
    r.p1(row, s) = net.chamber_pressure(ws.hyd, s, ChamberKind::kRod);
    r.p2(row, s) = net.chamber_pressure(ws.hyd, s, ChamberKind::kHead);
    const int c = net.strut_circuit(s);
    r.p3(row, s) = ws.hyd.gas_pressure[c];
    r.gas_volume(row, s) = ws.hyd.gas_volume[c];
    // Polytropic gas: T / T_rest = p V / (p V)_rest.
    r.gas_temperature(row, s) = cp.gas_temperature * ws.hyd.gas_pressure[c] * ws.hyd.gas_volume[c] /
                                (eq.gas_pressure[c] * eq.gas_volume[c]);
    const int d = net.strut_damper_node(s);
    r.orifice_flow(row, s) = d >= 0 ? ws.hyd.node_flow[d] : 0.0;
    r.damper_stage(row, s) = d >= 0 ? ws.hyd.node_stage[d] : 1;
    r.cavitating(row, s) = std::min(r.p1(row, s), r.p2(row, s)) < cp.vapour_pressure;
  }
  const std::vector<int>& pipes = net.pipe_nodes();
  for (size_t k = 0; k < pipes.size(); ++k) {
    const double q = ws.hyd.node_flow[pipes[k]], d = net.netlist_link(pipes[k]).pipe.diameter;
    r.pipe_flow(row, k) = q;
    r.pipe_reynolds(row, k) = fl.density * std::fabs(q) / (0.25 * M_PI * d * d) * d / fl.viscosity;
  }
}

void record_compressible(const VehicleModel& model, const VehicleModel::Workspace& ws, Result& r, Eigen::Index row) {
  const CompressibleNetwork& net = model.compressible();
  const CompressibleNetwork::Workspace& w = ws.comp;
  const double pa = model.params().fluid.atmospheric_pressure, pv = net.params().vapour_pressure;
  for (int s = 0; s < model.num_stations(); ++s) {
    const int hn = net.chamber_node(s, ChamberKind::kHead), rn = net.chamber_node(s, ChamberKind::kRod);
    r.p2(row, s) = hn >= 0 ? w.node_pressure[hn] : pa;
    r.p1(row, s) = rn >= 0 ? w.node_pressure[rn] : pa;
    const int c = net.strut_circuit(s);
    r.p3(row, s) = w.gas_pressure[c];
    r.gas_volume(row, s) = w.gas_volume[c];
    r.gas_temperature(row, s) = w.gas_temperature[c];
    const int b = net.strut_damper_branch(s);
    r.orifice_flow(row, s) = b >= 0 ? w.branch_flow[b] : 0.0;
    r.damper_stage(row, s) = b >= 0 ? net.damper_stage(w, b) : 1;
    r.cavitating(row, s) = std::min(r.p1(row, s), r.p2(row, s)) < pv;
  }
  const std::vector<int>& pipes = net.pipe_branches();
  for (size_t k = 0; k < pipes.size(); ++k) {
    r.pipe_flow(row, k) = w.branch_flow[pipes[k]];
    r.pipe_reynolds(row, k) = w.branch_reynolds[pipes[k]];
  }
  net.circuit_mass(w, r.fluid_mass.row(row).data());
}

// Every derived value of one sample into row `row` of r (all of r's derived arrays sized),
// from the workspace of the right-hand-side evaluation at time t and its ydot.
void derive_row(const VehicleModel& model, const Excitation& ex, const VehicleModel::Workspace& ws, Fidelity fidelity,
                double t, const double* ydot, Result& r, Eigen::Index row) {
  const StaticEquilibrium& eq = model.equilibrium();
  const int nq = model.num_coordinates();
  for (int i = 0; i < nq; ++i) r.qdd(row, i) = ydot[nq + i];
  if (fidelity == Fidelity::kCompressible) record_compressible(model, ws, r, row);
  else record_incompressible(model, ws, r, row);
  const Eigen::VectorXd& force = fidelity == Fidelity::kCompressible ? ws.comp.force : ws.hyd.force;
  for (int a = 0; a < model.num_axles(); ++a) {
    PerSide xt, xtd;
    ex.axle_road(a, t, xt, xtd);
    r.road(row, 2 * a) = xt[kLeft];
    r.road(row, 2 * a + 1) = xt[kRight];
  }
  for (int s = 0; s < model.num_stations(); ++s) {
    r.z(row, s) = ws.z[s] - eq.deflection[s];
    r.zd(row, s) = ws.zd[s];
    r.strut_force(row, s) = model.struts_at(s) * (force[s] - model.static_force()[s]);
    r.stop_force(row, s) = model.struts_at(s) * ws.stop[s];  // all struts of the station
    r.tyre_force(row, s) = ws.tyre[s];  // the evaluation's own, as tyre_forces() gives them
    // -static exactly off the ground (the contact law's value there): the sum is then 0.
    r.in_contact(row, s) = r.tyre_force(row, s) + eq.tyre_load[s] > 0.0;
  }
  r.lateral(row, 0) = ex.lateral ? ex.lateral->evaluate(t) : 0.0;
  r.longitudinal(row, 0) = ex.longitudinal ? ex.longitudinal->evaluate(t) : 0.0;
}

}  // namespace

DerivedRecorder::DerivedRecorder(const VehicleModel& model, const Excitation& excitation, VehicleSystem& system,
                                 const OutputSet& outputs)
    : model_(model), ex_(excitation), sys_(system), ydot_(system.size(), 0.0) {
  const std::vector<DerivedArray>& table = derived_arrays();
  for (size_t i = 0; i < table.size(); ++i)
    if (outputs[i]) {
      outputs_.set(i);
      chosen_.push_back(&table[i]);
    }
  none_ = chosen_.empty();
  every_ = chosen_.size() == table.size();
  scratch_.fidelity = system.fidelity();
  for (const DerivedArray& a : table) {
    const int cols = derived_columns(model, system.fidelity(), a.width);
    if (a.real) (scratch_.*a.real).setZero(1, cols);
    else (scratch_.*a.integer).setZero(1, cols);
  }
}

void DerivedRecorder::allocate(Result& r, Eigen::Index n) const {
  for (const DerivedArray* a : chosen_) {
    const int cols = derived_columns(model_, sys_.fidelity(), a->width);
    if (a->real) (r.*a->real).resize(n, cols);
    else (r.*a->integer).resize(n, cols);
  }
  r.derived |= outputs_;
}

void DerivedRecorder::record(double t, const double* y, Result& r, Eigen::Index row) {
  if (none_) return;
  if (sys_.rhs(t, y, ydot_.data()) != 0)
    detail::throw_run_failure("RHS_DOMAIN", t, y, sys_.size(), nullptr, sys_.failure_cause(), "");
  // Every array asked for (the lazy path's and outputs="all"'s case): straight into r's row,
  // no copy; else into one row of every array, then the chosen ones copied. Their
  // finiteness is checked afterwards over all rows at once (first_non_finite).
  if (every_) {
    derive_row(model_, ex_, sys_.workspace(), sys_.fidelity(), t, ydot_.data(), r, row);
    return;
  }
  derive_row(model_, ex_, sys_.workspace(), sys_.fidelity(), t, ydot_.data(), scratch_, 0);
  for (const DerivedArray* a : chosen_) {
    if (a->real) (r.*a->real).row(row) = (scratch_.*a->real).row(0);
    else (r.*a->integer).row(row) = (scratch_.*a->integer).row(0);
  }
}

namespace {

// No inf or NaN among n contiguous values: an exponent of all ones marks both. Integer
// operations only, so the loop vectorises (a floating-point test would need reassociation).
bool all_finite(const double* p, Eigen::Index n) {
  constexpr std::uint64_t kExponent = 0x7ff0000000000000ULL;
  std::uint64_t bad = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    std::uint64_t u;
    std::memcpy(&u, p + i, sizeof u);
    bad |= static_cast<std::uint64_t>((u & kExponent) == kExponent);
  }
  return bad == 0;
}

}  // namespace

Eigen::Index DerivedRecorder::first_non_finite(const Result& r, Eigen::Index n) const {
  // Never a silent NaN: one vectorised pass per array over the rows written (contiguous:
  // row-major) finds whether any value is not finite; only then is the first such row looked for.
  Eigen::Index first = -1;
  for (const DerivedArray* a : chosen_) {
    if (!a->real) continue;
    const RowMatrix& m = r.*a->real;
    if (all_finite(m.data(), n * m.cols())) continue;
    const auto rows = m.topRows(n);
    for (Eigen::Index k = 0; k < (first < 0 ? n : first); ++k)
      if (!rows.row(k).allFinite()) {
        first = k;
        break;
      }
  }
  return first;
}

SimulationError DerivedRecorder::non_finite_error(const Result& r, const Result& states, Eigen::Index row) const {
  std::ostringstream os;
  os.precision(10);
  for (const DerivedArray* a : chosen_) {
    if (!a->real) continue;
    const RowMatrix& m = r.*a->real;
    for (Eigen::Index c = 0; c < m.cols() && os.tellp() == 0; ++c)
      if (!std::isfinite(m(row, c))) {
        if (a->width == Width::kOne) os << "input " << a->name << " = " << m(row, c);
        else os << "output " << a->name << "[" << c << "] = " << m(row, c);
      }
  }
  os << " is not finite (the inputs or parameters drive the model beyond floating-point range)";
  std::vector<double> y(sys_.size());
  state_row(model_, states, row, y.data());
  try {
    detail::throw_run_failure("NON_FINITE_OUTPUT", states.t[row], y.data(), sys_.size(), nullptr, os.str(), "");
  } catch (const SimulationError& e) {
    return e;
  }
}

void state_row(const VehicleModel& model, const Result& r, Eigen::Index k, double* y) {
  const int nq = model.num_coordinates(), nm = model.mechanical_states();
  const RowMatrix& extra = r.fidelity == Fidelity::kCompressible ? r.hydraulic_state : r.levelled_volume;
  for (int i = 0; i < nq; ++i) {
    y[i] = r.q(k, i);
    y[nq + i] = r.qd(k, i);
  }
  for (Eigen::Index i = 0; i < extra.cols(); ++i) y[nm + i] = extra(k, i);
}

void derive_outputs(const VehicleModel& model, const Excitation& excitation, Result& r, const OutputSet& outputs) {
  const OutputSet missing = outputs & ~r.derived;
  if (missing.none()) return;
  excitation.check(model.num_axles());
  VehicleSystem sys(model, excitation, r.fidelity);
  const int n = sys.size(), nq = model.num_coordinates(), nm = model.mechanical_states();
  const Eigen::Index rows = r.t.size();
  const RowMatrix& extra = r.fidelity == Fidelity::kCompressible ? r.hydraulic_state : r.levelled_volume;
  if (r.q.rows() != rows || r.qd.rows() != rows || r.q.cols() != nq || extra.rows() != rows || extra.cols() != n - nm)
    throw std::invalid_argument("derive_outputs: the result's states do not fit this model and fidelity");
  // Every array is derived (one evaluation gives them all; writing them straight into
  // `out` costs less than copying the missing ones out of a scratch row), the missing ones kept.
  OutputSet every;
  for (size_t i = 0; i < derived_arrays().size(); ++i) every.set(i);
  DerivedRecorder rec(model, excitation, sys, every);
  Result out;  // filled apart: r is unchanged if a sample fails
  rec.allocate(out, rows);
  std::vector<double> y(n);
  Eigen::Index done = 0;
  try {
    for (; done < rows; ++done) {
      state_row(model, r, done, y.data());
      rec.record(r.t[done], y.data(), out, done);
    }
  } catch (const SimulationError&) {
    // An earlier sample's value that is not finite is the first failure.
    const Eigen::Index bad = rec.first_non_finite(out, done);
    if (bad >= 0) throw rec.non_finite_error(out, r, bad);
    throw;
  }
  const Eigen::Index bad = rec.first_non_finite(out, rows);
  if (bad >= 0) throw rec.non_finite_error(out, r, bad);
  const std::vector<DerivedArray>& table = derived_arrays();
  for (size_t i = 0; i < table.size(); ++i) {
    if (!missing[i]) continue;
    if (table[i].real) (r.*table[i].real).swap(out.*table[i].real);
    else (r.*table[i].integer).swap(out.*table[i].integer);
  }
  r.derived |= missing;
}

}  // namespace hydrolink
