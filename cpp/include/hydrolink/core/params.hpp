// Plain parameter structs of the roll-plane model. SI units throughout; every field has
// the thesis' default (Tables 3.1, 3.2) and a unit comment. Immutable once a model is
// built: the model copies them and validates them in its constructor.
#pragma once

#include <array>
#include <string>

namespace hydrolink {

enum Side : int { kLeft = 0, kRight = 1 };
inline const char* side_name(int s) { return s == kLeft ? "left" : "right"; }

// A value given per side of the roll plane: [0] left, [1] right.
using PerSide = std::array<double, 2>;

// The most axles a vehicle may have (the right-hand side is compiled for each count up to it).
constexpr int kMaxAxles = 4;

// Rigid bodies and tyres of the 4-DOF roll-plane vehicle (eqs 2.1-2.4, Table 3.1).
struct VehicleParams {
  double sprung_mass{14110.0};          // kg, m_s
  double unsprung_mass{3616.0};         // kg, m_u
  double sprung_inertia{19300.0};       // kg m^2, I_s (roll)
  double unsprung_inertia{3819.9};      // kg m^2, I_u (roll)
  PerSide tyre_stiffness{{3574.8e3, 3574.8e3}};  // N/m, k_tl, k_tr
  PerSide tyre_damping{{9500.0, 9500.0}};        // N s/m, c_tl, c_tr
  PerSide strut_half_track{{0.7, 0.7}};          // m, l_l, l_r (strut to sprung c.g.)
  PerSide tyre_half_track{{1.03, 1.03}};         // m, l_wl, l_wr (tyre to axle c.g.)
  double roll_centre_height{0.62};      // m, h_2 (sprung c.g. above its roll centre)
  int struts_per_side{4};               // -, N_u
  double gravity{9.81};                 // m/s^2 (9.81 reproduces Table 3.3's 14110 kg)
  double anti_roll_stiffness{0.0};      // N m/rad, k_g (eq 2.24); 0 = no bar
  bool gravity_roll_moment{true};       // include T'' = m_s g h_2 theta_s (eq 4.3)
  // The tyre can only push (total force = static load + increment >= 0; off the ground it
  // carries nothing, damping included). false = the thesis' linear tyre, which can pull.
  bool tyre_lift_off{true};
  // -, the width of the contact law's rounding as a share of the static tyre load: below
  // that total force the law bends smoothly (C1) to zero (docs/model.md); 0 = the exact kink.
  double tyre_contact_smoothing{0.01};
};

// Hydraulic fluid and gas (Table 3.1).
struct FluidParams {
  double density{797.0};                // kg/m^3, rho
  double viscosity{0.6};                // N s/m^2 (Pa s), mu
  double discharge_coefficient{0.7};    // -, C_d
  double polytropic_index{1.38};        // -, n
  double atmospheric_pressure{101300.0};  // Pa, p_a (absolute)
};

// One hydro-pneumatic strut with its accumulator (Table 3.2). gas_volume and
// static_pressure are the gas state at design ride height; together they fix the gas
// charge p_c v_c^n = p_0 v_0^n (eqs 2.8, 2.35).
struct StrutParams {
  double head_area{0.0289};             // m^2, A_2 (chamber II, piston head side)
  double rod_side_area{0.0};            // m^2, A_1 (chamber I, annulus); 0 = single-acting
  double gas_volume{0.00672};           // m^3, v_0 at design height
  double static_pressure{7.0e5};        // Pa absolute, p_0 at design height
  double orifice_area{3.0e-4};          // m^2, a (fixed orifice between II and III)
  // End stops (docs/model.md): travel from the STATIC position to the bump stop (compression)
  // and to the rebound stop (extension); beyond it an elastomer pushes back with
  // F = k d + k3 d^3 + c d' (d the stop's compression, never pulling). Why these defaults: a
  // bus strut of this size strokes about 0.07..0.1 m each way from ride height; the thesis'
  // studies stay clear of both (their largest: 0.047 m compression, 0.077 m extension in the
  // unconnected bus's lane change, 0.085 m at the identification's largest amplitude), so
  // their numbers do not move. An elastomer bump stop is a few 1e5 N/m at first touch and
  // stiffens steeply, here to about 5 static strut loads (17 kN a strut) at 0.04 m
  // compression; its damping a few kN s/m. +inf travel: no stop.
  double bump_travel{0.07};             // m, > 0
  double rebound_travel{0.10};          // m, > 0
  double stop_stiffness{3.0e5};         // N/m, k, >= 0
  double stop_cubic_stiffness{1.2e9};   // N/m^3, k3, >= 0
  double stop_damping{3.0e3};           // N s/m, c, >= 0
};

// A laminar interconnecting pipe (eq 2.38).
struct PipeParams {
  double length{1.5};                   // m, L
  double diameter{0.03};                // m, D
};

// Throws std::invalid_argument naming the field, its value and the allowed range.
void validate(const VehicleParams& v);
void validate(const FluidParams& f);
// A strut's fields named field[name] ("head_area[left]", "static_pressure[FL]"); its gas
// must be charged above the atmosphere (static_pressure > fluid.atmospheric_pressure).
void validate(const StrutParams& s, const std::string& name, const FluidParams& fluid);
void validate(const PipeParams& p);

namespace detail {
// "name[side] = value: expected > 0" style message, shared by every validate().
[[noreturn]] void throw_invalid(const std::string& field, double value, const std::string& range);
void require_positive(const std::string& field, double value);
void require_nonnegative(const std::string& field, double value);
void require_finite(const std::string& field, double value);
// strut_half_track < tyre_half_track: the strut stands on the axle inboard of its wheel.
void require_inboard(const std::string& strut_field, double strut_half_track, const std::string& tyre_field,
                     double tyre_half_track);
void require_tyre_contact_smoothing(double value);  // in [0, 1]
}  // namespace detail

}  // namespace hydrolink
