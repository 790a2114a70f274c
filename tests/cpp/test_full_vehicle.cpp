// The full vehicle: rest stays rest, analytic Jacobian = central differences, the roll-plane
// model as its special case, every layout at both fidelities, invalid netlists rejected,
// self-levelling restores ride height.
#include <algorithm>
#include <cmath>

#include "check.hpp"
#include "hydrolink/vehicles/full_vehicle_presets.hpp"
#include "hydrolink/dampers/fixed_orifice.hpp"
#include "hydrolink/inputs/half_sine.hpp"
#include "hydrolink/inputs/lane_change.hpp"

using namespace hydrolink;

namespace {
VehicleModel full(const std::string& preset_name, const std::string& layout) {
  FullDesign d = full_preset(preset_name);
  d.layout = layout;
  return VehicleModel(build_full_params(d));
}
SolverOptions opts(Method m = Method::kAdams, double rtol = 1e-9) {
  SolverOptions o;
  o.rtol = rtol;
  o.atol = 1e-11;
  o.method = m;
  return o;
}
}  // namespace

TEST(every_layout_rests_at_static_equilibrium) {
  for (const std::string& layout : full_layout_names()) {
    const VehicleModel m = full(layout == "unconnected" ? "unconnected" : "IC-3", layout);
    for (Fidelity f : {Fidelity::kIncompressible, Fidelity::kCompressible}) {
      auto ws = m.make_workspace(f);
      std::vector<double> y = m.rest_state(f), yd(y.size());
      CHECK(m.derivatives(Excitation{}, ws, 0.0, y.data(), yd.data()) == 0);
      double worst = 0.0;
      for (size_t i = 0; i < y.size(); ++i) worst = std::max(worst, std::fabs(yd[i]) / std::max(1.0, std::fabs(y[i])));
      if (worst > 1e-9) std::printf("  %s: largest rate at rest %.3g\n", layout.c_str(), worst);
      CHECK(worst < 1e-9);
    }
    // The lever rule holds at equilibrium: the tyres carry the whole weight.
    const auto& eq = m.equilibrium();
    double total = 0.0;
    for (double w : eq.tyre_load) total += w;
    const VehicleModelParams& p = m.params();
    CHECK_NEAR(total, (p.body_mass + p.axles[0].mass + p.axles[1].mass) * p.gravity, 1e-6 * total);
  }
}

TEST(analytic_jacobian_matches_central_differences) {
  for (const std::string& layout : {std::string("roll"), std::string("x")}) {
    const VehicleModel m = full("IC-3", layout);
    for (Fidelity f : {Fidelity::kIncompressible, Fidelity::kCompressible}) {
      const int n = m.state_size(f);
      auto ws = m.make_workspace(f);
      std::vector<double> y = m.rest_state(f);
      for (int i = 0; i < kFullNy; ++i) y[i] = 0.003 * std::sin(2.0 + i) * (i < kFullNq ? 1.0 : 30.0);
      for (int i = kFullNy; i < n; ++i) y[i] *= 1.0 + 0.02 * std::sin(1.0 + i);
      Eigen::MatrixXd ja(n, n), jn(n, n);
      CHECK(m.jacobian(Excitation{}, ws, 0.0, y.data(), ja.data()) == 0);
      std::vector<double> yp, ym, fp(n), fm(n);
      Eigen::VectorXd d1(n), d2(n);
      const auto central = [&](int k, double h, Eigen::VectorXd& d) {
        yp = y;
        ym = y;
        yp[k] += h;
        ym[k] -= h;
        m.derivatives(Excitation{}, ws, 0.0, yp.data(), fp.data());
        m.derivatives(Excitation{}, ws, 0.0, ym.data(), fm.data());
        for (int i = 0; i < n; ++i) d[i] = (fp[i] - fm[i]) / (2 * h);
      };
      for (int k = 0; k < n; ++k) {
        // 1e-5 relative: smaller steps are dominated by round-off in the pressure columns.
        // A 1e-5 step of a 1 MPa chamber is 10 Pa, not small against the orifice blend width
        // (181 Pa, Merritt's), so the differences are Richardson-extrapolated (h, h/2):
        // truncation error O(h^4) instead of O(h^2), round-off about 3x that of one difference.
        const double h = 1e-5 * std::max(std::fabs(y[k]), k < kFullNy ? 1e-2 : 1e-6);
        central(k, h, d1);
        central(k, 0.5 * h, d2);
        jn.col(k) = (4.0 * d2 - d1) / 3.0;
      }
      double worst = 0.0;
      for (int k = 0; k < n; ++k) {
        const double c = jn.col(k).cwiseAbs().maxCoeff();
        if (c > 0) worst = std::max(worst, (ja.col(k) - jn.col(k)).cwiseAbs().maxCoeff() / c);
      }
      if (worst > 1e-5) std::printf("  %s: worst column error %.3g\n", layout.c_str(), worst);
      CHECK(worst < 1e-5);
    }
  }
}

// The one model built with one axle (the roll plane) and with two identical axles under
// the same input (the full vehicle) moves the same way.
TEST(the_one_axle_build_equals_two_identical_axles) {
  for (const std::string& name : {std::string("unconnected"), std::string("anti-roll-bar"), std::string("IC-3")}) {
    const VehicleModel rp(build_params(preset(name)));
    FullDesign d = full_preset(name);
    const VehicleModel fv(build_full_params(d));
    auto road = std::make_shared<HalfSineRoad>(0.05, 0.2, 0.1, PerSide{1.0, -0.5});
    auto lat = std::make_shared<LaneChangeLateral>(0.3 * 9.81, 0.3, 1.0, 0.0);
    Excitation ex;
    ex.roads.fill(road);
    ex.lateral = lat;
    Excitation fex;
    fex.roads.fill(road);
    fex.lateral = lat;
    const std::vector<double> t = check::grid(4.0, 1e-2);
    const Result a = simulate(rp, ex, t, opts());
    const Result b = simulate(fv, fex, t, opts());
    const double pairs[4][2] = {{0, kZb}, {1, kTheta}, {2, kZf}, {3, kThetaF}};
    for (const auto& pr : pairs) {
      const int i = static_cast<int>(pr[0]), j = static_cast<int>(pr[1]);
      const double scale = a.q.col(i).cwiseAbs().maxCoeff();
      const double diff = (a.q.col(i) - b.q.col(j)).cwiseAbs().maxCoeff() / scale;
      if (diff > 1e-6) std::printf("  %s: coordinate %d differs by %.3g\n", name.c_str(), i, diff);
      CHECK(diff < 1e-6);
      CHECK((b.q.col(kZf) - b.q.col(kZr)).cwiseAbs().maxCoeff() < 1e-9 * std::max(1e-12, scale));
    }
    CHECK(b.q.col(kPhi).cwiseAbs().maxCoeff() < 1e-9);  // no pitch when front = rear
  }
}

TEST(layouts_stiffen_the_modes_they_couple) {
  // Static rates about equilibrium: pitch coupling stiffens pitch, roll coupling roll, and
  // the X layout stiffens both while warp stays soft.
  auto rates = [](const VehicleModel& m) {
    const Eigen::Matrix4d k = m.strut_state(m.equilibrium().deflection, {0, 0, 0, 0}).dforce_dz;
    const Eigen::Matrix<double, 4, kFullNq> j = m.strut_kinematics();
    Eigen::Vector4d out;
    for (int mode = 0; mode < 3; ++mode) {  // bounce, pitch, roll: body columns with axles fixed
      const Eigen::Vector4d v = j.col(mode);
      out[mode] = -v.dot(k * v);  // k = dF/dz < 0: the force falls as the strut extends
    }
    const Eigen::Vector4d w(1.0, -1.0, -1.0, 1.0);
    out[3] = -w.dot(k * w) / 4.0;
    return out;
  };
  const Eigen::Vector4d un = rates(full("IC-3", "unconnected")), roll = rates(full("IC-3", "roll")),
                        pitch = rates(full("IC-3", "pitch")), x = rates(full("IC-3", "x"));
  std::printf("  k [bounce, pitch, roll, warp] unconnected-IC-3 %.3g %.3g %.3g %.3g\n", un[0], un[1], un[2], un[3]);
  std::printf("  roll %.3g %.3g %.3g %.3g; pitch %.3g %.3g %.3g %.3g; x %.3g %.3g %.3g %.3g\n", roll[0], roll[1],
              roll[2], roll[3], pitch[0], pitch[1], pitch[2], pitch[3], x[0], x[1], x[2], x[3]);
  CHECK(roll[2] > 1.2 * pitch[2]);   // roll coupling: stiffer in roll than pitch coupling is
  CHECK(pitch[1] > 1.2 * roll[1]);   // pitch coupling: stiffer in pitch
  CHECK(x[1] > 1.2 * roll[1] && x[2] > 1.2 * pitch[2]);  // X: both
  CHECK(x[3] < 0.9 * roll[3] && x[3] < 0.9 * pitch[3]);  // and soft in warp
}

TEST(invalid_netlists_and_parameters_are_named) {
  FullDesign d = full_preset("IC-3");
  d.layout = "diagonal";
  CHECK_THROWS_WITH(build_full_params(d), std::invalid_argument, "layout");
  d = full_preset("IC-3");
  d.vehicle.cg_to_front = 7.0;
  CHECK_THROWS_WITH(build_full_params(d), std::invalid_argument, "cg_to_front");
  // A chamber in two circuits.
  FullVehicleParams p = build_full_params(full_preset("IC-3"));
  p.netlist.circuits[1].nodes.push_back(p.netlist.circuits[0].nodes[1]);
  CHECK_THROWS_WITH(VehicleModel{p}, std::invalid_argument, "in two places");
  std::vector<std::shared_ptr<const Damper>> dampers(4, std::make_shared<FixedOrifice>(3e-4));
  CHECK_THROWS_WITH(paired_netlist("bad", p.struts, {0, -1, -1, -1}, PipeParams{}, dampers), std::invalid_argument,
                    "not another strut");
}

TEST(a_custom_netlist_is_the_named_layout_it_spells_out) {
  // layout "custom" takes FullDesign::circuits as given (a vehicle file's [[circuit]]s);
  // the X layout's circuits spelt out give the X layout's model.
  FullDesign named = full_preset("IC-3");
  named.layout = "x";
  const FullVehicleParams ref = build_full_params(named);
  FullDesign custom = full_preset("IC-3");
  custom.layout = "custom";
  custom.circuits = ref.netlist.circuits;
  const FullVehicleParams own = build_full_params(custom);
  CHECK(own.netlist.name == "custom");
  const VehicleModel a(ref), b(own);
  for (int s = 0; s < 4; ++s) {
    CHECK(a.equilibrium().deflection[s] == b.equilibrium().deflection[s]);
    CHECK(a.equilibrium().p2[s] == b.equilibrium().p2[s]);
  }
  custom.circuits.pop_back();  // RR's chamber II in no circuit: rejected with the reason
  CHECK_THROWS_WITH(VehicleModel{build_full_params(custom)}, std::invalid_argument, "in no circuit");
  named.circuits = ref.netlist.circuits;  // circuits only with layout "custom"
  CHECK_THROWS_WITH(build_full_params(named), std::invalid_argument, "circuits");
}

TEST(self_levelling_restores_ride_height_after_a_rear_payload) {
  // Start at the unloaded equilibrium, then carry 30 % more body mass 1.5 m behind the c.g.
  FullDesign d = full_preset("IC-3");
  d.layout = "roll";
  const VehicleModel unloaded(build_full_params(d));
  FullDesign dl = d;
  const double m0 = dl.vehicle.body_mass, dm = 0.3 * m0, xp = -1.5;
  dl.vehicle.body_mass = m0 + dm;
  const double xc = dm * xp / (m0 + dm);  // the new c.g., forward of the old (< 0: it moves back)
  dl.vehicle.pitch_inertia += m0 * xc * xc + dm * (xp - xc) * (xp - xc);
  dl.vehicle.cg_to_front -= xc;
  dl.vehicle.levelling_time_constant = 2.0;
  const VehicleModel loaded(build_full_params(dl));
  // The unloaded design position in the loaded model's coordinates; stations measure from design height.
  std::vector<double> y0(loaded.state_size(Fidelity::kIncompressible), 0.0);
  for (int i = 0; i < kFullNq; ++i) y0[i] = unloaded.equilibrium().q[i] - loaded.equilibrium().q[i];
  const Result r = simulate(loaded, Excitation{}, check::grid(20.0, 0.05), opts(Method::kBdf, 1e-8), y0);
  // The body still rings after the step (the turbulent orifices barely damp small motions:
  // the amplitude falls as 1/t), so the levelled height is the mean over the last 5 s.
  const Eigen::Index n5 = std::lround(5.0 / 0.05), last = r.t.size() - n5;
  double sag = 0.0, end = 0.0;
  for (int s = 0; s < 4; ++s) {
    const double z_design = loaded.equilibrium().deflection[s];  // r.z is about the loaded equilibrium
    sag = std::max(sag, std::fabs(r.z.col(s).minCoeff() + z_design));
    end = std::max(end, std::fabs(r.z.col(s).tail(n5).mean() + z_design));
  }
  (void)last;
  std::printf("  largest height error %.4f m; mean error over the last 5 s of 20 (tau 2 s) %.2e m\n", sag, end);
  CHECK(sag > 0.01);
  CHECK(end < 1e-3 * sag);
  // Without levelling the rear sags more than the front: the body pitches nose-up.
  CHECK(loaded.equilibrium().q[kPhi] > 0.0);
  CHECK(loaded.equilibrium().deflection[2] < loaded.equilibrium().deflection[0]);
}

TEST_MAIN()
