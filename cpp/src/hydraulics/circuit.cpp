#include "hydrolink/hydraulics/circuit.hpp"

#include <stdexcept>

#include "hydrolink/dampers/fixed_orifice.hpp"

namespace hydrolink {

namespace {
// One accumulator per strut, charged as that strut's gas (Table 3.2), with the strut's
// damper between chamber II and it.
Circuit accumulator_circuit(const StrutParams& s, int strut, const std::shared_ptr<const Damper>& damper,
                            Netlist& net) {
  net.dampers.push_back(damper);
  Circuit c;
  c.gas_volume = s.gas_volume;
  c.gas_pressure = s.static_pressure;
  CircuitNode head;
  head.chamber = {strut, ChamberKind::kHead};
  head.parent = -1;
  head.link.kind = LinkKind::kOrifice;
  head.link.damper = static_cast<int>(net.dampers.size()) - 1;
  c.nodes.push_back(head);
  return c;
}
}  // namespace

StrutDampers fixed_orifices(const std::array<StrutParams, 2>& struts) {
  return {std::make_shared<FixedOrifice>(struts[0].orifice_area), std::make_shared<FixedOrifice>(struts[1].orifice_area)};
}

Netlist unconnected_netlist(const std::array<StrutParams, 2>& struts) {
  return unconnected_netlist(struts, fixed_orifices(struts));
}

Netlist unconnected_netlist(const std::array<StrutParams, 2>& struts, const StrutDampers& dampers) {
  return paired_netlist("unconnected", {struts[0], struts[1]}, {-1, -1}, PipeParams{}, {dampers[0], dampers[1]});
}

Netlist roll_interconnected_netlist(const std::array<StrutParams, 2>& struts, const PipeParams& pipe) {
  return roll_interconnected_netlist(struts, pipe, fixed_orifices(struts));
}

Netlist roll_interconnected_netlist(const std::array<StrutParams, 2>& struts, const PipeParams& pipe,
                                    const StrutDampers& dampers) {
  // Chamber I of the opposite strut piped to each chamber II (eq 2.38).
  return paired_netlist("roll-interconnected", {struts[0], struts[1]}, {1, 0}, pipe, {dampers[0], dampers[1]});
}

Netlist paired_netlist(const std::string& name, const std::vector<StrutParams>& struts, const std::vector<int>& partner,
                       const PipeParams& pipe, const std::vector<std::shared_ptr<const Damper>>& dampers) {
  const int n = static_cast<int>(struts.size());
  if (static_cast<int>(partner.size()) != n || static_cast<int>(dampers.size()) != n)
    throw std::invalid_argument("netlist: one partner and one damper per strut expected");
  Netlist net;
  net.name = name;
  for (int s = 0; s < n; ++s) {
    Circuit c = accumulator_circuit(struts[s], s, dampers[s], net);
    if (partner[s] >= 0) {
      if (partner[s] >= n || partner[s] == s)
        throw std::invalid_argument("netlist: strut " + std::to_string(s) + " is paired with strut " +
                                    std::to_string(partner[s]) + ", which is not another strut");
      CircuitNode rod;  // chamber I of the partner, piped to this chamber II (eq 2.38)
      rod.chamber = {partner[s], ChamberKind::kRod};
      rod.parent = 0;
      rod.link.kind = LinkKind::kPipe;
      rod.link.pipe = pipe;
      c.nodes.push_back(rod);
    }
    net.circuits.push_back(c);
  }
  return net;
}

}  // namespace hydrolink
