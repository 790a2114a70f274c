// Evaluates a Netlist for compressible fluid: the second fidelity level. Where the
// incompressible IncompressibleNetwork derives every pressure from the strut motion, here the
// hydraulics have states of their own:
//   - the absolute pressure of every chamber and of every inner node of a segmented pipe,
//     from mass conservation with an effective bulk modulus (fluid_compressibility.hpp):
//       dp/dt = beta(p) (r(p) Q_net - dV/dt) / V,  r = rho_a / (rho w);
//   - each accumulator's gas volume, dV_g/dt = -Q_in (polytropic p V^n = const), and for a
//     thermal accumulator its gas temperature, dT/dt = (T_w - T)/tau - (gamma - 1) T V_g'/V_g
//     (ideal gas, p V / T = const);
//   - each pipe segment's flow, (rho L_s / A) dQ/dt = p_up - p_down - friction - minor losses;
//   - each pressure-control valve's open area with valve_time_constant > 0,
//     tau_v da/dt = a(dp) - a.
// Orifice flows are algebraic (orifice_flow.hpp). Link flows are volume flows at the
// reference density rho_a (mass flow / rho_a), so the fluid mass of a closed circuit,
// sum rho w V over its nodes plus rho_a times the oil in its accumulator, is conserved by
// the equations exactly. Const after construction; all scratch lives in a Workspace.
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "hydrolink/hydraulics/circuit.hpp"
#include "hydrolink/hydraulics/compressible_params.hpp"
#include "hydrolink/hydraulics/incompressible_network.hpp"
#include "hydrolink/hydraulics/network_topology.hpp"

namespace hydrolink {

// The gas model of accumulator (circuit) `circuit` of `num_circuits`: params.gas_model's
// only entry, or its entry for that circuit. Throws std::invalid_argument for another count.
GasModel accumulator_gas_model(const CompressibleParams& params, int circuit, int num_circuits);

// The network's rest state: the incompressible static equilibrium it starts from.
struct HydraulicRest {
  std::vector<double> strut_deflection;  // (nstrut) m from design height
  std::vector<double> gas_volume;        // (ncircuit) m^3
  std::vector<double> gas_pressure;      // (ncircuit) Pa abs
};

class CompressibleNetwork {
 public:
  struct Workspace {
    Eigen::VectorXd hdot;              // (nh) d h / dt
    Eigen::VectorXd force;             // (nstrut) N, one strut: p2 A2 - p1 A1 - pa (A2 - A1)
    Eigen::VectorXd node_pressure;     // (nnode) Pa abs
    Eigen::VectorXd node_volume;       // (nnode) m^3
    Eigen::VectorXd gas_pressure;      // (ncircuit) Pa abs
    Eigen::VectorXd gas_volume;        // (ncircuit) m^3
    Eigen::VectorXd gas_temperature;   // (ncircuit) K (polytropic: from p V / T = const)
    Eigen::VectorXd branch_flow;       // (nbranch) m^3/s, up -> down
    Eigen::VectorXd branch_drop;       // (nbranch) Pa, p_up - p_down
    Eigen::VectorXd branch_reynolds;   // (nbranch) -, pipe segments only
    Eigen::VectorXd branch_area;       // (nbranch) m^2, orifices only
    Eigen::MatrixXd dh_dh;             // (nh x nh)
    Eigen::MatrixXd dh_dz, dh_dzd;     // (nh x nstrut)
    // scratch
    Eigen::VectorXd beta, dbeta, ratio, qnet, vdot, gas_dp_dv, gas_dp_dt, dq_ddrop, dq_darea;
    int failed_node{-1};               // pressure node with p <= 0 or V <= 0, or -1
    int failed_circuit{-1};            // accumulator with V_g <= 0 or T <= 0, or -1
  };

  CompressibleNetwork(const IncompressibleNetwork& incompressible, std::vector<StrutGeometry> struts, FluidParams fluid,
                      CompressibleParams params, const HydraulicRest& rest);

  int num_states() const { return nh_; }
  int num_struts() const { return static_cast<int>(struts_.size()); }
  int num_nodes() const { return static_cast<int>(nodes_.size()); }
  int num_branches() const { return static_cast<int>(branches_.size()); }
  int num_circuits() const { return static_cast<int>(accumulators_.size()); }
  const CompressibleParams& params() const { return params_; }
  Workspace make_workspace() const;

  // The state at static equilibrium (every derivative zero there).
  const Eigen::VectorXd& rest_state() const { return rest_; }
  // Typical magnitude of each state, for absolute tolerances (Pa, m^3, K, m^3/s, m^2): see
  // the k...Scale constants below for how each is derived from the rest state.
  const Eigen::VectorXd& state_scale() const { return scale_; }
  // Names of the states, e.g. "p[strut 0 chamber II]", "Q[pipe of circuit 0, segment 1]".
  const std::vector<std::string>& state_names() const { return names_; }

  // z: deflection from design height, zd: velocity (nstrut each); h: the hydraulic states.
  // Returns false (ws.failed_node / failed_circuit say which) at a state outside the model:
  // a pressure <= 0, an emptied chamber, a collapsed gas volume.
  bool evaluate(const double* z, const double* zd, const double* h, Workspace& ws, bool jacobian) const;

  // d force / d h (nstrut x nh): constant, the piston areas.
  const Eigen::MatrixXd& force_gradient() const { return dforce_dh_; }
  // Node of a strut's chamber (-1 if vented), the branch of its damper, the first segment
  // of each pipe link.
  int chamber_node(int strut, ChamberKind kind) const { return chamber_node_[2 * strut + static_cast<int>(kind)]; }
  // m, the strut deflection from design height at which the chamber holds no fluid (its
  // volume at design height plus sign A z is 0): chamber II empties below it, chamber I
  // above it; NaN for a chamber in no circuit (vented) or of zero area.
  double empty_deflection(int strut, ChamberKind kind) const;
  // m^3, the chamber's volume at deflection z from design height (NaN as above).
  double chamber_volume(int strut, ChamberKind kind, double z) const;
  int strut_damper_branch(int strut) const { return strut_damper_branch_[strut]; }
  int strut_circuit(int strut) const { return topo_->strut_circuit(strut); }
  const std::vector<int>& pipe_branches() const { return pipe_first_branch_; }
  // The damper's stage at a branch's current drop and area (after evaluate()).
  int damper_stage(const Workspace& ws, int branch) const;
  // Fluid mass per circuit [kg]: nodes' rho w V plus rho_a (V_g,rest - V_g) (after evaluate()).
  void circuit_mass(const Workspace& ws, double* mass) const;

 private:
  // Absolute-tolerance scales (atol_i = atol * scale_i), each a multiple of a rest quantity
  // so that one atol means the same relative resolution on every design:
  // an absolute pressure is never near zero (but in cavitation): a percent of the circuit's
  // rest pressure (7-10 kPa on the thesis' 0.7-1 MPa struts, where a fixed 1e4 Pa was used);
  static constexpr double kPressureScale = 1e-2;
  // a gas volume changes by a fraction of itself: its rest volume;
  static constexpr double kGasVolumeScale = 1.0;
  // a gas temperature stays near the wall's: the wall temperature;
  static constexpr double kTemperatureScale = 1.0;
  // a pipe carries what its chamber displaces, area times piston speed: at 1 m/s, beyond
  // every strut speed of the thesis' inputs;
  static constexpr double kReferencePistonSpeed = 1.0;  // m/s
  // a valve's area moves between its stage-I and its open area: its area at rest.
  static constexpr double kValveAreaScale = 1.0;

  struct Node {
    int strut{-1};         // -1: an inner pipe node
    int circuit{0};
    double sign{0.0};      // +1 chamber II (grows with z), -1 chamber I
    double area{0.0};      // m^2
    double volume0{0.0};   // m^3 at design height (z = 0)
  };
  struct Branch {
    int up{0};             // pressure node
    int down{0};           // pressure node, or -1 - circuit for the accumulator
    bool pipe{false};
    int damper{-1};        // orifice: index into dampers_
    int flow_state{-1};    // pipe segment: state index of its flow
    int valve_state{-1};   // orifice with valve dynamics: state index of its area
    double inertance{0.0}; // kg/m^4, rho L_s / A (times inertance_factor)
    double length{0.0}, diameter{0.0}, minor_loss{0.0};
    double area_scale{0.0};  // m^2, pipe segment: the piston area of the chamber it drains
  };
  struct Accumulator {
    int volume_state{0};
    int temperature_state{-1};  // thermal model only
    double charge{0.0};         // polytropic: p V^n; thermal: p V / T
    double rest_volume{0.0};
    double rest_pv{0.0};        // p V at rest: a polytropic gas's T = T_w p V / rest_pv
  };
  // Adds coef * dQ_b/dh to row `row` of dh_dh (Q_b's dependence on pressures, gas, valve).
  void add_flow_gradient(Workspace& ws, int row, int b, double coef) const;
  double down_pressure(const Workspace& ws, const Branch& br) const;
  const Damper& damper(const Branch& br) const { return *topo_->netlist().dampers[br.damper]; }

  std::shared_ptr<const NetworkTopology> topo_;  // the incompressible network's, shared
  std::vector<StrutGeometry> struts_;
  FluidParams fluid_;
  CompressibleParams params_;
  std::vector<Node> nodes_;
  std::vector<Branch> branches_;
  std::vector<Accumulator> accumulators_;
  std::vector<std::vector<int>> node_in_, node_out_;   // branches ending / starting at each node
  std::vector<std::vector<int>> acc_in_;               // branches ending at each accumulator
  std::vector<int> chamber_node_, strut_damper_branch_, pipe_first_branch_;
  int nh_{0}, gas_offset_{0};
  Eigen::VectorXd rest_, scale_;
  std::vector<std::string> names_;
  Eigen::MatrixXd dforce_dh_;
};

}  // namespace hydrolink
