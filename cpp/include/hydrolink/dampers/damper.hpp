// The damping restriction between a strut's chamber II and its accumulator, as a
// component the hydraulic circuit calls: given the volume flow through it, it returns
// the pressure drop, its slope, and the stage it operates in. Three kinds exist: the fixed
// orifice (fixed_orifice.hpp), the multi-stage valve of Chapter 5 (multistage_damper.hpp) and
// a measured force-velocity table (table_damper.hpp).
#pragma once

#include "hydrolink/core/params.hpp"

namespace hydrolink {

struct DamperState {
  double pressure_drop{0.0};   // Pa, p_23 = p_2 - p_3, same sign as the flow
  double slope{0.0};           // Pa s/m^3, d p_23 / d Q_23
  int stage{1};                // 1, 2, 3 (a fixed orifice is always stage 1)
  double area{0.0};            // m^2, the open orifice area at this flow
};

class Damper {
 public:
  virtual ~Damper() = default;
  // flow: Q_23 [m^3/s], positive from chamber II to the accumulator. Allocation-free.
  virtual DamperState evaluate(double flow, const FluidParams& fluid) const = 0;
  // The compressible model works the other way round, flow from pressure drop, and needs the
  // open area at a drop (signed, > 0 in compression) and d area / d drop. Allocation-free.
  virtual double area_at(double pressure_drop, double* slope) const = 0;
  // A damper whose law is not an orifice area (a measured table) gives the compressible model
  // its flow at a drop directly: sets flow Q_23 [m^3/s], slope d Q_23 / d p_23 and the
  // equivalent turbulent orifice area [m^2] (for output), and returns true; the model then
  // uses it in place of the orifice law with area_at(). Allocation-free.
  virtual bool flow_at(double pressure_drop, const FluidParams& fluid, double& flow, double& slope,
                       double& area) const {
    (void)pressure_drop, (void)fluid, (void)flow, (void)slope, (void)area;
    return false;
  }
  // The stage at a drop (1 for a fixed orifice).
  virtual int stage_at(double pressure_drop) const { (void)pressure_drop; return 1; }
  // Whether the area moves with the drop (a valve that may get opening dynamics).
  virtual bool variable_area() const { return false; }
};

}  // namespace hydrolink
