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

Result allocate(const RollPlaneModel& model, Fidelity fidelity, size_t n) {
  Result r;
  r.fidelity = fidelity;
  r.t.resize(n);
  const int npipe = fidelity == Fidelity::kCompressible ? static_cast<int>(model.compressible().pipe_branches().size())
                                                        : static_cast<int>(model.hydraulics().pipe_nodes().size());
  r.hydraulic_state.resize(n, model.state_size(fidelity) - kNy);
  r.pipe_flow.resize(n, npipe);
  r.pipe_reynolds.resize(n, npipe);
  r.gas_temperature.resize(n, 2);
  r.fluid_mass.resize(n, fidelity == Fidelity::kCompressible ? model.compressible().num_circuits() : 0);
  r.cavitating.resize(n, 2);
  for (RowMatrix* m : {&r.q, &r.qd, &r.qdd}) m->resize(n, kNq);
  for (RowMatrix* m : {&r.z, &r.zd, &r.p1, &r.p2, &r.p3, &r.gas_volume, &r.orifice_flow, &r.strut_force,
                       &r.tyre_force, &r.road})
    m->resize(n, 2);
  r.lateral.resize(n);
  r.damper_stage.resize(n, 2);
  return r;
}

// Pressures, gas, damper and pipe outputs of one row from the incompressible network.
void record_incompressible(const RollPlaneModel& model, const RollPlaneModel::Workspace& ws, Result& r, Eigen::Index row) {
  const IncompressibleNetwork& net = model.hydraulics();
  const StaticEquilibrium& eq = model.equilibrium();
  const CompressibleParams& cp = model.params().compressible;
  const FluidParams& fl = model.params().fluid;
  for (int s = 0; s < 2; ++s) {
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

void record_compressible(const RollPlaneModel& model, const RollPlaneModel::Workspace& ws, const double* h, Result& r,
                         Eigen::Index row) {
  const CompressibleNetwork& net = model.compressible();
  const CompressibleNetwork::Workspace& w = ws.comp;
  const double pa = model.params().fluid.atmospheric_pressure, pv = net.params().vapour_pressure;
  for (int s = 0; s < 2; ++s) {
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

void record(const RollPlaneModel& model, const Excitation& ex, VehicleSystem& sys, double t, const double* y,
            Result& r, Eigen::Index row, double* ydot) {
  if (sys.rhs(t, y, ydot) != 0) {
    std::ostringstream os;
    os.precision(10);
    os << "simulation failed at t = " << t << " s: " << sys.failure_cause();
    throw SimulationError(os.str(), t, "RHS_DOMAIN", std::vector<double>(y, y + sys.size()));
  }
  const RollPlaneModel::Workspace& ws = sys.workspace();
  const VehicleParams& v = model.params().vehicle;
  const StaticEquilibrium& eq = model.equilibrium();
  r.t[row] = t;
  for (int i = 0; i < kNq; ++i) {
    r.q(row, i) = y[i];
    r.qd(row, i) = y[kNq + i];
    r.qdd(row, i) = ydot[kNq + i];
  }
  PerSide xt{0.0, 0.0}, xtd{0.0, 0.0};
  if (ex.road) ex.road->evaluate(t, xt, xtd);
  const Eigen::Map<const Eigen::Vector4d> q(y), qd(y + kNq);
  if (sys.fidelity() == Fidelity::kCompressible) record_compressible(model, ws, y + kNy, r, row);
  else record_incompressible(model, ws, r, row);
  const Eigen::VectorXd& force = sys.fidelity() == Fidelity::kCompressible ? ws.comp.force : ws.hyd.force;
  for (int s = 0; s < 2; ++s) {
    r.z(row, s) = ws.z[s] - eq.deflection[s];
    r.zd(row, s) = ws.zd[s];
    r.strut_force(row, s) = v.struts_per_side * (force[s] - model.static_force()[s]);
    const Eigen::Matrix<double, 2, 4>& g = model.tyre_kinematics();
    r.tyre_force(row, s) = v.tyre_stiffness[s] * (xt[s] - g.row(s).dot(q)) + v.tyre_damping[s] * (xtd[s] - g.row(s).dot(qd));
    r.road(row, s) = xt[s];
  }
  r.lateral[row] = ex.lateral ? ex.lateral->evaluate(t) : 0.0;
  // Never a silent NaN: every output of the row is finite, or the run fails here.
  const std::pair<const char*, const RowMatrix*> outputs[] = {
      {"q", &r.q}, {"qd", &r.qd}, {"qdd", &r.qdd}, {"z", &r.z}, {"zd", &r.zd}, {"p1", &r.p1}, {"p2", &r.p2},
      {"p3", &r.p3}, {"gas_volume", &r.gas_volume}, {"orifice_flow", &r.orifice_flow},
      {"strut_force", &r.strut_force}, {"tyre_force", &r.tyre_force}, {"road", &r.road},
      {"hydraulic_state", &r.hydraulic_state}, {"pipe_flow", &r.pipe_flow}, {"pipe_reynolds", &r.pipe_reynolds},
      {"gas_temperature", &r.gas_temperature}, {"fluid_mass", &r.fluid_mass}};
  // One product per value finds any inf or NaN (x * 0 is NaN for both) without a branch
  // each; only then is the culprit looked for, to name it.
  double probe = 0.0;
  for (const auto& [name, m] : outputs) {
    const double* v = m->data() + row * m->cols();
    for (Eigen::Index c = 0; c < m->cols(); ++c) probe += v[c] * 0.0;
  }
  if (probe != 0.0) {  // NaN: name the first culprit
    for (const auto& [name, m] : outputs)
      for (Eigen::Index c = 0; c < m->cols(); ++c)
        if (!std::isfinite((*m)(row, c))) {
          std::ostringstream os;
          os.precision(10);
          os << "simulation failed at t = " << t << " s: output " << name << "[" << c << "] = " << (*m)(row, c)
             << " is not finite (the inputs or parameters drive the model beyond floating-point range)";
          throw SimulationError(os.str(), t, "NON_FINITE_OUTPUT", std::vector<double>(y, y + sys.size()));
        }
  }
  if (!std::isfinite(r.lateral[row]))
    throw SimulationError("simulation failed: the lateral input is not finite", t, "NON_FINITE_OUTPUT",
                          std::vector<double>(y, y + sys.size()));
}

// Keeps the first n rows of every array (a failed run's prefix).
void truncate(Result& r, Eigen::Index n) {
  r.t.conservativeResize(n);
  for (RowMatrix* m : {&r.q, &r.qd, &r.qdd, &r.z, &r.zd, &r.p1, &r.p2, &r.p3, &r.gas_volume, &r.orifice_flow,
                       &r.strut_force, &r.tyre_force, &r.road, &r.hydraulic_state, &r.pipe_flow, &r.pipe_reynolds,
                       &r.gas_temperature, &r.fluid_mass})
    m->conservativeResize(n, Eigen::NoChange);
  r.lateral.conservativeResize(n);
  r.damper_stage.conservativeResize(n, Eigen::NoChange);
  r.cavitating.conservativeResize(n, Eigen::NoChange);
}

}  // namespace

Result simulate(const RollPlaneModel& model, const Excitation& excitation, const std::vector<double>& times,
                const SolverOptions& options, const std::vector<double>& y0_in, OnError on_error, Fidelity fidelity) {
  const auto start = std::chrono::steady_clock::now();
  check_output_times(times);
  options.validate();
  check_method(options.method, fidelity == Fidelity::kCompressible, "the compressible fidelity");
  const int n = model.state_size(fidelity);
  std::vector<double> y = model.rest_state(fidelity);
  set_initial_state(y, y0_in, kNy);  // 8 values set the mechanics, the hydraulics start at rest
  SolverOptions opt = options;
  limit_max_step(opt, excitation.max_step());

  VehicleSystem sys(model, excitation, fidelity);
  Result res = allocate(model, fidelity, times.size());
  std::vector<double> ydot(n, 0.0);  // scratch for record()
  Eigen::Index recorded = 0;         // rows filled so far: the prefix a failed run keeps
  try {
    run_on_grid(sys, opt, times, excitation.kinks(), y,
                [&](size_t k, double t, const double* yy) {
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
  res.stats.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

}  // namespace hydrolink
