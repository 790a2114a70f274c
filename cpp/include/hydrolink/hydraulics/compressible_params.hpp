// Parameters of the compressible hydraulic model (the second fidelity level, beyond the
// thesis: its Sec. 6.4 asks for fluid compressibility, pipe losses and unsteady pipe flow).
// Plain data with SI units; every default is documented in docs/model.md. The thesis'
// incompressible model ignores all of them.
#pragma once

#include <vector>

namespace hydrolink {

enum class GasModel : int {
  kPolytropic = 0,  // p v^n = const with FluidParams::polytropic_index (eq 2.35)
  kThermal = 1,     // ideal gas with an energy equation and a heat-transfer time constant
};

struct CompressibleParams {
  // Fluid and walls.
  double bulk_modulus{1.5e9};          // Pa, of the oil (mineral oil 1.4-1.8 GPa)
  double wall_bulk_modulus{0.0};       // Pa, hose/wall compliance in series with the oil; 0 = rigid walls
  double air_fraction{0.0};            // -, undissolved air by volume at atmospheric pressure; 0 = none
  double air_polytropic_index{1.0};    // -, of the entrained air bubbles (1 = isothermal)
  double vapour_pressure{2.0e3};       // Pa abs: below it the fluid cavitates (flagged; its bulk modulus vanishes)
  // Chamber volumes at design height: V_II = A_2 head_column + head_dead_volume,
  // V_I = A_1 rod_column + rod_dead_volume (chamber II grows, chamber I shrinks with z).
  double head_column{0.15};            // m, fluid column over the piston in chamber II
  double rod_column{0.15};             // m, fluid column in the annulus, chamber I
  double head_dead_volume{2.0e-4};     // m^3, chamber II's ports and passages
  double rod_dead_volume{1.0e-4};      // m^3, chamber I's
  // Orifices: Q = C_d a sqrt(2/rho) dp / (dp^2 + dp_t^2)^(1/4), laminar below about dp_t
  // (orifice_flow.hpp). dp_t > 0 keeps the flow's slope finite at dp = 0.
  double orifice_transition_pressure{0.0};    // Pa, dp_t; 0 = derived from each orifice's own laminar
                                              // flow (Merritt: pi C_d^2 mu^2 / (8 rho delta^4 a)), > 0 fixed
  double orifice_laminar_coefficient{0.2};    // -, delta of Merritt's laminar law C_d = delta sqrt(Re), > 0
  double valve_time_constant{0.0};     // s, first-order lag of a pressure-control valve's area; 0 = none
  // Pipes: inertance rho L / A, friction laminar below laminar_reynolds, Blasius above
  // turbulent_reynolds, blended between; entry/exit losses K rho v|v| / 2.
  int pipe_segments{1};                // -, lumped segments per pipe (N - 1 inner compliant nodes)
  double inertance_factor{1.0};        // -, scales the pipe inertance (1 = physical; -> 0 for verification)
  bool turbulent_friction{true};       // false: laminar friction at every Reynolds number (the thesis' eq 2.38)
  double laminar_reynolds{2000.0};     // -, upper end of laminar flow
  double turbulent_reynolds{4000.0};   // -, lower end of turbulent flow
  double entry_loss{0.5};              // -, K of the pipe's entry
  double exit_loss{1.0};               // -, K of the pipe's exit
  // Accumulator gas: one model for every accumulator, or one per accumulator in netlist
  // circuit order (the roll-plane netlists: circuit 0 the left strut's, 1 the right's).
  std::vector<GasModel> gas_model{GasModel::kPolytropic};
  double heat_capacity_ratio{1.4};     // -, gamma of the gas (nitrogen)
  double thermal_time_constant{2.0};   // s, tau of the heat exchange with the wall (Pourmovahed & Otis 1990)
  double gas_temperature{293.15};      // K, wall (ambient) temperature = the gas temperature at rest
};

// Throws std::invalid_argument naming the field, its value and the allowed range.
void validate(const CompressibleParams& c);

}  // namespace hydrolink
