// One run of the vehicle model (either build: the roll plane's 2 stations or the full
// vehicle's 4): model + excitation + solver -> result arrays on the caller's time grid.
// Single runs, batches (batch.hpp) and every binding go through simulate().
#pragma once

#include <Eigen/Dense>
#include <bitset>
#include <string>
#include <vector>

#include "hydrolink/inputs/excitation.hpp"
#include "hydrolink/solvers/stepper.hpp"
#include "hydrolink/vehicles/vehicle_model.hpp"

namespace hydrolink {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowMatrixI = Eigen::Matrix<int, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Which derived arrays a run records: bit i is derived_arrays()[i] (derived_outputs.hpp);
// all bits set (the default) records every one.
using OutputSet = std::bitset<64>;

// Per-station arrays have one column per wheel station (roll plane: left, right; full
// vehicle: FL, FR, RL, RR). A run always records the states: t, q, qd and, by fidelity,
// hydraulic_state or levelled_volume. Every other array is derived from them (one
// right-hand-side evaluation a sample, derive_row() in derived_outputs.cpp): recorded
// during the run for the arrays the run was asked for (`derived`), or later by
// derive_outputs(); an array not (yet) derived has 0 rows.
struct Result {
  Eigen::VectorXd t;            // (n) s
  RowMatrix q, qd;              // (n x nq) the model's coordinates about equilibrium and rates
  RowMatrix qdd;                // (n x nq) their accelerations
  RowMatrix z, zd;              // (n x nstation) strut deflection [m] / velocity [m/s] about equilibrium
  RowMatrix p1, p2, p3;         // (n x nstation) Pa abs: chamber I, chamber II, the station's accumulator
  RowMatrix gas_volume;         // (n x nstation) m^3, the station's accumulator
  RowMatrix orifice_flow;       // (n x nstation) m^3/s, Q_23 through the station's damper
  RowMatrix strut_force;        // (n x nstation) N, all struts of the station (N_u), increment over static (hydraulic)
  RowMatrix stop_force;         // (n x nstation) N, their end stops: > 0 extending (bump stop), < 0 at the rebound stop
  RowMatrix tyre_force;         // (n x nstation) N, increment over static, positive pushing the axle up
  RowMatrix road;               // (n x nstation) m, the road under each tyre
  RowMatrix lateral;           // (n x 1) m/s^2, a_y
  RowMatrix longitudinal;       // (n x 1) m/s^2, a_x
  RowMatrixI damper_stage;      // (n x nstation) 1, 2, 3
  RowMatrix gas_temperature;    // (n x nstation) K, the station's accumulator (polytropic: T_rest p V / (p V)_rest)
  RowMatrix pipe_flow;          // (n x npipe) m^3/s, each pipe's flow (compressible: its first segment) towards the accumulator
  RowMatrix pipe_reynolds;      // (n x npipe) -, its Reynolds number
  RowMatrixI cavitating;        // (n x nstation) 1 where a chamber of the strut is below the vapour pressure
  RowMatrixI in_contact;        // (n x nstation) 1 where the tyre touches the road (total tyre force > 0)
  RowMatrix fluid_mass;         // (n x ncircuit) kg, fluid in each circuit (compressible only; n x 0 otherwise)
  RowMatrix hydraulic_state;    // (n x nh) the compressible model's hydraulic states (n x 0 otherwise)
  RowMatrix levelled_volume;    // (n x ncircuit) m^3 pumped in by the levelling valves (n x 0 without)
  Fidelity fidelity{Fidelity::kIncompressible};
  OutputSet derived;            // the derived arrays that hold values
  SolverStats stats;
  // A run with OnError::kPartial that failed keeps the samples before the failure (n is
  // then smaller than the grid), complete = false, and what SimulationError would have said.
  bool complete{true};
  struct Failure {
    std::string message;
    double t{0.0};
    std::string flag;
    std::vector<double> state;
  } failure;
};

// What simulate() does when the run fails: throw SimulationError (default), or return the
// samples computed before the failure with Result::complete = false (never silently: the
// caller asked for it and the result says so).
enum class OnError : int { kRaise = 0, kPartial = 1 };

// times: strictly increasing, finite, at least 2; y0: initial state about equilibrium, 2 nq
// values (q, qd; the hydraulics at rest) or the whole state of the fidelity (compressible:
// q, qd, h). outputs: the derived arrays recorded during the run (the others can be
// derived later, derive_outputs()); with none, no sample costs a right-hand-side
// evaluation. stats.rhs_evals counts the solver's evaluations and, when outputs are
// recorded, the one each output row takes. Throws std::invalid_argument for bad arguments
// (always) and SimulationError if the run fails (with OnError::kRaise): a recorded output
// that is not finite fails the run at its sample (NON_FINITE_OUTPUT).
Result simulate(const VehicleModel& model, const Excitation& excitation, const std::vector<double>& times,
                const SolverOptions& options, const std::vector<double>& y0 = {},
                OnError on_error = OnError::kRaise, Fidelity fidelity = Fidelity::kIncompressible,
                const OutputSet& outputs = OutputSet().set());

}  // namespace hydrolink
