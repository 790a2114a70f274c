// A Netlist flattened once, for both evaluators (incompressible_network.hpp,
// compressible_network.hpp): its chambers as one array of nodes, circuit by circuit and
// parents before children, each with its parent, its link and its piston area, and the maps
// from a strut to its chambers, its accumulator's circuit and its damper. Building it checks
// the netlist's structure against the struts (std::invalid_argument); immutable after.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "hydrolink/hydraulics/circuit.hpp"

namespace hydrolink {

struct StrutGeometry {
  double head_area;      // m^2, A_2
  double rod_side_area;  // m^2, A_1
  std::string name{};    // for messages: "left", "FL", ...; empty = "strut <index>"
};

class NetworkTopology {
 public:
  struct Node {
    int circuit{0};
    int parent{-1};        // node index of the parent, -1 = the circuit's accumulator
    ChamberRef chamber{};
    Link link{};           // from this chamber to its parent
    double area{0.0};      // m^2, the chamber's piston area: A_2 (head) or A_1 (rod side)
    double sign{0.0};      // +1 chamber II (grows with extension z), -1 chamber I (shrinks)
  };

  NetworkTopology(Netlist netlist, std::vector<StrutGeometry> struts);

  int num_struts() const { return static_cast<int>(struts_.size()); }
  int num_circuits() const { return static_cast<int>(netlist_.circuits.size()); }
  int num_nodes() const { return static_cast<int>(nodes_.size()); }
  const Netlist& netlist() const { return netlist_; }
  const std::vector<StrutGeometry>& struts() const { return struts_; }
  const Circuit& circuit(int c) const { return netlist_.circuits[c]; }
  const Node& node(int i) const { return nodes_[i]; }
  // The damper of an orifice node.
  const Damper& damper(int node) const { return *netlist_.dampers[nodes_[node].link.damper]; }
  // Node of a strut's chamber, or -1 if vented.
  int chamber_node(int strut, ChamberKind kind) const { return chamber_node_[2 * strut + static_cast<int>(kind)]; }
  // Circuit holding a strut's chamber II: its accumulator is "the strut's" (p_3).
  int strut_circuit(int strut) const { return nodes_[chamber_node(strut, ChamberKind::kHead)].circuit; }
  // The strut's damper: the first orifice node on the path from its chamber II to the
  // accumulator, or -1.
  int strut_damper_node(int strut) const { return strut_damper_node_[strut]; }
  // Nodes whose link is a pipe, in netlist order.
  const std::vector<int>& pipe_nodes() const { return pipe_nodes_; }
  // "left", "FL", or "strut 2" when the geometry has no name.
  std::string strut_name(int strut) const;

 private:
  Netlist netlist_;
  std::vector<StrutGeometry> struts_;
  std::vector<Node> nodes_;
  std::vector<int> chamber_node_;       // (2 nstrut) node of each chamber or -1
  std::vector<int> strut_damper_node_;  // (nstrut)
  std::vector<int> pipe_nodes_;
};

}  // namespace hydrolink
