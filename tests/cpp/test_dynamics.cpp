// Physics invariants of the dynamic model: rest stays rest, the linear limit, fluid volume
// conservation, energy never created, mirror symmetry, and convergence with tolerance.
#include <algorithm>
#include <cmath>

#include "check.hpp"
#include "hydrolink/inputs/half_sine.hpp"

using namespace hydrolink;

namespace {
SolverOptions tight(double atol = 1e-12) {
  SolverOptions o;
  o.rtol = 1e-10;
  o.atol = atol;
  return o;
}
double max_abs(const RowMatrix& m) { return m.cwiseAbs().maxCoeff(); }

// Linear response to the same bump by classical RK4 on M qdd + C qd + K q = B u (independent of CVODE).
RowMatrix linear_response(const VehicleModel& m, const Excitation& ex, const std::vector<double>& t, int sub) {
  const Linearization lin = m.linearize(m.params().gravity_moments);
  const Eigen::Matrix4d minv = lin.mass.inverse();
  auto f = [&](double tt, const Eigen::Matrix<double, 8, 1>& y) {
    PerSide x{0, 0}, xd{0, 0};
    ex.roads[0]->evaluate(tt, x, xd);
    const Eigen::Vector2d xv(x[0], x[1]), xdv(xd[0], xd[1]);
    Eigen::Matrix<double, 8, 1> d;
    d.head<4>() = y.tail<4>();
    d.tail<4>() = minv * (lin.road_displacement * xv + lin.road_rate * xdv - lin.damping * y.tail<4>() - lin.stiffness * y.head<4>());
    return d;
  };
  RowMatrix q(t.size(), 4);
  Eigen::Matrix<double, 8, 1> y = Eigen::Matrix<double, 8, 1>::Zero();
  q.row(0) = y.head<4>().transpose();
  for (size_t k = 1; k < t.size(); ++k) {
    const double h = (t[k] - t[k - 1]) / sub;
    for (int s = 0; s < sub; ++s) {
      const double tt = t[k - 1] + s * h;
      const auto k1 = f(tt, y), k2 = f(tt + h / 2, y + h / 2 * k1), k3 = f(tt + h / 2, y + h / 2 * k2), k4 = f(tt + h, y + h * k3);
      y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    q.row(k) = y.head<4>().transpose();
  }
  return q;
}
}  // namespace

TEST(zero_input_stays_at_rest) {
  for (const auto& name : preset_names()) {
    const VehicleModel m = check::model(name);
    const Result r = simulate(m, Excitation{}, check::grid(5.0, 0.01), SolverOptions{});
    CHECK(max_abs(r.q) < 1e-12);
    CHECK(max_abs(r.qd) < 1e-12);
    CHECK(max_abs(r.strut_force) < 1e-9);
  }
}

TEST(small_inputs_match_the_linearised_model) {
  // The orifice force is quadratic in velocity, so the nonlinear response divided by the
  // amplitude approaches the linear one as O(amplitude).
  const auto t = check::grid(2.0, 0.005);
  for (const char* name : {"unconnected", "anti-roll-bar", "IC-2", "IC-3"}) {
    const VehicleModel m = check::model(name);
    double err[2];
    int i = 0;
    for (double eps : {1e-4, 1e-6}) {
      const Excitation ex = check::bump(eps, {1.0, -0.3});
      const Result r = simulate(m, ex, t, tight(1e-6 * eps * 1e-6));
      const RowMatrix lin = linear_response(m, ex, t, 20);
      err[i++] = max_abs(r.q - lin) / max_abs(lin);
    }
    std::printf("  %s: relative departure from linear %.3g (1e-4 m), %.3g (1e-6 m)\n", name, err[0], err[1]);
    CHECK(err[1] < 1e-3);
    CHECK(err[1] < 0.05 * err[0]);
  }
}

TEST(fluid_volume_is_conserved_in_interconnected_circuits) {
  for (const char* name : {"IC-1", "IC-2", "IC-3"}) {
    const VehicleModel m = check::model(name);
    const StrutParams& a = m.params().struts[0];
    const StrutParams& b = m.params().struts[1];
    const auto t = check::grid(1.5, 1e-4);
    const Result r = simulate(m, check::bump(0.05, {1.0, -1.0}), t, tight());
    const double v0l = m.equilibrium().gas_volume[0], v0r = m.equilibrium().gas_volume[1];
    double worst_geom = 0.0, worst_flow = 0.0, int_l = 0.0, int_r = 0.0;
    for (Eigen::Index k = 0; k < r.t.size(); ++k) {
      // Circuit "left" holds chamber II_l (grows A_2 z_l), chamber I_r (shrinks A_1 z_r)
      // and accumulator III_l: their fluid adds up to a constant.
      const double dl = a.head_area * r.z(k, 0) - b.rod_side_area * r.z(k, 1) - (r.gas_volume(k, 0) - v0l);
      const double dr = b.head_area * r.z(k, 1) - a.rod_side_area * r.z(k, 0) - (r.gas_volume(k, 1) - v0r);
      worst_geom = std::max({worst_geom, std::fabs(dl), std::fabs(dr)});
      if (k > 0) {  // the gas volume changes by minus what flowed through the orifice
        const double h = r.t[k] - r.t[k - 1];
        int_l += 0.5 * h * (r.orifice_flow(k, 0) + r.orifice_flow(k - 1, 0));
        int_r += 0.5 * h * (r.orifice_flow(k, 1) + r.orifice_flow(k - 1, 1));
        worst_flow = std::max({worst_flow, std::fabs(r.gas_volume(k, 0) - v0l + int_l), std::fabs(r.gas_volume(k, 1) - v0r + int_r)});
      }
    }
    const double swing = (r.gas_volume.col(0).array() - v0l).abs().maxCoeff();
    std::printf("  %s: gas swing %.3g m^3, bookkeeping %.3g, flow integral %.3g\n", name, swing, worst_geom, worst_flow);
    CHECK(swing > 1e-4);  // the test is not vacuous
    CHECK(worst_geom < 1e-15);
    CHECK(worst_flow < 1e-5 * swing);  // trapezoid rule at dt = 1e-4 s: O(dt^2)
  }
}

TEST(free_decay_never_creates_energy) {
  for (const auto& name : preset_names()) {
    const VehicleModel m = check::model(name);
    const Eigen::Vector4d mass(m.params().body_mass, m.params().roll_inertia,
                               m.params().axles[0].mass, m.params().axles[0].roll_inertia);
    auto ws = m.make_workspace();
    // Potential about equilibrium: U(q) = -int_0^1 Q(s q) . q ds along a straight path,
    // Q the generalised force at rest (gas springs, tyres, bar, gravity roll moment).
    static const double gx[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831, 0.9061798459386640};
    static const double gw[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665, 0.2369268850561891};
    auto potential = [&](const Eigen::Vector4d& q) {
      double u = 0.0;
      for (int seg = 0; seg < 20; ++seg)
        for (int g = 0; g < 5; ++g) {
          const double s = (seg + 0.5 + 0.5 * gx[g]) / 20.0;
          double y[kNy] = {0}, yd[kNy];
          for (int i = 0; i < 4; ++i) y[i] = s * q[i];
          m.derivatives(Excitation{}, ws, 0.0, y, yd);
          double dot = 0.0;
          for (int i = 0; i < 4; ++i) dot += mass[i] * yd[4 + i] * q[i];
          u -= gw[g] * 0.5 / 20.0 * dot;
        }
      return u;
    };
    const std::vector<double> y0 = {0.03, 0.03, 0.005, -0.004, 0.0, 0.0, 0.0, 0.0};
    const Result r = simulate(m, Excitation{}, check::grid(4.0, 0.01), tight(), y0);
    std::vector<double> e(r.t.size());
    for (Eigen::Index k = 0; k < r.t.size(); ++k) {
      const Eigen::Vector4d q = r.q.row(k).transpose(), qd = r.qd.row(k).transpose();
      e[k] = 0.5 * (mass.array() * qd.array().square()).sum() + potential(q);
    }
    double worst_rise = 0.0;
    for (size_t k = 1; k < e.size(); ++k) worst_rise = std::max(worst_rise, e[k] - e[k - 1]);
    std::printf("  %s: E0 = %.6g J, E(4 s) = %.6g J, largest rise %.3g J\n", name.c_str(), e.front(), e.back(), worst_rise);
    CHECK(e.front() > 100.0);
    CHECK(worst_rise < 1e-6 * e.front());
    CHECK(e.back() < 0.05 * e.front());
  }
}

TEST(left_and_right_inputs_give_mirror_responses) {
  const auto t = check::grid(2.0, 0.01);
  for (const auto& name : preset_names()) {
    const VehicleModel m = check::model(name);
    const Result l = simulate(m, check::bump(0.05, {1.0, 0.0}), t, tight());
    const Result r = simulate(m, check::bump(0.05, {0.0, 1.0}), t, tight());
    const double sx = max_abs(l.q.col(0)), sth = max_abs(l.q.col(1));
    CHECK(sth > 1e-4);
    CHECK(max_abs(l.q.col(0) - r.q.col(0)) < 1e-6 * sx);
    CHECK(max_abs(l.q.col(1) + r.q.col(1)) < 1e-6 * sth);
    CHECK(max_abs(l.q.col(2) - r.q.col(2)) < 1e-6 * max_abs(l.q.col(2)));
    CHECK(max_abs(l.q.col(3) + r.q.col(3)) < 1e-6 * max_abs(l.q.col(3)));
    CHECK(max_abs(l.p3.col(0) - r.p3.col(1)) < 1e-6 * max_abs(l.p3));
  }
}

TEST(solution_converges_as_tolerances_tighten) {
  const VehicleModel m = check::model("IC-3");
  const auto t = check::grid(2.0, 0.01);
  const Excitation ex = check::bump(0.05, {1.0, -1.0});
  SolverOptions ref = tight(1e-14);
  ref.rtol = 1e-12;
  const Result r0 = simulate(m, ex, t, ref);
  double prev = 1e300;
  for (double rtol : {1e-4, 1e-6, 1e-8}) {
    for (Method method : {Method::kBdf, Method::kAdams}) {
      SolverOptions o;
      o.rtol = rtol;
      o.atol = rtol * 1e-2;
      o.method = method;
      const Result r = simulate(m, ex, t, o);
      const double err = max_abs(r.q.col(1) - r0.q.col(1)) / max_abs(r0.q.col(1));
      std::printf("  rtol %.0e %s: roll error %.3g, %ld steps\n", rtol, method == Method::kBdf ? "BDF  " : "Adams", err, r.stats.steps);
      CHECK(err < 200 * rtol);
      if (method == Method::kBdf) {
        CHECK(err < prev);
        prev = err;
      }
    }
  }
}

TEST(finite_difference_jacobian_gives_the_same_answer) {
  const VehicleModel m = check::model("IC-1");
  const auto t = check::grid(1.0, 0.01);
  const Excitation ex = check::bump(0.05, {1.0, -1.0});
  SolverOptions a = tight(), b = tight();
  a.method = b.method = Method::kBdf;  // the Jacobian kind is BDF's (Adams iterates without one)
  b.jacobian = JacobianKind::kFiniteDifference;
  const Result ra = simulate(m, ex, t, a), rb = simulate(m, ex, t, b);
  CHECK(max_abs(ra.q - rb.q) < 1e-7 * max_abs(ra.q));
  CHECK(ra.stats.jac_evals > 0);
}

TEST_MAIN()
