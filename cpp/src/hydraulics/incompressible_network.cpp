#include "hydrolink/hydraulics/incompressible_network.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "hydrolink/dampers/fixed_orifice.hpp"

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
    NodePlan& plan = node_plan_[i];
    plan = NodePlan{nd.circuit, nd.parent, NodeLaw::kPipe, node_pipe_resistance_[i], nullptr};
    if (nd.link.kind == LinkKind::kOrifice) {
      plan.damper = &topo.damper(i);
      const auto* fixed = dynamic_cast<const FixedOrifice*>(plan.damper);
      plan.law = fixed ? NodeLaw::kFixedOrifice : NodeLaw::kDamper;
      plan.coefficient = fixed ? fixed->coefficient(fluid_) : 0.0;
    }
  }
  strut_plan_.resize(ns);
  for (int s = 0; s < ns; ++s) {
    const double a2 = topo.struts()[s].head_area, a1 = topo.struts()[s].rod_side_area;
    strut_plan_[s] = StrutPlan{a2, a1, fluid_.atmospheric_pressure * (a2 - a1), topo.chamber_node(s, ChamberKind::kHead),
                               topo.chamber_node(s, ChamberKind::kRod)};
  }
  ns_ = ns;
  nc_ = nc;
  nn_ = nn;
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
  ws.node_slope = Eigen::VectorXd::Zero(nn);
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
// NS > 0: n is NS, known at compile time (the loop unrolls); NS = 0: any n.
template <int NS = 0>
inline double row_dot(const double* row, const double* x, int n) {
  if (NS > 0) n = NS;
  if (n == 0) return 0.0;
  double sum = row[0] * x[0];
  for (int j = 1; j < n; ++j) sum += row[j] * x[j];
  return sum;
}
}  // namespace

bool IncompressibleNetwork::evaluate(const double* z, const double* zd, Workspace& ws, bool derivatives,
                                     const double* added_volume) const {
  // The values first, through raw pointers into the workspace and the flattened plans (the
  // right-hand side's path: no Eigen dynamic rows, no virtual call for a pipe or a fixed
  // orifice), then, for a Jacobian only, their gradients from the stored slopes: the same
  // operations on the same numbers as one pass, bit for bit.
  const int ns = ns_, nc = nc_, nn = nn_;
  const double n = fluid_.polytropic_index;
  double* const gas_volume = ws.gas_volume.data();
  double* const gas_pressure = ws.gas_pressure.data();
  double* const flow = ws.node_flow.data();
  double* const pressure = ws.node_pressure.data();
  double* const slope = ws.node_slope.data();
  int* const stage = ws.node_stage.data();
  ws.collapsed_circuit = -1;
  // The value pass at a compile-time strut count for the vehicles' networks (2 struts: the
  // roll plane, 4: the full vehicle), any count otherwise: the same operations either way.
  const auto values = [&](auto ns_known) {
    constexpr int NS = decltype(ns_known)::value;
    const double* row = gas_dz_rows_.data();
    for (int c = 0; c < nc; ++c, row += ns) {
      const double v = gas_v0_[c] + row_dot<NS>(row, z, ns) - (added_volume ? added_volume[c] : 0.0);  // eq (2.47)
      gas_volume[c] = v;
      if (!(v > 0.0)) {
        ws.collapsed_circuit = c;
        return false;
      }
      gas_pressure[c] = gas_charge_[c] * std::pow(v, -n);  // eq (2.46)
    }
    row = flow_dzd_rows_.data();
    for (int i = 0; i < nn; ++i, row += ns) {
      const NodePlan& nd = node_plan_[i];
      const double q = row_dot<NS>(row, zd, ns);
      flow[i] = q;
      double dp;
      switch (nd.law) {
        case NodeLaw::kPipe:
          slope[i] = nd.coefficient;  // eq (2.38), laminar
          dp = nd.coefficient * q;
          stage[i] = 0;
          break;
        case NodeLaw::kFixedOrifice:
          FixedOrifice::law(nd.coefficient, q, dp, slope[i]);  // eq (2.44)
          stage[i] = 1;
          break;
        default: {
          const DamperState d = nd.damper->evaluate(q, fluid_);  // eq (2.44)
          dp = d.pressure_drop;
          slope[i] = d.slope;
          stage[i] = d.stage;
        }
      }
      // The chamber is upstream of its link when the flow runs towards the accumulator.
      pressure[i] = (nd.parent < 0 ? gas_pressure[nd.circuit] : pressure[nd.parent]) + dp;
    }
    const double pa = fluid_.atmospheric_pressure;
    double* const force = ws.force.data();
    for (int s = 0; s < (NS > 0 ? NS : ns); ++s) {
      const StrutPlan& sp = strut_plan_[s];
      const double p1 = sp.rod_node >= 0 ? pressure[sp.rod_node] : pa;
      // eqs (2.17), (2.51) before the static part
      force[s] = pressure[sp.head_node] * sp.head_area - p1 * sp.rod_side_area - sp.vented_force;
    }
    return true;
  };
  const bool ok = ns == 2   ? values(std::integral_constant<int, 2>{})
                  : ns == 4 ? values(std::integral_constant<int, 4>{})
                            : values(std::integral_constant<int, 0>{});
  if (!ok || !derivatives) return ok;
  for (int c = 0; c < nc; ++c) ws.dgas_dz.row(c) = (-n * gas_pressure[c] / gas_volume[c]) * gas_dz_.row(c);
  for (int i = 0; i < nn; ++i) {
    const int parent = node_plan_[i].parent;
    if (parent < 0) {
      ws.node_dp_dz.row(i) = ws.dgas_dz.row(node_plan_[i].circuit);
      ws.node_dp_dzd.row(i) = slope[i] * flow_dzd_.row(i);
    } else {
      ws.node_dp_dz.row(i) = ws.node_dp_dz.row(parent);
      ws.node_dp_dzd.row(i) = ws.node_dp_dzd.row(parent) + slope[i] * flow_dzd_.row(i);
    }
  }
  for (int s = 0; s < ns; ++s) {
    const StrutPlan& sp = strut_plan_[s];
    const double a2 = sp.head_area, a1 = sp.rod_side_area;
    const int h = sp.head_node, r = sp.rod_node;
    ws.dforce_dz.row(s) = a2 * ws.node_dp_dz.row(h);
    ws.dforce_dzd.row(s) = a2 * ws.node_dp_dzd.row(h);
    if (r >= 0) {
      ws.dforce_dz.row(s) -= a1 * ws.node_dp_dz.row(r);
      ws.dforce_dzd.row(s) -= a1 * ws.node_dp_dzd.row(r);
    }
  }
  return true;
}

double IncompressibleNetwork::chamber_pressure(const Workspace& ws, int strut, ChamberKind kind) const {
  const int node = chamber_node(strut, kind);
  return node >= 0 ? ws.node_pressure[node] : fluid_.atmospheric_pressure;
}

}  // namespace hydrolink
