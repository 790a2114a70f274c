#include "hydrolink/vehicles/vehicle.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace hydrolink {

namespace {
std::vector<StrutGeometry> geometry(const RollPlaneParams& p) {
  validate(p.vehicle);
  validate(p.fluid);
  for (int s = 0; s < 2; ++s) validate(p.struts[s], side_name(s), p.fluid);
  std::vector<StrutGeometry> g;
  for (int s = 0; s < 2; ++s) g.push_back({p.struts[s].head_area, p.struts[s].rod_side_area, side_name(s)});
  return g;
}
}  // namespace

RollPlaneModel::RollPlaneModel(RollPlaneParams params)
    : params_(std::move(params)), network_(params_.netlist, geometry(params_), params_.fluid) {
  if (network_.num_struts() != 2) throw std::invalid_argument("netlist: the roll-plane vehicle has 2 struts");
  const VehicleParams& v = params_.vehicle;
  const double ll = v.strut_half_track[kLeft], lr = v.strut_half_track[kRight];
  const double wl = v.tyre_half_track[kLeft], wr = v.tyre_half_track[kRight];
  // eq (2.16): z_l = x_s - x_u - (th_s - th_u) l_l, z_r = x_s - x_u + (th_s - th_u) l_r
  strut_j_ << 1.0, -ll, -1.0, ll,
              1.0, lr, -1.0, -lr;
  // Tyre contact heights: x_u - l_wl th_u, x_u + l_wr th_u (eqs 2.3, 2.4)
  tyre_g_ << 0.0, 0.0, 1.0, -wl,
             0.0, 0.0, 1.0, wr;
  mass_ << v.sprung_mass, v.sprung_inertia, v.unsprung_mass, v.unsprung_inertia;
  solve_equilibrium();
  HydraulicRest rest;
  rest.strut_deflection.assign(equilibrium_.deflection.begin(), equilibrium_.deflection.end());
  rest.gas_volume = equilibrium_.gas_volume;
  rest.gas_pressure = equilibrium_.gas_pressure;
  // A design the thesis model can run may still be outside the compressible one (a static
  // deflection that empties a chamber): that is an error of a compressible run, not of the
  // design. Invalid compressible parameters are the design's error at once.
  validate(params_.compressible);
  try {
    compressible_.emplace(network_, geometry(params_), params_.fluid, params_.compressible, rest);
  } catch (const std::invalid_argument& e) {
    compressible_error_ = e.what();
  }
}

const CompressibleNetwork& RollPlaneModel::compressible() const {
  if (!compressible_)
    throw std::invalid_argument("fidelity 'compressible' is not available for this design: " + compressible_error_);
  return *compressible_;
}

RollPlaneModel::Workspace RollPlaneModel::make_workspace(Fidelity fidelity) const {
  Workspace ws;
  ws.fidelity = fidelity;
  ws.hyd = network_.make_workspace();
  if (fidelity == Fidelity::kCompressible) ws.comp = compressible().make_workspace();
  return ws;
}

int RollPlaneModel::state_size(Fidelity fidelity) const {
  return kNy + (fidelity == Fidelity::kCompressible ? compressible().num_states() : 0);
}

std::vector<double> RollPlaneModel::rest_state(Fidelity fidelity) const {
  std::vector<double> y(state_size(fidelity), 0.0);
  if (fidelity == Fidelity::kCompressible)
    for (int i = 0; i < compressible_->num_states(); ++i) y[kNy + i] = compressible_->rest_state()[i];
  return y;
}

std::vector<double> RollPlaneModel::state_scale(Fidelity fidelity) const {
  std::vector<double> s(state_size(fidelity), 1.0);
  if (fidelity == Fidelity::kCompressible)
    for (int i = 0; i < compressible_->num_states(); ++i) s[kNy + i] = compressible_->state_scale()[i];
  return s;
}

namespace {
// Every static-equilibrium failure is a mismatch between the load and the gas springs:
// name all the fields that set them, so the message points at whichever was changed.
const char* const kEquilibriumFields =
    " (the static load comes from sprung_mass, gravity, strut_half_track and struts_per_side; the gas springs "
    "that carry it from static_pressure, gas_volume, head_area, rod_side_area, polytropic_index and "
    "atmospheric_pressure)";
[[noreturn]] void equilibrium_error(const std::string& what) {
  throw std::invalid_argument("static equilibrium: " + what + kEquilibriumFields);
}
}  // namespace

void RollPlaneModel::solve_equilibrium() {
  const VehicleParams& v = params_.vehicle;
  const double ll = v.strut_half_track[kLeft], lr = v.strut_half_track[kRight];
  StaticEquilibrium& eq = equilibrium_;
  // eq (2.6): the lever rule splits the sprung weight between the sides.
  eq.load[kLeft] = v.sprung_mass * v.gravity * lr / (v.struts_per_side * (ll + lr));
  eq.load[kRight] = v.sprung_mass * v.gravity * ll / (v.struts_per_side * (ll + lr));
  // Newton on f(z) = w (eqs 2.5, 2.34 with the gas law 2.35 and continuity 2.36), from
  // design height, halving steps that would collapse a gas volume.
  auto ws = network_.make_workspace();
  Eigen::Vector2d z = Eigen::Vector2d::Zero(), zd = Eigen::Vector2d::Zero();
  const Eigen::Vector2d w(eq.load[kLeft], eq.load[kRight]);
  if (!w.allFinite() || !(w.minCoeff() > 0.0)) {
    std::ostringstream os;
    os << "the load per strut (" << w[0] << ", " << w[1] << ") N is out of floating-point range";
    equilibrium_error(os.str());
  }
  const double tol = 1e-12 * w.cwiseAbs().maxCoeff();
  network_.evaluate(z.data(), zd.data(), ws, true);
  if (!ws.force.allFinite() || !ws.dforce_dz.allFinite())
    equilibrium_error("the strut forces at design height are not finite");
  Eigen::Vector2d r = ws.force - w;
  int it = 0;
  for (; it < 100 && r.cwiseAbs().maxCoeff() > tol; ++it) {
    const Eigen::Matrix2d k = ws.dforce_dz;
    if (!(std::fabs(k.determinant()) > 0.0) || !std::isfinite(k.determinant()))
      equilibrium_error("the suspension has no stiffness at the design point");
    Eigen::Vector2d step = -k.fullPivLu().solve(r);
    double lambda = 1.0;
    for (int h = 0; h < 60; ++h, lambda *= 0.5) {
      const Eigen::Vector2d trial = z + lambda * step;
      if (network_.evaluate(trial.data(), zd.data(), ws, true) &&
          (ws.force - w).cwiseAbs().maxCoeff() < r.cwiseAbs().maxCoeff() * (1.0 - 1e-4 * lambda) + tol) {
        z = trial;
        break;
      }
    }
    const Eigen::Vector2d r_new = ws.force - w;
    if (!(r_new.cwiseAbs().maxCoeff() < r.cwiseAbs().maxCoeff()) && r_new.cwiseAbs().maxCoeff() > tol) {
      network_.evaluate(z.data(), zd.data(), ws, true);
      std::ostringstream os;
      os << "no deflection carries the loads (" << w[0] << ", " << w[1] << ") N per strut; residual "
         << r.cwiseAbs().maxCoeff() << " N";
      equilibrium_error(os.str());
    }
    r = r_new;
  }
  network_.evaluate(z.data(), zd.data(), ws, true);
  if (r.cwiseAbs().maxCoeff() > tol * 1e3 || !z.allFinite())
    equilibrium_error("Newton did not converge");
  const double max_def = 0.5;  // m; beyond this the "design" no longer describes the vehicle
  for (int s = 0; s < 2; ++s) {
    if (std::fabs(z[s]) > max_def) {
      std::ostringstream os;
      os << "strut " << side_name(s) << " sits " << z[s] << " m from design height (expected within +-" << max_def
         << " m): the gas springs do not match the load of " << w[s] << " N";
      equilibrium_error(os.str());
    }
  }
  eq.iterations = it;
  for (int s = 0; s < 2; ++s) {
    eq.deflection[s] = z[s];
    eq.p1[s] = network_.chamber_pressure(ws, s, ChamberKind::kRod);
    eq.p2[s] = network_.chamber_pressure(ws, s, ChamberKind::kHead);
    eq.p3[s] = ws.gas_pressure[network_.strut_circuit(s)];
    static_force_[s] = ws.force[s];
  }
  eq.gas_volume.assign(ws.gas_volume.data(), ws.gas_volume.data() + ws.gas_volume.size());
  eq.gas_pressure.assign(ws.gas_pressure.data(), ws.gas_pressure.data() + ws.gas_pressure.size());
}

StrutState RollPlaneModel::strut_state(const PerSide& z, const PerSide& zd) const {
  auto ws = network_.make_workspace();
  if (!network_.evaluate(z.data(), zd.data(), ws, true)) {
    std::ostringstream os;
    os << "strut_state: at deflection (" << z[0] << ", " << z[1] << ") m the gas volume of circuit "
       << ws.collapsed_circuit << " is " << ws.gas_volume[ws.collapsed_circuit] << " m^3 (must be > 0)";
    throw std::domain_error(os.str());
  }
  StrutState st;
  st.dforce_dz = ws.dforce_dz;
  st.dforce_dzd = ws.dforce_dzd;
  for (int s = 0; s < 2; ++s) {
    st.force[s] = ws.force[s];
    st.p1[s] = network_.chamber_pressure(ws, s, ChamberKind::kRod);
    st.p2[s] = network_.chamber_pressure(ws, s, ChamberKind::kHead);
    const int c = network_.strut_circuit(s);
    st.p3[s] = ws.gas_pressure[c];
    st.gas_volume[s] = ws.gas_volume[c];
    const int d = network_.strut_damper_node(s);
    st.orifice_flow[s] = d >= 0 ? ws.node_flow[d] : 0.0;
    if (d >= 0) {
      const DamperState ds = network_.damper_state(ws, d);
      st.damper_pressure[s] = ds.pressure_drop;
      st.damper_area[s] = ds.area;
      st.damper_stage[s] = ds.stage;
    }
  }
  return st;
}

void RollPlaneModel::accelerations(const Excitation& ex, double t, const double* y, const double* strut_force,
                                   double* qdd) const {
  const VehicleParams& v = params_.vehicle;
  const Eigen::Map<const Eigen::Vector4d> q(y), qd(y + kNq);
  // Generalised strut forces, increments over the static force (eqs 2.19, 2.53).
  const double nu = v.struts_per_side;
  const Eigen::Vector2d f(nu * (strut_force[0] - static_force_[0]), nu * (strut_force[1] - static_force_[1]));
  PerSide xt{0.0, 0.0}, xtd{0.0, 0.0};
  if (ex.road) ex.road->evaluate(t, xt, xtd);
  Eigen::Vector2d ft;
  for (int s = 0; s < 2; ++s)
    ft[s] = v.tyre_stiffness[s] * (xt[s] - tyre_g_.row(s).dot(q)) + v.tyre_damping[s] * (xtd[s] - tyre_g_.row(s).dot(qd));
  const double ay = ex.lateral ? ex.lateral->evaluate(t) : 0.0;
  // eqs (4.1)-(4.3): T = m_s h_2 (a_y + g theta_s)
  const double roll_moment = v.sprung_mass * v.roll_centre_height * (ay + (v.gravity_roll_moment ? v.gravity * q[kThetaS] : 0.0));
  const double bar = v.anti_roll_stiffness * (q[kThetaS] - q[kThetaU]);  // eqs (2.23), (2.27), (2.29)
  Eigen::Vector4d gen = strut_j_.transpose() * f + tyre_g_.transpose() * ft;
  gen[kThetaS] += roll_moment - bar;
  gen[kThetaU] += bar;
  for (int i = 0; i < kNq; ++i) qdd[i] = gen[i] / mass_[i];
}

int RollPlaneModel::derivatives(const Excitation& ex, Workspace& ws, double t, const double* y,
                                double* ydot) const {
  if (ws.fidelity == Fidelity::kCompressible) return compressible_derivatives(ex, ws, t, y, ydot);
  const Eigen::Map<const Eigen::Vector4d> q(y), qd(y + kNq);
  for (int s = 0; s < 2; ++s) {
    ws.z[s] = equilibrium_.deflection[s] + strut_j_.row(s).dot(q);  // eq (2.16)
    ws.zd[s] = strut_j_.row(s).dot(qd);                              // eq (2.10)
  }
  if (!network_.evaluate(ws.z, ws.zd, ws.hyd, false)) return 1;
  for (int i = 0; i < kNq; ++i) ydot[i] = qd[i];
  accelerations(ex, t, y, ws.hyd.force.data(), ydot + kNq);
  return 0;
}

void RollPlaneModel::body_jacobian(Eigen::Matrix4d& dq, Eigen::Matrix4d& dqd) const {
  const VehicleParams& v = params_.vehicle;
  const Eigen::Matrix2d kt = Eigen::Vector2d(v.tyre_stiffness[0], v.tyre_stiffness[1]).asDiagonal();
  const Eigen::Matrix2d ct = Eigen::Vector2d(v.tyre_damping[0], v.tyre_damping[1]).asDiagonal();
  dq = -tyre_g_.transpose() * kt * tyre_g_;
  dqd = -tyre_g_.transpose() * ct * tyre_g_;
  const double kg = v.anti_roll_stiffness;  // eqs (2.23), (2.27), (2.29)
  dq(kThetaS, kThetaS) -= kg;
  dq(kThetaS, kThetaU) += kg;
  dq(kThetaU, kThetaS) += kg;
  dq(kThetaU, kThetaU) -= kg;
  if (v.gravity_roll_moment) dq(kThetaS, kThetaS) += v.sprung_mass * v.roll_centre_height * v.gravity;  // eq (4.3)
}

int RollPlaneModel::jacobian(const Excitation& ex, Workspace& ws, double t, const double* y, double* jac) const {
  if (ws.fidelity == Fidelity::kCompressible) return compressible_jacobian(ex, ws, t, y, jac);
  const VehicleParams& v = params_.vehicle;
  const Eigen::Map<const Eigen::Vector4d> q(y), qd(y + kNq);
  for (int s = 0; s < 2; ++s) {
    ws.z[s] = equilibrium_.deflection[s] + strut_j_.row(s).dot(q);
    ws.zd[s] = strut_j_.row(s).dot(qd);
  }
  if (!network_.evaluate(ws.z, ws.zd, ws.hyd, true)) return 1;
  const double nu = v.struts_per_side;
  Eigen::Matrix4d dq, dqd;
  body_jacobian(dq, dqd);
  dq += nu * strut_j_.transpose() * ws.hyd.dforce_dz.topLeftCorner<2, 2>() * strut_j_;
  dqd += nu * strut_j_.transpose() * ws.hyd.dforce_dzd.topLeftCorner<2, 2>() * strut_j_;
  Eigen::Map<Eigen::Matrix<double, kNy, kNy>> j(jac);
  j.setZero();
  j.topRightCorner<kNq, kNq>().setIdentity();
  for (int i = 0; i < kNq; ++i) {
    j.block<1, kNq>(kNq + i, 0) = dq.row(i) / mass_[i];
    j.block<1, kNq>(kNq + i, kNq) = dqd.row(i) / mass_[i];
  }
  return 0;
}

Linearization RollPlaneModel::linearize(bool gravity_roll_moment) const {
  RollPlaneModel copy = *this;  // same equilibrium; only the switch differs
  copy.params_.vehicle.gravity_roll_moment = gravity_roll_moment;
  Workspace ws = copy.make_workspace();
  double y[kNy] = {0.0};
  Eigen::Matrix<double, kNy, kNy> j;
  copy.jacobian(Excitation{}, ws, 0.0, y, j.data());
  Linearization lin;
  lin.mass = mass_.asDiagonal();
  lin.stiffness = -(lin.mass * j.bottomLeftCorner<kNq, kNq>());
  lin.damping = -(lin.mass * j.bottomRightCorner<kNq, kNq>());
  const VehicleParams& v = params_.vehicle;
  const Eigen::Matrix2d kt = Eigen::Vector2d(v.tyre_stiffness[0], v.tyre_stiffness[1]).asDiagonal();
  const Eigen::Matrix2d ct = Eigen::Vector2d(v.tyre_damping[0], v.tyre_damping[1]).asDiagonal();
  lin.road_displacement = tyre_g_.transpose() * kt;
  lin.road_rate = tyre_g_.transpose() * ct;
  lin.lateral << 0.0, v.sprung_mass * v.roll_centre_height, 0.0, 0.0;
  return lin;
}

}  // namespace hydrolink
