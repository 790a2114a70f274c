// The roll-plane vehicle on the compressible hydraulics: the mechanics of vehicle.cpp
// (eqs 2.1-2.4 with the strut forces of the chamber pressures), the hydraulic states of
// compressible_network.hpp appended to y = [q, qd, h].
#include <Eigen/Dense>

#include "hydrolink/vehicles/vehicle.hpp"

namespace hydrolink {

int RollPlaneModel::compressible_derivatives(const Excitation& ex, Workspace& ws, double t, const double* y,
                                             double* ydot) const {
  const Eigen::Map<const Eigen::Vector4d> q(y), qd(y + kNq);
  for (int s = 0; s < 2; ++s) {
    ws.z[s] = equilibrium_.deflection[s] + strut_j_.row(s).dot(q);  // eq (2.16)
    ws.zd[s] = strut_j_.row(s).dot(qd);                              // eq (2.10)
  }
  const CompressibleNetwork& net = *compressible_;
  if (!net.evaluate(ws.z, ws.zd, y + kNy, ws.comp, false)) return 1;
  for (int i = 0; i < kNq; ++i) ydot[i] = qd[i];
  accelerations(ex, t, y, ws.comp.force.data(), ydot + kNq);
  for (int i = 0; i < net.num_states(); ++i) ydot[kNy + i] = ws.comp.hdot[i];
  return 0;
}

int RollPlaneModel::compressible_jacobian(const Excitation& ex, Workspace& ws, double t, const double* y,
                                          double* jac) const {
  (void)ex;
  (void)t;
  const VehicleParams& v = params_.vehicle;
  const CompressibleNetwork& net = *compressible_;
  const int nh = net.num_states(), n = kNy + nh;
  const Eigen::Map<const Eigen::Vector4d> q(y), qd(y + kNq);
  for (int s = 0; s < 2; ++s) {
    ws.z[s] = equilibrium_.deflection[s] + strut_j_.row(s).dot(q);
    ws.zd[s] = strut_j_.row(s).dot(qd);
  }
  if (!net.evaluate(ws.z, ws.zd, y + kNy, ws.comp, true)) return 1;
  Eigen::Map<Eigen::MatrixXd> j(jac, n, n);
  j.setZero();
  j.block<kNq, kNq>(0, kNq).setIdentity();
  // Mechanics: the tyres, the bar and the gravity roll moment act on q directly; the struts
  // only through their chamber pressures (no stiffness of their own at fixed h).
  Eigen::Matrix4d dq, dqd;
  body_jacobian(dq, dqd);
  j.block(kNq, kNy, kNq, nh).noalias() = strut_j_.transpose() * net.force_gradient();  // (4 x nh)
  for (int i = 0; i < kNq; ++i) {
    j.block<1, kNq>(kNq + i, 0) = dq.row(i) / mass_[i];
    j.block<1, kNq>(kNq + i, kNq) = dqd.row(i) / mass_[i];
    j.block(kNq + i, kNy, 1, nh) *= v.struts_per_side / mass_[i];  // eqs (2.19), (2.53): N_u struts
  }
  // Hydraulics: through the strut deflections z = z_eq + J q and velocities J qd.
  j.block(kNy, 0, nh, kNq) = ws.comp.dh_dz * strut_j_;
  j.block(kNy, kNq, nh, kNq) = ws.comp.dh_dzd * strut_j_;
  j.block(kNy, kNy, nh, nh) = ws.comp.dh_dh;
  return 0;
}

}  // namespace hydrolink
