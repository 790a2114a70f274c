// The vehicle model as the OdeSystem a Stepper integrates, at either fidelity: the one
// adapter for single runs of either vehicle, batches and steady-state sweeps. It turns
// states outside the model and non-finite derivatives into recoverable failures with a
// cause for the error message.
#pragma once

#include <string>

#include "hydrolink/inputs/excitation.hpp"
#include "hydrolink/solvers/stepper.hpp"
#include "hydrolink/vehicles/vehicle_model.hpp"

namespace hydrolink {

class VehicleSystem final : public OdeSystem {
 public:
  VehicleSystem(const VehicleModel& model, const Excitation& ex, Fidelity fidelity);
  int size() const override { return size_; }
  int rhs(double t, const double* y, double* ydot) override;
  int jacobian(double t, const double* y, double* jac) override;
  bool has_jacobian() const override { return model_.has_jacobian(); }
  void tolerance_scales(double* scale) const override;
  std::string failure_cause() const override { return cause_; }
  VehicleModel::Workspace& workspace() { return ws_; }
  Fidelity fidelity() const { return ws_.fidelity; }
  // The compressible fidelity is stiff (oil columns near 130 Hz, orifice eigenvalues near -1e5 1/s).
  bool stiff() const override { return ws_.fidelity == Fidelity::kCompressible; }

 private:
  void note_failure();
  void note_non_finite(double t, int i, double v);
  const VehicleModel& model_;
  const Excitation& ex_;
  VehicleModel::Workspace ws_;
  int size_;
  std::string cause_;
};

// The solver options of one run of `model` driven by `ex` (the one place every run gets
// them): checks the options, the method against the fidelity and the inputs against the
// vehicle (std::invalid_argument), takes the excitation's step limit if tighter, and a
// difference-quotient Jacobian where the model has no analytic one (self-levelling).
SolverOptions run_options(const VehicleModel& model, const Excitation& ex, const SolverOptions& options,
                          Fidelity fidelity);

}  // namespace hydrolink
