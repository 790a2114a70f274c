// The roll-plane model as the OdeSystem a Stepper integrates, at either fidelity: one adapter
// for single runs, batches and steady-state sweeps. It turns states outside the model and
// non-finite derivatives into recoverable failures with a cause for the error message.
#pragma once

#include <string>

#include "hydrolink/inputs/excitation.hpp"
#include "hydrolink/solvers/stepper.hpp"
#include "hydrolink/vehicles/vehicle.hpp"

namespace hydrolink {

class VehicleSystem final : public OdeSystem {
 public:
  VehicleSystem(const RollPlaneModel& model, const Excitation& ex, Fidelity fidelity);
  int size() const override { return size_; }
  int rhs(double t, const double* y, double* ydot) override;
  int jacobian(double t, const double* y, double* jac) override;
  bool has_jacobian() const override { return true; }
  void tolerance_scales(double* scale) const override;
  std::string failure_cause() const override { return cause_; }
  RollPlaneModel::Workspace& workspace() { return ws_; }
  Fidelity fidelity() const { return ws_.fidelity; }
  // The compressible fidelity is stiff (oil columns near 130 Hz, orifice eigenvalues near -1e5 1/s).
  bool stiff() const override { return ws_.fidelity == Fidelity::kCompressible; }

 private:
  void note_failure();
  void note_non_finite(double t, int i, double v);
  const RollPlaneModel& model_;
  const Excitation& ex_;
  RollPlaneModel::Workspace ws_;
  int size_;
  std::string cause_;
};

}  // namespace hydrolink
