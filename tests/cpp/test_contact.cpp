// Tyre lift-off and strut end stops (issue 15): rest stays rest, a wheel off the ground
// carries no tyre force (free flight), the stops push beyond their travel and never pull,
// the analytic Jacobian matches central differences in and out of contact and on the stops,
// and tyre_lift_off = false is the thesis' linear tyre bit for bit.
#include <algorithm>
#include <cmath>
#include <vector>

#include "check.hpp"
#include "hydrolink/vehicles/full_vehicle_presets.hpp"

using namespace hydrolink;

namespace {
VehicleModel full(const std::string& name) { return VehicleModel(build_full_params(full_preset(name))); }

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
  // Axle 0.06 m up (the struts short of their 0.07 m bump travel): the tyres (3.57 MN/m,
  // 87 kN static) would pull with 127 kN; with lift-off they carry nothing and the axle
  // falls with its struts' force and gravity.
  const VehicleModel m(build_params(preset("IC-3")));
  const Fidelity f = Fidelity::kIncompressible;
  auto ws = m.make_workspace(f);
  const double lift = 0.06;
  const std::vector<double> y = lifted(m, f, kXu, lift, 0.0);
  std::vector<double> yd(y.size());
  CHECK(m.derivatives(Excitation{}, ws, 0.0, y.data(), yd.data()) == 0);
  double ft[2];
  m.tyre_forces(Excitation{}, 0.0, y.data(), ft);
  const StaticEquilibrium& eq = m.equilibrium();
  CHECK(ft[0] == -eq.tyre_load[0] && ft[1] == -eq.tyre_load[1]);
  // The struts' absolute force on the axle (all N_u units of both sides), pushing it down.
  const PerSide l = m.params().axles[0].strut_half_track;  // eq (2.10): zd = xd_s - xd_u -+ l (thd_s - thd_u)
  CHECK(ws.stop[0] == 0.0 && ws.stop[1] == 0.0);
  const StrutState st = m.strut_state({eq.deflection[0] - lift, eq.deflection[1] - lift},
                                      {y[kXsDot] - l[0] * y[kThetaSDot], y[kXsDot] + l[1] * y[kThetaSDot]});
  const double mu = m.params().axles[0].mass, g = m.params().gravity;
  const double strut = m.struts_at(0) * (st.force[0] + st.force[1]);
  CHECK_NEAR(yd[kXuDot], -strut / mu - g, 1e-9 * g);
}

TEST(a_tyre_above_the_road_does_not_push_however_fast_it_closes) {
  // The wheel 5 mm above the road (its spring force F_0 + k (x_t - x) below zero) closing on
  // it at 1.9 m/s: damping c = 9500 N s/m would add 18 kN to the spring's -18 kN and more;
  // the tyre must carry nothing until it touches, and the switch says it is off the ground.
  const VehicleModel m(build_params(preset("IC-3")));
  const StaticEquilibrium& eq = m.equilibrium();
  const double k = m.params().axles[0].tyre_stiffness[0], f0 = eq.tyre_load[0];
  for (double closing : {0.0, 1.9, 10.0}) {
    std::vector<double> y = lifted(m, Fidelity::kIncompressible, kXu, f0 / k + 0.005, -closing);
    double ft[2], contact[2];
    m.tyre_forces(Excitation{}, 0.0, y.data(), ft, nullptr, contact);
    CHECK(ft[0] == -f0 && ft[1] == -eq.tyre_load[1]);
    CHECK(contact[0] < 0.0 && contact[1] < 0.0);
  }
  // Touching (1 mm into the tyre, the spring force 3.6 kN) at 1.9 m/s: the damper adds to it,
  // gated by the spring force's share of w (rounded), never more than the linear tyre.
  std::vector<double> y = lifted(m, Fidelity::kIncompressible, kXu, f0 / k - 0.001, -1.9);
  double ft[2];
  m.tyre_forces(Excitation{}, 0.0, y.data(), ft);
  const double c = m.params().axles[0].tyre_damping[0];
  CHECK(ft[0] + f0 > 0.0 && ft[0] + f0 <= k * 0.001 + c * 1.9 + 1e-9);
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

TEST(jacobian_matches_differences_in_and_out_of_contact_and_on_the_stops) {
  // Axle lifts (struts compressed as much): in full contact (0.01 m), in the contact law's
  // rounding (total force within w of 0: 87 kN static over 3.57 MN/m is 0.0244 m of tyre
  // deflection), off the ground (0.05 m), on the bump stop (0.015 m past its travel) and,
  // the axle lowered, on the rebound stop; the roll plane and the full vehicle's rear axle.
  for (Fidelity f : {Fidelity::kIncompressible, Fidelity::kCompressible}) {
    const VehicleModel rp(build_params(preset("IC-3"))), fv(full("IC-3"));
    const double static_lift = rp.equilibrium().tyre_load[0] / rp.params().axles[0].tyre_stiffness[0];
    const StrutParams& sp = rp.params().struts[0];
    for (double lift : {0.01, static_lift * (1.0 - 0.5 * 0.01), 0.05, sp.bump_travel + 0.015,
                        -(sp.rebound_travel + 0.015)}) {
      // at rest on the tyre, and closing or leaving (the damper's gate within the rounding)
      for (double rate : {0.0, -0.02, 0.02}) {
        std::vector<double> y = lifted(rp, f, kXu, lift, rate);
        y[kThetaU] = 0.001;  // the sides differ
        check::jacobian_matches_differences(rp, f, Excitation{}, 0.0, y);
        std::vector<double> yf = lifted(fv, f, fv.axle_bounce(1), lift, rate);
        yf[fv.axle_roll(1)] = 0.002;
        check::jacobian_matches_differences(fv, f, Excitation{}, 0.0, yf);
      }
    }
  }
}

TEST(contact_smoothing_is_validated) {
  Design d = preset("IC-3");
  d.vehicle.tyre_contact_smoothing = 1.5;
  CHECK_THROWS_WITH(VehicleModel(build_params(d)), std::invalid_argument, "tyre_contact_smoothing");
}

TEST(end_stops_push_beyond_their_travel_and_never_pull) {
  // Axle 0.09 m up: the struts 0.02 m into their bump stops (0.07 m travel), still rising
  // into them: F = k d + k3 d^3 + c d' per strut, extending; moving out fast they let go.
  const VehicleModel m(build_params(preset("IC-3")));
  const StrutParams& sp = m.params().struts[0];
  auto ws = m.make_workspace();
  std::vector<double> y = lifted(m, Fidelity::kIncompressible, kXu, sp.bump_travel + 0.02, 0.0), yd(y.size());
  y[kXsDot] = -0.1;  // the body falls onto the axle: both struts compress at 0.1 m/s
  y[kThetaSDot] = 0.0;
  CHECK(m.derivatives(Excitation{}, ws, 0.0, y.data(), yd.data()) == 0);
  const double d = 0.02, f = sp.stop_stiffness * d + sp.stop_cubic_stiffness * d * d * d + sp.stop_damping * 0.1;
  for (int s = 0; s < 2; ++s) CHECK_NEAR(ws.stop[s], f, 1e-9 * f);
  y[kXsDot] = 10.0;  // leaving faster than the rubber recovers: c d' outweighs k d + k3 d^3
  CHECK(m.derivatives(Excitation{}, ws, 0.0, y.data(), yd.data()) == 0);
  CHECK(ws.stop[0] == 0.0 && ws.stop[1] == 0.0);
  // 0.02 m past the rebound travel: the stop pulls the strut in (negative force).
  y = lifted(m, Fidelity::kIncompressible, kXu, -(sp.rebound_travel + 0.02), 0.0);
  y[kXsDot] = y[kThetaSDot] = 0.0;
  CHECK(m.derivatives(Excitation{}, ws, 0.0, y.data(), yd.data()) == 0);
  const double fr = sp.stop_stiffness * d + sp.stop_cubic_stiffness * d * d * d;
  for (int s = 0; s < 2; ++s) CHECK_NEAR(ws.stop[s], -fr, 1e-9 * fr);
}

TEST(end_stop_parameters_are_validated) {
  Design d = preset("IC-3");
  d.struts[kLeft].bump_travel = 0.0;
  CHECK_THROWS_WITH(VehicleModel(build_params(d)), std::invalid_argument, "bump_travel[left]");
  d = preset("IC-3");
  d.struts[kRight].stop_cubic_stiffness = -1.0;
  CHECK_THROWS_WITH(VehicleModel(build_params(d)), std::invalid_argument, "stop_cubic_stiffness[right]");
  d = preset("IC-3");
  d.struts[kLeft].rebound_travel = INFINITY;  // no rebound stop: allowed
  CHECK(VehicleModel(build_params(d)).params().struts[0].rebound_travel == INFINITY);
}

TEST_MAIN()
