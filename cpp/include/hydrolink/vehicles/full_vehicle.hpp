// The full vehicle (thesis Sec. 6.4's future work): a rigid body with bounce, pitch and roll
// on two beam axles (bounce and roll each) - 7 DOF - with four wheel stations, each a group
// of identical struts, and a hydraulic netlist joining their chambers (unconnected, roll-,
// pitch- or X-coupled, or any valid netlist), at either fidelity.
//
// q = [z_b, phi, theta, z_f, theta_f, z_r, theta_r]: body bounce [m], pitch [rad, positive
// lifts the front], roll [rad, positive lifts the right side], front and rear axle bounce
// and roll, about static equilibrium. Stations 0 FL, 1 FR, 2 RL, 3 RR at x = +a (front) or
// -b (rear) from the body's c.g. and y = -l (left) or +l (right). A station's deflection
// (positive = extension) is z_i = (z_b + x_i phi + y_i theta) - (z_axle + y_i theta_axle),
// the roll-plane model's eq (2.16) per axle; its tyre acts at y = -l_w, +l_w of its axle.
// With two identical axles under the same input the model is two copies of the roll plane.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "hydrolink/hydraulics/circuit.hpp"
#include "hydrolink/hydraulics/compressible_network.hpp"
#include "hydrolink/inputs/excitation.hpp"
#include "hydrolink/hydraulics/incompressible_network.hpp"
#include "hydrolink/solvers/integrator.hpp"
#include "hydrolink/core/params.hpp"
#include "hydrolink/runs/simulate.hpp"
#include "hydrolink/vehicles/vehicle.hpp"

namespace hydrolink {

constexpr int kFullNq = 7;
constexpr int kFullNy = 14;
enum FullState : int { kZb = 0, kPhi, kTheta, kZf, kThetaF, kZr, kThetaR };

struct AxleParams {
  double mass{1808.0};                           // kg, unsprung mass of the axle
  double roll_inertia{1909.95};                  // kg m^2
  PerSide tyre_stiffness{{1787.4e3, 1787.4e3}};  // N/m, per wheel
  PerSide tyre_damping{{4750.0, 4750.0}};        // N s/m, per wheel
  PerSide strut_half_track{{0.7, 0.7}};          // m, strut to the body's centre plane
  PerSide tyre_half_track{{1.03, 1.03}};         // m, tyre to the axle's centre
  int struts_per_station{2};                     // -, identical struts at each wheel station
  double anti_roll_stiffness{0.0};               // N m/rad between body and this axle
};

struct FullVehicleParams {
  double body_mass{14110.0};        // kg
  double pitch_inertia{1.42e5};     // kg m^2 (about m L^2 / 12 for an 11 m bus body)
  double roll_inertia{19300.0};     // kg m^2
  double wheelbase{6.0};            // m
  double cg_to_front{3.0};          // m, a (b = wheelbase - a)
  double roll_centre_height{0.62};  // m, c.g. above the roll axis (roll moment m h (a_y + g theta))
  double pitch_centre_height{0.62}; // m, c.g. above the pitch axis (pitch moment m h (a_x... ), see derivatives)
  double gravity{9.81};             // m/s^2
  bool gravity_moments{true};       // m g h theta and m g h phi terms
  std::array<AxleParams, 2> axles;  // front, rear
  FluidParams fluid;
  std::vector<StrutParams> struts;  // 4 stations: FL, FR, RL, RR
  Netlist netlist;
  CompressibleParams compressible;
  // Self-levelling: a valve per circuit pumps fluid in (out) while the circuit's strut sits
  // below (above) design height, dV/dt = -A_2 z / tau: the height error decays with tau.
  double levelling_time_constant{0.0};  // s; 0 = no levelling
};

void validate(const FullVehicleParams& p);

// Inputs of the full vehicle: a road under the front wheels (left, right) and under the
// rear ones - the front road delayed by wheelbase / speed (rear_delay), or a road of its own
// - and lateral / longitudinal accelerations (a_x < 0 braking).
struct FullExcitation {
  std::shared_ptr<const RoadInput> front, rear;
  double rear_delay{0.0};  // s, used when rear is empty
  std::shared_ptr<const LateralInput> lateral, longitudinal;
  void road(double t, double* x, double* xd) const;  // 4 wheels FL FR RL RR
  std::vector<double> kinks() const;
  double max_step() const;
};

struct FullEquilibrium {
  std::vector<double> q;            // (7) static state from the design position
  std::vector<double> deflection;   // (4) m, each station's deflection from design height
  std::vector<double> load;         // (4) N, each strut unit's force
  std::vector<double> gas_volume, gas_pressure;  // per circuit
  std::vector<double> tyre_load;    // (4) N per wheel
  int iterations{0};
};

class FullVehicleModel {
 public:
  struct Workspace {
    Fidelity fidelity{Fidelity::kIncompressible};
    IncompressibleNetwork::Workspace hyd;
    CompressibleNetwork::Workspace comp;
    double z[4], zd[4];
    Eigen::VectorXd force;  // (4) one strut unit each, absolute
  };
  explicit FullVehicleModel(FullVehicleParams params);

  const FullVehicleParams& params() const { return params_; }
  const IncompressibleNetwork& hydraulics() const { return network_; }
  const CompressibleNetwork& compressible() const;
  const FullEquilibrium& equilibrium() const { return eq_; }
  const Eigen::Matrix<double, 4, kFullNq>& strut_kinematics() const { return strut_j_; }
  const Eigen::Matrix<double, 4, kFullNq>& tyre_kinematics() const { return tyre_g_; }
  int levelling_states() const { return params_.levelling_time_constant > 0.0 ? network_.num_circuits() : 0; }
  int state_size(Fidelity f) const;
  std::vector<double> rest_state(Fidelity f) const;
  std::vector<double> state_scale(Fidelity f) const;
  Workspace make_workspace(Fidelity f) const;

  // y = [q - q_eq (7), qd (7), then the compressible hydraulics or the levelled volumes].
  int derivatives(const FullExcitation& ex, Workspace& ws, double t, const double* y, double* ydot) const;
  // Analytic Jacobian (column-major); not available with levelling (returns -1 then).
  int jacobian(const FullExcitation& ex, Workspace& ws, double t, const double* y, double* jac) const;
  bool has_jacobian() const { return levelling_states() == 0; }
  // Strut unit forces (4) and their derivatives at deflections z from design height and
  // velocities zd (incompressible), for the mode properties.
  void strut_forces(const double* z, const double* zd, Eigen::Vector4d& f, Eigen::Matrix4d& dfdz,
                    Eigen::Matrix4d& dfdzd) const;

 private:
  void solve_equilibrium();
  // Generalised accelerations from absolute strut forces (one unit each) and the inputs.
  void accelerations(const FullExcitation& ex, double t, const double* y, const double* force, double* qdd) const;
  void body_jacobian(Eigen::Matrix<double, kFullNq, kFullNq>& dq, Eigen::Matrix<double, kFullNq, kFullNq>& dqd) const;

  FullVehicleParams params_;
  IncompressibleNetwork network_;
  FullEquilibrium eq_;
  Eigen::Matrix<double, 4, kFullNq> strut_j_, tyre_g_;
  Eigen::Matrix<double, kFullNq, 1> mass_, weight_;   // generalised masses, gravity forces
  Eigen::Vector4d units_, tyre_static_;                // struts per station; static tyre loads
  Eigen::Matrix<double, kFullNq, 1> q_eq_;
  std::optional<CompressibleNetwork> compressible_;
  std::string compressible_error_;
};

struct FullResult {
  Eigen::VectorXd t;
  RowMatrix q, qd, qdd;          // (n x 7)
  RowMatrix z, zd;               // (n x 4) station deflection about equilibrium, velocity
  RowMatrix p1, p2, p3;          // (n x 4) Pa abs
  RowMatrix gas_volume;          // (n x 4) the station's accumulator
  RowMatrix strut_force;         // (n x 4) N, all struts of the station, increment over static
  RowMatrix tyre_force;          // (n x 4) N increment over static, positive pushing the axle up
  RowMatrix road;                // (n x 4) m
  RowMatrixI damper_stage, cavitating;  // (n x 4)
  RowMatrix levelled_volume;     // (n x ncircuit) m^3 pumped in by the levelling valves (n x 0 without)
  Eigen::VectorXd lateral, longitudinal;
  SolverStats stats;
  Fidelity fidelity{Fidelity::kIncompressible};
};

// One run from static equilibrium (or y0: 14 values or the whole state). Throws
// std::invalid_argument for bad arguments and SimulationError if the run fails.
FullResult simulate_full(const FullVehicleModel& model, const FullExcitation& ex, const std::vector<double>& times,
                         const SolverOptions& options, const std::vector<double>& y0 = {},
                         Fidelity fidelity = Fidelity::kIncompressible);

}  // namespace hydrolink
