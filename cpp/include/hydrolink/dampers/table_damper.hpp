// A measured damper: the force-velocity curve of a damper dyno, F(v), as a table.
//
// Conventions (thesis reading notes: z positive in extension): `velocity` is the strut's
// extension rate v = z' [m/s] (> 0 rebound, < 0 compression) and `force` the damping force
// F [N] that resists it (> 0 in rebound, pulling the strut together; < 0 in compression), so
// F rises with v. The curve is the strut's on the dyno as an unconnected strut (Fig 2.2,
// chamber I vented), where all of chamber II's displacement, Q_23 = -A_2 v, passes the valve
// and the valve's drop acts on the head area, F = -p_23 A_2 (erratum 1: f = (p_2 - p_0) A_2).
// That maps the curve to the valve's own law for any circuit:
//   p_23(Q_23) = -G(-Q_23 / A_2) / A_2,   d p_23 / d Q_23 = G'(v) / A_2^2,
// with G(v) = F(v) - F(0): the force a dyno records at rest (a gas force, friction) is taken
// off, because the model's gas spring carries the static force. In an interconnected circuit
// the same valve then sees the flows of both struts (eq 2.43), as the fixed orifice does.
//
// F is the monotone cubic Hermite interpolant of the samples (core/pchip.hpp, Fritsch-
// Carlson): C^1, so the analytic Jacobian is continuous; beyond the table it continues
// linearly with the end secants. The compressible model needs the inverse, the flow at a
// drop (flow_at): the samples' force must therefore be strictly increasing, and the table
// must reach both sides of v = 0.
#pragma once

#include <string>
#include <vector>

#include "hydrolink/core/pchip.hpp"
#include "hydrolink/dampers/damper.hpp"

namespace hydrolink {

struct TableDamperParams {
  std::vector<double> velocity;  // m/s, strut extension rate v, strictly increasing, velocity[0] < 0 < velocity[n-1]
  std::vector<double> force;     // N, damping force F(v) resisting v, strictly increasing, as many as velocity
  // std::invalid_argument naming the field (`where`.velocity[3]), its value and the range.
  void validate(const std::string& where) const;
};

class TableDamper final : public Damper {
 public:
  // head_area: A_2 of the strut the damper sits on [m^2], > 0. Validates p, naming `where`.
  TableDamper(const TableDamperParams& p, double head_area, const std::string& where = "damper");
  DamperState evaluate(double flow, const FluidParams& fluid) const override;
  // Not an orifice: the area law is unused (flow_at gives the flow); 0.
  double area_at(double pressure_drop, double* slope) const override;
  bool flow_at(double pressure_drop, const FluidParams& fluid, double& flow, double& slope,
               double& area) const override;
  // The curve with the offset taken off, G(v) = F(v) - F(0), and its slope; v [m/s].
  double force(double velocity, double* slope = nullptr) const;
  // The strut velocity at which G(v) = g (the inverse; g [N]), and dv/dG.
  double velocity_at(double g, double* slope = nullptr) const;
  double rest_force() const { return f0_; }  // F(0) [N], the offset taken off
  const TableDamperParams& params() const { return p_; }

 private:
  TableDamperParams p_;
  double area_;  // A_2 [m^2]
  Pchip curve_;
  double f0_;
};

}  // namespace hydrolink
