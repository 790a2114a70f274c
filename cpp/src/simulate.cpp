#include "hydrolink/simulate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>
#include <sstream>
#include <stdexcept>

#include "hydrolink/errors.hpp"

namespace hydrolink {

namespace {

class RollPlaneSystem final : public OdeSystem {
 public:
  RollPlaneSystem(const RollPlaneModel& m, const Excitation& ex) : model_(m), ex_(ex), ws_(m.make_workspace()) {}
  int size() const override { return kNy; }
  int rhs(double t, const double* y, double* ydot) override {
    const int r = model_.derivatives(ex_, ws_, t, y, ydot);
    if (r) {
      note_collapse();
      return r;
    }
    // A finite state whose derivative overflows (huge inputs or parameters) is outside the
    // model's range: say so and let CVODE retry with a smaller step (recoverable), rather
    // than hand it inf/NaN that it would only report as an error-test failure.
    for (int i = 0; i < kNy; ++i)
      if (!std::isfinite(ydot[i])) {
        note_non_finite(t, i, ydot[i]);
        return 1;
      }
    cause_.clear();  // the cause describes the last call only: no stale blame later
    return 0;
  }
  int jacobian(double t, const double* y, double* jac) override {
    const int r = model_.jacobian(ex_, ws_, t, y, jac);
    if (r) note_collapse();
    return r;
  }
  bool has_jacobian() const override { return true; }
  std::string failure_cause() const override { return cause_; }
  RollPlaneModel::Workspace& workspace() { return ws_; }

 private:
  void note_collapse() {
    const int c = ws_.hyd.collapsed_circuit;
    if (c < 0) return;
    std::ostringstream os;
    const int strut = model_.params().netlist.circuits[c].nodes.front().chamber.strut;
    if (std::isnan(ws_.hyd.gas_volume[c])) {  // not a collapse: the solver tried a NaN state
      os << "the solver tried a non-finite state (the inputs or parameters drive the model beyond "
            "floating-point range)";
    } else {
      os << "the gas volume of the " << side_name(strut) << " strut's accumulator (circuit " << c
         << ") was driven to " << ws_.hyd.gas_volume[c] << " m^3 (it must stay > 0)";
    }
    cause_ = os.str();
  }
  void note_non_finite(double t, int i, double v) {
    static const char* names[kNy] = {"x_s", "theta_s", "x_u", "theta_u", "xd_s", "thetad_s", "xd_u", "thetad_u"};
    std::ostringstream os;
    os.precision(10);
    os << "the right-hand side is not finite at t = " << t << " s (d" << names[i] << "/dt = " << v
       << "): the inputs or parameters drive the model beyond floating-point range";
    cause_ = os.str();
  }
  const RollPlaneModel& model_;
  const Excitation& ex_;
  RollPlaneModel::Workspace ws_;
  std::string cause_;
};

void check_times(const std::vector<double>& times) {
  if (times.size() < 2) throw std::invalid_argument("t: expected at least 2 output times, got " + std::to_string(times.size()));
  for (size_t i = 0; i < times.size(); ++i) {
    detail::require_finite("t[" + std::to_string(i) + "]", times[i]);
    if (i > 0 && !(times[i] > times[i - 1])) {
      std::ostringstream r;
      r.precision(12);
      r << "> t[" << i - 1 << "] = " << times[i - 1] << " (strictly increasing)";
      detail::throw_invalid("t[" + std::to_string(i) + "]", times[i], r.str());
    }
    // CVODE cannot return at an output closer to the last than round-off ("tout too close
    // to t0", "tout too far back", both CV_ILL_INPUT): require a resolvable spacing, the
    // same 1e-13 max(1, |t|) s as for sampled inputs.
    if (i > 0) {
      const double resolvable = 1e-13 * std::max({1.0, std::fabs(times[i]), std::fabs(times[i - 1])});
      if (!(times[i] - times[i - 1] >= resolvable)) {
        std::ostringstream r;
        r.precision(17);
        r << ">= t[" << i - 1 << "] + " << resolvable << " (t[" << i - 1 << "] = " << times[i - 1]
          << "; output times closer than 1e-13 max(1, |t|) s cannot be resolved)";
        detail::throw_invalid("t[" + std::to_string(i) + "]", times[i], r.str());
      }
    }
  }
}

Result allocate(size_t n) {
  Result r;
  r.t.resize(n);
  for (RowMatrix* m : {&r.q, &r.qd, &r.qdd}) m->resize(n, kNq);
  for (RowMatrix* m : {&r.z, &r.zd, &r.p1, &r.p2, &r.p3, &r.gas_volume, &r.orifice_flow, &r.strut_force,
                       &r.tyre_force, &r.road})
    m->resize(n, 2);
  r.lateral.resize(n);
  r.damper_stage.resize(n, 2);
  return r;
}

void record(const RollPlaneModel& model, const Excitation& ex, RollPlaneSystem& sys, double t, const double* y,
            Result& r, Eigen::Index row) {
  double ydot[kNy];
  if (sys.rhs(t, y, ydot) != 0) {
    std::ostringstream os;
    os.precision(10);
    os << "simulation failed at t = " << t << " s: " << sys.failure_cause();
    throw SimulationError(os.str(), t, "RHS_DOMAIN", std::vector<double>(y, y + kNy));
  }
  const RollPlaneModel::Workspace& ws = sys.workspace();
  const HydraulicNetwork& net = model.hydraulics();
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
  for (int s = 0; s < 2; ++s) {
    r.z(row, s) = ws.z[s] - eq.deflection[s];
    r.zd(row, s) = ws.zd[s];
    r.p1(row, s) = net.chamber_pressure(ws.hyd, s, ChamberKind::kRod);
    r.p2(row, s) = net.chamber_pressure(ws.hyd, s, ChamberKind::kHead);
    const int c = net.strut_circuit(s);
    r.p3(row, s) = ws.hyd.gas_pressure[c];
    r.gas_volume(row, s) = ws.hyd.gas_volume[c];
    const int d = net.strut_damper_node(s);
    r.orifice_flow(row, s) = d >= 0 ? ws.hyd.node_flow[d] : 0.0;
    r.damper_stage(row, s) = d >= 0 ? ws.hyd.node_stage[d] : 1;
    r.strut_force(row, s) = v.struts_per_side * (ws.hyd.force[s] - model.static_force()[s]);
    const Eigen::Matrix<double, 2, 4>& g = model.tyre_kinematics();
    r.tyre_force(row, s) = v.tyre_stiffness[s] * (xt[s] - g.row(s).dot(q)) + v.tyre_damping[s] * (xtd[s] - g.row(s).dot(qd));
    r.road(row, s) = xt[s];
  }
  r.lateral[row] = ex.lateral ? ex.lateral->evaluate(t) : 0.0;
  // Never a silent NaN: every output of the row is finite, or the run fails here.
  const std::pair<const char*, const RowMatrix*> outputs[] = {
      {"q", &r.q}, {"qd", &r.qd}, {"qdd", &r.qdd}, {"z", &r.z}, {"zd", &r.zd}, {"p1", &r.p1}, {"p2", &r.p2},
      {"p3", &r.p3}, {"gas_volume", &r.gas_volume}, {"orifice_flow", &r.orifice_flow},
      {"strut_force", &r.strut_force}, {"tyre_force", &r.tyre_force}, {"road", &r.road}};
  for (const auto& [name, m] : outputs)
    for (Eigen::Index c = 0; c < m->cols(); ++c)
      if (!std::isfinite((*m)(row, c))) {
        std::ostringstream os;
        os.precision(10);
        os << "simulation failed at t = " << t << " s: output " << name << "[" << c << "] = " << (*m)(row, c)
           << " is not finite (the inputs or parameters drive the model beyond floating-point range)";
        throw SimulationError(os.str(), t, "NON_FINITE_OUTPUT", std::vector<double>(y, y + kNy));
      }
  if (!std::isfinite(r.lateral[row]))
    throw SimulationError("simulation failed: the lateral input is not finite", t, "NON_FINITE_OUTPUT",
                          std::vector<double>(y, y + kNy));
}

// Keeps the first n rows of every array (a failed run's prefix).
void truncate(Result& r, Eigen::Index n) {
  r.t.conservativeResize(n);
  for (RowMatrix* m : {&r.q, &r.qd, &r.qdd, &r.z, &r.zd, &r.p1, &r.p2, &r.p3, &r.gas_volume, &r.orifice_flow,
                       &r.strut_force, &r.tyre_force, &r.road})
    m->conservativeResize(n, Eigen::NoChange);
  r.lateral.conservativeResize(n);
  r.damper_stage.conservativeResize(n, Eigen::NoChange);
}

}  // namespace

Result simulate(const RollPlaneModel& model, const Excitation& excitation, const std::vector<double>& times,
                const SolverOptions& options, const std::vector<double>& y0_in, OnError on_error) {
  const auto start = std::chrono::steady_clock::now();
  check_times(times);
  options.validate();
  std::vector<double> y(kNy, 0.0);
  if (!y0_in.empty()) {
    if (y0_in.size() != static_cast<size_t>(kNy))
      throw std::invalid_argument("initial state: expected 8 values (q, qd), got " + std::to_string(y0_in.size()));
    for (int i = 0; i < kNy; ++i) detail::require_finite("initial state[" + std::to_string(i) + "]", y0_in[i]);
    y = y0_in;
  }
  SolverOptions opt = options;
  const double hx = excitation.max_step();
  // Only a finite limit: a record spanning more than the double range has infinite spacing.
  if (hx > 0.0 && std::isfinite(hx) && (opt.max_step == 0.0 || hx < opt.max_step)) opt.max_step = hx;

  RollPlaneSystem sys(model, excitation);
  const double t0 = times.front();
  Result res = allocate(times.size());
  Eigen::Index recorded = 0;            // rows filled so far: the prefix a failed run keeps
  std::unique_ptr<Integrator> integ;    // freed on every path, also when the run throws
  try {
    record(model, excitation, sys, t0, y.data(), res, 0);
    recorded = 1;
    std::vector<double> kinks;
    for (double k : excitation.kinks())
      if (k > t0 && k <= times.back()) kinks.push_back(k);
    size_t ki = 0;
    integ = std::make_unique<Integrator>(sys, opt, t0, y.data());
    double t = t0;
    for (size_t k = 1; k < times.size(); ++k) {
      const double tout = times[k];
      while (t < tout) {
        // A kink within round-off of the current time is already reached: CVODE cannot stop
        // there (a stop 5e-324 s ahead is "behind" it, CV_ILL_INPUT), nor need it.
        while (ki < kinks.size() && kinks[ki] - t <= 1e-12 * std::max(1.0, std::fabs(t))) ++ki;
        double tstop = ki < kinks.size() ? kinks[ki] : std::numeric_limits<double>::infinity();
        // A kink within round-off of an output time is that output time: CVODE then returns
        // at it as a stop (and disarms the stop) instead of stepping onto it unnoticed.
        if (std::fabs(tstop - tout) <= 1e-12 * std::max(1.0, std::fabs(tout))) tstop = tout;
        double reached = t;
        const bool at_kink = integ->advance(tout, tstop, y.data(), reached);
        t = reached;
        if (at_kink) {
          integ->reinit(t, y.data());  // the input's slope jumps here: restart the history
          ++ki;
        } else {
          t = tout;
        }
      }
      record(model, excitation, sys, tout, y.data(), res, static_cast<Eigen::Index>(k));
      recorded = static_cast<Eigen::Index>(k) + 1;
    }
  } catch (const SimulationError& e) {
    if (on_error == OnError::kRaise) throw;
    res.complete = false;
    res.failure = Result::Failure{e.what(), e.t(), e.flag(), e.state()};
    truncate(res, recorded);
  }
  if (integ) res.stats = integ->stats();
  res.stats.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

}  // namespace hydrolink
