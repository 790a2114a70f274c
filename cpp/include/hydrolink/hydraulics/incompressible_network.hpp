// Evaluates a Netlist for incompressible fluid (the thesis' model): the accumulator gas
// volumes follow algebraically from the strut deflections, the flow in each link from the
// strut velocities (a tree rooted at the accumulator carries what its subtree displaces),
// and each chamber pressure is its accumulator's gas pressure plus the drops along the
// path. The netlist is flattened once (network_topology.hpp), shared with the compressible
// evaluator. Const after construction; all scratch lives in a Workspace.
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <vector>

#include "hydrolink/hydraulics/circuit.hpp"
#include "hydrolink/hydraulics/network_topology.hpp"

namespace hydrolink {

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
    Eigen::VectorXd node_slope;       // (nnode) Pa s/m^3, d(pressure drop)/d(flow) of each link
    std::vector<int> node_stage;      // (nnode)
    Eigen::VectorXd force;            // (nstrut) N, one strut: p2 A2 - p1 A1 - pa (A2 - A1)
    Eigen::MatrixXd dforce_dz;        // (nstrut x nstrut) N/m
    Eigen::MatrixXd dforce_dzd;       // (nstrut x nstrut) N s/m
    int collapsed_circuit{-1};        // circuit whose gas volume reached <= 0, or -1
  };

  IncompressibleNetwork(Netlist netlist, std::vector<StrutGeometry> struts, FluidParams fluid);

  int num_struts() const { return topo_->num_struts(); }
  int num_circuits() const { return topo_->num_circuits(); }
  int num_nodes() const { return topo_->num_nodes(); }
  const Netlist& netlist() const { return topo_->netlist(); }
  // The flattened netlist, shared with the CompressibleNetwork built on this one.
  const NetworkTopology& topology() const { return *topo_; }
  const std::shared_ptr<const NetworkTopology>& shared_topology() const { return topo_; }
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
  int chamber_node(int strut, ChamberKind kind) const { return topo_->chamber_node(strut, kind); }
  int node_circuit(int node) const { return topo_->node(node).circuit; }
  // Circuit holding a strut's chamber II: its accumulator is "the strut's" (p_3).
  int strut_circuit(int strut) const { return topo_->strut_circuit(strut); }
  // Node whose link is the strut's own damper (the orifice on the path from chamber II), or -1.
  int strut_damper_node(int strut) const { return topo_->strut_damper_node(strut); }
  // The damper of an orifice node re-evaluated at the node's flow (for analysis, not the RHS).
  DamperState damper_state(const Workspace& ws, int node) const {
    return topo_->damper(node).evaluate(ws.node_flow[node], fluid_);
  }
  // d(gas volume)/dz for a circuit (volume bookkeeping; used by conservation tests).
  const Eigen::MatrixXd& gas_volume_gradient() const { return gas_dz_; }
  const FluidParams& fluid() const { return fluid_; }
  // Nodes whose link is a pipe, in netlist order; the link of a node.
  const std::vector<int>& pipe_nodes() const { return topo_->pipe_nodes(); }
  const Link& netlist_link(int node) const { return topo_->node(node).link; }

 private:
  std::shared_ptr<const NetworkTopology> topo_;
  FluidParams fluid_;
  std::vector<double> node_pipe_resistance_;  // Pa s/m^3, 128 mu L / (pi D^4) (eq 2.38)
  Eigen::VectorXd gas_v0_;             // (ncircuit)
  Eigen::VectorXd gas_charge_;         // (ncircuit) p_0 v_0^n
  Eigen::MatrixXd gas_dz_;             // (ncircuit x nstrut) dV_gas/dz
  Eigen::MatrixXd flow_dzd_;           // (nnode x nstrut) dQ_link/dzd
  // The same, flattened for evaluate()'s loops: no Eigen dynamic row access and topology
  // indirections in the right-hand side (docs/performance.md, issue 17's default path); the
  // sums run in the order of Eigen's dot() of a strided row: bit for bit the same values.
  // A link's law, chosen once here: the laminar pipe and the fixed orifice (every preset's
  // links) inline in the right-hand side, any other damper through its virtual evaluate().
  enum class NodeLaw : int { kPipe, kFixedOrifice, kDamper };
  struct NodePlan {
    int circuit, parent;     // as NetworkTopology::Node
    NodeLaw law;
    double coefficient;      // kPipe: the resistance [Pa s/m^3]; kFixedOrifice: FixedOrifice::coefficient
    const Damper* damper;    // the orifice's (kFixedOrifice, kDamper), nullptr for a pipe
  };
  struct StrutPlan {
    double head_area, rod_side_area;  // m^2, A_2, A_1
    double vented_force;              // N, pa (A_2 - A_1): the atmosphere's share of the force
    int head_node, rod_node;          // nodes of chambers II and I (rod_node -1: vented)
  };
  int ns_{0}, nc_{0}, nn_{0};          // struts, circuits, nodes (the topology's, kept at hand)
  std::vector<NodePlan> node_plan_;    // (nnode)
  std::vector<StrutPlan> strut_plan_;  // (nstrut)
  std::vector<double> gas_dz_rows_;    // (ncircuit x nstrut) gas_dz_, row-major
  std::vector<double> flow_dzd_rows_;  // (nnode x nstrut) flow_dzd_, row-major
};

}  // namespace hydrolink
