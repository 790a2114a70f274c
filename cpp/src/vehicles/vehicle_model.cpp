#include "hydrolink/vehicles/vehicle_model.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <type_traits>

namespace hydrolink {

namespace {
// The static-equilibrium Newton (one for every build). Converged when the largest
// generalised-force residual is below kNewtonTolerance times the vehicle's weight;
// accepted if below kNewtonAcceptance times it once the steps stop reducing it (round-off).
// 1e-14: near round-off, so that the share of the body's weight (a part of the whole,
// which the axles' weights on their tyres make larger) still balances to 1e-12 of it.
constexpr double kNewtonTolerance = 1e-14;
constexpr double kNewtonAcceptance = 1e-9;
constexpr int kNewtonIterations = 100;
constexpr int kStepHalvings = 60;
// m; a station further than this from design height at rest means the "design" no longer
// describes the vehicle: its gas springs do not match the load.
constexpr double kMaxStaticDeflection = 0.5;
// -; the gas volume at rest over its design value must lie in [f, 1/f]: a charge that the
// static load compresses to a quarter of its volume (the gas pressure 1/f^n = 6.8 times
// static_pressure at n = 1.38), or lets expand four times, was not made for this load; the
// usual cause is a wrong unit or a static_pressure meant as gauge or in bar.
constexpr double kMinStaticGasFraction = 0.25;

// The coordinate layout at a compile-time number of axles (VehicleModel's index functions).
template <int NA>
struct Layout {
  static constexpr int nb = NA > 1 ? 3 : 2;  // body coordinates, first; then each axle's bounce and roll
  static constexpr int nq = nb + 2 * NA, ns = 2 * NA;
  static constexpr int pitch = NA > 1 ? 1 : -1, roll = NA > 1 ? 2 : 1;
  static constexpr int axle_roll(int a) { return nb + 2 * a + 1; }
  // The coordinates a station's strut (eq 2.16) and tyre (eqs 2.3, 2.4) can move with: every
  // body coordinate and its own axle's, the tyre its axle's only; the kinematic matrices are
  // zero elsewhere by construction, so the RHS's sums skip those columns. Sums that start at
  // +0.0 and skip terms that are +-0 give the same doubles (a partial sum is never -0).
  static constexpr bool moves_strut(int s, int j) { return j < nb || (j - nb) / 2 == s / 2; }
  static constexpr bool moves_tyre(int s, int j) { return j >= nb && (j - nb) / 2 == s / 2; }
};

// f(std::integral_constant<int, NA>) at the vehicle's number of axles: the one place the
// run-time count picks the compiled layout.
template <class F>
decltype(auto) with_axles(int na, F&& f) {
  static_assert(kMaxAxles == 4, "with_axles lists every count up to kMaxAxles");
  switch (na) {
    case 1: return f(std::integral_constant<int, 1>{});
    case 2: return f(std::integral_constant<int, 2>{});
    case 3: return f(std::integral_constant<int, 3>{});
    default: return f(std::integral_constant<int, 4>{});
  }
}

std::vector<StrutGeometry> geometry(const VehicleModelParams& p) {
  std::vector<StrutGeometry> g;
  for (size_t i = 0; i < p.struts.size(); ++i)
    g.push_back({p.struts[i].head_area, p.struts[i].rod_side_area,
                 i < p.station_names.size() ? p.station_names[i] : std::string()});
  return g;
}

// The structure the builders cannot get wrong by a value: checked before the network is built.
const VehicleModelParams& checked(const VehicleModelParams& p) {
  const size_t n = p.axles.size();
  if (n < 1 || n > kMaxAxles) detail::throw_invalid("axles", static_cast<double>(n), "1 to " + std::to_string(kMaxAxles) + " axles");
  if (p.axle_position.size() != n)
    detail::throw_invalid("axle_position", static_cast<double>(p.axle_position.size()), "one per axle");
  if (p.struts.size() != 2 * n)
    detail::throw_invalid("struts", static_cast<double>(p.struts.size()), "one per station (2 per axle)");
  if (p.station_names.size() != 2 * n)
    detail::throw_invalid("station_names", static_cast<double>(p.station_names.size()), "one per station");
  return p;
}
}  // namespace

VehicleModel::VehicleModel(VehicleModelParams params)
    : params_(std::move(params)), network_(checked(params_).netlist, geometry(params_), params_.fluid) {
  const int na = num_axles(), ns = num_stations();
  if (network_.num_struts() != ns)
    throw std::invalid_argument("netlist: " + std::to_string(network_.num_struts()) + " struts for a vehicle of " +
                                std::to_string(ns) + " wheel stations");
  nq_ = (na > 1 ? 3 : 2) + 2 * na;
  strut_j_.setZero(ns, nq_);
  tyre_g_.setZero(ns, nq_);
  units_.resize(ns);
  tyre_k_.resize(ns);
  tyre_c_.resize(ns);
  mass_.resize(nq_);
  mass_[body_bounce()] = params_.body_mass;
  if (body_pitch() >= 0) mass_[body_pitch()] = params_.pitch_inertia;
  mass_[body_roll()] = params_.roll_inertia;
  for (int i = 0; i < ns; ++i) {
    const int a = i / 2, side = i % 2;
    const AxleParams& ax = params_.axles[a];
    const double x = params_.axle_position[a];
    const double y = side == kLeft ? -ax.strut_half_track[kLeft] : ax.strut_half_track[kRight];
    const double yw = side == kLeft ? -ax.tyre_half_track[kLeft] : ax.tyre_half_track[kRight];
    // eq (2.16) per axle: z = (z_b + x phi + y theta) - (z_axle + y theta_axle)
    strut_j_(i, body_bounce()) = 1.0;
    if (body_pitch() >= 0) strut_j_(i, body_pitch()) = x;
    strut_j_(i, body_roll()) = y;
    strut_j_(i, axle_bounce(a)) = -1.0;
    strut_j_(i, axle_roll(a)) = -y;
    // Tyre contact heights: z_axle + y_w theta_axle (eqs 2.3, 2.4)
    tyre_g_(i, axle_bounce(a)) = 1.0;
    tyre_g_(i, axle_roll(a)) = yw;
    units_[i] = ax.struts_per_station;
    tyre_k_[i] = ax.tyre_stiffness[side];
    tyre_c_[i] = ax.tyre_damping[side];
    mass_[axle_bounce(a)] = ax.mass;
    mass_[axle_roll(a)] = ax.roll_inertia;
  }
  const auto moves = [&](int i, int j, bool strut) {  // Layout::moves_strut / moves_tyre at run time
    return with_axles(na, [&](auto n) {
      using L = Layout<decltype(n)::value>;
      return strut ? L::moves_strut(i, j) : L::moves_tyre(i, j);
    });
  };
  for (int i = 0; i < ns; ++i)
    for (int j = 0; j < nq_; ++j) {
      j_[i][j] = strut_j_(i, j);
      g_[i][j] = tyre_g_(i, j);
      // The right-hand side's sums skip these columns: they must stay zero.
      if ((!moves(i, j, true) && j_[i][j] != 0.0) || (!moves(i, j, false) && g_[i][j] != 0.0))
        throw std::logic_error("VehicleModel: the kinematics couple station " + std::to_string(i) +
                               " to coordinate " + std::to_string(j) + ", which the right-hand side skips");
    }
  solve_equilibrium();
  HydraulicRest rest;
  rest.strut_deflection = eq_.deflection;
  rest.gas_volume = eq_.gas_volume;
  rest.gas_pressure = eq_.gas_pressure;
  // A design the thesis model can run may still be outside the compressible one (a static
  // deflection that empties a chamber): that is an error of a compressible run, not of the
  // design. Invalid compressible parameters are the design's error at once.
  validate(params_.compressible);
  try {
    compressible_.emplace(network_, geometry(params_), params_.fluid, params_.compressible, rest);
  } catch (const std::invalid_argument& e) {
    compressible_error_ = e.what();
  }
}

const CompressibleNetwork& VehicleModel::compressible() const {
  if (!compressible_)
    throw std::invalid_argument("fidelity 'compressible' is not available for this design: " + compressible_error_);
  return *compressible_;
}

std::string VehicleModel::range_note(Fidelity fidelity, const std::vector<double>& y) const {
  if (fidelity != Fidelity::kCompressible || !compressible_ || y.size() < static_cast<size_t>(nq_)) return "";
  const CompressibleNetwork& net = *compressible_;
  const CompressibleParams& cp = net.params();
  std::ostringstream os;
  os.precision(4);
  for (int s = 0; s < num_stations(); ++s) {
    double z = eq_.deflection[s];  // from design height: z = z_eq + J q (eq 2.16)
    for (int i = 0; i < nq_; ++i) z += strut_j_(s, i) * y[i];
    for (ChamberKind kind : {ChamberKind::kHead, ChamberKind::kRod}) {
      const double v = net.chamber_volume(s, kind, z), rest = net.chamber_volume(s, kind, eq_.deflection[s]);
      if (!(rest > 0.0) || !(v < 0.02 * rest)) continue;  // NaN: a vented chamber
      const bool head = kind == ChamberKind::kHead;
      if (os.tellp() > 0) os << "; ";
      os << "chamber " << (head ? "II" : "I") << " of " << station_name(s) << " holds " << v << " m^3, "
         << 100.0 * v / rest << " % of its volume at rest: the strut is " << z << " m from design height (" << eq_.deflection[s]
         << " m at rest) and the chamber is empty at " << net.empty_deflection(s, kind) << " m (compressible."
         << (head ? "head_column = " : "rod_column = ") << (head ? cp.head_column : cp.rod_column) << " m, "
         << (head ? "head_dead_volume = " : "rod_dead_volume = ") << (head ? cp.head_dead_volume : cp.rod_dead_volume)
         << " m^3)";
    }
  }
  if (os.tellp() == 0) return "";
  return "; at the last good state the compressible model is at its edge: " + os.str() +
         ": the piston has reached the chamber's end (where the end stop is further, or does not hold the strut); "
         "lengthen the fluid column or the dead volume, stiffen the stop, or check the static deflection (a gas "
         "charge that carries the load only far from design height)";
}

std::vector<std::string> coordinate_names(int num_axles) {
  if (num_axles == 1) return {"x_s", "theta_s", "x_u", "theta_u"};
  if (num_axles == 2) return {"z_b", "phi", "theta", "z_f", "theta_f", "z_r", "theta_r"};
  std::vector<std::string> names{"z_b", "phi", "theta"};
  for (int a = 1; a <= num_axles; ++a) {  // z_1, theta_1, z_2, ... front to rear
    names.push_back("z_" + std::to_string(a));
    names.push_back("theta_" + std::to_string(a));
  }
  return names;
}

std::string VehicleModel::coordinate_name(int i) const { return coordinate_names(num_axles())[i]; }

int VehicleModel::state_size(Fidelity f) const {
  return mechanical_states() + (f == Fidelity::kCompressible ? compressible().num_states() : levelling_states());
}

std::vector<double> VehicleModel::rest_state(Fidelity f) const {
  std::vector<double> y(state_size(f), 0.0);
  if (f == Fidelity::kCompressible)
    for (int i = 0; i < compressible_->num_states(); ++i) y[mechanical_states() + i] = compressible_->rest_state()[i];
  return y;
}

std::vector<double> VehicleModel::state_scale(Fidelity f) const {
  std::vector<double> s(state_size(f), 1.0);
  const int nm = mechanical_states();
  if (f == Fidelity::kCompressible)
    for (int i = 0; i < compressible_->num_states(); ++i) s[nm + i] = compressible_->state_scale()[i];
  else
    for (int i = 0; i < levelling_states(); ++i) s[nm + i] = 1e-2;  // m^3 per m of piston travel
  return s;
}

VehicleModel::Workspace VehicleModel::make_workspace(Fidelity f) const {
  Workspace ws;
  ws.fidelity = f;
  ws.hyd = network_.make_workspace();
  if (f == Fidelity::kCompressible) {
    if (levelling_states() > 0)
      throw std::invalid_argument("fidelity 'compressible': self-levelling (levelling_time_constant > 0) is modelled "
                                  "for the incompressible fidelity only");
    ws.comp = compressible().make_workspace();
  }
  return ws;
}

void VehicleModel::bar_and_gravity(const double* q, bool gravity, double* gen) const {
  with_axles(num_axles(), [&](auto n) { bar_and_gravity_n<decltype(n)::value>(q, gravity, gen); });
}

template <int NA>
void VehicleModel::bar_and_gravity_n(const double* q, bool gravity, double* gen) const {
  using L = Layout<NA>;
  const VehicleModelParams& p = params_;
  const double g = gravity && p.gravity_moments ? p.gravity : 0.0;
  gen[L::roll] += p.body_mass * p.roll_centre_height * g * q[L::roll];  // eq (4.3)
  if constexpr (L::pitch >= 0) gen[L::pitch] += p.body_mass * p.pitch_centre_height * g * q[L::pitch];
  for (int a = 0; a < NA; ++a) {  // eqs (2.23), (2.27), (2.29) per axle
    const double bar = p.axles[a].anti_roll_stiffness * (q[L::roll] - q[L::axle_roll(a)]);
    gen[L::roll] -= bar;
    gen[L::axle_roll(a)] += bar;
  }
}

void VehicleModel::body_jacobian(bool gravity, QMatrix& dq, QMatrix& dqd, const double* tyre_slope,
                                 const double* damping_slope) const {
  StationVector k = tyre_k_, c = tyre_c_;
  if (tyre_slope)  // the contact law: d ft / d y = (d ft / d spring) k dx / dy + (d ft / d damper) c dxd / dy
    for (int s = 0; s < num_stations(); ++s) {
      k[s] *= tyre_slope[s];
      c[s] *= damping_slope ? damping_slope[s] : tyre_slope[s];
    }
  dq.noalias() = -(tyre_g_.transpose() * k.asDiagonal() * tyre_g_);
  dqd.noalias() = -(tyre_g_.transpose() * c.asDiagonal() * tyre_g_);
  // The bars and gravity moments are linear in q: their columns are their values at unit q.
  double e[kMaxNq], col[kMaxNq];
  for (int j = 0; j < nq_; ++j) {
    for (int i = 0; i < nq_; ++i) e[i] = col[i] = 0.0;
    e[j] = 1.0;
    bar_and_gravity(e, gravity, col);
    for (int i = 0; i < nq_; ++i) dq(i, j) += col[i];
  }
}

void VehicleModel::solve_equilibrium() {
  // Newton on the generalised forces R(q) = 0 from the design position (q = 0: every
  // strut at design height, the tyres touching the road unloaded), halving steps that would
  // collapse a gas volume or not reduce the residual.
  const VehicleModelParams& p = params_;
  const int ns = num_stations(), na = num_axles();
  const std::string& fields = p.equilibrium_fields;
  auto fail = [&](const std::string& what) { throw std::invalid_argument("static equilibrium: " + what + fields); };
  // The tyres' reference (docs/model.md): at the design position every tyre touches the
  // level road unloaded, F_0 = 0; the solve sinks them by their loads over their stiffness,
  // so how the weight shares over any number of axles and sides follows from the stiffnesses
  // (statically indeterminate beyond one axle) rather than from a rule.
  QVector weight = QVector::Zero(nq_);
  weight[body_bounce()] = -p.body_mass * p.gravity;
  double total_weight = p.body_mass * p.gravity;
  for (int a = 0; a < na; ++a) {
    weight[axle_bounce(a)] = -p.axles[a].mass * p.gravity;
    total_weight += p.axles[a].mass * p.gravity;
  }
  if (!std::isfinite(total_weight)) {
    std::ostringstream os;
    os << "the weight " << total_weight << " N is out of floating-point range";
    fail(os.str());
  }
  auto ws = network_.make_workspace();
  const double zd[kMaxStations] = {};
  QMatrix kbody(nq_, nq_), cbody(nq_, nq_);
  body_jacobian(true, kbody, cbody);
  StationVector z(ns);
  auto residual = [&](const QVector& x, QVector& r, QMatrix* jac) {
    z.noalias() = strut_j_ * x;
    if (!network_.evaluate(z.data(), zd, ws, jac != nullptr)) return false;
    const StationVector f = units_.cwiseProduct(ws.force);
    const StationVector ft = -tyre_k_.cwiseProduct(tyre_g_ * x);
    r.noalias() = strut_j_.transpose() * f + tyre_g_.transpose() * ft;
    r += weight;
    bar_and_gravity(x.data(), true, r.data());
    if (jac) {
      const StationMatrix k = ws.dforce_dz;
      jac->noalias() = strut_j_.transpose() * units_.asDiagonal() * k * strut_j_;
      *jac += kbody;
    }
    return r.allFinite();
  };
  QVector q = QVector::Zero(nq_), r(nq_), rt(nq_), trial(nq_), step(nq_);
  QMatrix jac(nq_, nq_);
  if (!residual(q, r, &jac)) fail("the forces at the design position are not finite");
  const Eigen::VectorXd design_gas = ws.gas_volume;  // at q = 0: the design gas volumes
  const double tol = kNewtonTolerance * total_weight;
  int it = 0;
  for (; it < kNewtonIterations && r.cwiseAbs().maxCoeff() > tol; ++it) {
    if (!jac.allFinite()) fail("the suspension's stiffness is not finite");
    step = -jac.fullPivLu().solve(r);
    double lambda = 1.0;
    bool moved = false;
    for (int h = 0; h < kStepHalvings; ++h, lambda *= 0.5) {
      trial = q + lambda * step;
      if (residual(trial, rt, nullptr) && rt.cwiseAbs().maxCoeff() < r.cwiseAbs().maxCoeff() * (1.0 - 1e-4 * lambda)) {
        q = trial;
        moved = true;
        break;
      }
    }
    if (!moved) break;
    residual(q, r, &jac);
  }
  if (!(r.cwiseAbs().maxCoeff() <= kNewtonAcceptance * total_weight) || !q.allFinite()) {
    std::ostringstream os;
    os << "no position carries the vehicle (residual " << r.cwiseAbs().maxCoeff() << " N after " << it
       << " Newton steps)";
    fail(os.str());
  }
  // A tyre the static load compresses by more than any tyre deflects (the road is at 0 and
  // the tyre touches it unloaded at the design position): its stiffness is the likely error.
  const StationVector contact = tyre_g_ * q;
  for (int i = 0; i < ns; ++i)
    if (-contact[i] > kMaxStaticDeflection) {
      const int a = i / 2, side = i % 2;
      const std::string axle = a < static_cast<int>(p.axle_names.size()) ? p.axle_names[a] + "." : "";
      std::ostringstream os;
      os.precision(6);
      os << axle << "tyre_stiffness[" << side_name(side) << "] = " << p.axles[a].tyre_stiffness[side]
         << " N/m: the static load of " << -contact[i] * p.axles[a].tyre_stiffness[side] << " N compresses the "
         << station_name(i) << " tyre by " << -contact[i] << " m (expected within " << kMaxStaticDeflection
         << " m: a tyre deflects a few centimetres under its load; is the unit N/m? Or the load's?)" << fields;
      throw std::invalid_argument(os.str());
    }
  z.noalias() = strut_j_ * q;
  for (int i = 0; i < ns; ++i)
    if (std::fabs(z[i]) > kMaxStaticDeflection) {
      std::ostringstream os;
      os << "station " << station_name(i) << " sits " << z[i] << " m from design height (expected within +-"
         << kMaxStaticDeflection << " m): the gas springs do not match the load";
      fail(os.str());
    }
  network_.evaluate(z.data(), zd, ws, false);
  for (int i = 0; i < ns; ++i) {
    const int c = network_.strut_circuit(i);
    const double fraction = ws.gas_volume[c] / design_gas[c];
    if (!(fraction >= kMinStaticGasFraction && fraction <= 1.0 / kMinStaticGasFraction)) {
      const std::string at = "[" + station_name(i) + "]";
      std::ostringstream os;
      os.precision(6);
      os << "static_pressure" << at << " = " << p.struts[i].static_pressure << " Pa with gas_volume" << at << " = "
         << p.struts[i].gas_volume << " m^3: at rest the load " << (fraction < 1.0 ? "compresses" : "expands")
         << " the accumulator gas of station " << station_name(i) << " to " << 100.0 * fraction
         << " % of its design volume (expected " << 100.0 * kMinStaticGasFraction << " to "
         << 100.0 / kMinStaticGasFraction
         << " %: this gas charge cannot carry the load near design height; is static_pressure absolute, in Pa?)";
      fail(os.str());
    }
  }
  eq_.q.assign(q.data(), q.data() + nq_);
  eq_.deflection.assign(z.data(), z.data() + ns);
  eq_.load.assign(ws.force.data(), ws.force.data() + ns);
  eq_.gas_volume.assign(ws.gas_volume.data(), ws.gas_volume.data() + ws.gas_volume.size());
  eq_.gas_pressure.assign(ws.gas_pressure.data(), ws.gas_pressure.data() + ws.gas_pressure.size());
  const StationVector ft = -tyre_k_.cwiseProduct(tyre_g_ * q);
  eq_.tyre_load.assign(ft.data(), ft.data() + ns);
  for (int i = 0; i < ns; ++i)
    if (p.tyre_lift_off && !(ft[i] > 0.0)) {  // a tyre that can only push must carry the vehicle at rest
      std::ostringstream os;
      os << "the " << station_name(i) << " tyre carries " << ft[i] << " N at rest (a tyre can only push: > 0)";
      fail(os.str());
    }
  tyre_static_ = ft;
  contact_width_ = p.tyre_contact_smoothing * ft;
  eq_.p1.resize(ns);
  eq_.p2.resize(ns);
  eq_.p3.resize(ns);
  for (int s = 0; s < ns; ++s) {
    eq_.p1[s] = network_.chamber_pressure(ws, s, ChamberKind::kRod);
    eq_.p2[s] = network_.chamber_pressure(ws, s, ChamberKind::kHead);
    eq_.p3[s] = ws.gas_pressure[network_.strut_circuit(s)];
  }
  eq_.iterations = it;
  static_force_ = ws.force;
}

StrutState VehicleModel::strut_state(const std::vector<double>& z, const std::vector<double>& zd) const {
  const int ns = num_stations();
  if (static_cast<int>(z.size()) != ns || static_cast<int>(zd.size()) != ns)
    throw std::invalid_argument("strut_state: z and zd need " + std::to_string(ns) + " values each (one per station)");
  auto ws = network_.make_workspace();
  if (!network_.evaluate(z.data(), zd.data(), ws, true)) {
    std::ostringstream os;
    os << "strut_state: at deflection (";
    for (int s = 0; s < ns; ++s) os << (s ? ", " : "") << z[s];
    os << ") m the gas volume of circuit " << ws.collapsed_circuit << " is " << ws.gas_volume[ws.collapsed_circuit]
       << " m^3 (must be > 0)";
    throw std::domain_error(os.str());
  }
  StrutState st;
  st.dforce_dz = ws.dforce_dz;
  st.dforce_dzd = ws.dforce_dzd;
  for (auto* v : {&st.force, &st.p1, &st.p2, &st.p3, &st.gas_volume, &st.orifice_flow, &st.damper_pressure,
                  &st.damper_area})
    v->assign(ns, 0.0);
  st.damper_stage.assign(ns, 1);
  for (int s = 0; s < ns; ++s) {
    st.force[s] = ws.force[s];
    st.p1[s] = network_.chamber_pressure(ws, s, ChamberKind::kRod);
    st.p2[s] = network_.chamber_pressure(ws, s, ChamberKind::kHead);
    const int c = network_.strut_circuit(s);
    st.p3[s] = ws.gas_pressure[c];
    st.gas_volume[s] = ws.gas_volume[c];
    const int d = network_.strut_damper_node(s);
    if (d >= 0) {
      st.orifice_flow[s] = ws.node_flow[d];
      const DamperState ds = network_.damper_state(ws, d);
      st.damper_pressure[s] = ds.pressure_drop;
      st.damper_area[s] = ds.area;
      st.damper_stage[s] = ds.stage;
    }
  }
  return st;
}

void VehicleModel::strut_motion(const double* y, Workspace& ws) const {
  with_axles(num_axles(), [&](auto n) { strut_motion_n<decltype(n)::value>(y, ws); });
}

template <int NA>
void VehicleModel::strut_motion_n(const double* y, Workspace& ws) const {
  using L = Layout<NA>;
  for (int s = 0; s < L::ns; ++s) {
    double z = 0.0, zd = 0.0;
    for (int j = 0; j < L::nq; ++j) {
      if (!L::moves_strut(s, j)) continue;
      z += j_[s][j] * y[j];           // eq (2.16)
      zd += j_[s][j] * y[L::nq + j];  // eq (2.10)
    }
    ws.z[s] = eq_.deflection[s] + z;
    ws.zd[s] = zd;
  }
}

void VehicleModel::tyre_forces(const Excitation& ex, double t, const double* y, double* ft, double* slope,
                               double* contact, double* damping_slope) const {
  with_axles(num_axles(),
             [&](auto n) { tyre_forces_n<decltype(n)::value>(ex, t, y, ft, slope, contact, damping_slope); });
}

void VehicleModel::switching_functions(const Excitation& ex, Workspace& ws, double t, const double* y,
                                       double* g) const {
  strut_motion(y, ws);
  double ft[kMaxStations], contact[kMaxStations];
  tyre_forces(ex, t, y, ft, nullptr, contact);
  for (int s = 0; s < num_stations(); ++s) {
    const StrutParams& sp = params_.struts[s];
    const double dz = ws.z[s] - eq_.deflection[s];
    const double bump = -dz - sp.bump_travel, reb = dz - sp.rebound_travel;
    const double reach = bump > 0.0 ? bump : std::max(bump, reb), rate = bump > 0.0 ? -ws.zd[s] : ws.zd[s];
    const double k = sp.stop_stiffness > 0.0 ? sp.stop_stiffness : 1.0;
    g[kSwitchesPerStation * s] = contact[s];
    g[kSwitchesPerStation * s + 1] =
        reach > 0.0 ? ((sp.stop_stiffness + sp.stop_cubic_stiffness * reach * reach) * reach + sp.stop_damping * rate) / k
                    : reach;
  }
}

template <int NA>
void VehicleModel::tyre_forces_n(const Excitation& ex, double t, const double* y, double* ft, double* slope,
                                 double* contact, double* damping_slope) const {
  using L = Layout<NA>;
  for (int a = 0; a < NA; ++a) {
    PerSide xt, xtd;
    ex.axle_road(a, t, xt, xtd);
    for (int side = 0; side < 2; ++side) {
      const int s = 2 * a + side;
      double x = 0.0, xd = 0.0;
      for (int j = 0; j < L::nq; ++j) {
        if (!L::moves_tyre(s, j)) continue;
        x += g_[s][j] * y[j];
        xd += g_[s][j] * y[L::nq + j];
      }
      const double spring = tyre_k_[s] * (xt[side] - x), damper = tyre_c_[s] * (xtd[side] - xd);
      const double lin = spring + damper;  // eqs (2.3), (2.4)
      // The contact law (docs/model.md). The tyre touches where its spring force
      // F_s = F_0 + k (x_t - x) is positive: gated by it, the damper force adds, and the sum
      // F = phi(F_s) + gate(F_s) c (xd_t - xd) is rounded by phi again so that the tyre never
      // pulls. phi is F itself at or above the width w, nothing at or below 0, and the cubic
      // F^2 (2w - F) / w^2 between (C1, never above F); the gate is 1 at or above w, 0 at or
      // below 0 and the smoothstep between. In full contact (F_s >= w and F >= w) this is
      // the linear tyre, bit for bit (rest and every thesis run); a wheel above the road
      // carries nothing however fast it closes on it.
      const double f_static = tyre_static_[s], w = contact_width_[s];
      const double fs = f_static + spring, f = f_static + lin;
      double dk = 1.0, dc = 1.0;  // d ft / d spring, d ft / d damper
      if (!params_.tyre_lift_off || (fs >= w && f >= w)) {
        ft[s] = lin;
        if (contact) contact[s] = params_.tyre_lift_off ? std::min(fs, f) : f;
      } else {
        double ps = fs, dps = 1.0, gate = 1.0, dgate = 0.0;
        if (fs <= 0.0) {
          ps = dps = gate = 0.0;
        } else if (fs < w) {
          const double r = fs / w;
          ps = fs * fs * (2.0 * w - fs) / (w * w);
          dps = fs * (4.0 * w - 3.0 * fs) / (w * w);
          gate = r * r * (3.0 - 2.0 * r);
          dgate = 6.0 * r * (1.0 - r) / w;
        }
        const double raw = fs >= w ? f : ps + gate * damper;
        double pr = raw, dpr = 1.0;
        if (raw <= 0.0) {
          pr = dpr = 0.0;
        } else if (raw < w) {
          pr = raw * raw * (2.0 * w - raw) / (w * w);
          dpr = raw * (4.0 * w - 3.0 * raw) / (w * w);
        }
        ft[s] = pr - f_static;
        dk = dpr * (dps + dgate * damper);
        dc = dpr * gate;
        if (contact) contact[s] = std::min(fs, raw);
      }
      if (slope) slope[s] = dk;
      if (damping_slope) damping_slope[s] = dc;
    }
  }
}

void VehicleModel::end_stops(Workspace& ws) const {
  with_axles(num_axles(), [&](auto n) { end_stops_n<decltype(n)::value>(ws); });
}

template <int NA>
void VehicleModel::end_stops_n(Workspace& ws) const {
  for (int s = 0; s < Layout<NA>::ns; ++s) {
    // The stop's compression d beyond the travel from the static position, and its rate:
    // the bump stop's when compressed (d = -dz - travel), the rebound stop's when extended.
    const StrutParams& sp = params_.struts[s];
    const double dz = ws.z[s] - eq_.deflection[s];
    const double bump = -dz - sp.bump_travel, rebound = dz - sp.rebound_travel;
    const double d = bump > 0.0 ? bump : rebound, rate = bump > 0.0 ? -ws.zd[s] : ws.zd[s];
    const double sign = bump > 0.0 ? 1.0 : -1.0;  // the bump stop extends the strut, the rebound stop compresses it
    ws.stop[s] = ws.stop_k[s] = ws.stop_c[s] = 0.0;
    if (!(d > 0.0)) continue;
    // F = k d + k3 d^3 + c d' (the elastomer), never pulling: a stop leaving faster than its
    // rubber recovers lets go.
    const double f = (sp.stop_stiffness + sp.stop_cubic_stiffness * d * d) * d + sp.stop_damping * rate;
    if (!(f > 0.0)) continue;
    ws.stop[s] = sign * f;
    ws.stop_k[s] = -(sp.stop_stiffness + 3.0 * sp.stop_cubic_stiffness * d * d);  // d(sign f)/dz: dd/dz = -sign
    ws.stop_c[s] = -sp.stop_damping;
  }
}

template <int NA>
void VehicleModel::accelerations_n(const Excitation& ex, double t, const double* y, const double* strut_force,
                                   Workspace& ws, double* qdd) const {
  using L = Layout<NA>;
  const VehicleModelParams& p = params_;
  // Generalised strut forces, increments over the static force (eqs 2.19, 2.53), and the
  // tyre force increments: about equilibrium the preloads and weights cancel.
  double f[L::ns];
  double* ft = ws.tyre;
  for (int s = 0; s < L::ns; ++s) f[s] = units_[s] * (strut_force[s] - static_force_[s] + ws.stop[s]);
  tyre_forces_n<NA>(ex, t, y, ft, nullptr);
  double gen[L::nq];
  for (int j = 0; j < L::nq; ++j) {
    double struts = 0.0, tyres = 0.0;
    for (int s = 0; s < L::ns; ++s) {
      if (L::moves_strut(s, j)) struts += j_[s][j] * f[s];
      if (L::moves_tyre(s, j)) tyres += g_[s][j] * ft[s];
    }
    gen[j] = struts + tyres;
  }
  // eqs (4.1)-(4.3): T = m h (a_y + g theta); braking (a_x < 0) throws the body forward
  // above the pitch axis: the nose dips (phi < 0).
  if (ex.lateral) gen[L::roll] += p.body_mass * p.roll_centre_height * ex.lateral->evaluate(t);
  if constexpr (L::pitch >= 0)
    if (ex.longitudinal) gen[L::pitch] += p.body_mass * p.pitch_centre_height * ex.longitudinal->evaluate(t);
  bar_and_gravity_n<NA>(y, true, gen);
  for (int j = 0; j < L::nq; ++j) qdd[j] = gen[j] / mass_[j];
}

int VehicleModel::derivatives(const Excitation& ex, Workspace& ws, double t, const double* y, double* ydot) const {
  return with_axles(num_axles(), [&](auto n) { return derivatives_n<decltype(n)::value>(ex, ws, t, y, ydot); });
}

// The right-hand side at a compile-time number of axles: one dispatch a call, the
// kinematics, end stops and accelerations inlined at their fixed sizes.
template <int NA>
int VehicleModel::derivatives_n(const Excitation& ex, Workspace& ws, double t, const double* y, double* ydot) const {
  using L = Layout<NA>;
  strut_motion_n<NA>(y, ws);
  end_stops_n<NA>(ws);
  constexpr int nm = 2 * L::nq;
  const double* force;
  if (ws.fidelity == Fidelity::kCompressible) {
    const CompressibleNetwork& net = *compressible_;
    if (!net.evaluate(ws.z, ws.zd, y + nm, ws.comp, false)) return 1;
    force = ws.comp.force.data();
    for (int i = 0; i < net.num_states(); ++i) ydot[nm + i] = ws.comp.hdot[i];
  } else {
    const int nl = levelling_states();
    if (!network_.evaluate(ws.z, ws.zd, ws.hyd, false, nl ? y + nm : nullptr)) return 1;
    force = ws.hyd.force.data();
    for (int c = 0; c < nl; ++c) {  // the levelling valve of circuit c watches its chamber II's strut
      const int s = params_.netlist.circuits[c].nodes.front().chamber.strut;
      ydot[nm + c] = -params_.struts[s].head_area * ws.z[s] / params_.levelling_time_constant;
    }
  }
  for (int i = 0; i < L::nq; ++i) ydot[i] = y[L::nq + i];
  accelerations_n<NA>(ex, t, y, force, ws, ydot + L::nq);
  return 0;
}

int VehicleModel::jacobian(const Excitation& ex, Workspace& ws, double t, const double* y, double* jac) const {
  if (levelling_states() > 0) return -1;
  strut_motion(y, ws);
  end_stops(ws);
  const int nm = mechanical_states(), n = state_size(ws.fidelity), nh = n - nm;
  double ft[kMaxStations], slope[kMaxStations], damping_slope[kMaxStations];
  tyre_forces(ex, t, y, ft, slope, nullptr, damping_slope);
  QMatrix kq(nq_, nq_), cq(nq_, nq_);
  body_jacobian(true, kq, cq, slope, damping_slope);
  StationVector ks(num_stations()), cs(num_stations());  // the end stops, all units of a station
  for (int s = 0; s < num_stations(); ++s) {
    ks[s] = units_[s] * ws.stop_k[s];
    cs[s] = units_[s] * ws.stop_c[s];
  }
  kq.noalias() += strut_j_.transpose() * ks.asDiagonal() * strut_j_;
  cq.noalias() += strut_j_.transpose() * cs.asDiagonal() * strut_j_;
  Eigen::Map<Eigen::MatrixXd> j(jac, n, n);
  j.setZero();
  j.block(0, nq_, nq_, nq_).setIdentity();
  if (ws.fidelity == Fidelity::kCompressible) {
    // The struts act only through their chamber pressures (no stiffness of their own at fixed h).
    const CompressibleNetwork& net = *compressible_;
    if (!net.evaluate(ws.z, ws.zd, y + nm, ws.comp, true)) return 1;
    j.block(nq_, nm, nq_, nh).noalias() = strut_j_.transpose() * units_.asDiagonal() * net.force_gradient();
    // Hydraulics: through the strut deflections z = z_eq + J q and velocities J qd.
    j.block(nm, 0, nh, nq_).noalias() = ws.comp.dh_dz * strut_j_;
    j.block(nm, nq_, nh, nq_).noalias() = ws.comp.dh_dzd * strut_j_;
    j.block(nm, nm, nh, nh) = ws.comp.dh_dh;
  } else {
    if (!network_.evaluate(ws.z, ws.zd, ws.hyd, true)) return 1;
    const StationMatrix kz = ws.hyd.dforce_dz, cz = ws.hyd.dforce_dzd;
    kq.noalias() += strut_j_.transpose() * units_.asDiagonal() * kz * strut_j_;
    cq.noalias() += strut_j_.transpose() * units_.asDiagonal() * cz * strut_j_;
  }
  for (int i = 0; i < nq_; ++i) {
    j.block(nq_ + i, 0, 1, nq_) = kq.row(i) / mass_[i];
    j.block(nq_ + i, nq_, 1, nq_) = cq.row(i) / mass_[i];
    if (nh > 0) j.block(nq_ + i, nm, 1, nh) /= mass_[i];
  }
  return 0;
}

Linearization VehicleModel::linearize(bool gravity_moments) const {
  const int ns = num_stations();
  auto ws = make_workspace();
  std::vector<double> y(mechanical_states(), 0.0);
  strut_motion(y.data(), ws);
  network_.evaluate(ws.z, ws.zd, ws.hyd, true);
  QMatrix kq(nq_, nq_), cq(nq_, nq_);
  body_jacobian(gravity_moments, kq, cq);
  const StationMatrix kz = ws.hyd.dforce_dz, cz = ws.hyd.dforce_dzd;
  kq.noalias() += strut_j_.transpose() * units_.asDiagonal() * kz * strut_j_;
  cq.noalias() += strut_j_.transpose() * units_.asDiagonal() * cz * strut_j_;
  Linearization lin;
  lin.mass = Eigen::MatrixXd(mass_.asDiagonal());
  lin.stiffness = -kq;
  lin.damping = -cq;
  lin.road_displacement = tyre_g_.transpose() * tyre_k_.asDiagonal();
  lin.road_rate = tyre_g_.transpose() * tyre_c_.asDiagonal();
  lin.lateral = Eigen::VectorXd::Zero(nq_);
  lin.lateral[body_roll()] = params_.body_mass * params_.roll_centre_height;
  (void)ns;
  return lin;
}

}  // namespace hydrolink
