// The one vehicle model: a rigid body on N beam axles (1 <= N <= kMaxAxles), each axle with
// a left and a right wheel station (a group of identical struts and a tyre), a hydraulic
// netlist joining any of the stations' chambers, an anti-roll bar per axle, the gravity
// moments and optional self-levelling, at either fidelity (incompressible: eqs 2.1-2.55;
// compressible: the chamber pressures, gas and pipe flows as states).
//
// Generalised coordinates: the body's [bounce, pitch (only when N > 1), roll], then per
// axle [bounce, roll]. N = 1 is the thesis' roll plane, q = [x_s, theta_s, x_u, theta_u]
// (vehicle.hpp builds it from RollPlaneParams); N = 2 q = [z_b, phi, theta, z_f, theta_f,
// z_r, theta_r] (full_vehicle.hpp builds it from FullVehicleParams); N > 2 [z_b, phi,
// theta, z_1, theta_1, ..., z_N, theta_N], front to rear. Positive roll lifts the right
// side, positive pitch the front; a station's deflection is positive in extension (the
// reading notes' conventions):
//   z_i = (z_b + x_i phi + y_i theta) - (z_axle + y_i theta_axle)       eq (2.16) per axle,
// with the station at x_i (its axle ahead of the c.g. > 0) and y_i = -l_l (left) or +l_r
// (right); its tyre acts at y = -l_wl, +l_wr of the axle. Stations are ordered axle by axle,
// left then right (roll plane: left, right; two axles: FL, FR, RL, RR).
//
// Static equilibrium (one convention for every build): a Newton over q from the design
// position (every strut at design height, body and axles level, every tyre touching the
// level road unloaded) balancing the strut forces, the tyres, the weights, the anti-roll
// bars and the gravity moments. The bars are unstressed and the gravity moments vanish at
// the design position, which is where the body is physically level; the tyres' loads at rest
// come out of the solve (with more than one axle the vehicle is statically indeterminate:
// the share of each axle and side follows from the stiffnesses, not from a rule). The thesis'
// roll plane took the lever-rule strut loads (eq 2.6) and let its bar and gravity moment act
// on q about that equilibrium; the two agree exactly when the design is symmetric (every
// thesis preset) or has no bar and no gravity moment.
// The state y = [q - q_eq, qd, then the compressible hydraulics or the levelled volumes] is
// measured from that equilibrium; the right-hand side uses force increments over it
// (the tyres, bars and gravity moments are linear in q), so rest stays rest exactly.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "hydrolink/core/params.hpp"
#include "hydrolink/hydraulics/circuit.hpp"
#include "hydrolink/hydraulics/compressible_network.hpp"
#include "hydrolink/hydraulics/incompressible_network.hpp"
#include "hydrolink/inputs/excitation.hpp"

namespace hydrolink {

constexpr int kMaxStations = 2 * kMaxAxles;
constexpr int kMaxNq = 3 + 2 * kMaxAxles;

// The hydraulic model of a run: the thesis' incompressible one (pressures algebraic in the
// strut motion) or the compressible one (pressures, gas, pipe flows as states).
enum class Fidelity : int { kIncompressible = 0, kCompressible = 1 };

// Fixed-capacity matrices: the right-hand side and the Jacobian never touch the heap.
using QVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxNq, 1>;
using QMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxNq, kMaxNq>;
using StationVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxStations, 1>;
using StationMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxStations, kMaxStations>;
using KinematicMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxStations, kMaxNq>;

struct AxleParams {
  double mass{1808.0};                           // kg, unsprung mass of the axle
  double roll_inertia{1909.95};                  // kg m^2
  PerSide tyre_stiffness{{1787.4e3, 1787.4e3}};  // N/m, per wheel
  PerSide tyre_damping{{4750.0, 4750.0}};        // N s/m, per wheel
  PerSide strut_half_track{{0.7, 0.7}};          // m, strut to the body's centre plane
  PerSide tyre_half_track{{1.03, 1.03}};         // m, tyre to the axle's centre
  int struts_per_station{2};                     // -, identical struts at each wheel station
  double anti_roll_stiffness{0.0};               // N m/rad between body and this axle
};

// What the one model is built from; vehicle.hpp and full_vehicle.hpp fill it from their
// own parameters (and validate those, naming their fields).
struct VehicleModelParams {
  double body_mass{14110.0};           // kg
  double roll_inertia{19300.0};        // kg m^2
  double pitch_inertia{0.0};           // kg m^2 (N > 1 only)
  double roll_centre_height{0.62};     // m, c.g. above the roll axis: T = m h (a_y + g theta), eqs (4.1)-(4.3)
  double pitch_centre_height{0.62};    // m, c.g. above the pitch axis: m h (a_x + g phi) (N > 1 only)
  double gravity{9.81};                // m/s^2
  bool gravity_moments{true};          // the m g h theta (and m g h phi) terms
  // The tyre contact (docs/model.md): with lift-off the total tyre force F = F_static + k (x_t - x)
  // + c (xd_t - xd) is replaced by phi(F): 0 for F <= 0, F for F >= w, F^2 (2w - F) / w^2 between
  // (C1, below F, zero slope at 0), w = tyre_contact_smoothing * F_static of the station.
  bool tyre_lift_off{true};            // false: the thesis' linear tyre that can pull
  double tyre_contact_smoothing{0.01}; // -, w as a share of the static tyre load; 0 = the exact kink
  std::vector<AxleParams> axles;       // 1 to kMaxAxles, front first
  std::vector<double> axle_position;   // m, each axle ahead of the body's c.g. (> 0) or behind
  FluidParams fluid;
  std::vector<StrutParams> struts;     // one per station, axle by axle, left then right
  Netlist netlist;
  CompressibleParams compressible;     // used by Fidelity::kCompressible only
  // Self-levelling: a valve per circuit pumps fluid in (out) while the circuit's strut sits
  // below (above) design height, dV/dt = -A_2 z / tau: the height error decays with tau.
  double levelling_time_constant{0.0};  // s; 0 = no levelling
  // Names of the builder's fields that set the static load and the springs, for the
  // message of an equilibrium that fails; and the stations' names.
  std::string equilibrium_fields;
  std::vector<std::string> station_names;
  // The axles' names, which prefix their fields in messages ("front.tyre_stiffness[left]");
  // empty for the roll plane, whose axle's fields have no prefix.
  std::vector<std::string> axle_names;
};

// The names of the generalised coordinates of a vehicle of num_axles axles (VehicleModel::coordinate_name).
std::vector<std::string> coordinate_names(int num_axles);

// Static equilibrium under the vehicle's own weight (eqs 2.5-2.8, 2.34-2.36, per station).
struct StaticEquilibrium {
  std::vector<double> q;            // (nq) the static position from the design position
  std::vector<double> deflection;   // (nstation) m, from design height (extension > 0)
  std::vector<double> load;         // (nstation) N, one strut unit's force
  std::vector<double> p1, p2, p3;   // (nstation) Pa abs: chamber I, chamber II, the station's accumulator
  std::vector<double> gas_volume;   // (ncircuit) m^3
  std::vector<double> gas_pressure; // (ncircuit) Pa
  std::vector<double> tyre_load;    // (nstation) N per wheel
  int iterations{0};                // Newton iterations taken
};

// Linearisation about static equilibrium: M qdd + C qd + K q = B_x x_t + B_xd xd_t + B_a a_y.
struct Linearization {
  Eigen::MatrixXd mass, damping, stiffness;       // (nq x nq)
  Eigen::MatrixXd road_displacement, road_rate;   // (nq x nstation)
  Eigen::VectorXd lateral;                        // (nq)
};

// One strut unit per station evaluated at given deflections and velocities (static analysis).
struct StrutState {
  std::vector<double> force;                 // N, one strut unit: p2 A2 - p1 A1 - pa (A2 - A1)
  Eigen::MatrixXd dforce_dz, dforce_dzd;     // N/m, N s/m (one unit)
  std::vector<double> p1, p2, p3;            // Pa abs
  std::vector<double> gas_volume;            // m^3, the station's accumulator
  std::vector<double> orifice_flow;          // m^3/s, Q_23 through the station's damper
  std::vector<double> damper_pressure;       // Pa, p_23 across it (same sign as the flow)
  std::vector<double> damper_area;           // m^2, its open area
  std::vector<int> damper_stage;
};

struct RollPlaneParams;    // vehicle.hpp
struct FullVehicleParams;  // full_vehicle.hpp

class VehicleModel {
 public:
  struct Workspace {
    Fidelity fidelity{Fidelity::kIncompressible};
    IncompressibleNetwork::Workspace hyd;
    CompressibleNetwork::Workspace comp;  // sized for the compressible fidelity only
    double z[kMaxStations], zd[kMaxStations];
    // The end stops' force on one strut unit (positive extending it) and its slopes d/dz, d/dzd.
    double stop[kMaxStations], stop_k[kMaxStations], stop_c[kMaxStations];
    // The tyre force increments of the last evaluation, as tyre_forces() gives them (the
    // derived outputs read them rather than evaluate the contact law and the road again).
    double tyre[kMaxStations];
  };

  // Checks the structure (1 to kMaxAxles axles, a strut per station, the netlist's stations) and
  // solves the static equilibrium (std::invalid_argument naming the fields); immutable
  // afterwards. The builders validate their parameters before they call it.
  explicit VehicleModel(VehicleModelParams params);
  // The two builds (defined beside their parameters): validate, convert, construct.
  explicit VehicleModel(const RollPlaneParams& params);
  explicit VehicleModel(const FullVehicleParams& params);

  const VehicleModelParams& params() const { return params_; }
  int num_axles() const { return static_cast<int>(params_.axles.size()); }
  int num_stations() const { return 2 * num_axles(); }
  int num_coordinates() const { return nq_; }        // nq
  int mechanical_states() const { return 2 * nq_; } // q, qd
  // Coordinate indices: body bounce, pitch (-1 without), roll; axle bounce and roll.
  int body_bounce() const { return 0; }
  int body_pitch() const { return num_axles() > 1 ? 1 : -1; }
  int body_roll() const { return num_axles() > 1 ? 2 : 1; }
  int axle_bounce(int axle) const { return (num_axles() > 1 ? 3 : 2) + 2 * axle; }
  int axle_roll(int axle) const { return axle_bounce(axle) + 1; }
  const std::string& station_name(int s) const { return params_.station_names[s]; }
  // x_s, theta_s, x_u, theta_u (one axle), z_b, phi, theta, z_f, theta_f, z_r, theta_r (two)
  // or z_b, phi, theta, z_1, theta_1, ... (more).
  std::string coordinate_name(int i) const;
  // Struts per station (N_u of eq 2.19).
  double struts_at(int station) const { return params_.axles[station / 2].struts_per_station; }

  const IncompressibleNetwork& hydraulics() const { return network_; }
  // The compressible hydraulics, at rest at the same static equilibrium. Throws
  // std::invalid_argument (saying why) if the design is outside the compressible model.
  const CompressibleNetwork& compressible() const;
  const StaticEquilibrium& equilibrium() const { return eq_; }
  // Static single-unit strut forces at equilibrium (what the RHS subtracts).
  const std::vector<double>& static_force() const { return eq_.load; }
  // z = z_eq + J q (eq 2.16); generalised strut forces act through J^T.
  const KinematicMatrix& strut_kinematics() const { return strut_j_; }
  // Tyre contact points' heights = G q.
  const KinematicMatrix& tyre_kinematics() const { return tyre_g_; }

  int levelling_states() const { return params_.levelling_time_constant > 0.0 ? network_.num_circuits() : 0; }
  // Size of the first-order state: 2 nq, plus the hydraulic states when compressible (or
  // the levelled volumes when levelling).
  int state_size(Fidelity fidelity) const;
  // The state at static equilibrium: zeros, then the compressible hydraulics' rest state.
  std::vector<double> rest_state(Fidelity fidelity) const;
  // Typical magnitude of each state (1 for the mechanics), for absolute tolerances.
  std::vector<double> state_scale(Fidelity fidelity) const;
  Workspace make_workspace(Fidelity fidelity = Fidelity::kIncompressible) const;

  // A sentence on how close the state y (a failed run's last good one) is to the edge of the
  // compressible model, or "": the chambers whose fluid column is nearly used up (under 2 %
  // of their volume at rest left) and where each empties. For a solver failure's message.
  std::string range_note(Fidelity fidelity, const std::vector<double>& y) const;

  // Strut state at deflections z from DESIGN height and velocities zd (nstation each, not
  // about equilibrium). Throws std::domain_error if a gas volume is not positive there.
  StrutState strut_state(const std::vector<double>& z, const std::vector<double>& zd) const;

  // Right-hand side dy/dt = f(t, y) of the workspace's fidelity, allocation-free. Returns 0,
  // or 1 (recoverable) at a state outside the model (a gas volume not positive:
  // ws.hyd.collapsed_circuit; compressible: ws.comp.failed_node / failed_circuit).
  int derivatives(const Excitation& ex, Workspace& ws, double t, const double* y, double* ydot) const;
  // Analytic Jacobian df/dy (column-major, state_size square). Same return codes; -1 with
  // self-levelling (no analytic Jacobian: has_jacobian() is false).
  int jacobian(const Excitation& ex, Workspace& ws, double t, const double* y, double* jac) const;
  bool has_jacobian() const { return levelling_states() == 0; }

  // M qdd + C qd + K q = ... about equilibrium, with or without the gravity moments.
  Linearization linearize(bool gravity_moments) const;

  // Tyre force increments over static (positive pushing the axle up) at state y, time t,
  // after the contact law (>= -static load with lift-off, nothing while the spring force
  // F_s = F_0 + k (x_t - x) is not positive); slope (optional): d ft / d F_s, and
  // damping_slope (optional): d ft / d (c (xd_t - xd)), of each station's contact law (1 in
  // full contact, 0 off the ground). contact (optional): each station's contact force
  // before the law's rounding, min(F_s, F): positive exactly while the tyre touches.
  void tyre_forces(const Excitation& ex, double t, const double* y, double* ft, double* slope = nullptr,
                   double* contact = nullptr, double* damping_slope = nullptr) const;

  // The switches of the right-hand side at state y, time t (ws: scratch), the one definition
  // the solvers' event landing (VehicleSystem::switches) and the FMU's event indicators use,
  // kSwitchesPerStation a station: g[2s] the tyre's contact force min(F_s, F) before the
  // contact law's rounding (off the ground where it is <= 0), g[2s + 1] the end stop's: its compression d beyond the
  // travel while free (<= 0), its force F = k d + k3 d^3 + c d' over k once reached (> 0
  // exactly while the stop pushes; it lets go where F falls through 0, before d does when
  // leaving fast). As end_stops() and tyre_forces().
  static constexpr int kSwitchesPerStation = 2;
  void switching_functions(const Excitation& ex, Workspace& ws, double t, const double* y, double* g) const;

 private:
  void solve_equilibrium();
  // Strut deflections (from design height) and velocities of state y into ws.z, ws.zd.
  void strut_motion(const double* y, Workspace& ws) const;
  // The end stops of every station at ws.z, ws.zd into ws.stop, ws.stop_k, ws.stop_c.
  void end_stops(Workspace& ws) const;
  // Generalised forces of the bars and the gravity moments at q (about the design position
  // or equilibrium alike: both are linear in q).
  void bar_and_gravity(const double* q, bool gravity, double* gen) const;
  // d gen / d q and d gen / d qd of the tyres, the bars and the gravity moments:
  // everything but the struts.
  // tyre_slope, damping_slope: the contact law's slopes per station on the tyre's stiffness
  // and damping (nullptr: 1, the tyres in full contact; damping_slope nullptr: tyre_slope).
  void body_jacobian(bool gravity, QMatrix& dq, QMatrix& dqd, const double* tyre_slope = nullptr,
                     const double* damping_slope = nullptr) const;
  // The same at a compile-time number of axles (loops the compiler unrolls): what the
  // right-hand side runs; the functions above dispatch to them.
  template <int NA> int derivatives_n(const Excitation& ex, Workspace& ws, double t, const double* y,
                                      double* ydot) const;
  template <int NA> void strut_motion_n(const double* y, Workspace& ws) const;
  template <int NA> void end_stops_n(Workspace& ws) const;
  template <int NA> void tyre_forces_n(const Excitation& ex, double t, const double* y, double* ft,
                                       double* slope, double* contact = nullptr,
                                       double* damping_slope = nullptr) const;
  // Generalised accelerations from the strut forces (one unit each, absolute, end stops in
  // ws.stop) and the inputs.
  template <int NA> void accelerations_n(const Excitation& ex, double t, const double* y, const double* strut_force,
                                         Workspace& ws, double* qdd) const;
  template <int NA> void bar_and_gravity_n(const double* q, bool gravity, double* gen) const;

  VehicleModelParams params_;
  IncompressibleNetwork network_;
  int nq_{0};
  StaticEquilibrium eq_;
  StationVector static_force_, units_, tyre_k_, tyre_c_;
  StationVector tyre_static_, contact_width_;  // N: static tyre loads at equilibrium, the contact law's w
  KinematicMatrix strut_j_, tyre_g_;
  double j_[kMaxStations][kMaxNq]{}, g_[kMaxStations][kMaxNq]{};  // strut_j_, tyre_g_ row by row, for the RHS
  QVector mass_;
  std::optional<CompressibleNetwork> compressible_;
  std::string compressible_error_;  // why compressible_ is empty
};

}  // namespace hydrolink
