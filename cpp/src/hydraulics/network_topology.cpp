#include "hydrolink/hydraulics/network_topology.hpp"

#include <cmath>
#include <stdexcept>

namespace hydrolink {

namespace {
const char* chamber_name(ChamberKind k) { return k == ChamberKind::kHead ? "chamber II (head)" : "chamber I (rod side)"; }

[[noreturn]] void bad_netlist(const std::string& what) { throw std::invalid_argument("netlist: " + what); }
}  // namespace

std::string NetworkTopology::strut_name(int strut) const {
  return struts_[strut].name.empty() ? "strut " + std::to_string(strut) : struts_[strut].name;
}

NetworkTopology::NetworkTopology(Netlist netlist, std::vector<StrutGeometry> struts)
    : netlist_(std::move(netlist)), struts_(std::move(struts)) {
  const int ns = num_struts(), nc = num_circuits();
  if (nc == 0) bad_netlist("has no circuit");
  chamber_node_.assign(2 * ns, -1);
  for (int c = 0; c < nc; ++c) {
    const Circuit& circ = netlist_.circuits[c];
    const std::string where = "circuit " + std::to_string(c);
    if (!(circ.gas_volume > 0.0) || !std::isfinite(circ.gas_volume))
      bad_netlist(where + ": accumulator gas_volume must be > 0");
    if (!(circ.gas_pressure > 0.0) || !std::isfinite(circ.gas_pressure))
      bad_netlist(where + ": accumulator gas_pressure must be > 0");
    if (circ.nodes.empty()) bad_netlist(where + " has no chamber");
    const int first = num_nodes();
    for (int k = 0; k < static_cast<int>(circ.nodes.size()); ++k) {
      const CircuitNode& cn = circ.nodes[k];
      const int s = cn.chamber.strut;
      if (s < 0 || s >= ns) bad_netlist(where + ": chamber of strut " + std::to_string(s) + " which does not exist");
      if (cn.parent < -1 || cn.parent >= k)
        bad_netlist(where + ": node " + std::to_string(k) + " must name an earlier node or the accumulator (-1) as parent");
      int& slot = chamber_node_[2 * s + static_cast<int>(cn.chamber.kind)];
      if (slot != -1)
        bad_netlist(std::string(chamber_name(cn.chamber.kind)) + " of strut " + std::to_string(s) + " is in two places");
      const bool head = cn.chamber.kind == ChamberKind::kHead;
      const double area = head ? struts_[s].head_area : struts_[s].rod_side_area;
      if (!(area > 0.0)) {  // a single-acting strut's chamber I cannot be joined to anything
        const std::string field = std::string(head ? "head_area" : "rod_side_area") + "[" + strut_name(s) + "]";
        detail::throw_invalid(field, area,
                              "> 0 for layout '" + netlist_.name + "' (its " + chamber_name(cn.chamber.kind) +
                                  " is in circuit " + std::to_string(c) +
                                  "; 0 means a single-acting, unconnected strut)");
      }
      if (cn.link.kind == LinkKind::kOrifice) {
        if (cn.link.damper < 0 || cn.link.damper >= static_cast<int>(netlist_.dampers.size()) ||
            !netlist_.dampers[cn.link.damper])
          bad_netlist(where + ": orifice names no damper");
      } else {
        validate(cn.link.pipe);
      }
      slot = first + k;
      Node nd;
      nd.circuit = c;
      nd.parent = cn.parent < 0 ? -1 : first + cn.parent;
      nd.chamber = cn.chamber;
      nd.link = cn.link;
      nd.area = area;
      nd.sign = head ? 1.0 : -1.0;
      nodes_.push_back(nd);
      if (cn.link.kind == LinkKind::kPipe) pipe_nodes_.push_back(first + k);
    }
  }
  for (int s = 0; s < ns; ++s)
    if (chamber_node_[2 * s] < 0)
      bad_netlist("chamber II (head) of strut " + std::to_string(s) + " is in no circuit: the strut could carry no load");
  strut_damper_node_.assign(ns, -1);
  for (int s = 0; s < ns; ++s)
    for (int i = chamber_node_[2 * s]; i >= 0; i = nodes_[i].parent)
      if (nodes_[i].link.kind == LinkKind::kOrifice) {
        strut_damper_node_[s] = i;
        break;
      }
}

}  // namespace hydrolink
