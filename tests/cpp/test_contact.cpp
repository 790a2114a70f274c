// Tyre lift-off and strut end stops (issue 15): rest stays rest, a wheel off the ground
// carries no tyre force (free flight), the analytic Jacobian matches central differences in
// and out of contact, and tyre_lift_off = false is the thesis' linear tyre bit for bit.
#include <algorithm>
#include <cmath>
#include <vector>

#include "check.hpp"
#include "hydrolink/vehicles/full_vehicle_presets.hpp"

using namespace hydrolink;

namespace {
VehicleModel full(const std::string& name) { return VehicleModel(build_full_params(full_preset(name))); }

// Central differences of the model's right-hand side against its analytic Jacobian at y.
void check_jacobian(const VehicleModel& m, Fidelity f, const Excitation& ex, double t, const std::vector<double>& y) {
  const int n = static_cast<int>(y.size());
  auto ws = m.make_workspace(f);
  std::vector<double> jac(n * n), yp(y), ym(y), fp(n), fm(n);
  CHECK(m.jacobian(ex, ws, t, y.data(), jac.data()) == 0);
  const std::vector<double> scale = m.state_scale(f);
  double worst = 0.0;
  for (int j = 0; j < n; ++j) {
    yp = y;
    ym = y;
    const double h = 1e-7 * std::max(scale[j], std::fabs(y[j]));
    yp[j] += h;
    ym[j] -= h;
    CHECK(m.derivatives(ex, ws, t, yp.data(), fp.data()) == 0);
    CHECK(m.derivatives(ex, ws, t, ym.data(), fm.data()) == 0);
    for (int i = 0; i < n; ++i) {
      const double fd = (fp[i] - fm[i]) / (2 * h), an = jac[j * n + i];
      const double err = std::fabs(an - fd) / std::max(1.0, std::fabs(fd));
      worst = std::max(worst, err);
      if (err > 1e-5) std::printf("  d f[%d] / d y[%d]: analytic %.9g, differences %.9g\n", i, j, an, fd);
    }
  }
  CHECK(worst < 1e-5);
}

// The mechanical state with coordinate `axle` raised by `lift` [m] (and rate `rate` [m/s]).
std::vector<double> lifted(const VehicleModel& m, Fidelity f, int axle, double lift, double rate) {
  std::vector<double> y = m.rest_state(f);
  y[axle] = lift;
  y[m.num_coordinates() + axle] = rate;
  // The body moving (the struts away from zero velocity, where the orifice law's square root
  // leaves central differences behind: the tyre's rounding is what is tested here).
  y[m.num_coordinates() + m.body_bounce()] = 0.1;
  y[m.num_coordinates() + m.body_roll()] = 0.05;
  return y;
}
}  // namespace

TEST(rest_stays_rest_with_lift_off) {
  for (const auto& name : preset_names())
    for (Fidelity f : {Fidelity::kIncompressible, Fidelity::kCompressible}) {
      for (const VehicleModel* m : {new VehicleModel(build_params(preset(name))), new VehicleModel(full(name))}) {
        CHECK(m->params().tyre_lift_off);
        auto ws = m->make_workspace(f);
        std::vector<double> y = m->rest_state(f), yd(y.size());
        CHECK(m->derivatives(Excitation{}, ws, 0.0, y.data(), yd.data()) == 0);
        for (int i = 0; i < m->mechanical_states(); ++i) CHECK(yd[i] == 0.0);  // exactly: no rounding at rest
        delete m;
      }
    }
}

TEST(a_wheel_off_the_ground_is_in_free_flight) {
  // Axle 0.1 m up at rest speed: the tyres (3.57 MN/m, 87 kN static) would pull with 270 kN;
  // with lift-off they carry nothing and the axle falls with its struts' force and gravity.
  const VehicleModel m(build_params(preset("IC-3")));
  const Fidelity f = Fidelity::kIncompressible;
  auto ws = m.make_workspace(f);
  const std::vector<double> y = lifted(m, f, kXu, 0.1, 0.0);
  std::vector<double> yd(y.size());
  CHECK(m.derivatives(Excitation{}, ws, 0.0, y.data(), yd.data()) == 0);
  double ft[2];
  m.tyre_forces(Excitation{}, 0.0, y.data(), ft);
  const StaticEquilibrium& eq = m.equilibrium();
  CHECK(ft[0] == -eq.tyre_load[0] && ft[1] == -eq.tyre_load[1]);
  // The struts' absolute force on the axle (all N_u units of both sides), pushing it down.
  const PerSide l = m.params().axles[0].strut_half_track;  // eq (2.10): zd = xd_s - xd_u -+ l (thd_s - thd_u)
  const StrutState st = m.strut_state({eq.deflection[0] - 0.1, eq.deflection[1] - 0.1},
                                      {y[kXsDot] - l[0] * y[kThetaSDot], y[kXsDot] + l[1] * y[kThetaSDot]});
  const double mu = m.params().axles[0].mass, g = m.params().gravity;
  const double strut = m.struts_at(0) * (st.force[0] + st.force[1]);
  CHECK_NEAR(yd[kXuDot], -strut / mu - g, 1e-9 * g);
}

TEST(lift_off_false_is_the_linear_tyre) {
  Design d = preset("IC-3");
  d.vehicle.tyre_lift_off = false;
  const VehicleModel m(build_params(d));
  auto ws = m.make_workspace();
  const std::vector<double> y = lifted(m, Fidelity::kIncompressible, kXu, 0.1, 0.3);
  double ft[2];
  m.tyre_forces(Excitation{}, 0.0, y.data(), ft);
  const double k = d.vehicle.tyre_stiffness[0], c = d.vehicle.tyre_damping[0];
  CHECK(ft[0] == k * (0.0 - 0.1) + c * (0.0 - 0.3));  // eqs (2.3), (2.4), pulling
}

TEST(jacobian_matches_differences_in_and_out_of_contact) {
  // Off the ground (0.1 m up), in the contact law's rounding (total force within w of 0:
  // 87 kN static over 3.57 MN/m is 0.0244 m of tyre deflection), and in full contact.
  for (Fidelity f : {Fidelity::kIncompressible, Fidelity::kCompressible}) {
    const VehicleModel rp(build_params(preset("IC-3"))), fv(full("IC-3"));
    const double static_lift = rp.equilibrium().tyre_load[0] / rp.params().axles[0].tyre_stiffness[0];
    for (double lift : {0.1, static_lift * (1.0 - 0.5 * 0.01), 0.01}) {
      std::vector<double> y = lifted(rp, f, kXu, lift, 0.0);
      y[kThetaU] = 0.001;  // the sides differ
      check_jacobian(rp, f, Excitation{}, 0.0, y);
      std::vector<double> yf = lifted(fv, f, fv.axle_bounce(0), lift, 0.0);
      yf[fv.axle_roll(1)] = 0.002;
      check_jacobian(fv, f, Excitation{}, 0.0, yf);
    }
  }
}

TEST(contact_smoothing_is_validated) {
  Design d = preset("IC-3");
  d.vehicle.tyre_contact_smoothing = 1.5;
  CHECK_THROWS_WITH(VehicleModel(build_params(d)), std::invalid_argument, "tyre_contact_smoothing");
}

TEST_MAIN()
