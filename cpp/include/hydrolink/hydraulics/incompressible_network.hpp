// Evaluates a Netlist for incompressible fluid (the thesis' model): the accumulator gas
// volumes follow algebraically from the strut deflections, the flow in each link from the
// strut velocities (a tree rooted at the accumulator carries what its subtree displaces),
// and each chamber pressure is its accumulator's gas pressure plus the drops along the
// path. Const after construction; all scratch lives in a Workspace.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "hydrolink/hydraulics/circuit.hpp"

namespace hydrolink {

struct StrutGeometry {
  double head_area;      // m^2, A_2
  double rod_side_area;  // m^2, A_1
};

class IncompressibleNetwork {
 public:
  struct Workspace {
    Eigen::VectorXd gas_volume;       // (ncircuit) m^3
    Eigen::VectorXd gas_pressure;     // (ncircuit) Pa
    Eigen::MatrixXd dgas_dz;          // (ncircuit x nstrut)
    Eigen::VectorXd node_flow;        // (nnode) m^3/s, towards the parent
    Eigen::VectorXd node_pressure;    // (nnode) Pa
    Eigen::MatrixXd node_dp_dz;       // (nnode x nstrut)
    Eigen::MatrixXd node_dp_dzd;      // (nnode x nstrut)
    std::vector<int> node_stage;      // (nnode)
    Eigen::VectorXd force;            // (nstrut) N, one strut: p2 A2 - p1 A1 - pa (A2 - A1)
    Eigen::MatrixXd dforce_dz;        // (nstrut x nstrut) N/m
    Eigen::MatrixXd dforce_dzd;       // (nstrut x nstrut) N s/m
    int collapsed_circuit{-1};        // circuit whose gas volume reached <= 0, or -1
  };

  IncompressibleNetwork(Netlist netlist, std::vector<StrutGeometry> struts, FluidParams fluid);

  int num_struts() const { return static_cast<int>(struts_.size()); }
  int num_circuits() const { return static_cast<int>(netlist_.circuits.size()); }
  int num_nodes() const { return static_cast<int>(node_circuit_.size()); }
  const Netlist& netlist() const { return netlist_; }
  Workspace make_workspace() const;

  // z: deflection from design height, zd: velocity (nstrut each, positive = extension).
  // Returns false (and sets ws.collapsed_circuit) if a gas volume is not positive.
  // added_volume (ncircuit, optional): fluid a levelling valve has pumped into each circuit
  // [m^3]; it takes the place of gas in the accumulator.
  bool evaluate(const double* z, const double* zd, Workspace& ws, bool derivatives,
                const double* added_volume = nullptr) const;

  // Pressure of a strut's chamber after evaluate(); atmospheric if vented.
  double chamber_pressure(const Workspace& ws, int strut, ChamberKind kind) const;
  // Node of a strut's chamber, or -1 if vented.
  int chamber_node(int strut, ChamberKind kind) const { return chamber_node_[2 * strut + static_cast<int>(kind)]; }
  int node_circuit(int node) const { return node_circuit_[node]; }
  // Circuit holding a strut's chamber II: its accumulator is "the strut's" (p_3).
  int strut_circuit(int strut) const { return node_circuit_[chamber_node(strut, ChamberKind::kHead)]; }
  // Node whose link is the strut's own damper (the orifice on the path from chamber II), or -1.
  int strut_damper_node(int strut) const { return strut_damper_node_[strut]; }
  // The damper of an orifice node re-evaluated at the node's flow (for analysis, not the RHS).
  DamperState damper_state(const Workspace& ws, int node) const {
    return netlist_.dampers[node_link_[node].damper]->evaluate(ws.node_flow[node], fluid_);
  }
  // d(gas volume)/dz for a circuit (volume bookkeeping; used by conservation tests).
  const Eigen::MatrixXd& gas_volume_gradient() const { return gas_dz_; }
  const FluidParams& fluid() const { return fluid_; }
  // Nodes whose link is a pipe, in netlist order; the link of a node.
  const std::vector<int>& pipe_nodes() const { return pipe_nodes_; }
  const Link& netlist_link(int node) const { return node_link_[node]; }

 private:
  Netlist netlist_;
  std::vector<StrutGeometry> struts_;
  FluidParams fluid_;
  // Flattened nodes (circuit by circuit), parents before children.
  std::vector<int> node_circuit_;      // circuit of each node
  std::vector<int> node_parent_;       // global parent index, -1 = accumulator
  std::vector<int> node_strut_;
  std::vector<Link> node_link_;
  std::vector<double> node_pipe_resistance_;  // Pa s/m^3, 128 mu L / (pi D^4) (eq 2.38)
  std::vector<int> chamber_node_;      // (2 nstrut) node of each chamber or -1
  std::vector<int> strut_damper_node_;
  std::vector<int> pipe_nodes_;
  Eigen::VectorXd gas_v0_;             // (ncircuit)
  Eigen::VectorXd gas_charge_;         // (ncircuit) p_0 v_0^n
  Eigen::MatrixXd gas_dz_;             // (ncircuit x nstrut) dV_gas/dz
  Eigen::MatrixXd flow_dzd_;           // (nnode x nstrut) dQ_link/dzd
};

}  // namespace hydrolink
