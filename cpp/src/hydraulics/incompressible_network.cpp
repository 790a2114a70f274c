#include "hydrolink/hydraulics/incompressible_network.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace hydrolink {

namespace {
const char* chamber_name(ChamberKind k) { return k == ChamberKind::kHead ? "chamber II (head)" : "chamber I (rod side)"; }

[[noreturn]] void bad_netlist(const std::string& what) {
  throw std::invalid_argument("netlist: " + what);
}
}  // namespace

IncompressibleNetwork::IncompressibleNetwork(Netlist netlist, std::vector<StrutGeometry> struts, FluidParams fluid)
    : netlist_(std::move(netlist)), struts_(std::move(struts)), fluid_(fluid) {
  const int ns = num_struts();
  const int nc = num_circuits();
  if (nc == 0) bad_netlist("has no circuit");
  chamber_node_.assign(2 * ns, -1);
  gas_v0_.resize(nc);
  gas_charge_.resize(nc);
  gas_dz_ = Eigen::MatrixXd::Zero(nc, ns);
  const double n = fluid_.polytropic_index;

  for (int c = 0; c < nc; ++c) {
    const Circuit& circ = netlist_.circuits[c];
    std::ostringstream where;
    where << "circuit " << c;
    if (!(circ.gas_volume > 0.0) || !std::isfinite(circ.gas_volume))
      bad_netlist(where.str() + ": accumulator gas_volume must be > 0");
    if (!(circ.gas_pressure > 0.0) || !std::isfinite(circ.gas_pressure))
      bad_netlist(where.str() + ": accumulator gas_pressure must be > 0");
    if (circ.nodes.empty()) bad_netlist(where.str() + " has no chamber");
    gas_v0_[c] = circ.gas_volume;
    gas_charge_[c] = circ.gas_pressure * std::pow(circ.gas_volume, n);  // eq (2.35)
    // Each input may be in range and the charge still overflow or underflow (v_0 = 1e-300
    // with n = 1.7): the gas law would then give 0, inf or NaN pressures at rest.
    if (!(gas_charge_[c] > 0.0) || !std::isfinite(gas_charge_[c]) ||
        !std::isfinite(gas_charge_[c] * std::pow(circ.gas_volume, -n))) {
      std::ostringstream os;
      os << where.str() << ": the gas charge p_0 v_0^n = " << gas_charge_[c]
         << " is out of floating-point range (static_pressure, gas_volume, polytropic_index)";
      bad_netlist(os.str());
    }
    const int first = num_nodes();
    for (int k = 0; k < static_cast<int>(circ.nodes.size()); ++k) {
      const CircuitNode& node = circ.nodes[k];
      const int s = node.chamber.strut;
      if (s < 0 || s >= ns) bad_netlist(where.str() + ": chamber of strut " + std::to_string(s) + " which does not exist");
      if (node.parent < -1 || node.parent >= k)
        bad_netlist(where.str() + ": node " + std::to_string(k) + " must name an earlier node or the accumulator (-1) as parent");
      int& slot = chamber_node_[2 * s + static_cast<int>(node.chamber.kind)];
      if (slot != -1)
        bad_netlist(std::string(chamber_name(node.chamber.kind)) + " of strut " + std::to_string(s) + " is in two places");
      const double area = node.chamber.kind == ChamberKind::kHead ? struts_[s].head_area : struts_[s].rod_side_area;
      if (!(area > 0.0))
        bad_netlist(std::string(chamber_name(node.chamber.kind)) + " of strut " + std::to_string(s) + " has zero area");
      if (node.link.kind == LinkKind::kOrifice) {
        if (node.link.damper < 0 || node.link.damper >= static_cast<int>(netlist_.dampers.size()) ||
            !netlist_.dampers[node.link.damper])
          bad_netlist(where.str() + ": orifice names no damper");
      } else {
        validate(node.link.pipe);
      }
      slot = first + k;
      node_circuit_.push_back(c);
      node_parent_.push_back(node.parent < 0 ? -1 : first + node.parent);
      node_strut_.push_back(s);
      node_link_.push_back(node.link);
      node_pipe_resistance_.push_back(
          node.link.kind == LinkKind::kPipe
              ? 128.0 * fluid_.viscosity * node.link.pipe.length / (M_PI * std::pow(node.link.pipe.diameter, 4))
              : 0.0);
      // D = 1e-100 gives D^4 = 0: an infinite resistance, and inf * 0 = NaN at rest.
      if (node.link.kind == LinkKind::kPipe &&
          (!std::isfinite(node_pipe_resistance_.back()) || !(node_pipe_resistance_.back() > 0.0))) {
        std::ostringstream os;
        os << where.str() << ": the pipe's laminar resistance 128 mu L / (pi D^4) = " << node_pipe_resistance_.back()
           << " Pa s/m^3 is out of floating-point range (viscosity, pipe_length, pipe_diameter)";
        bad_netlist(os.str());
      }
      // Chamber II grows by A_2 dz, chamber I shrinks by A_1 dz (eqs 2.39, 2.47); the
      // fluid comes from (goes to) the accumulator, whose gas volume follows.
      gas_dz_(c, s) += node.chamber.kind == ChamberKind::kHead ? area : -area;
    }
  }
  for (int s = 0; s < ns; ++s)
    if (chamber_node_[2 * s] < 0)
      bad_netlist("chamber II (head) of strut " + std::to_string(s) + " is in no circuit: the strut could carry no load");

  // Link flows, towards the accumulator: a link carries what its chamber and everything
  // below it displace, Q = -sum dV/dt (eqs 2.41-2.43). Children come after parents.
  const int nn = num_nodes();
  flow_dzd_ = Eigen::MatrixXd::Zero(nn, ns);
  for (int i = nn - 1; i >= 0; --i) {
    const int s = node_strut_[i];
    const bool head = chamber_node_[2 * s] == i;
    flow_dzd_(i, s) -= head ? struts_[s].head_area : -struts_[s].rod_side_area;
    if (node_parent_[i] >= 0) flow_dzd_.row(node_parent_[i]) += flow_dzd_.row(i);
  }
  for (int i = 0; i < nn; ++i)
    if (node_link_[i].kind == LinkKind::kPipe) pipe_nodes_.push_back(i);
  // A strut's damper: the first orifice on the path from its chamber II to the accumulator.
  strut_damper_node_.assign(ns, -1);
  for (int s = 0; s < ns; ++s)
    for (int i = chamber_node_[2 * s]; i >= 0; i = node_parent_[i])
      if (node_link_[i].kind == LinkKind::kOrifice) { strut_damper_node_[s] = i; break; }
  // Every damper must give a finite drop and slope at rest: a discharge coefficient of
  // 5e-324 passes "> 0" but makes rho / (2 C_d^2 a^2) infinite, and the drop at zero flow
  // NaN (inf * 0), a silent NaN in every output. (Overflow at large flows is a run's
  // failure, reported as a SimulationError when it happens.)
  for (int i = 0; i < nn; ++i) {
    if (node_link_[i].kind != LinkKind::kOrifice) continue;
    const DamperState d = netlist_.dampers[node_link_[i].damper]->evaluate(0.0, fluid_);
    if (!std::isfinite(d.pressure_drop) || !std::isfinite(d.slope)) {
      std::ostringstream os;
      os << "circuit " << node_circuit_[i] << ": the orifice of strut " << node_strut_[i]
         << " gives a non-finite pressure drop at rest (orifice_area, discharge_coefficient and density are "
            "out of floating-point range together)";
      bad_netlist(os.str());
    }
  }
}

IncompressibleNetwork::Workspace IncompressibleNetwork::make_workspace() const {
  const int ns = num_struts(), nc = num_circuits(), nn = num_nodes();
  Workspace ws;
  ws.gas_volume = Eigen::VectorXd::Zero(nc);
  ws.gas_pressure = Eigen::VectorXd::Zero(nc);
  ws.dgas_dz = Eigen::MatrixXd::Zero(nc, ns);
  ws.node_flow = Eigen::VectorXd::Zero(nn);
  ws.node_pressure = Eigen::VectorXd::Zero(nn);
  ws.node_dp_dz = Eigen::MatrixXd::Zero(nn, ns);
  ws.node_dp_dzd = Eigen::MatrixXd::Zero(nn, ns);
  ws.node_stage.assign(nn, 1);
  ws.force = Eigen::VectorXd::Zero(ns);
  ws.dforce_dz = Eigen::MatrixXd::Zero(ns, ns);
  ws.dforce_dzd = Eigen::MatrixXd::Zero(ns, ns);
  return ws;
}

bool IncompressibleNetwork::evaluate(const double* z, const double* zd, Workspace& ws, bool derivatives,
                                const double* added_volume) const {
  const int ns = num_struts(), nc = num_circuits(), nn = num_nodes();
  const double n = fluid_.polytropic_index;
  const Eigen::Map<const Eigen::VectorXd> zv(z, ns), zdv(zd, ns);
  ws.collapsed_circuit = -1;
  for (int c = 0; c < nc; ++c) {
    const double v = gas_v0_[c] + gas_dz_.row(c).dot(zv) - (added_volume ? added_volume[c] : 0.0);  // eq (2.47)
    ws.gas_volume[c] = v;
    if (!(v > 0.0)) {
      ws.collapsed_circuit = c;
      return false;
    }
    const double p = gas_charge_[c] * std::pow(v, -n);  // eq (2.46)
    ws.gas_pressure[c] = p;
    if (derivatives) ws.dgas_dz.row(c) = (-n * p / v) * gas_dz_.row(c);
  }
  for (int i = 0; i < nn; ++i) {
    const double q = flow_dzd_.row(i).dot(zdv);
    ws.node_flow[i] = q;
    double dp, slope;
    if (node_link_[i].kind == LinkKind::kOrifice) {
      const DamperState d = netlist_.dampers[node_link_[i].damper]->evaluate(q, fluid_);  // eq (2.44)
      dp = d.pressure_drop;
      slope = d.slope;
      ws.node_stage[i] = d.stage;
    } else {
      slope = node_pipe_resistance_[i];  // eq (2.38), laminar
      dp = slope * q;
      ws.node_stage[i] = 0;
    }
    // The chamber is upstream of its link when the flow runs towards the accumulator.
    const int parent = node_parent_[i];
    const double p_parent = parent < 0 ? ws.gas_pressure[node_circuit_[i]] : ws.node_pressure[parent];
    ws.node_pressure[i] = p_parent + dp;
    if (derivatives) {
      if (parent < 0) {
        ws.node_dp_dz.row(i) = ws.dgas_dz.row(node_circuit_[i]);
        ws.node_dp_dzd.row(i) = slope * flow_dzd_.row(i);
      } else {
        ws.node_dp_dz.row(i) = ws.node_dp_dz.row(parent);
        ws.node_dp_dzd.row(i) = ws.node_dp_dzd.row(parent) + slope * flow_dzd_.row(i);
      }
    }
  }
  const double pa = fluid_.atmospheric_pressure;
  for (int s = 0; s < ns; ++s) {
    const double a2 = struts_[s].head_area, a1 = struts_[s].rod_side_area;
    const int h = chamber_node_[2 * s], r = chamber_node_[2 * s + 1];
    const double p2 = ws.node_pressure[h];
    const double p1 = r >= 0 ? ws.node_pressure[r] : pa;
    ws.force[s] = p2 * a2 - p1 * a1 - pa * (a2 - a1);  // eqs (2.17), (2.51) before the static part
    if (derivatives) {
      ws.dforce_dz.row(s) = a2 * ws.node_dp_dz.row(h);
      ws.dforce_dzd.row(s) = a2 * ws.node_dp_dzd.row(h);
      if (r >= 0) {
        ws.dforce_dz.row(s) -= a1 * ws.node_dp_dz.row(r);
        ws.dforce_dzd.row(s) -= a1 * ws.node_dp_dzd.row(r);
      }
    }
  }
  return true;
}

double IncompressibleNetwork::chamber_pressure(const Workspace& ws, int strut, ChamberKind kind) const {
  const int node = chamber_node(strut, kind);
  return node >= 0 ? ws.node_pressure[node] : fluid_.atmospheric_pressure;
}

}  // namespace hydrolink
