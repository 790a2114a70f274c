// The 4-DOF roll-plane vehicle (eqs 2.1-2.4, 2.26-2.33) on a hydraulic netlist.
// q = [x_s, theta_s, x_u, theta_u] about static equilibrium; positive roll lifts the right
// side; strut deflection z positive in extension (the reading notes' conventions).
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
#include "hydrolink/core/params.hpp"

namespace hydrolink {

enum State : int { kXs = 0, kThetaS, kXu, kThetaU, kXsDot, kThetaSDot, kXuDot, kThetaUDot };
constexpr int kNq = 4;   // generalised coordinates
constexpr int kNy = 8;   // first-order state of the mechanics; the compressible model appends its hydraulic states

// The hydraulic model of a run: the thesis' incompressible one (pressures algebraic in the
// strut motion) or the compressible one (pressures, gas, pipe flows as states).
enum class Fidelity : int { kIncompressible = 0, kCompressible = 1 };

struct RollPlaneParams {
  VehicleParams vehicle;
  FluidParams fluid;
  std::array<StrutParams, 2> struts;
  Netlist netlist;  // e.g. unconnected_netlist(struts) or roll_interconnected_netlist(...)
  CompressibleParams compressible;  // used by Fidelity::kCompressible only
};

// Static equilibrium under the vehicle's own weight (eqs 2.5-2.8, 2.34-2.36), per strut unit.
struct StaticEquilibrium {
  PerSide load{};          // N, w_l, w_r (eq 2.6)
  PerSide deflection{};    // m, strut deflection from design height (extension > 0)
  PerSide p1{}, p2{}, p3{};  // Pa abs: chamber I, chamber II, the strut's accumulator
  std::vector<double> gas_volume;    // m^3 per circuit
  std::vector<double> gas_pressure;  // Pa per circuit
  int iterations{0};       // Newton iterations taken
};

// Linearisation about static equilibrium: M qdd + C qd + K q = B_x x_t + B_xd xd_t + B_a a_y.
struct Linearization {
  Eigen::Matrix4d mass, damping, stiffness;
  Eigen::Matrix<double, 4, 2> road_displacement, road_rate;
  Eigen::Vector4d lateral;
};

// One strut state evaluated at a given deflection and velocity (for static analysis).
struct StrutState {
  PerSide force{};                 // N, one strut unit: p2 A2 - p1 A1 - pa (A2 - A1)
  Eigen::Matrix2d dforce_dz, dforce_dzd;  // N/m, N s/m (one unit)
  PerSide p1{}, p2{}, p3{};        // Pa abs
  PerSide gas_volume{};            // m^3, the strut's accumulator
  PerSide orifice_flow{};          // m^3/s, Q_23 through the strut's damper
  PerSide damper_pressure{};       // Pa, p_23 across it (same sign as the flow)
  PerSide damper_area{};           // m^2, its open area
  std::array<int, 2> damper_stage{{1, 1}};
};

class RollPlaneModel {
 public:
  struct Workspace {
    Fidelity fidelity{Fidelity::kIncompressible};
    IncompressibleNetwork::Workspace hyd;
    CompressibleNetwork::Workspace comp;  // sized for the compressible fidelity only
    double z[2], zd[2];
  };

  // Validates every parameter (std::invalid_argument naming it) and solves the static
  // equilibrium; the model is immutable afterwards.
  explicit RollPlaneModel(RollPlaneParams params);

  const RollPlaneParams& params() const { return params_; }
  const IncompressibleNetwork& hydraulics() const { return network_; }
  const StaticEquilibrium& equilibrium() const { return equilibrium_; }
  // The compressible hydraulics, at rest at the same static equilibrium. Throws
  // std::invalid_argument (saying why) if the design is outside the compressible model.
  const CompressibleNetwork& compressible() const;
  Workspace make_workspace(Fidelity fidelity = Fidelity::kIncompressible) const;
  // Size of the first-order state: 8, plus the hydraulic states when compressible.
  int state_size(Fidelity fidelity) const;
  // The state at static equilibrium: zeros, then the compressible hydraulics' rest state.
  std::vector<double> rest_state(Fidelity fidelity) const;
  // Typical magnitude of each state (1 for the mechanics), for absolute tolerances.
  std::vector<double> state_scale(Fidelity fidelity) const;

  // z = z_eq + J q (eq 2.16); generalised strut forces act through J^T.
  const Eigen::Matrix<double, 2, 4>& strut_kinematics() const { return strut_j_; }
  // Tyre contact points' heights = G q.
  const Eigen::Matrix<double, 2, 4>& tyre_kinematics() const { return tyre_g_; }

  // Strut state at deflection z from DESIGN height and velocity zd (not about equilibrium).
  // Throws std::domain_error if a gas volume is not positive there.
  StrutState strut_state(const PerSide& z, const PerSide& zd) const;

  // Static single-unit strut forces at equilibrium (what the RHS subtracts).
  const PerSide& static_force() const { return static_force_; }

  // Right-hand side dy/dt = f(t, y) of the workspace's fidelity, allocation-free. Returns 0,
  // or 1 (recoverable) at a state outside the model (a gas volume not positive:
  // ws.hyd.collapsed_circuit; compressible: ws.comp.failed_node / failed_circuit).
  int derivatives(const Excitation& ex, Workspace& ws, double t, const double* y, double* ydot) const;
  // Analytic Jacobian df/dy (column-major, state_size square). Same return codes.
  int jacobian(const Excitation& ex, Workspace& ws, double t, const double* y, double* jac) const;

  Linearization linearize(bool gravity_roll_moment) const;

 private:
  void solve_equilibrium();
  // Generalised accelerations from the strut forces (one unit each, absolute) and the inputs.
  void accelerations(const Excitation& ex, double t, const double* y, const double* strut_force, double* qdd) const;
  // d qdd / d q and d qdd / d qd (times the masses) of the tyres, the bar and the gravity
  // roll moment: everything but the struts.
  void body_jacobian(Eigen::Matrix4d& dq, Eigen::Matrix4d& dqd) const;
  int compressible_derivatives(const Excitation& ex, Workspace& ws, double t, const double* y, double* ydot) const;
  int compressible_jacobian(const Excitation& ex, Workspace& ws, double t, const double* y, double* jac) const;

  RollPlaneParams params_;
  IncompressibleNetwork network_;
  StaticEquilibrium equilibrium_;
  PerSide static_force_{};
  Eigen::Matrix<double, 2, 4> strut_j_, tyre_g_;
  Eigen::Vector4d mass_;
  std::optional<CompressibleNetwork> compressible_;
  std::string compressible_error_;  // why compressible_ is empty
};

}  // namespace hydrolink
