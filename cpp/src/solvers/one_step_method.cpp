#include "hydrolink/solvers/one_step_method.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

namespace hydrolink {

namespace {
constexpr double kShrinkOnRhsFailure = 0.25;  // as CVODE after a recoverable RHS failure
constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kInf = std::numeric_limits<double>::infinity();
// s per s of |t|: the grid's round-off for kinks and output times (grid_run.cpp).
constexpr double kRoundOffStep = 1e-12;

std::string with_cause(const std::string& what, const std::string& cause) {
  return cause.empty() ? what : what + ": " + cause;
}
std::string seconds(const char* what, double v) {
  std::ostringstream os;
  os.precision(6);
  os << what << v << " s";
  return os.str();
}
}  // namespace

OneStepMethod::OneStepMethod(OdeSystem& system, const SolverOptions& options, double t0, const double* y0,
                             const char* flag_prefix)
    : sys_(system),
      n_(system.size()),
      rtol_(options.rtol),
      max_step_(options.max_step),
      max_steps_(options.max_steps),
      atol_(Eigen::VectorXd::Constant(n_, options.atol)),
      t_(t0),
      t_old_(t0),
      y_(Eigen::Map<const Eigen::VectorXd>(y0, n_)),
      prefix_(flag_prefix) {
  options.validate();
  std::vector<double> scale(n_, 1.0);
  system.tolerance_scales(scale.data());
  for (int i = 0; i < n_; ++i) atol_[i] *= scale[i];
}

int OneStepMethod::call_rhs(double t, const double* y, double* ydot) {
  ++stats_.rhs_evals;
  try {
    return sys_.rhs(t, y, ydot);
  } catch (...) {
    pending_ = std::current_exception();
    return -1;
  }
}

void OneStepMethod::fail(const char* what, const std::string& message) {
  std::exception_ptr p = pending_;
  pending_ = nullptr;
  detail::throw_run_failure(std::string(prefix_) + "_" + what, t_, y_.data(), n_, p, "", message);
}

void OneStepMethod::fail_rhs(const std::string& what) { fail("RHS_FAIL", with_cause(what, sys_.failure_cause())); }

double OneStepMethod::start_time() const { return from_right_ ? std::nextafter(t_, kInf) : t_; }

double OneStepMethod::starting_step(const double* f, double* f_norm) const {
  double d0 = 0.0, d1 = 0.0;
  for (int i = 0; i < n_; ++i) {
    const double sk = atol_[i] + rtol_ * std::fabs(y_[i]);
    d0 += (y_[i] / sk) * (y_[i] / sk);
    d1 += (f[i] / sk) * (f[i] / sk);
  }
  d0 = std::sqrt(d0 / n_);
  d1 = std::sqrt(d1 / n_);
  if (f_norm) *f_norm = d1;
  return (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
}

double OneStepMethod::explicit_starting_step(double tstop, const double* f, double* y_scratch, double* f_scratch,
                                             int order) {
  // Sec. II.4, "starting step size": from the sizes of y0, f0 and an estimate of y''.
  double d1 = 0.0;  // |f0| in the weighted RMS norm
  double h0 = starting_step(f, &d1);
  if (max_step_ > 0.0) h0 = std::min(h0, max_step_);
  h0 = std::min(h0, tstop - t_);  // never evaluate beyond a kink
  for (int i = 0; i < n_; ++i) y_scratch[i] = y_[i] + h0 * f[i];
  const int r = call_rhs(t_ + h0, y_scratch, f_scratch);
  if (r < 0) fail_rhs("the right-hand side failed choosing the first step");
  if (r > 0) return h0;  // a small first step; the step loop shrinks it further if it must
  double d2 = 0.0;
  for (int i = 0; i < n_; ++i) {
    const double sk = atol_[i] + rtol_ * std::fabs(y_[i]);
    d2 += ((f_scratch[i] - f[i]) / sk) * ((f_scratch[i] - f[i]) / sk);
  }
  d2 = std::sqrt(d2 / n_) / h0;
  const double dmax = std::max(d1, d2);
  const double h1 = dmax <= 1e-15 ? std::max(1e-6, 1e-3 * h0) : std::pow(0.01 / dmax, 1.0 / order);
  double h = std::min(100.0 * h0, h1);
  if (max_step_ > 0.0) h = std::min(h, max_step_);
  return h;
}

void OneStepMethod::explicit_step_start(double tstop, double* f, bool& have_f, double* y_scratch, double* f_scratch,
                                        double* ewt) {
  if (!have_f) {
    // After a restart at a kink, f from the side the steps go on: one ulp after it.
    const int r = call_rhs(start_time(), y_.data(), f);
    // A failure at the current state cannot be cured by a smaller step.
    if (r != 0) fail_rhs("the right-hand side failed at the current state");
    have_f = true;
    from_right_ = false;
  }
  if (h_ == 0.0) h_ = explicit_starting_step(tstop, f, y_scratch, f_scratch, 5);
  for (int i = 0; i < n_; ++i) ewt[i] = 1.0 / (rtol_ * std::fabs(y_[i]) + atol_[i]);
}

bool OneStepMethod::pi_step_control(double err, double h, double& facold, double& h_next) {
  // DOPRI5's defaults: safety factor, step ratio bounds 0.2..10, the PI controller's beta and
  // the error exponent 1/5 - 0.75 beta of the stabilised control.
  constexpr double kSafe = 0.9, kFacMin = 0.2, kFacMax = 10.0, kBeta = 0.04, kExpo = 0.2 - 0.75 * kBeta;
  if (!std::isfinite(err)) {  // an overflowing trial state: shrink as far as one rejection may
    reject(kFacMin * h);
    return false;
  }
  const double fac11 = std::pow(err, kExpo);
  if (err > 1.0) {
    reject(h / std::min(1.0 / kFacMin, fac11 / kSafe));
    return false;
  }
  // Accepted. The PI controller (stabilised control): the previous error enters with beta.
  double fac = fac11 / std::pow(facold, kBeta);
  fac = std::max(1.0 / kFacMax, std::min(1.0 / kFacMin, fac / kSafe));
  h_next = h / fac;
  if (rejected_) h_next = std::min(h_next, h);  // no growth right after a rejection
  facold = std::max(err, 1e-4);
  return true;
}

OneStepMethod::Span OneStepMethod::next_span(double tstop, const std::string& rhs_cause) {
  // Hairer's test: a step this small no longer changes t.
  if (0.1 * h_ <= kEps * std::fabs(t_) || !(h_ > 0.0)) {
    if (!rhs_cause.empty())
      fail("RHS_FAIL", with_cause(seconds("the right-hand side failed at every step tried down to h = ", h_),
                                  rhs_cause));
    fail("STEP_TOO_SMALL", seconds("the error test failed at every step tried down to h = ", h_));
  }
  Span s{h_, 0.0, 0.0};
  if (max_step_ > 0.0) s.h = std::min(s.h, max_step_);
  const bool clipped = t_ + s.h >= tstop;
  if (clipped) s.h = tstop - t_;
  s.t_new = clipped ? tstop : t_ + s.h;
  // A step that ends on a stop (a kink of the inputs) sees them from its own side.
  s.t_end = clipped ? std::nextafter(tstop, -kInf) : s.t_new;
  return s;
}

void OneStepMethod::reject(double h_next) {
  ++stats_.error_test_failures;
  rejected_ = true;
  h_ = h_next;
}

void OneStepMethod::reject_rhs_failure(double h, std::string& rhs_cause) {
  rhs_cause = sys_.failure_cause();
  if (rhs_cause.empty()) rhs_cause = "it returned a recoverable failure";
  reject(kShrinkOnRhsFailure * h);
}

void OneStepMethod::accept(double t_new, double h_next) {
  have_dense_ = true;
  rejected_ = false;
  from_right_ = false;
  t_old_ = t_;
  t_ = t_new;
  h_ = max_step_ > 0.0 ? std::min(h_next, max_step_) : h_next;
  ++stats_.steps;
}

bool OneStepMethod::advance(double tout, double tstop, double* y, double& t_reached) {
  const bool has_stop = std::isfinite(tstop);
  const double target = has_stop ? std::min(tout, tstop) : tout;
  if (!(target >= t_) && !(have_dense_ && target >= t_old_)) {
    std::ostringstream os;
    os.precision(17);
    os << "output time " << target << " s is behind the last step (from " << t_old_ << " s)";
    fail("ILL_INPUT", os.str());
  }
  long taken = 0;
  while (t_ < target) {
    if (taken >= max_steps_) {
      std::ostringstream os;
      os.precision(10);
      os << "max_steps = " << max_steps_ << " steps taken on the way to t = " << target << " s";
      fail("TOO_MUCH_WORK", os.str());
    }
    step(has_stop ? tstop : kInf);
    ++taken;
  }
  if (target == t_) std::copy(y_.data(), y_.data() + n_, y);
  else interpolate(target, y);
  t_reached = target;
  return has_stop && target >= tstop;
}

void OneStepMethod::reinit(double t, const double* y) {
  t_ = t;
  t_old_ = t;
  y_ = Eigen::Map<const Eigen::VectorXd>(y, n_);
  from_right_ = true;
  have_dense_ = false;
  rejected_ = false;
  // A step to try of round-off size is the leftover of a step clipped to within round-off of
  // this stop (a kink the grid moved onto a nearby output time: a step of one ulp, whose
  // proposal can grow only tenfold); kept, the next step would fail Hairer's test
  // (<prefix>_STEP_TOO_SMALL: tsit5 on the full vehicle at the rear axle's kink, t = 0.7 s).
  // Choose the starting step afresh instead; any other step to try is kept (the results of
  // every run not near this edge stay bit for bit those of before).
  if (h_ < kRoundOffStep * std::max(1.0, std::fabs(t))) h_ = 0.0;
  restart();
  ++stats_.restarts;
}

}  // namespace hydrolink
