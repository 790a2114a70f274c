#include "hydrolink/hydraulics/incompressible_network.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace hydrolink {

IncompressibleNetwork::IncompressibleNetwork(Netlist netlist, std::vector<StrutGeometry> struts, FluidParams fluid)
    : topo_(std::make_shared<const NetworkTopology>(std::move(netlist), std::move(struts))), fluid_(fluid) {
  const NetworkTopology& topo = *topo_;
  const int ns = num_struts(), nc = num_circuits(), nn = num_nodes();
  gas_v0_.resize(nc);
  gas_charge_.resize(nc);
  gas_dz_ = Eigen::MatrixXd::Zero(nc, ns);
  const double n = fluid_.polytropic_index;
  for (int c = 0; c < nc; ++c) {
    const Circuit& circ = topo.circuit(c);
    gas_v0_[c] = circ.gas_volume;
    gas_charge_[c] = circ.gas_pressure * std::pow(circ.gas_volume, n);  // eq (2.35)
    // Each input may be in range and the charge still overflow or underflow (v_0 = 1e-300
    // with n = 1.7): the gas law would then give 0, inf or NaN pressures at rest.
    if (!(gas_charge_[c] > 0.0) || !std::isfinite(gas_charge_[c]) ||
        !std::isfinite(gas_charge_[c] * std::pow(circ.gas_volume, -n))) {
      std::ostringstream os;
      os << "netlist: circuit " << c << ": the gas charge p_0 v_0^n = " << gas_charge_[c]
         << " is out of floating-point range (static_pressure, gas_volume, polytropic_index)";
      throw std::invalid_argument(os.str());
    }
  }
  node_pipe_resistance_.assign(nn, 0.0);
  flow_dzd_ = Eigen::MatrixXd::Zero(nn, ns);
  for (int i = 0; i < nn; ++i) {
    const NetworkTopology::Node& nd = topo.node(i);
    // Chamber II grows by A_2 dz, chamber I shrinks by A_1 dz (eqs 2.39, 2.47); the
    // fluid comes from (goes to) the accumulator, whose gas volume follows.
    gas_dz_(nd.circuit, nd.chamber.strut) += nd.sign * nd.area;
    if (nd.link.kind != LinkKind::kPipe) continue;
    const double r = 128.0 * fluid_.viscosity * nd.link.pipe.length / (M_PI * std::pow(nd.link.pipe.diameter, 4));
    node_pipe_resistance_[i] = r;
    // D = 1e-100 gives D^4 = 0: an infinite resistance, and inf * 0 = NaN at rest.
    if (!std::isfinite(r) || !(r > 0.0)) {
      std::ostringstream os;
      os << "netlist: circuit " << nd.circuit << ": the pipe's laminar resistance 128 mu L / (pi D^4) = " << r
         << " Pa s/m^3 is out of floating-point range (viscosity, pipe_length, pipe_diameter)";
      throw std::invalid_argument(os.str());
    }
  }
  // Link flows, towards the accumulator: a link carries what its chamber and everything
  // below it displace, Q = -sum dV/dt (eqs 2.41-2.43). Children come after parents.
  for (int i = nn - 1; i >= 0; --i) {
    const NetworkTopology::Node& nd = topo.node(i);
    flow_dzd_(i, nd.chamber.strut) -= nd.sign * nd.area;
    if (nd.parent >= 0) flow_dzd_.row(nd.parent) += flow_dzd_.row(i);
  }
  gas_dz_rows_.resize(static_cast<size_t>(nc) * ns);
  flow_dzd_rows_.resize(static_cast<size_t>(nn) * ns);
  for (int c = 0; c < nc; ++c)
    for (int s = 0; s < ns; ++s) gas_dz_rows_[static_cast<size_t>(c) * ns + s] = gas_dz_(c, s);
  node_plan_.resize(nn);
  for (int i = 0; i < nn; ++i) {
    const NetworkTopology::Node& nd = topo.node(i);
    for (int s = 0; s < ns; ++s) flow_dzd_rows_[static_cast<size_t>(i) * ns + s] = flow_dzd_(i, s);
    const bool orifice = nd.link.kind == LinkKind::kOrifice;
    node_plan_[i] = NodePlan{nd.circuit, nd.parent, orifice ? &topo.damper(i) : nullptr, node_pipe_resistance_[i]};
  }
  strut_plan_.resize(ns);
  for (int s = 0; s < ns; ++s)
    strut_plan_[s] = StrutPlan{topo.struts()[s].head_area, topo.struts()[s].rod_side_area,
                               topo.chamber_node(s, ChamberKind::kHead), topo.chamber_node(s, ChamberKind::kRod)};
  // Every damper must give a finite drop and slope at rest: a discharge coefficient of
  // 5e-324 passes "> 0" but makes rho / (2 C_d^2 a^2) infinite, and the drop at zero flow
  // NaN (inf * 0), a silent NaN in every output. (Overflow at large flows is a run's
  // failure, reported as a SimulationError when it happens.)
  for (int i = 0; i < nn; ++i) {
    if (topo.node(i).link.kind != LinkKind::kOrifice) continue;
    const DamperState d = topo.damper(i).evaluate(0.0, fluid_);
    if (!std::isfinite(d.pressure_drop) || !std::isfinite(d.slope)) {
      std::ostringstream os;
      os << "netlist: circuit " << topo.node(i).circuit << ": the orifice of strut " << topo.node(i).chamber.strut
         << " gives a non-finite pressure drop at rest (orifice_area, discharge_coefficient and density are "
            "out of floating-point range together)";
      throw std::invalid_argument(os.str());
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

namespace {
// sum_j row[j] x[j] in the order Eigen's dot() of a strided row takes: from the first term on.
inline double row_dot(const double* row, const double* x, int n) {
  if (n == 0) return 0.0;
  double sum = row[0] * x[0];
  for (int j = 1; j < n; ++j) sum += row[j] * x[j];
  return sum;
}
}  // namespace

bool IncompressibleNetwork::evaluate(const double* z, const double* zd, Workspace& ws, bool derivatives,
                                const double* added_volume) const {
  const int ns = num_struts(), nc = num_circuits(), nn = num_nodes();
  const double n = fluid_.polytropic_index;
  ws.collapsed_circuit = -1;
  for (int c = 0; c < nc; ++c) {
    const double v = gas_v0_[c] + row_dot(&gas_dz_rows_[static_cast<size_t>(c) * ns], z, ns) -
                     (added_volume ? added_volume[c] : 0.0);  // eq (2.47)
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
    const NodePlan& nd = node_plan_[i];
    const double q = row_dot(&flow_dzd_rows_[static_cast<size_t>(i) * ns], zd, ns);
    ws.node_flow[i] = q;
    double dp, slope;
    if (nd.damper) {
      const DamperState d = nd.damper->evaluate(q, fluid_);  // eq (2.44)
      dp = d.pressure_drop;
      slope = d.slope;
      ws.node_stage[i] = d.stage;
    } else {
      slope = nd.resistance;  // eq (2.38), laminar
      dp = slope * q;
      ws.node_stage[i] = 0;
    }
    // The chamber is upstream of its link when the flow runs towards the accumulator.
    const int parent = nd.parent;
    const double p_parent = parent < 0 ? ws.gas_pressure[nd.circuit] : ws.node_pressure[parent];
    ws.node_pressure[i] = p_parent + dp;
    if (derivatives) {
      if (parent < 0) {
        ws.node_dp_dz.row(i) = ws.dgas_dz.row(nd.circuit);
        ws.node_dp_dzd.row(i) = slope * flow_dzd_.row(i);
      } else {
        ws.node_dp_dz.row(i) = ws.node_dp_dz.row(parent);
        ws.node_dp_dzd.row(i) = ws.node_dp_dzd.row(parent) + slope * flow_dzd_.row(i);
      }
    }
  }
  const double pa = fluid_.atmospheric_pressure;
  for (int s = 0; s < ns; ++s) {
    const StrutPlan& sp = strut_plan_[s];
    const double a2 = sp.head_area, a1 = sp.rod_side_area;
    const int h = sp.head_node, r = sp.rod_node;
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
