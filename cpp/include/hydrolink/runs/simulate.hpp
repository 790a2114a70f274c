// One run: model + excitation + solver -> result arrays on the caller's time grid.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "hydrolink/inputs/excitation.hpp"
#include "hydrolink/solvers/stepper.hpp"
#include "hydrolink/vehicles/vehicle.hpp"

namespace hydrolink {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowMatrixI = Eigen::Matrix<int, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct Result {
  Eigen::VectorXd t;            // (n) s
  RowMatrix q, qd, qdd;         // (n x 4) x_s [m], theta_s [rad], x_u, theta_u and rates
  RowMatrix z, zd;              // (n x 2) strut deflection [m] / velocity [m/s] about equilibrium, left, right
  RowMatrix p1, p2, p3;         // (n x 2) Pa abs: chamber I, chamber II, the strut's accumulator
  RowMatrix gas_volume;         // (n x 2) m^3, the strut's accumulator
  RowMatrix orifice_flow;       // (n x 2) m^3/s, Q_23 through the strut's damper
  RowMatrix strut_force;        // (n x 2) N, generalised (N_u struts) increment over static
  RowMatrix tyre_force;         // (n x 2) N, increment over static, positive pushing the axle up
  RowMatrix road;               // (n x 2) m, x_tl, x_tr
  Eigen::VectorXd lateral;      // (n) m/s^2, a_y
  RowMatrixI damper_stage;      // (n x 2) 1, 2, 3
  RowMatrix gas_temperature;    // (n x 2) K, the strut's accumulator (polytropic: T_rest p V / (p V)_rest)
  RowMatrix pipe_flow;          // (n x npipe) m^3/s, each pipe's flow (compressible: its first segment) towards the accumulator
  RowMatrix pipe_reynolds;      // (n x npipe) -, its Reynolds number
  RowMatrixI cavitating;        // (n x 2) 1 where a chamber of the strut is below the vapour pressure
  RowMatrix fluid_mass;         // (n x ncircuit) kg, fluid in each circuit (compressible only; n x 0 otherwise)
  RowMatrix hydraulic_state;    // (n x nh) the compressible model's hydraulic states (n x 0 otherwise)
  Fidelity fidelity{Fidelity::kIncompressible};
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

// times: strictly increasing, finite, at least 2; y0: initial state about equilibrium, 8 values
// (q, qd; the hydraulics at rest) or the whole state of the fidelity (compressible: q, qd, h).
// Throws std::invalid_argument for bad arguments (always) and SimulationError if the run
// fails (with OnError::kRaise).
Result simulate(const RollPlaneModel& model, const Excitation& excitation, const std::vector<double>& times,
                const SolverOptions& options, const std::vector<double>& y0 = {},
                OnError on_error = OnError::kRaise, Fidelity fidelity = Fidelity::kIncompressible);

}  // namespace hydrolink
