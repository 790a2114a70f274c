// The arrays of a Result derived from its states: pressures, forces, accelerations, flows.
// Each sample's values come from one right-hand-side evaluation at (t, y), so they are
// the same whether derived during the run (simulate() with those outputs) or afterwards
// from the recorded states (derive_outputs(), e.g. on first access from Python): one
// DerivedRecorder does both. Every derived array is named once, in derived_arrays()
// (derived_outputs.cpp): its name, width and member; the binding, the allocation, the
// non-finite check and a failed run's truncation all read that table.
#pragma once

#include <string>
#include <vector>

#include "hydrolink/core/errors.hpp"
#include "hydrolink/runs/simulate.hpp"
#include "hydrolink/runs/vehicle_system.hpp"

namespace hydrolink {

// The columns of a derived array.
enum class Width : int { kCoordinates, kStations, kPipes, kCircuits, kOne };

struct DerivedArray {
  const char* name;
  Width width;
  RowMatrix Result::*real{nullptr};      // the array, real-valued
  RowMatrixI Result::*integer{nullptr};  // or integer-valued
  bool boolean{false};                   // an integer array of 0/1 flags (Python: bool)
  DerivedArray(const char* n, Width w, RowMatrix Result::*m) : name(n), width(w), real(m) {}
  DerivedArray(const char* n, Width w, RowMatrixI Result::*m, bool is_bool = false)
      : name(n), width(w), integer(m), boolean(is_bool) {}
};

// Every derived array, in a fixed order (bit i of an OutputSet is entry i).
const std::vector<DerivedArray>& derived_arrays();

// The set naming `names` (each one of derived_arrays()' or of the states, which are always
// recorded: t, q, qd, hydraulic_state, levelled_volume); std::invalid_argument naming
// "outputs" and the known names otherwise.
OutputSet output_set(const std::vector<std::string>& names);
// The names of the states a Result always holds.
const std::vector<std::string>& state_names();

// Columns of a derived array of `model` at `fidelity`.
int derived_columns(const VehicleModel& model, Fidelity fidelity, Width width);

// Derives the arrays of `outputs` a run asked for, one sample at a time, into a Result.
class DerivedRecorder {
 public:
  DerivedRecorder(const VehicleModel& model, const Excitation& excitation, VehicleSystem& system,
                  const OutputSet& outputs);
  // Sizes r's arrays of `outputs` to n rows (the states are the caller's).
  void allocate(Result& r, Eigen::Index n) const;
  // Row `row` of r's arrays of `outputs` at (t, y): one right-hand-side evaluation (a
  // failed one: SimulationError RHS_DOMAIN).
  void record(double t, const double* y, Result& r, Eigen::Index row);
  // Never a silent NaN, checked over rows [0, n) of r's arrays of `outputs` at once (one
  // vectorised pass an array rather than a test a value a row): the first row holding a
  // value that is not finite, -1 if none.
  Eigen::Index first_non_finite(const Result& r, Eigen::Index n) const;
  // The failure such a row is (SimulationError NON_FINITE_OUTPUT naming the array and
  // column, at the row's time and state in `states`).
  SimulationError non_finite_error(const Result& r, const Result& states, Eigen::Index row) const;
  bool empty() const { return none_; }

 private:
  const VehicleModel& model_;
  const Excitation& ex_;
  VehicleSystem& sys_;
  OutputSet outputs_;
  bool none_;
  bool every_;  // every derived array asked for
  std::vector<const DerivedArray*> chosen_;
  Result scratch_;  // one row of every derived array, filled by each evaluation
  std::vector<double> ydot_;
};

// Derives every array of `outputs` that r does not hold yet, for all its samples, from
// its states; `model`, `excitation` and r.fidelity must be those of the run. A sample
// whose outputs are not finite: SimulationError (NON_FINITE_OUTPUT, its t), r unchanged.
void derive_outputs(const VehicleModel& model, const Excitation& excitation, Result& r, const OutputSet& outputs);

// The state vector of row k of r's states (q, qd, then the hydraulic or levelling states).
void state_row(const VehicleModel& model, const Result& r, Eigen::Index k, double* y);

}  // namespace hydrolink
