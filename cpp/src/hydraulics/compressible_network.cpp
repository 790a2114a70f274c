#include "hydrolink/hydraulics/compressible_network.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "hydrolink/hydraulics/fluid_compressibility.hpp"
#include "hydrolink/hydraulics/orifice_flow.hpp"
#include "hydrolink/hydraulics/pipe_friction.hpp"

namespace hydrolink {

namespace {
const char* chamber_label(ChamberKind k) { return k == ChamberKind::kHead ? "II" : "I"; }
}  // namespace

GasModel accumulator_gas_model(const CompressibleParams& p, int circuit, int num_circuits) {
  const int n = static_cast<int>(p.gas_model.size());
  if (n != 1 && n != num_circuits)
    detail::throw_invalid("gas_model (entries)", n,
                          "1 (every accumulator) or " + std::to_string(num_circuits) + " (one per circuit)");
  return p.gas_model[n == 1 ? 0 : circuit];
}

CompressibleNetwork::CompressibleNetwork(const IncompressibleNetwork& inc, std::vector<StrutGeometry> struts,
                                         FluidParams fluid, CompressibleParams params, const HydraulicRest& rest)
    : topo_(inc.shared_topology()), struts_(std::move(struts)), fluid_(fluid), params_(params) {
  validate(params_);
  const NetworkTopology& topo = *topo_;
  const int ns = num_struts(), nc = topo.num_circuits();
  if (ns != topo.num_struts())
    throw std::invalid_argument("compressible network: " + std::to_string(ns) + " struts for a netlist of " +
                                std::to_string(topo.num_struts()));
  // Pressure nodes: first the netlist's chambers, numbered as in the topology, then the
  // inner nodes of segmented pipes. Volumes at design height.
  chamber_node_.assign(2 * ns, -1);
  for (int i = 0; i < topo.num_nodes(); ++i) {
    const NetworkTopology::Node& tn = topo.node(i);
    const bool head = tn.chamber.kind == ChamberKind::kHead;
    Node nd;
    nd.strut = tn.chamber.strut;
    nd.circuit = tn.circuit;
    nd.sign = tn.sign;
    nd.area = tn.area;
    nd.volume0 = head ? nd.area * params_.head_column + params_.head_dead_volume
                      : nd.area * params_.rod_column + params_.rod_dead_volume;
    chamber_node_[2 * nd.strut + static_cast<int>(tn.chamber.kind)] = i;
    std::ostringstream name;
    name << "p[strut " << nd.strut << " chamber " << chamber_label(tn.chamber.kind) << "]";
    names_.push_back(name.str());
    nodes_.push_back(nd);
  }
  // Links. An orifice is one branch; a pipe N segments with N - 1 inner nodes, its volume
  // split evenly between the segments' ends.
  std::vector<int> own_branch(topo.num_nodes(), -1);  // first branch leaving each chamber
  std::vector<int> valve_branches;
  for (int i = 0; i < topo.num_nodes(); ++i) {
    const NetworkTopology::Node& tn = topo.node(i);
    const int c = tn.circuit;
    const int parent = tn.parent < 0 ? -1 - c : tn.parent;
    own_branch[i] = num_branches();
    if (tn.link.kind == LinkKind::kOrifice) {
      Branch b;
      b.up = i;
      b.down = parent;
      b.damper = tn.link.damper;
      if (params_.valve_time_constant > 0.0 && damper(b).variable_area()) valve_branches.push_back(num_branches());
      branches_.push_back(b);
      continue;
    }
    const int n = params_.pipe_segments;
    const double length = tn.link.pipe.length, diameter = tn.link.pipe.diameter;
    const double area = 0.25 * M_PI * diameter * diameter;
    const double seg_volume = area * length / n;
    nodes_[i].volume0 += 0.5 * seg_volume;
    if (parent >= 0) nodes_[parent].volume0 += 0.5 * seg_volume;
    int up = i;
    pipe_first_branch_.push_back(num_branches());
    for (int k = 0; k < n; ++k) {
      int down = parent;
      if (k < n - 1) {
        Node inner;
        inner.circuit = c;
        inner.volume0 = seg_volume;
        down = num_nodes();
        std::ostringstream name;
        name << "p[pipe of circuit " << c << ", inner node " << k + 1 << "]";
        names_.push_back(name.str());
        nodes_.push_back(inner);
      }
      Branch b;
      b.up = up;
      b.down = down;
      b.pipe = true;
      b.length = length / n;
      b.diameter = diameter;
      b.minor_loss = (params_.entry_loss + params_.exit_loss) / n;
      b.inertance = params_.inertance_factor * fluid_.density * b.length / area;
      b.area_scale = tn.area;
      branches_.push_back(b);
      up = down;
    }
  }
  // State layout: node pressures, gas volumes, gas temperatures, pipe flows, valve areas.
  const int np = num_nodes();
  nh_ = np;
  gas_offset_ = nh_;
  accumulators_.resize(nc);
  for (int c = 0; c < nc; ++c) {
    accumulators_[c].volume_state = nh_++;
    names_.push_back("V_gas[circuit " + std::to_string(c) + "]");
  }
  for (int c = 0; c < nc; ++c) {
    if (accumulator_gas_model(params_, c, nc) == GasModel::kThermal) {
      accumulators_[c].temperature_state = nh_++;
      names_.push_back("T_gas[circuit " + std::to_string(c) + "]");
    }
  }
  for (int b = 0; b < num_branches(); ++b)
    if (branches_[b].pipe) {
      branches_[b].flow_state = nh_++;
      names_.push_back("Q[branch " + std::to_string(b) + ", pipe segment]");
    }
  for (int b : valve_branches) {
    branches_[b].valve_state = nh_++;
    names_.push_back("a_valve[branch " + std::to_string(b) + "]");
  }
  node_in_.assign(np, {});
  node_out_.assign(np, {});
  acc_in_.assign(nc, {});
  for (int b = 0; b < num_branches(); ++b) {
    node_out_[branches_[b].up].push_back(b);
    if (branches_[b].down >= 0) node_in_[branches_[b].down].push_back(b);
    else acc_in_[-1 - branches_[b].down].push_back(b);
  }
  // A strut's damper: the branch of the topology's damper node.
  strut_damper_branch_.assign(ns, -1);
  for (int s = 0; s < ns; ++s)
    if (topo.strut_damper_node(s) >= 0) strut_damper_branch_[s] = own_branch[topo.strut_damper_node(s)];
  // Rest: every node of a circuit at its gas pressure, no flow, the wall temperature.
  if (static_cast<int>(rest.gas_volume.size()) != nc || static_cast<int>(rest.gas_pressure.size()) != nc ||
      static_cast<int>(rest.strut_deflection.size()) != ns)
    throw std::invalid_argument("compressible network: the rest state does not match the netlist");
  rest_ = Eigen::VectorXd::Zero(nh_);
  scale_ = Eigen::VectorXd::Ones(nh_);
  for (int j = 0; j < np; ++j) {
    rest_[j] = rest.gas_pressure[nodes_[j].circuit];
    scale_[j] = kPressureScale * rest_[j];
    if (nodes_[j].strut >= 0) {
      const double v = nodes_[j].volume0 + nodes_[j].sign * nodes_[j].area * rest.strut_deflection[nodes_[j].strut];
      if (!(v > 0.0)) {
        std::ostringstream os;
        os << "head_column/rod_column: chamber " << names_[j] << " holds " << v << " m^3 at the static deflection of "
           << rest.strut_deflection[nodes_[j].strut]
           << " m (expected > 0: lengthen the fluid columns or the dead volumes, or change the load or gas "
              "springs that set the deflection)";
        throw std::invalid_argument(os.str());
      }
    }
  }
  const double n = fluid_.polytropic_index;
  for (int c = 0; c < nc; ++c) {
    Accumulator& a = accumulators_[c];
    a.rest_volume = rest.gas_volume[c];
    a.rest_pv = rest.gas_pressure[c] * rest.gas_volume[c];  // once, not a pow per RHS call
    rest_[a.volume_state] = a.rest_volume;
    scale_[a.volume_state] = kGasVolumeScale * a.rest_volume;
    if (a.temperature_state >= 0) {
      a.charge = rest.gas_pressure[c] * a.rest_volume / params_.gas_temperature;
      rest_[a.temperature_state] = params_.gas_temperature;
      scale_[a.temperature_state] = kTemperatureScale * params_.gas_temperature;
    } else {
      a.charge = rest.gas_pressure[c] * std::pow(a.rest_volume, n);
    }
  }
  for (const Branch& b : branches_) {
    if (b.flow_state >= 0) scale_[b.flow_state] = kReferencePistonSpeed * b.area_scale;
    if (b.valve_state >= 0) {
      rest_[b.valve_state] = damper(b).area_at(0.0, nullptr);
      scale_[b.valve_state] = kValveAreaScale * rest_[b.valve_state];
    }
  }
  dforce_dh_ = Eigen::MatrixXd::Zero(ns, nh_);
  for (int s = 0; s < ns; ++s) {
    const int h = chamber_node(s, ChamberKind::kHead), r = chamber_node(s, ChamberKind::kRod);
    if (h >= 0) dforce_dh_(s, h) = struts_[s].head_area;
    if (r >= 0) dforce_dh_(s, r) = -struts_[s].rod_side_area;
  }
  // The rest state must be a rest state: catches an inconsistent build at once.
  Workspace ws = make_workspace();
  std::vector<double> z(rest.strut_deflection), zd(ns, 0.0);
  if (!evaluate(z.data(), zd.data(), rest_.data(), ws, false) || !ws.hdot.allFinite())
    throw std::invalid_argument(
        "compressible network: the fluid is outside the model's range at rest (bulk_modulus, air_fraction, "
        "vapour_pressure, wall_bulk_modulus)");
}

CompressibleNetwork::Workspace CompressibleNetwork::make_workspace() const {
  const int ns = num_struts(), nc = num_circuits(), np = num_nodes(), nb = num_branches();
  Workspace ws;
  ws.hdot = Eigen::VectorXd::Zero(nh_);
  ws.force = Eigen::VectorXd::Zero(ns);
  ws.node_pressure = Eigen::VectorXd::Zero(np);
  ws.node_volume = Eigen::VectorXd::Zero(np);
  ws.gas_pressure = Eigen::VectorXd::Zero(nc);
  ws.gas_volume = Eigen::VectorXd::Zero(nc);
  ws.gas_temperature = Eigen::VectorXd::Zero(nc);
  ws.branch_flow = Eigen::VectorXd::Zero(nb);
  ws.branch_drop = Eigen::VectorXd::Zero(nb);
  ws.branch_reynolds = Eigen::VectorXd::Zero(nb);
  ws.branch_area = Eigen::VectorXd::Zero(nb);
  ws.dh_dh = Eigen::MatrixXd::Zero(nh_, nh_);
  ws.dh_dz = Eigen::MatrixXd::Zero(nh_, ns);
  ws.dh_dzd = Eigen::MatrixXd::Zero(nh_, ns);
  for (Eigen::VectorXd* v : {&ws.beta, &ws.dbeta, &ws.ratio, &ws.qnet, &ws.vdot}) *v = Eigen::VectorXd::Zero(np);
  for (Eigen::VectorXd* v : {&ws.gas_dp_dv, &ws.gas_dp_dt}) *v = Eigen::VectorXd::Zero(nc);
  for (Eigen::VectorXd* v : {&ws.dq_ddrop, &ws.dq_darea}) *v = Eigen::VectorXd::Zero(nb);
  return ws;
}

double CompressibleNetwork::down_pressure(const Workspace& ws, const Branch& br) const {
  return br.down >= 0 ? ws.node_pressure[br.down] : ws.gas_pressure[-1 - br.down];
}

bool CompressibleNetwork::evaluate(const double* z, const double* zd, const double* h, Workspace& ws,
                                   bool jacobian) const {
  const int ns = num_struts(), nc = num_circuits(), np = num_nodes(), nb = num_branches();
  const double n = fluid_.polytropic_index;
  ws.failed_node = ws.failed_circuit = -1;
  // Accumulators: eq (2.46) (polytropic), or the ideal gas p = (p V / T) T / V.
  for (int c = 0; c < nc; ++c) {
    const Accumulator& a = accumulators_[c];
    const double v = h[a.volume_state];
    ws.gas_volume[c] = v;
    if (!(v > 0.0)) {
      ws.failed_circuit = c;
      return false;
    }
    if (a.temperature_state >= 0) {
      const double t = h[a.temperature_state];
      if (!(t > 0.0)) {
        ws.failed_circuit = c;
        return false;
      }
      const double p = a.charge * t / v;
      ws.gas_pressure[c] = p;
      ws.gas_temperature[c] = t;
      ws.gas_dp_dv[c] = -p / v;
      ws.gas_dp_dt[c] = a.charge / v;
    } else {
      const double p = a.charge * std::pow(v, -n);
      ws.gas_pressure[c] = p;
      ws.gas_temperature[c] = params_.gas_temperature * p * v / a.rest_pv;
      ws.gas_dp_dv[c] = -n * p / v;
      ws.gas_dp_dt[c] = 0.0;
    }
  }
  // Nodes: pressure, geometric volume and its rate, fluid properties.
  for (int j = 0; j < np; ++j) {
    const Node& nd = nodes_[j];
    const double p = h[j];
    ws.node_pressure[j] = p;
    double v = nd.volume0, vdot = 0.0;
    if (nd.strut >= 0) {
      v += nd.sign * nd.area * z[nd.strut];
      vdot = nd.sign * nd.area * zd[nd.strut];
    }
    ws.node_volume[j] = v;
    ws.vdot[j] = vdot;
    FluidCompressibility fc;
    if (!(v > 0.0) || !fluid_compressibility(p, params_, fluid_, fc)) {
      ws.failed_node = j;
      return false;
    }
    ws.beta[j] = fc.bulk_modulus;
    ws.dbeta[j] = fc.dbulk_dp;
    ws.ratio[j] = fc.volume_ratio;
  }
  // Branch flows: orifices from their drop, pipe segments from their states.
  for (int b = 0; b < nb; ++b) {
    const Branch& br = branches_[b];
    const double drop = ws.node_pressure[br.up] - down_pressure(ws, br);
    ws.branch_drop[b] = drop;
    if (br.pipe) {
      const double q = h[br.flow_state];
      ws.branch_flow[b] = q;
      const PipeLoss loss = pipe_loss(q, br.length, br.diameter, br.minor_loss, fluid_.density, fluid_.viscosity,
                                      params_.turbulent_friction, params_.laminar_reynolds, params_.turbulent_reynolds);
      ws.branch_reynolds[b] = loss.reynolds;
      ws.hdot[br.flow_state] = (drop - loss.drop) / br.inertance;
      if (jacobian) ws.dq_ddrop[b] = loss.slope;  // kept for the Jacobian of the flow state
      continue;
    }
    double law_flow, law_slope, law_area;
    if (damper(br).flow_at(drop, fluid_, law_flow, law_slope, law_area)) {  // a measured table
      ws.branch_area[b] = law_area;
      ws.branch_flow[b] = law_flow;
      ws.dq_ddrop[b] = law_slope;
      ws.dq_darea[b] = 0.0;
      continue;
    }
    double da = 0.0;
    const double target = damper(br).area_at(drop, &da);
    const double area = br.valve_state >= 0 ? h[br.valve_state] : target;
    ws.branch_area[b] = area;
    const OrificeFlow of = orifice_flow(drop, area, fluid_.discharge_coefficient, fluid_.density,
                                        params_.orifice_transition_pressure, fluid_.viscosity,
                                        params_.orifice_laminar_coefficient);
    ws.branch_flow[b] = of.flow;
    if (br.valve_state >= 0) {
      ws.hdot[br.valve_state] = (target - area) / params_.valve_time_constant;
      ws.dq_ddrop[b] = of.dflow_ddrop;
      ws.dq_darea[b] = of.dflow_darea;
      if (jacobian) {
        ws.dh_dh.row(br.valve_state).setZero();
        // d a_target / d drop = da; the drop depends on the up and down pressures.
        ws.dh_dh(br.valve_state, br.up) += da / params_.valve_time_constant;
        ws.dh_dh(br.valve_state, br.valve_state) -= 1.0 / params_.valve_time_constant;
      }
    } else {
      ws.dq_ddrop[b] = of.dflow_ddrop + of.dflow_darea * da;
      ws.dq_darea[b] = 0.0;
    }
  }
  // Continuity: dp/dt = beta (r Q_net - V') / V at each node.
  for (int j = 0; j < np; ++j) {
    double q = 0.0;
    for (int b : node_in_[j]) q += ws.branch_flow[b];
    for (int b : node_out_[j]) q -= ws.branch_flow[b];
    ws.qnet[j] = q;
    ws.hdot[j] = ws.beta[j] * (ws.ratio[j] * q - ws.vdot[j]) / ws.node_volume[j];
  }
  // Accumulators: the gas volume shrinks by what flows in; the gas temperature.
  for (int c = 0; c < nc; ++c) {
    const Accumulator& a = accumulators_[c];
    double qin = 0.0;
    for (int b : acc_in_[c]) qin += ws.branch_flow[b];
    ws.hdot[a.volume_state] = -qin;
    if (a.temperature_state >= 0) {
      const double t = ws.gas_temperature[c], v = ws.gas_volume[c], g1 = params_.heat_capacity_ratio - 1.0;
      ws.hdot[a.temperature_state] = (params_.gas_temperature - t) / params_.thermal_time_constant - g1 * t * (-qin) / v;
    }
  }
  // Strut forces, eqs (2.17), (2.51) before the static part.
  const double pa = fluid_.atmospheric_pressure;
  for (int s = 0; s < ns; ++s) {
    const int hn = chamber_node(s, ChamberKind::kHead), rn = chamber_node(s, ChamberKind::kRod);
    const double a2 = struts_[s].head_area, a1 = struts_[s].rod_side_area;
    const double p2 = hn >= 0 ? ws.node_pressure[hn] : pa, p1 = rn >= 0 ? ws.node_pressure[rn] : pa;
    ws.force[s] = p2 * a2 - p1 * a1 - pa * (a2 - a1);
  }
  if (!jacobian) return true;

  // Jacobian. Rows of valve states were started above; every other row is built here.
  for (int j = 0; j < gas_offset_ + nc; ++j) ws.dh_dh.row(j).setZero();
  for (int c = 0; c < nc; ++c)
    if (accumulators_[c].temperature_state >= 0) ws.dh_dh.row(accumulators_[c].temperature_state).setZero();
  for (const Branch& br : branches_)
    if (br.pipe) ws.dh_dh.row(br.flow_state).setZero();
  ws.dh_dz.setZero();
  ws.dh_dzd.setZero();
  for (int j = 0; j < np; ++j) {
    const Node& nd = nodes_[j];
    const double v = ws.node_volume[j], beta = ws.beta[j], r = ws.ratio[j], q = ws.qnet[j];
    // d/dp of beta (r q - V')/V through beta(p) and r(p), r' = -r / beta.
    ws.dh_dh(j, j) += (ws.dbeta[j] * (r * q - ws.vdot[j]) - r * q) / v;
    const double coef = beta * r / v;
    for (int b : node_in_[j]) add_flow_gradient(ws, j, b, coef);
    for (int b : node_out_[j]) add_flow_gradient(ws, j, b, -coef);
    if (nd.strut >= 0) {
      ws.dh_dz(j, nd.strut) = -ws.hdot[j] / v * nd.sign * nd.area;
      ws.dh_dzd(j, nd.strut) = -beta / v * nd.sign * nd.area;
    }
  }
  for (int c = 0; c < nc; ++c) {
    const Accumulator& a = accumulators_[c];
    for (int b : acc_in_[c]) add_flow_gradient(ws, a.volume_state, b, -1.0);
    if (a.temperature_state >= 0) {
      const int row = a.temperature_state;
      const double t = ws.gas_temperature[c], v = ws.gas_volume[c], g1 = params_.heat_capacity_ratio - 1.0;
      const double vdot = ws.hdot[a.volume_state];
      ws.dh_dh(row, row) += -1.0 / params_.thermal_time_constant - g1 * vdot / v;
      ws.dh_dh(row, a.volume_state) += g1 * t * vdot / (v * v);
      for (int b : acc_in_[c]) add_flow_gradient(ws, row, b, g1 * t / v);
    }
  }
  for (int b = 0; b < nb; ++b) {
    const Branch& br = branches_[b];
    if (br.pipe) {
      const int row = br.flow_state;
      ws.dh_dh(row, br.up) += 1.0 / br.inertance;
      if (br.down >= 0) {
        ws.dh_dh(row, br.down) -= 1.0 / br.inertance;
      } else {
        const Accumulator& a = accumulators_[-1 - br.down];
        ws.dh_dh(row, a.volume_state) -= ws.gas_dp_dv[-1 - br.down] / br.inertance;
        if (a.temperature_state >= 0) ws.dh_dh(row, a.temperature_state) -= ws.gas_dp_dt[-1 - br.down] / br.inertance;
      }
      ws.dh_dh(row, row) -= ws.dq_ddrop[b] / br.inertance;  // the loss slope, stored above
    } else if (br.valve_state >= 0) {
      // The target area's drop dependence on the downstream side (up side added above).
      const int row = br.valve_state;
      const double da_up = ws.dh_dh(row, br.up);
      if (br.down >= 0) {
        ws.dh_dh(row, br.down) -= da_up;
      } else {
        const Accumulator& a = accumulators_[-1 - br.down];
        ws.dh_dh(row, a.volume_state) -= da_up * ws.gas_dp_dv[-1 - br.down];
        if (a.temperature_state >= 0) ws.dh_dh(row, a.temperature_state) -= da_up * ws.gas_dp_dt[-1 - br.down];
      }
    }
  }
  return true;
}

void CompressibleNetwork::add_flow_gradient(Workspace& ws, int row, int b, double coef) const {
  const Branch& br = branches_[b];
  if (br.pipe) {
    ws.dh_dh(row, br.flow_state) += coef;
    return;
  }
  const double g = coef * ws.dq_ddrop[b];
  ws.dh_dh(row, br.up) += g;
  if (br.down >= 0) {
    ws.dh_dh(row, br.down) -= g;
  } else {
    const int c = -1 - br.down;
    ws.dh_dh(row, accumulators_[c].volume_state) -= g * ws.gas_dp_dv[c];
    if (accumulators_[c].temperature_state >= 0) ws.dh_dh(row, accumulators_[c].temperature_state) -= g * ws.gas_dp_dt[c];
  }
  if (br.valve_state >= 0) ws.dh_dh(row, br.valve_state) += coef * ws.dq_darea[b];
}

int CompressibleNetwork::damper_stage(const Workspace& ws, int branch) const {
  const Branch& br = branches_[branch];
  if (br.pipe || br.damper < 0) return 0;
  return damper(br).stage_at(ws.branch_drop[branch]);
}

void CompressibleNetwork::circuit_mass(const Workspace& ws, double* mass) const {
  const int nc = num_circuits();
  for (int c = 0; c < nc; ++c) mass[c] = fluid_.density * (accumulators_[c].rest_volume - ws.gas_volume[c]);
  for (int j = 0; j < num_nodes(); ++j) {
    FluidCompressibility fc;
    fluid_compressibility(ws.node_pressure[j], params_, fluid_, fc);
    mass[nodes_[j].circuit] += fc.mass_density * ws.node_volume[j];
  }
}

double CompressibleNetwork::empty_deflection(int strut, ChamberKind kind) const {
  const int j = chamber_node(strut, kind);
  if (j < 0 || !(nodes_[j].area > 0.0)) return std::nan("");
  return -nodes_[j].volume0 / (nodes_[j].sign * nodes_[j].area);
}

double CompressibleNetwork::chamber_volume(int strut, ChamberKind kind, double z) const {
  const int j = chamber_node(strut, kind);
  if (j < 0 || !(nodes_[j].area > 0.0)) return std::nan("");
  return nodes_[j].volume0 + nodes_[j].sign * nodes_[j].area * z;
}

}  // namespace hydrolink
