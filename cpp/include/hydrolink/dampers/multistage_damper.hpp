// The passive multi-stage damper of Sec. 5.2 (Figs 5.1-5.6, thesis reading notes): a fixed orifice a_1
// (stage I) in parallel with a pressure-control valve that starts to open when the drop
// |p_23| reaches the crack pressure p_01 and is fully open, total area a_2, at p_02 (stage
// II in between, stage III beyond). Between them the total area grows linearly with |p_23|
// (Fig 5.5). The tuning factor delta scales both preset pressures (eq 5.6); compression
// (flow into the accumulator, Q_23 > 0) and rebound may have their own presets.
//
// For a flow Q the drop solves p a(p)^2 = rho Q^2 / (2 C_d^2) (eq 2.44 with a(p)), whose
// left side is strictly increasing in p: it is solved by safeguarded Newton iteration to
// round-off, closed form in stages I and III. `smoothing` > 0 replaces the kinks of a(p) at
// p_01 and p_02 by a smooth ramp of that width (Pa): the thesis notes its sharp stage
// transitions are an artefact of the analysis (Sec. 5.3, Fig 5.13).
#pragma once

#include <string>

#include "hydrolink/dampers/damper.hpp"

namespace hydrolink {

struct MultiStageParams {
  double stage1_area{2e-4};          // m^2, a_1: the fixed orifice (Sec. 5.2.2)
  double open_area{6.1e-4};          // m^2, a_2: fully open (thesis reading notes: from 0.28 m/s at p_02 in IC-3's roll mode)
  double crack_pressure{150e3};      // Pa, p_01, compression
  double open_pressure{156e3};       // Pa, p_02, compression
  double rebound_crack_pressure{0};  // Pa, p_01 in rebound; 0 = as compression
  double rebound_open_pressure{0};   // Pa, p_02 in rebound; 0 = as compression
  double tuning{1.0};                // -, delta (eq 5.6)
  double smoothing{0.0};             // Pa, width of the smoothed valve opening; 0 = sharp
  void validate(const char* where) const;  // std::invalid_argument naming the field
};

class MultiStageDamper final : public Damper {
 public:
  // Validates p, naming its fields `where`.stage1_area etc. (std::invalid_argument).
  explicit MultiStageDamper(const MultiStageParams& p, const std::string& where = "damper");
  DamperState evaluate(double flow, const FluidParams& fluid) const override;
  double area_at(double pressure_drop, double* slope) const override;
  int stage_at(double pressure_drop) const override;
  bool variable_area() const override { return true; }
  // Total open area [m^2] and its slope at a drop |p| [Pa], for one flow direction.
  double area(double p, bool compression, double* slope = nullptr) const;
  const MultiStageParams& params() const { return p_; }

 private:
  double p01(bool c) const { return c ? c01_ : r01_; }
  double p02(bool c) const { return c ? c02_ : r02_; }
  MultiStageParams p_;
  double c01_, c02_, r01_, r02_;  // presets times the tuning factor
};

}  // namespace hydrolink
