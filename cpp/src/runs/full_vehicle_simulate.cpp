// One run of the full vehicle: the model as an OdeSystem, the output grid, result arrays.
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "hydrolink/core/errors.hpp"
#include "hydrolink/vehicles/full_vehicle.hpp"
#include "hydrolink/runs/grid_run.hpp"

namespace hydrolink {

namespace {

class FullVehicleSystem final : public OdeSystem {
 public:
  FullVehicleSystem(const FullVehicleModel& m, const FullExcitation& ex, Fidelity f)
      : model_(m), ex_(ex), ws_(m.make_workspace(f)), size_(m.state_size(f)) {}
  int size() const override { return size_; }
  int rhs(double t, const double* y, double* ydot) override {
    const int r = model_.derivatives(ex_, ws_, t, y, ydot);
    if (r) {
      cause_ = "a gas volume, chamber volume or pressure was driven through zero (a state outside the model)";
      return r;
    }
    for (int i = 0; i < size_; ++i)
      if (!std::isfinite(ydot[i])) {
        std::ostringstream os;
        os << "the right-hand side is not finite at t = " << t << " s (state " << i
           << "): the inputs or parameters drive the model beyond floating-point range";
        cause_ = os.str();
        return 1;
      }
    cause_.clear();
    return 0;
  }
  int jacobian(double t, const double* y, double* jac) override { return model_.jacobian(ex_, ws_, t, y, jac); }
  bool has_jacobian() const override { return model_.has_jacobian(); }
  bool stiff() const override { return ws_.fidelity == Fidelity::kCompressible; }
  void tolerance_scales(double* s) const override {
    const std::vector<double> v = model_.state_scale(ws_.fidelity);
    std::copy(v.begin(), v.end(), s);
  }
  std::string failure_cause() const override { return cause_; }
  FullVehicleModel::Workspace& workspace() { return ws_; }

 private:
  const FullVehicleModel& model_;
  const FullExcitation& ex_;
  FullVehicleModel::Workspace ws_;
  int size_;
  std::string cause_;
};

}  // namespace

FullResult simulate_full(const FullVehicleModel& model, const FullExcitation& ex, const std::vector<double>& times,
                         const SolverOptions& options, const std::vector<double>& y0_in, Fidelity fidelity) {
  const auto start = std::chrono::steady_clock::now();
  check_output_times(times);
  options.validate();
  if (!(ex.rear_delay >= 0.0) || !std::isfinite(ex.rear_delay))
    detail::throw_invalid("rear_delay", ex.rear_delay, ">= 0 s (wheelbase / speed)");
  FullVehicleSystem sys(model, ex, fidelity);
  const int n = sys.size();
  std::vector<double> y = model.rest_state(fidelity);
  set_initial_state(y, y0_in, kFullNy);
  SolverOptions opt = options;
  limit_max_step(opt, ex.max_step());
  if (opt.method == Method::kBdf && !model.has_jacobian()) opt.jacobian = JacobianKind::kFiniteDifference;

  const size_t rows = times.size();
  FullResult r;
  r.fidelity = fidelity;
  r.t.resize(rows);
  for (RowMatrix* m : {&r.q, &r.qd, &r.qdd}) m->resize(rows, kFullNq);
  for (RowMatrix* m : {&r.z, &r.zd, &r.p1, &r.p2, &r.p3, &r.gas_volume, &r.strut_force, &r.tyre_force, &r.road})
    m->resize(rows, 4);
  r.damper_stage.resize(rows, 4);
  r.cavitating.resize(rows, 4);
  r.levelled_volume.resize(rows, fidelity == Fidelity::kIncompressible ? model.levelling_states() : 0);
  r.lateral.resize(rows);
  r.longitudinal.resize(rows);
  std::vector<double> ydot(n);
  const FullVehicleParams& p = model.params();
  const FullEquilibrium& eq = model.equilibrium();
  const double pa = p.fluid.atmospheric_pressure, pv = p.compressible.vapour_pressure;
  auto record = [&](size_t k, double t, const double* yy) {
    if (sys.rhs(t, yy, ydot.data()) != 0) {
      std::ostringstream os;
      os.precision(10);
      os << "simulation failed at t = " << t << " s: " << sys.failure_cause();
      throw SimulationError(os.str(), t, "RHS_DOMAIN", std::vector<double>(yy, yy + n));
    }
    const FullVehicleModel::Workspace& ws = sys.workspace();
    r.t[k] = t;
    for (int i = 0; i < kFullNq; ++i) {
      r.q(k, i) = yy[i];
      r.qd(k, i) = yy[kFullNq + i];
      r.qdd(k, i) = ydot[kFullNq + i];
    }
    double xr[4], xrd[4];
    ex.road(t, xr, xrd);
    const Eigen::Map<const Eigen::Matrix<double, kFullNq, 1>> dq(yy), qd(yy + kFullNq);
    for (int s = 0; s < 4; ++s) {
      const AxleParams& ax = p.axles[s / 2];
      r.z(k, s) = ws.z[s] - eq.deflection[s];
      r.zd(k, s) = ws.zd[s];
      r.road(k, s) = xr[s];
      // Increment over the static tyre load: about equilibrium the preload cancels.
      r.tyre_force(k, s) = ax.tyre_stiffness[s % 2] * (xr[s] - model.tyre_kinematics().row(s).dot(dq)) +
                           ax.tyre_damping[s % 2] * (xrd[s] - model.tyre_kinematics().row(s).dot(qd));
      if (fidelity == Fidelity::kCompressible) {
        const CompressibleNetwork& net = model.compressible();
        const int h = net.chamber_node(s, ChamberKind::kHead), rr = net.chamber_node(s, ChamberKind::kRod);
        r.p2(k, s) = h >= 0 ? ws.comp.node_pressure[h] : pa;
        r.p1(k, s) = rr >= 0 ? ws.comp.node_pressure[rr] : pa;
        const int c = net.strut_circuit(s);
        r.p3(k, s) = ws.comp.gas_pressure[c];
        r.gas_volume(k, s) = ws.comp.gas_volume[c];
        const int b = net.strut_damper_branch(s);
        r.damper_stage(k, s) = b >= 0 ? net.damper_stage(ws.comp, b) : 1;
        r.strut_force(k, s) = ax.struts_per_station * (ws.comp.force[s] - eq.load[s]);
      } else {
        const IncompressibleNetwork& net = model.hydraulics();
        r.p1(k, s) = net.chamber_pressure(ws.hyd, s, ChamberKind::kRod);
        r.p2(k, s) = net.chamber_pressure(ws.hyd, s, ChamberKind::kHead);
        const int c = net.strut_circuit(s);
        r.p3(k, s) = ws.hyd.gas_pressure[c];
        r.gas_volume(k, s) = ws.hyd.gas_volume[c];
        const int d = net.strut_damper_node(s);
        r.damper_stage(k, s) = d >= 0 ? ws.hyd.node_stage[d] : 1;
        r.strut_force(k, s) = ax.struts_per_station * (ws.hyd.force[s] - eq.load[s]);
      }
      r.cavitating(k, s) = std::min(r.p1(k, s), r.p2(k, s)) < pv;
    }
    for (Eigen::Index c = 0; c < r.levelled_volume.cols(); ++c) r.levelled_volume(k, c) = yy[kFullNy + c];
    r.lateral[k] = ex.lateral ? ex.lateral->evaluate(t) : 0.0;
    r.longitudinal[k] = ex.longitudinal ? ex.longitudinal->evaluate(t) : 0.0;
    for (const RowMatrix* m : {&r.q, &r.qd, &r.qdd, &r.p1, &r.p2, &r.p3, &r.strut_force, &r.tyre_force})
      if (!m->row(k).allFinite())
        throw SimulationError("simulation failed: a non-finite output (the inputs or parameters drive the model "
                              "beyond floating-point range)", t, "NON_FINITE_OUTPUT", std::vector<double>(yy, yy + n));
  };
  run_on_grid(sys, opt, times, ex.kinks(), y, record, r.stats);
  r.stats.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace hydrolink
