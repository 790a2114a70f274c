// The measured force-velocity damper (table_damper.hpp): a table sampled from the fixed
// orifice's own law is that orifice (pointwise and in a run, both fidelities); the inverse
// used by the compressible model inverts; the analytic Jacobian matches central
// differences at both fidelities; bad tables are rejected naming the field.
#include <cmath>
#include <vector>

#include "check.hpp"
#include "hydrolink/dampers/damper_spec.hpp"
#include "hydrolink/dampers/fixed_orifice.hpp"
#include "hydrolink/dampers/table_damper.hpp"

using namespace hydrolink;

namespace {
const FluidParams kFluid{};

// The dyno curve of a fixed orifice a on a strut of head area A (unconnected, chamber I
// vented): Q_23 = -A v, F = -A p_23 with eq (2.44) p_23 = (rho/2)(Q/(C_d a))^2 sgn(Q), so
// F(v) = rho A^3 / (2 C_d^2 a^2) v |v|; 2n + 1 samples over +-vmax, spaced as a dyno is
// (densest at low speed: v_i = vmax (i/n)^2).
TableDamperParams orifice_table(double head_area, double a, int n = 30, double vmax = 1.5) {
  const double k = kFluid.density * std::pow(head_area, 3) /
                   (2.0 * kFluid.discharge_coefficient * kFluid.discharge_coefficient * a * a);
  TableDamperParams p;
  for (int i = -n; i <= n; ++i) {
    const double v = vmax * i * std::abs(i) / (n * n);
    p.velocity.push_back(v);
    p.force.push_back(k * v * std::fabs(v));
  }
  return p;
}

Design with_table(Design d) {
  for (int s = 0; s < 2; ++s) {
    d.dampers[s].kind = DamperKind::kTable;
    d.dampers[s].table = orifice_table(d.struts[s].head_area, d.struts[s].orifice_area);
  }
  return d;
}

SolverOptions bdf() {
  SolverOptions o;
  o.rtol = 1e-8;
  o.atol = 1e-10;
  o.method = Method::kBdf;
  return o;
}
}  // namespace

TEST(a_table_of_the_orifice_law_is_the_orifice) {
  const double A = 0.02473, a = 3e-4;
  const TableDamper t(orifice_table(A, a), A);
  const FixedOrifice f(a);
  CHECK(t.rest_force() == 0.0);
  double worst = 0.0;
  for (double v = -2.0; v <= 2.0; v += 0.0173) {
    const double q = -A * v;
    const DamperState dt = t.evaluate(q, kFluid), df = f.evaluate(q, kFluid);
    CHECK((dt.pressure_drop > 0) == (q > 0) || q == 0.0);  // the drop has the flow's sign
    if (std::fabs(v) <= 1.5 && std::fabs(v) > 0.1)
      worst = std::max(worst, std::fabs(dt.pressure_drop - df.pressure_drop) / std::fabs(df.pressure_drop));
    // Equivalent area: the orifice itself where the table follows it.
    if (std::fabs(v) > 0.2 && std::fabs(v) < 1.5) CHECK_NEAR(dt.area, a, 0.01 * a);
  }
  // Cubic Hermite of v|v| with 0.05 m/s spacing: the error is a fraction of a percent away
  // from the kink of the second derivative at v = 0.
  std::printf("  worst relative drop error over 0.1 < |v| < 1.5 m/s: %.3g\n", worst);
  CHECK(worst < 2e-3);
  // Beyond the table: linear (equal steps at 1.5, 2, 2.5 m/s), so below the orifice's square law.
  const double p15 = t.evaluate(-A * 1.5, kFluid).pressure_drop, p20 = t.evaluate(-A * 2.0, kFluid).pressure_drop,
               p25 = t.evaluate(-A * 2.5, kFluid).pressure_drop;
  CHECK_NEAR(p25 - p20, p20 - p15, 1e-9 * std::fabs(p15));
  CHECK(p20 > f.evaluate(-A * 2.0, kFluid).pressure_drop);  // drops are negative in rebound
}

TEST(the_slope_is_the_derivative_and_the_inverse_inverts) {
  TableDamperParams p;
  p.velocity = {-1.0, -0.3, -0.05, 0.0, 0.1, 0.4, 1.2};
  p.force = {-9000, -4000, -900, 150, 1800, 5000, 8000};  // an offset of 150 N at rest
  const double A = 0.02;
  const TableDamper t(p, A);
  CHECK_NEAR(t.rest_force(), 150.0, 1e-12);
  CHECK(t.evaluate(0.0, kFluid).pressure_drop == 0.0);
  for (double v = -1.6; v <= 1.6; v += 0.0371) {
    const double q = -A * v, h = 1e-7;
    const DamperState d = t.evaluate(q, kFluid);
    const double fd = (t.evaluate(q + h * A, kFluid).pressure_drop - t.evaluate(q - h * A, kFluid).pressure_drop) / (2 * h * A);
    CHECK_NEAR(d.slope, fd, 1e-5 * std::max(1.0, d.slope));
    CHECK(d.slope > 0.0);
    double flow, slope, area;
    CHECK(t.flow_at(d.pressure_drop, kFluid, flow, slope, area));
    CHECK_NEAR(flow, q, 1e-12 * std::max(1.0, std::fabs(q)) + 1e-15);
    CHECK_NEAR(slope * d.slope, 1.0, 1e-9);
  }
}

TEST(a_run_with_the_orifice_table_reproduces_the_fixed_orifice) {
  for (const char* name : {"unconnected", "IC-3"})
    for (Fidelity f : {Fidelity::kIncompressible, Fidelity::kCompressible}) {
      const VehicleModel mf(build_params(preset(name))), mt(build_params(with_table(preset(name))));
      Excitation ex;
      ex.roads.fill(std::make_shared<HalfSineRoad>(0.05, 0.2, 0.1, PerSide{1.0, -1.0}));
      const std::vector<double> t = check::grid(2.0, 0.002);
      const Result rf = simulate(mf, ex, t, bdf(), {}, OnError::kRaise, f);
      const Result rt = simulate(mt, ex, t, bdf(), {}, OnError::kRaise, f);
      for (int c = 0; c < 4; ++c) {
        const double peak = rf.q.col(c).cwiseAbs().maxCoeff(), diff = (rf.q.col(c) - rt.q.col(c)).cwiseAbs().maxCoeff();
        std::printf("  %s %s q[%d]: peak %.4g, max |table - fixed| %.3g (%.2g %%)\n", name,
                    f == Fidelity::kCompressible ? "compressible" : "incompressible", c, peak, diff, 100 * diff / peak);
        // Measured: <= 0.07 % incompressible; <= 0.24 % compressible, where the fixed orifice
        // is blended to laminar flow near zero drop (orifice_flow.hpp) and the table is not.
        CHECK(diff < (f == Fidelity::kCompressible ? 5e-3 : 1e-3) * peak);
      }
    }
}

TEST(the_analytic_jacobian_matches_central_differences) {
  const VehicleModel m(build_params(with_table(preset("IC-3"))));
  for (Fidelity f : {Fidelity::kIncompressible, Fidelity::kCompressible}) {
    std::vector<double> y = m.rest_state(f);
    const double dq[8] = {0.01, 0.004, -0.003, 0.002, 0.3, -0.2, 0.1, 0.4};
    for (int i = 0; i < 8; ++i) y[i] = dq[i];
    if (f == Fidelity::kCompressible)
      for (size_t i = 8; i < y.size(); ++i) {
        const double s = m.state_scale(f)[i];
        if (s > 1e3) y[i] += 3e4 * std::sin(1.0 + i);  // pressures +-30 kPa: flows through the tables
      }
    check::jacobian_matches_differences(m, f, Excitation{}, 0.0, y);
  }
}

TEST(bad_tables_are_rejected_naming_the_field) {
  const StrutParams strut{};
  auto spec = [](std::vector<double> v, std::vector<double> f) {
    DamperSpec s;
    s.kind = DamperKind::kTable;
    s.table.velocity = std::move(v);
    s.table.force = std::move(f);
    return s;
  };
  CHECK_THROWS_WITH(make_damper(spec({-1, 0.5, 0.2}, {-1, 1, 2}), strut, "left"), std::invalid_argument,
                    "damper[left].velocity[2]: expected > damper[left].velocity[1] = 0.5 (strictly increasing), got 0.2");
  CHECK_THROWS_WITH(make_damper(spec({-1, 0, 1}, {-1, 1, 1}), strut, "FL"), std::invalid_argument,
                    "damper[FL].force[2]: expected > damper[FL].force[1] = 1");
  CHECK_THROWS_WITH(make_damper(spec({0.1, 0.5}, {1, 2}), strut, "left"), std::invalid_argument,
                    "damper[left].velocity[0]: expected < 0");
  CHECK_THROWS_WITH(make_damper(spec({-1, -0.5}, {1, 2}), strut, "right"), std::invalid_argument,
                    "damper[right].velocity[1]: expected > 0");
  CHECK_THROWS_WITH(make_damper(spec({-1, 1}, {1}), strut, "left"), std::invalid_argument,
                    "damper[left].force (number of samples): expected as many as damper[left].velocity (2), got 1");
  CHECK_THROWS_WITH(make_damper(spec({-1}, {1}), strut, "left"), std::invalid_argument,
                    "damper[left].velocity (number of samples): expected >= 2, got 1");
  CHECK_THROWS_WITH(make_damper(spec({-1, NAN, 1}, {1, 2, 3}), strut, "left"), std::invalid_argument,
                    "damper[left].velocity[1]: expected a finite number, got nan");
}

TEST_MAIN()
