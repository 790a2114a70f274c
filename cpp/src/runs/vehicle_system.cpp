#include "hydrolink/runs/vehicle_system.hpp"

#include "hydrolink/runs/grid_run.hpp"

#include <cmath>
#include <sstream>

namespace hydrolink {

VehicleSystem::VehicleSystem(const VehicleModel& m, const Excitation& ex, Fidelity fidelity)
    : model_(m), ex_(ex), ws_(m.make_workspace(fidelity)), size_(m.state_size(fidelity)) {}

int VehicleSystem::rhs(double t, const double* y, double* ydot) {
  const int r = model_.derivatives(ex_, ws_, t, y, ydot);
  if (r) {
    note_failure();
    return r;
  }
  // A finite state whose derivative overflows (huge inputs or parameters) is outside the
  // model's range: say so and let CVODE retry with a smaller step (recoverable), rather
  // than hand it inf/NaN that it would only report as an error-test failure.
  // One test for all: sum ydot_i * 0 is 0 when every ydot_i is finite and NaN when one is
  // not (inf * 0 = NaN); the state is searched for the culprit only then.
  double probe = 0.0;
  for (int i = 0; i < size_; ++i) probe += ydot[i] * 0.0;
  if (!(probe == 0.0))
    for (int i = 0; i < size_; ++i)
      if (!std::isfinite(ydot[i])) {
        note_non_finite(t, i, ydot[i]);
        return 1;
      }
  cause_.clear();  // the cause describes the last call only: no stale blame later
  return 0;
}

int VehicleSystem::jacobian(double t, const double* y, double* jac) {
  const int r = model_.jacobian(ex_, ws_, t, y, jac);
  if (r) note_failure();
  return r;
}

void VehicleSystem::tolerance_scales(double* scale) const {
  const std::vector<double> s = model_.state_scale(ws_.fidelity);
  for (int i = 0; i < size_; ++i) scale[i] = s[i];
}

void VehicleSystem::note_failure() {
  std::ostringstream os;
  if (ws_.fidelity == Fidelity::kCompressible) {
    const CompressibleNetwork& net = model_.compressible();
    const CompressibleNetwork::Workspace& w = ws_.comp;
    if (w.failed_circuit >= 0) {
      os << "the gas of circuit " << w.failed_circuit << "'s accumulator was driven to volume "
         << w.gas_volume[w.failed_circuit] << " m^3 (it must stay > 0)";
    } else if (w.failed_node >= 0) {
      const int j = w.failed_node;
      os << "the solver tried " << net.state_names()[j] << " = " << w.node_pressure[j] << " Pa in a volume of "
         << w.node_volume[j] << " m^3 (both must stay > 0: a chamber emptied, or a pressure was driven through zero)";
    } else {
      return;
    }
    cause_ = os.str();
    return;
  }
  const int c = ws_.hyd.collapsed_circuit;
  if (c < 0) return;
  const int station = model_.params().netlist.circuits[c].nodes.front().chamber.strut;
  if (std::isnan(ws_.hyd.gas_volume[c])) {  // not a collapse: the solver tried a NaN state
    os << "the solver tried a non-finite state (the inputs or parameters drive the model beyond "
          "floating-point range)";
  } else {
    os << "the gas volume of the " << model_.station_name(station) << " strut's accumulator (circuit " << c
       << ") was driven to " << ws_.hyd.gas_volume[c] << " m^3 (it must stay > 0)";
  }
  cause_ = os.str();
}

void VehicleSystem::note_non_finite(double t, int i, double v) {
  const int nq = model_.num_coordinates(), nm = model_.mechanical_states();
  std::ostringstream os;
  os.precision(10);
  const std::string name = i < nq   ? model_.coordinate_name(i)
                           : i < nm ? model_.coordinate_name(i - nq) + "_dot"
                           : ws_.fidelity == Fidelity::kCompressible
                               ? model_.compressible().state_names()[i - nm]
                               : "levelled_volume[" + std::to_string(i - nm) + "]";
  os << "the right-hand side is not finite at t = " << t << " s (d" << name << "/dt = " << v
     << "): the inputs or parameters drive the model beyond floating-point range";
  cause_ = os.str();
}

SolverOptions run_options(const VehicleModel& model, const Excitation& ex, const SolverOptions& options,
                          Fidelity fidelity) {
  options.validate();
  check_method(options.method, fidelity == Fidelity::kCompressible, "the compressible fidelity");
  ex.check(model.num_axles());
  SolverOptions opt = options;
  opt.method = resolved(options.method, fidelity == Fidelity::kCompressible);
  limit_max_step(opt, ex.max_step());
  if (opt.method == Method::kBdf && !model.has_jacobian()) opt.jacobian = JacobianKind::kFiniteDifference;
  return opt;
}

}  // namespace hydrolink
