#include "hydrolink/runs/simulate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>
#include <sstream>
#include <stdexcept>

#include "hydrolink/core/errors.hpp"
#include "hydrolink/runs/grid_run.hpp"
#include "hydrolink/runs/vehicle_system.hpp"

namespace hydrolink {

namespace {

Result allocate(const VehicleModel& model, Fidelity fidelity, size_t n) {
  Result r;
  r.fidelity = fidelity;
  r.t.resize(n);
  const bool comp = fidelity == Fidelity::kCompressible;
  const int ns = model.num_stations(), nq = model.num_coordinates();
  const int npipe = comp ? static_cast<int>(model.compressible().pipe_branches().size())
                         : static_cast<int>(model.hydraulics().pipe_nodes().size());
  r.hydraulic_state.resize(n, comp ? model.compressible().num_states() : 0);
  r.levelled_volume.resize(n, comp ? 0 : model.levelling_states());
  r.pipe_flow.resize(n, npipe);
  r.pipe_reynolds.resize(n, npipe);
  r.fluid_mass.resize(n, comp ? model.compressible().num_circuits() : 0);
  for (RowMatrix* m : {&r.q, &r.qd, &r.qdd}) m->resize(n, nq);
  for (RowMatrix* m : {&r.z, &r.zd, &r.p1, &r.p2, &r.p3, &r.gas_volume, &r.orifice_flow, &r.strut_force,
                       &r.tyre_force, &r.road, &r.gas_temperature})
    m->resize(n, ns);
  r.lateral.resize(n);
  r.longitudinal.resize(n);
  r.damper_stage.resize(n, ns);
  r.cavitating.resize(n, ns);
  r.in_contact.resize(n, ns);
  return r;
}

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

void record_compressible(const VehicleModel& model, const VehicleModel::Workspace& ws, const double* h, Result& r,
                         Eigen::Index row) {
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
  for (int i = 0; i < net.num_states(); ++i) r.hydraulic_state(row, i) = h[i];
}

// Every array of the result by name, for the non-finite check and for truncate().
struct Outputs {
  std::pair<const char*, RowMatrix*> matrices[19];
  std::pair<const char*, Eigen::VectorXd*> vectors[2];
  explicit Outputs(Result& r)
      : matrices{{"q", &r.q}, {"qd", &r.qd}, {"qdd", &r.qdd}, {"z", &r.z}, {"zd", &r.zd}, {"p1", &r.p1},
                 {"p2", &r.p2}, {"p3", &r.p3}, {"gas_volume", &r.gas_volume}, {"orifice_flow", &r.orifice_flow},
                 {"strut_force", &r.strut_force}, {"tyre_force", &r.tyre_force}, {"road", &r.road},
                 {"hydraulic_state", &r.hydraulic_state}, {"pipe_flow", &r.pipe_flow},
                 {"pipe_reynolds", &r.pipe_reynolds}, {"gas_temperature", &r.gas_temperature},
                 {"fluid_mass", &r.fluid_mass}, {"levelled_volume", &r.levelled_volume}},
        vectors{{"lateral", &r.lateral}, {"longitudinal", &r.longitudinal}} {}
};

// Never a silent NaN: every output of the row is finite, or the run fails here. One
// product per value finds any inf or NaN (x * 0 is NaN for both) without a branch each;
// only then is the culprit looked for, to name it.
void check_finite(Result& r, Eigen::Index row, double t, const double* y, int n) {
  const Outputs out(r);
  double probe = 0.0;
  for (const auto& [name, m] : out.matrices) {
    const double* v = m->data() + row * m->cols();
    for (Eigen::Index c = 0; c < m->cols(); ++c) probe += v[c] * 0.0;
  }
  for (const auto& [name, v] : out.vectors) probe += (*v)[row] * 0.0;
  if (probe == 0.0) return;
  std::ostringstream os;
  os.precision(10);
  for (const auto& [name, m] : out.matrices)
    for (Eigen::Index c = 0; c < m->cols() && os.tellp() == 0; ++c)
      if (!std::isfinite((*m)(row, c))) os << "output " << name << "[" << c << "] = " << (*m)(row, c);
  for (const auto& [name, v] : out.vectors)
    if (os.tellp() == 0 && !std::isfinite((*v)[row])) os << "input " << name << " = " << (*v)[row];
  os << " is not finite (the inputs or parameters drive the model beyond floating-point range)";
  detail::throw_run_failure("NON_FINITE_OUTPUT", t, y, n, nullptr, os.str(), "");
}

// One output row: the state, the derived outputs of one more right-hand-side evaluation
// (counted by the caller in stats.rhs_evals), the non-finite check.
void record(const VehicleModel& model, const Excitation& ex, VehicleSystem& sys, double t, const double* y,
            Result& r, Eigen::Index row, double* ydot) {
  if (sys.rhs(t, y, ydot) != 0)
    detail::throw_run_failure("RHS_DOMAIN", t, y, sys.size(), nullptr, sys.failure_cause(), "");
  const VehicleModel::Workspace& ws = sys.workspace();
  const StaticEquilibrium& eq = model.equilibrium();
  const int nq = model.num_coordinates(), nm = model.mechanical_states();
  r.t[row] = t;
  for (int i = 0; i < nq; ++i) {
    r.q(row, i) = y[i];
    r.qd(row, i) = y[nq + i];
    r.qdd(row, i) = ydot[nq + i];
  }
  if (sys.fidelity() == Fidelity::kCompressible) record_compressible(model, ws, y + nm, r, row);
  else record_incompressible(model, ws, r, row);
  for (Eigen::Index c = 0; c < r.levelled_volume.cols(); ++c) r.levelled_volume(row, c) = y[nm + c];
  const Eigen::VectorXd& force = sys.fidelity() == Fidelity::kCompressible ? ws.comp.force : ws.hyd.force;
  model.tyre_forces(ex, t, y, r.tyre_force.row(row).data());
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
    // -static exactly off the ground (the contact law's value there): the sum is then 0.
    r.in_contact(row, s) = r.tyre_force(row, s) + eq.tyre_load[s] > 0.0;
  }
  r.lateral[row] = ex.lateral ? ex.lateral->evaluate(t) : 0.0;
  r.longitudinal[row] = ex.longitudinal ? ex.longitudinal->evaluate(t) : 0.0;
  check_finite(r, row, t, y, sys.size());
}

// Keeps the first n rows of every array (a failed run's prefix).
void truncate(Result& r, Eigen::Index n) {
  r.t.conservativeResize(n);
  for (const auto& [name, m] : Outputs(r).matrices) m->conservativeResize(n, Eigen::NoChange);
  for (const auto& [name, v] : Outputs(r).vectors) v->conservativeResize(n);
  r.damper_stage.conservativeResize(n, Eigen::NoChange);
  r.cavitating.conservativeResize(n, Eigen::NoChange);
  r.in_contact.conservativeResize(n, Eigen::NoChange);
}

}  // namespace

Result simulate(const VehicleModel& model, const Excitation& excitation, const std::vector<double>& times,
                const SolverOptions& options, const std::vector<double>& y0_in, OnError on_error, Fidelity fidelity) {
  const auto start = std::chrono::steady_clock::now();
  check_output_times(times);
  const SolverOptions opt = run_options(model, excitation, options, fidelity);
  const int n = model.state_size(fidelity);
  std::vector<double> y = model.rest_state(fidelity);
  set_initial_state(y, y0_in, model.mechanical_states());  // q, qd set the mechanics, the hydraulics start at rest

  VehicleSystem sys(model, excitation, fidelity);
  Result res = allocate(model, fidelity, times.size());
  std::vector<double> ydot(n, 0.0);  // scratch for record()
  Eigen::Index recorded = 0;         // rows filled so far: the prefix a failed run keeps
  long record_evals = 0;             // record()'s own right-hand-side evaluations
  try {
    run_on_grid(sys, opt, times, excitation.kinks(), y,
                [&](size_t k, double t, const double* yy) {
                  ++record_evals;
                  record(model, excitation, sys, t, yy, res, static_cast<Eigen::Index>(k), ydot.data());
                  recorded = static_cast<Eigen::Index>(k) + 1;
                },
                res.stats);
  } catch (const SimulationError& e) {
    if (on_error == OnError::kRaise) throw;
    res.complete = false;
    res.failure = Result::Failure{e.what(), e.t(), e.flag(), e.state()};
    truncate(res, recorded);
  }
  res.stats.rhs_evals += record_evals;
  res.stats.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

}  // namespace hydrolink
