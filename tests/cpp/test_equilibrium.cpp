// Static equilibrium against closed forms (eqs 2.5-2.8, 2.34-2.36), and the analytic
// Jacobian against central differences.
#include <cmath>

#include "check.hpp"
#include "hydrolink/inputs/half_sine.hpp"

using namespace hydrolink;

namespace {
Design asymmetric(const std::string& name) {
  Design d = preset(name);
  d.vehicle.strut_half_track = {0.62, 0.78};  // c.g. nearer the left strut: the left carries more
  d.struts[kRight].gas_volume *= 1.2;
  d.struts[kLeft].static_pressure *= 1.05;
  d.struts[kRight].orifice_area *= 0.8;
  return d;
}
}  // namespace

TEST(unconnected_asymmetric_equilibrium_matches_closed_form) {
  // Without a moment that depends on the roll angle (no gravity roll moment, no bar) the
  // lever rule (eq 2.6) is the exact balance, whatever the struts' deflections.
  Design d = asymmetric("unconnected");
  d.vehicle.gravity_roll_moment = false;
  const VehicleModel m(build_params(d));
  const StaticEquilibrium& eq = m.equilibrium();
  const double g = d.vehicle.gravity, ll = 0.62, lr = 0.78, nu = 4, pa = d.fluid.atmospheric_pressure, n = d.fluid.polytropic_index;
  const double w[2] = {d.vehicle.sprung_mass * g * lr / (nu * (ll + lr)), d.vehicle.sprung_mass * g * ll / (nu * (ll + lr))};
  for (int s = 0; s < 2; ++s) {
    const StrutParams& sp = d.struts[s];
    CHECK_NEAR(eq.load[s], w[s], 1e-9 * w[s]);
    const double p = w[s] / sp.head_area + pa;                          // eq (2.7)
    const double v = sp.gas_volume * std::pow(sp.static_pressure / p, 1.0 / n);  // eq (2.8)
    CHECK_NEAR(eq.p2[s], p, 1e-9 * p);
    CHECK_NEAR(eq.p3[s], p, 1e-9 * p);
    CHECK_NEAR(eq.p1[s], pa, 1e-9);
    CHECK_NEAR(eq.deflection[s], (v - sp.gas_volume) / sp.head_area, 1e-12);  // eq (2.15)
    CHECK_NEAR(m.static_force()[s], w[s], 1e-9 * w[s]);
  }
  CHECK(eq.load[kLeft] > eq.load[kRight]);
}

TEST(asymmetric_equilibrium_balances_the_bar_and_the_gravity_roll_moment) {
  // The one equilibrium convention (vehicle_model.hpp): a Newton from the design position,
  // the bar unstressed and the gravity moment zero there. At rest the body leans, and the
  // strut loads carry the bar torque and m_s g h_2 theta_s besides the lever rule's moment.
  for (const char* name : {"unconnected", "IC-3"}) {
    Design d = asymmetric(name);
    d.vehicle.anti_roll_stiffness = 2e5;
    const VehicleModel m(build_params(d));
    const StaticEquilibrium& eq = m.equilibrium();
    const VehicleParams& v = d.vehicle;
    const double nu = v.struts_per_side, ll = v.strut_half_track[kLeft], lr = v.strut_half_track[kRight];
    const double th_s = eq.q[kThetaS], th_u = eq.q[kThetaU], w = v.sprung_mass * v.gravity;
    std::printf("  %s: theta_s %.3g rad, theta_u %.3g rad at rest\n", name, th_s, th_u);
    CHECK(std::fabs(th_s) > 1e-4);  // it does lean: the check below is not trivially met
    CHECK_NEAR(nu * (eq.load[kLeft] + eq.load[kRight]), w, 1e-9 * w);
    const double moment = nu * (-eq.load[kLeft] * ll + eq.load[kRight] * lr) +
                          v.sprung_mass * v.roll_centre_height * v.gravity * th_s - v.anti_roll_stiffness * (th_s - th_u);
    CHECK_NEAR(moment, 0.0, 1e-9 * w);
    // The tyres carry the whole weight.
    CHECK_NEAR(eq.tyre_load[0] + eq.tyre_load[1], w + v.unsprung_mass * v.gravity, 1e-9 * w);
  }
}

TEST(interconnected_asymmetric_equilibrium_matches_closed_form) {
  for (const char* name : {"IC-1", "IC-2", "IC-3"}) {
    const Design d = asymmetric(name);
    const VehicleModel m(build_params(d));
    const StaticEquilibrium& eq = m.equilibrium();
    const double pa = d.fluid.atmospheric_pressure, n = d.fluid.polytropic_index;
    const StrutParams &l = d.struts[0], &r = d.struts[1];
    // eq (2.34) with p_1l = p_3r, p_2l = p_3l (one pressure per circuit at rest): linear in p_3.
    Eigen::Matrix2d a;
    a << l.head_area, -l.rod_side_area, -r.rod_side_area, r.head_area;
    const Eigen::Vector2d b(eq.load[0] + pa * (l.head_area - l.rod_side_area), eq.load[1] + pa * (r.head_area - r.rod_side_area));
    const Eigen::Vector2d p = a.lu().solve(b);
    // eq (2.35): gas volumes; eq (2.36): continuity gives the deflections.
    const Eigen::Vector2d v(l.gas_volume * std::pow(l.static_pressure / p[0], 1 / n), r.gas_volume * std::pow(r.static_pressure / p[1], 1 / n));
    Eigen::Matrix2d c;
    c << l.head_area, -r.rod_side_area, -l.rod_side_area, r.head_area;
    const Eigen::Vector2d z = c.lu().solve(Eigen::Vector2d(v[0] - l.gas_volume, v[1] - r.gas_volume));
    for (int s = 0; s < 2; ++s) {
      CHECK_NEAR(eq.p3[s], p[s], 1e-9 * p[s]);
      CHECK_NEAR(eq.p2[s], p[s], 1e-9 * p[s]);
      CHECK_NEAR(eq.p1[s], p[1 - s], 1e-9 * p[s]);  // chamber I_l sits in the right circuit
      CHECK_NEAR(eq.deflection[s], z[s], 1e-11);
      CHECK_NEAR(eq.gas_volume[s], v[s], 1e-14);
    }
  }
}

TEST(symmetric_presets_sit_near_design_height) {
  // Table 3.3: the presets carry the 14110 kg body at design height (IC-2/3 carry about
  // 14115 kg, reading notes item 8, so they sit a fraction of a millimetre high).
  for (const auto& name : preset_names()) {
    const VehicleModel m = check::model(name);
    const StaticEquilibrium& eq = m.equilibrium();
    CHECK(std::fabs(eq.deflection[0]) < 2e-4);
    CHECK_NEAR(eq.deflection[0], eq.deflection[1], 1e-15);
  }
}

TEST(analytic_jacobian_matches_central_differences) {
  for (const auto& name : preset_names()) {
    Design d = asymmetric(name);
    d.vehicle.anti_roll_stiffness = 1e5;
    const VehicleModel m(build_params(d));
    Excitation ex;
    ex.roads.fill(std::make_shared<HalfSineRoad>(0.03, 0.2, 0.0, PerSide{1.0, -0.5}));
    auto ws = m.make_workspace();
    const double y[kNy] = {0.01, 0.005, -0.003, 0.001, 0.1, -0.05, 0.2, 0.3};
    double jac[kNy * kNy];
    CHECK(m.jacobian(ex, ws, 0.05, y, jac) == 0);
    for (int j = 0; j < kNy; ++j) {
      double yp[kNy], ym[kNy], fp[kNy], fm[kNy];
      std::copy(y, y + kNy, yp);
      std::copy(y, y + kNy, ym);
      const double h = 1e-6 * std::max(1.0, std::fabs(y[j]));
      yp[j] += h;
      ym[j] -= h;
      m.derivatives(ex, ws, 0.05, yp, fp);
      m.derivatives(ex, ws, 0.05, ym, fm);
      for (int i = 0; i < kNy; ++i) {
        const double fd = (fp[i] - fm[i]) / (2 * h);
        const double an = jac[j * kNy + i];
        CHECK_NEAR(an, fd, 1e-6 * std::max(1.0, std::fabs(fd)));
      }
    }
  }
}

TEST(linearised_stiffness_reproduces_table_3_3_rates) {
  // Pure bounce: K_v = 2 N_u n p_0 A^2 / v_0 (eqs 3.21, 3.22): A = A_2 unconnected, A_r interconnected.
  struct Row { const char* name; double area; double p0; double v0; };
  for (const Row& r : {Row{"unconnected", 0.0289, 7e5, 0.00672}, Row{"IC-1", 0.0289, 7e5, 0.00672},
                       Row{"IC-3", 0.02473 - 0.00547, 1e6, 0.00672}}) {
    const VehicleModel m = check::model(r.name);
    const StrutState st = m.strut_state({0.0, 0.0}, {0.0, 0.0});
    const double kv = -4.0 * st.dforce_dz.sum();
    const double expected = 2 * 4 * 1.38 * r.p0 * r.area * r.area / r.v0;
    CHECK_NEAR(kv, expected, 1e-9 * expected);
  }
}

TEST_MAIN()
