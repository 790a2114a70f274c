#include "hydrolink/vehicles/full_vehicle.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace hydrolink {

namespace {
const char* const kStation[4] = {"FL", "FR", "RL", "RR"};
// Every equilibrium failure names all the fields that set the loads and the springs.
const char* const kEquilibriumFields =
    " (the load: body_mass, wheelbase, cg_to_front, gravity and the axles' masses; the gas springs that carry it: "
    "static_pressure, gas_volume, head_area, rod_side_area; the gravity moments m g h that can overturn a body on "
    "soft springs: roll_centre_height, pitch_centre_height; the pitch inertia: pitch_inertia, body_length)";
std::string axle_field(int a, const char* f) { return std::string(a == 0 ? "front." : "rear.") + f; }

std::vector<StrutGeometry> station_geometry(const FullVehicleParams& p) {
  validate(p);
  std::vector<StrutGeometry> g;
  for (int i = 0; i < 4; ++i) g.push_back({p.struts[i].head_area, p.struts[i].rod_side_area, kStation[i]});
  return g;
}
}  // namespace

void validate(const FullVehicleParams& p) {
  using namespace detail;
  require_positive("body_mass", p.body_mass);
  require_positive("pitch_inertia", p.pitch_inertia);
  require_positive("roll_inertia", p.roll_inertia);
  require_positive("wheelbase", p.wheelbase);
  require_finite("cg_to_front", p.cg_to_front);
  if (!(p.cg_to_front > 0.0 && p.cg_to_front < p.wheelbase))
    throw_invalid("cg_to_front", p.cg_to_front, "in (0, wheelbase = " + std::to_string(p.wheelbase) + ") m");
  require_nonnegative("roll_centre_height", p.roll_centre_height);
  require_nonnegative("pitch_centre_height", p.pitch_centre_height);
  require_positive("gravity", p.gravity);
  require_nonnegative("levelling_time_constant", p.levelling_time_constant);
  for (int a = 0; a < 2; ++a) {
    const AxleParams& x = p.axles[a];
    require_positive(axle_field(a, "mass"), x.mass);
    require_positive(axle_field(a, "roll_inertia"), x.roll_inertia);
    for (int s = 0; s < 2; ++s) {
      const std::string side = std::string("[") + side_name(s) + "]";
      require_positive(axle_field(a, "tyre_stiffness") + side, x.tyre_stiffness[s]);
      require_nonnegative(axle_field(a, "tyre_damping") + side, x.tyre_damping[s]);
      require_positive(axle_field(a, "strut_half_track") + side, x.strut_half_track[s]);
      require_positive(axle_field(a, "tyre_half_track") + side, x.tyre_half_track[s]);
    }
    if (x.struts_per_station < 1 || x.struts_per_station > 1000)
      throw_invalid(axle_field(a, "struts_per_station"), x.struts_per_station, "an integer in [1, 1000]");
    require_nonnegative(axle_field(a, "anti_roll_stiffness"), x.anti_roll_stiffness);
  }
  validate(p.fluid);
  if (p.struts.size() != 4) throw_invalid("struts", static_cast<double>(p.struts.size()), "4 stations (FL, FR, RL, RR)");
  for (int i = 0; i < 4; ++i) validate(p.struts[i], kStation[i], p.fluid);
}

void FullExcitation::road(double t, double* x, double* xd) const {
  PerSide a{0.0, 0.0}, ad{0.0, 0.0}, b{0.0, 0.0}, bd{0.0, 0.0};
  if (front) front->evaluate(t, a, ad);
  if (rear) rear->evaluate(t, b, bd);
  else if (front) front->evaluate(t - rear_delay, b, bd);  // the rear wheels follow the front ones
  x[0] = a[0], x[1] = a[1], x[2] = b[0], x[3] = b[1];
  xd[0] = ad[0], xd[1] = ad[1], xd[2] = bd[0], xd[3] = bd[1];
}

std::vector<double> FullExcitation::kinks() const {
  std::vector<double> k, f;
  if (front) front->kinks(f);
  k = f;
  if (rear) rear->kinks(k);
  else
    for (double x : f) k.push_back(x + rear_delay);
  if (lateral) lateral->kinks(k);
  if (longitudinal) longitudinal->kinks(k);
  std::sort(k.begin(), k.end());
  k.erase(std::unique(k.begin(), k.end()), k.end());
  return k;
}

double FullExcitation::max_step() const {
  double h = 0.0;
  auto take = [&](double x) {
    if (x > 0.0 && (h == 0.0 || x < h)) h = x;
  };
  if (front) take(front->max_step());
  if (rear) take(rear->max_step());
  if (lateral) take(lateral->max_step());
  if (longitudinal) take(longitudinal->max_step());
  return h;
}

FullVehicleModel::FullVehicleModel(FullVehicleParams params)
    : params_(std::move(params)), network_(params_.netlist, station_geometry(params_), params_.fluid) {
  if (network_.num_struts() != 4) throw std::invalid_argument("netlist: the full vehicle has 4 wheel stations");
  const FullVehicleParams& p = params_;
  const double a = p.cg_to_front, b = p.wheelbase - a;
  strut_j_.setZero();
  tyre_g_.setZero();
  for (int i = 0; i < 4; ++i) {
    const int axle = i / 2, side = i % 2;
    const AxleParams& ax = p.axles[axle];
    const double x = axle == 0 ? a : -b;
    const double y = side == kLeft ? -ax.strut_half_track[kLeft] : ax.strut_half_track[kRight];
    const double yw = side == kLeft ? -ax.tyre_half_track[kLeft] : ax.tyre_half_track[kRight];
    const int za = axle == 0 ? kZf : kZr, ta = axle == 0 ? kThetaF : kThetaR;
    // z_i = (z_b + x phi + y theta) - (z_axle + y theta_axle): eq (2.16) per axle
    strut_j_(i, kZb) = 1.0;
    strut_j_(i, kPhi) = x;
    strut_j_(i, kTheta) = y;
    strut_j_(i, za) = -1.0;
    strut_j_(i, ta) = -y;
    tyre_g_(i, za) = 1.0;
    tyre_g_(i, ta) = yw;
    units_[i] = ax.struts_per_station;
  }
  mass_ << p.body_mass, p.pitch_inertia, p.roll_inertia, p.axles[0].mass, p.axles[0].roll_inertia, p.axles[1].mass,
      p.axles[1].roll_inertia;
  weight_.setZero();
  weight_[kZb] = -p.body_mass * p.gravity;
  weight_[kZf] = -p.axles[0].mass * p.gravity;
  weight_[kZr] = -p.axles[1].mass * p.gravity;
  // Static tyre loads: the lever rule, body weight over the axles then the sides (eq 2.6),
  // plus the axle's own weight. The linear tyres are preloaded by these; the equilibrium
  // below then balances every force exactly.
  for (int i = 0; i < 4; ++i) {
    const int axle = i / 2, side = i % 2;
    const AxleParams& ax = p.axles[axle];
    const double share = axle == 0 ? b / p.wheelbase : a / p.wheelbase;
    const double ls = ax.strut_half_track[kLeft], rs = ax.strut_half_track[kRight];
    const double lw = ax.tyre_half_track[kLeft], rw = ax.tyre_half_track[kRight];
    const double body = p.body_mass * p.gravity * share * (side == kLeft ? rs / (ls + rs) : ls / (ls + rs));
    const double own = ax.mass * p.gravity * (side == kLeft ? rw / (lw + rw) : lw / (lw + rw));
    tyre_static_[i] = body + own;
  }
  solve_equilibrium();
  HydraulicRest rest;
  rest.strut_deflection = eq_.deflection;
  rest.gas_volume = eq_.gas_volume;
  rest.gas_pressure = eq_.gas_pressure;
  validate(p.compressible);
  try {
    compressible_.emplace(network_, station_geometry(params_), params_.fluid, params_.compressible, rest);
  } catch (const std::invalid_argument& e) {
    compressible_error_ = e.what();
  }
}

const CompressibleNetwork& FullVehicleModel::compressible() const {
  if (!compressible_)
    throw std::invalid_argument("fidelity 'compressible' is not available for this design: " + compressible_error_);
  return *compressible_;
}

void FullVehicleModel::body_jacobian(Eigen::Matrix<double, kFullNq, kFullNq>& dq,
                                     Eigen::Matrix<double, kFullNq, kFullNq>& dqd) const {
  const FullVehicleParams& p = params_;
  Eigen::Vector4d kt, ct;
  for (int i = 0; i < 4; ++i) {
    kt[i] = p.axles[i / 2].tyre_stiffness[i % 2];
    ct[i] = p.axles[i / 2].tyre_damping[i % 2];
  }
  dq = -tyre_g_.transpose() * kt.asDiagonal() * tyre_g_;
  dqd = -tyre_g_.transpose() * ct.asDiagonal() * tyre_g_;
  for (int a = 0; a < 2; ++a) {  // anti-roll bars, eqs (2.23), (2.27), (2.29) per axle
    const double k = p.axles[a].anti_roll_stiffness;
    const int ta = a == 0 ? kThetaF : kThetaR;
    dq(kTheta, kTheta) -= k;
    dq(kTheta, ta) += k;
    dq(ta, kTheta) += k;
    dq(ta, ta) -= k;
  }
  if (p.gravity_moments) {  // eq (4.3) and its pitch counterpart
    dq(kTheta, kTheta) += p.body_mass * p.roll_centre_height * p.gravity;
    dq(kPhi, kPhi) += p.body_mass * p.pitch_centre_height * p.gravity;
  }
}

void FullVehicleModel::strut_forces(const double* z, const double* zd, Eigen::Vector4d& f, Eigen::Matrix4d& dfdz,
                                    Eigen::Matrix4d& dfdzd) const {
  auto ws = network_.make_workspace();
  if (!network_.evaluate(z, zd, ws, true)) {
    std::ostringstream os;
    os << "strut_forces: the gas volume of circuit " << ws.collapsed_circuit << " is not positive there";
    throw std::domain_error(os.str());
  }
  f = ws.force;
  dfdz = ws.dforce_dz;
  dfdzd = ws.dforce_dzd;
}

void FullVehicleModel::solve_equilibrium() {
  // Newton on the generalised forces R(q) = 0 from the design position (q = 0: every
  // strut at design height, the tyres at their lever-rule loads), halving steps that would
  // collapse a gas volume or not reduce the residual.
  auto ws = network_.make_workspace();
  Eigen::Matrix<double, kFullNq, 1> q = Eigen::Matrix<double, kFullNq, 1>::Zero();
  const double zd[4] = {0, 0, 0, 0};
  Eigen::Matrix<double, kFullNq, kFullNq> kbody, cbody;
  body_jacobian(kbody, cbody);
  Eigen::Vector4d kt;
  for (int i = 0; i < 4; ++i) kt[i] = params_.axles[i / 2].tyre_stiffness[i % 2];
  auto residual = [&](const Eigen::Matrix<double, kFullNq, 1>& x, Eigen::Matrix<double, kFullNq, 1>& r,
                      Eigen::Matrix<double, kFullNq, kFullNq>* jac) {
    Eigen::Vector4d z = strut_j_ * x;
    if (!network_.evaluate(z.data(), zd, ws, jac != nullptr)) return false;
    const Eigen::Vector4d f = units_.cwiseProduct(ws.force);
    const Eigen::Vector4d ft = tyre_static_ - kt.cwiseProduct(tyre_g_ * x);
    r = strut_j_.transpose() * f + tyre_g_.transpose() * ft + weight_;
    const FullVehicleParams& p = params_;
    if (p.gravity_moments) {
      r[kTheta] += p.body_mass * p.roll_centre_height * p.gravity * x[kTheta];
      r[kPhi] += p.body_mass * p.pitch_centre_height * p.gravity * x[kPhi];
    }
    for (int a = 0; a < 2; ++a) {
      const int ta = a == 0 ? kThetaF : kThetaR;
      const double bar = p.axles[a].anti_roll_stiffness * (x[kTheta] - x[ta]);
      r[kTheta] -= bar;
      r[ta] += bar;
    }
    if (jac) *jac = strut_j_.transpose() * units_.asDiagonal() * ws.dforce_dz * strut_j_ + kbody;
    return r.allFinite();
  };
  Eigen::Matrix<double, kFullNq, 1> r, rt;
  Eigen::Matrix<double, kFullNq, kFullNq> jac;
  if (!residual(q, r, &jac))
    throw std::invalid_argument(std::string("static equilibrium: the forces at the design position are not finite") +
                                kEquilibriumFields);
  const double scale = params_.body_mass * params_.gravity;
  int it = 0;
  for (; it < 100 && r.cwiseAbs().maxCoeff() > 1e-11 * scale; ++it) {
    const Eigen::Matrix<double, kFullNq, 1> step = -jac.fullPivLu().solve(r);
    double lambda = 1.0;
    bool moved = false;
    for (int h = 0; h < 60; ++h, lambda *= 0.5) {
      const Eigen::Matrix<double, kFullNq, 1> trial = q + lambda * step;
      if (residual(trial, rt, nullptr) && rt.cwiseAbs().maxCoeff() < r.cwiseAbs().maxCoeff() * (1.0 - 1e-4 * lambda)) {
        q = trial;
        moved = true;
        break;
      }
    }
    if (!moved) break;
    residual(q, r, &jac);
  }
  if (!(r.cwiseAbs().maxCoeff() <= 1e-8 * scale) || !q.allFinite()) {
    std::ostringstream os;
    os << "static equilibrium: no position carries the vehicle (residual " << r.cwiseAbs().maxCoeff()
       << " N after " << it << " Newton steps" << kEquilibriumFields;
    throw std::invalid_argument(os.str());
  }
  const Eigen::Vector4d z = strut_j_ * q;
  for (int i = 0; i < 4; ++i)
    if (std::fabs(z[i]) > 0.5) {
      std::ostringstream os;
      os << "static equilibrium: station " << kStation[i] << " sits " << z[i]
         << " m from design height (expected within +-0.5 m): the gas springs do not match the load (body_mass, "
            "cg_to_front, wheelbase, gravity; static_pressure, gas_volume, head_area, rod_side_area)";
      throw std::invalid_argument(os.str());
    }
  network_.evaluate(z.data(), zd, ws, false);
  q_eq_ = q;
  eq_.q.assign(q.data(), q.data() + kFullNq);
  eq_.deflection.assign(z.data(), z.data() + 4);
  eq_.load.assign(ws.force.data(), ws.force.data() + 4);
  eq_.gas_volume.assign(ws.gas_volume.data(), ws.gas_volume.data() + ws.gas_volume.size());
  eq_.gas_pressure.assign(ws.gas_pressure.data(), ws.gas_pressure.data() + ws.gas_pressure.size());
  const Eigen::Vector4d ft = tyre_static_ - Eigen::Vector4d(kt.cwiseProduct(tyre_g_ * q));
  eq_.tyre_load.assign(ft.data(), ft.data() + 4);
  eq_.iterations = it;
}

int FullVehicleModel::state_size(Fidelity f) const {
  return kFullNy + (f == Fidelity::kCompressible ? compressible().num_states() : levelling_states());
}

std::vector<double> FullVehicleModel::rest_state(Fidelity f) const {
  std::vector<double> y(state_size(f), 0.0);
  if (f == Fidelity::kCompressible)
    for (int i = 0; i < compressible().num_states(); ++i) y[kFullNy + i] = compressible().rest_state()[i];
  return y;
}

std::vector<double> FullVehicleModel::state_scale(Fidelity f) const {
  std::vector<double> s(state_size(f), 1.0);
  if (f == Fidelity::kCompressible)
    for (int i = 0; i < compressible().num_states(); ++i) s[kFullNy + i] = compressible().state_scale()[i];
  else
    for (int i = 0; i < levelling_states(); ++i) s[kFullNy + i] = 1e-2;  // m^3 per m of piston travel
  return s;
}

FullVehicleModel::Workspace FullVehicleModel::make_workspace(Fidelity f) const {
  Workspace ws;
  ws.fidelity = f;
  ws.hyd = network_.make_workspace();
  if (f == Fidelity::kCompressible) {
    if (levelling_states() > 0)
      throw std::invalid_argument("fidelity 'compressible': self-levelling (levelling_time_constant > 0) is modelled "
                                  "for the incompressible fidelity only");
    ws.comp = compressible().make_workspace();
  }
  ws.force = Eigen::VectorXd::Zero(4);
  return ws;
}

void FullVehicleModel::accelerations(const FullExcitation& ex, double t, const double* y, const double* force,
                                     double* qdd) const {
  const FullVehicleParams& p = params_;
  const Eigen::Map<const Eigen::Matrix<double, kFullNq, 1>> dq(y), qd(y + kFullNq);
  const Eigen::Matrix<double, kFullNq, 1> q = q_eq_ + dq;
  double xr[4], xrd[4];
  ex.road(t, xr, xrd);
  Eigen::Vector4d ft, f;
  for (int i = 0; i < 4; ++i) {
    const AxleParams& ax = p.axles[i / 2];
    ft[i] = tyre_static_[i] + ax.tyre_stiffness[i % 2] * (xr[i] - tyre_g_.row(i).dot(q)) +
            ax.tyre_damping[i % 2] * (xrd[i] - tyre_g_.row(i).dot(qd));
    f[i] = units_[i] * force[i];
  }
  Eigen::Matrix<double, kFullNq, 1> gen = strut_j_.transpose() * f + tyre_g_.transpose() * ft + weight_;
  const double ay = ex.lateral ? ex.lateral->evaluate(t) : 0.0;
  const double ax = ex.longitudinal ? ex.longitudinal->evaluate(t) : 0.0;
  const double g = p.gravity_moments ? p.gravity : 0.0;
  gen[kTheta] += p.body_mass * p.roll_centre_height * (ay + g * q[kTheta]);  // eqs (4.1)-(4.3)
  // Braking (a_x < 0) throws the body forward above the pitch axis: the nose dips (phi < 0).
  gen[kPhi] += p.body_mass * p.pitch_centre_height * (ax + g * q[kPhi]);
  for (int a = 0; a < 2; ++a) {
    const int ta = a == 0 ? kThetaF : kThetaR;
    const double bar = p.axles[a].anti_roll_stiffness * (q[kTheta] - q[ta]);
    gen[kTheta] -= bar;
    gen[ta] += bar;
  }
  for (int i = 0; i < kFullNq; ++i) qdd[i] = gen[i] / mass_[i];
}

int FullVehicleModel::derivatives(const FullExcitation& ex, Workspace& ws, double t, const double* y,
                                  double* ydot) const {
  const Eigen::Map<const Eigen::Matrix<double, kFullNq, 1>> dq(y), qd(y + kFullNq);
  for (int i = 0; i < 4; ++i) {
    ws.z[i] = eq_.deflection[i] + strut_j_.row(i).dot(dq);
    ws.zd[i] = strut_j_.row(i).dot(qd);
  }
  const double* force;
  if (ws.fidelity == Fidelity::kCompressible) {
    if (!compressible_->evaluate(ws.z, ws.zd, y + kFullNy, ws.comp, false)) return 1;
    force = ws.comp.force.data();
    for (int i = 0; i < compressible_->num_states(); ++i) ydot[kFullNy + i] = ws.comp.hdot[i];
  } else {
    const int nl = levelling_states();
    if (!network_.evaluate(ws.z, ws.zd, ws.hyd, false, nl ? y + kFullNy : nullptr)) return 1;
    force = ws.hyd.force.data();
    for (int c = 0; c < nl; ++c) {  // the levelling valve of circuit c watches its chamber II's strut
      const int s = params_.netlist.circuits[c].nodes.front().chamber.strut;
      ydot[kFullNy + c] = -params_.struts[s].head_area * ws.z[s] / params_.levelling_time_constant;
    }
  }
  for (int i = 0; i < kFullNq; ++i) ydot[i] = qd[i];
  accelerations(ex, t, y, force, ydot + kFullNq);
  return 0;
}

int FullVehicleModel::jacobian(const FullExcitation& ex, Workspace& ws, double t, const double* y,
                               double* jac) const {
  (void)ex;
  (void)t;
  if (levelling_states() > 0) return -1;
  const Eigen::Map<const Eigen::Matrix<double, kFullNq, 1>> dq(y), qd(y + kFullNq);
  for (int i = 0; i < 4; ++i) {
    ws.z[i] = eq_.deflection[i] + strut_j_.row(i).dot(dq);
    ws.zd[i] = strut_j_.row(i).dot(qd);
  }
  Eigen::Matrix<double, kFullNq, kFullNq> kq, cq;
  body_jacobian(kq, cq);
  const int n = state_size(ws.fidelity);
  Eigen::Map<Eigen::MatrixXd> j(jac, n, n);
  j.setZero();
  j.block<kFullNq, kFullNq>(0, kFullNq).setIdentity();
  if (ws.fidelity == Fidelity::kCompressible) {
    const CompressibleNetwork& net = *compressible_;
    const int nh = net.num_states();
    if (!net.evaluate(ws.z, ws.zd, y + kFullNy, ws.comp, true)) return 1;
    j.block(kFullNq, kFullNy, kFullNq, nh).noalias() = strut_j_.transpose() * units_.asDiagonal() * net.force_gradient();
    j.block(kFullNy, 0, nh, kFullNq) = ws.comp.dh_dz * strut_j_;
    j.block(kFullNy, kFullNq, nh, kFullNq) = ws.comp.dh_dzd * strut_j_;
    j.block(kFullNy, kFullNy, nh, nh) = ws.comp.dh_dh;
  } else {
    if (!network_.evaluate(ws.z, ws.zd, ws.hyd, true)) return 1;
    kq += strut_j_.transpose() * units_.asDiagonal() * ws.hyd.dforce_dz * strut_j_;
    cq += strut_j_.transpose() * units_.asDiagonal() * ws.hyd.dforce_dzd * strut_j_;
  }
  for (int i = 0; i < kFullNq; ++i) {
    j.block<1, kFullNq>(kFullNq + i, 0) = kq.row(i) / mass_[i];
    j.block<1, kFullNq>(kFullNq + i, kFullNq) = cq.row(i) / mass_[i];
    if (ws.fidelity == Fidelity::kCompressible)
      j.block(kFullNq + i, kFullNy, 1, n - kFullNy) /= mass_[i];
  }
  return 0;
}

}  // namespace hydrolink
