// A run that could not finish: the solver failed, or the model left its domain (a gas
// volume driven to zero). Carries the time reached, the solver flag and the last good state.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace hydrolink {

class SimulationError : public std::runtime_error {
 public:
  SimulationError(const std::string& message, double t, std::string flag, std::vector<double> state)
      : std::runtime_error(message), t_(t), flag_(std::move(flag)), state_(std::move(state)) {}
  double t() const { return t_; }                          // s, time the solver reached
  const std::string& flag() const { return flag_; }        // e.g. "CV_TOO_MUCH_WORK"
  const std::vector<double>& state() const { return state_; }  // last good y at t()

 private:
  double t_;
  std::string flag_;
  std::vector<double> state_;
};

}  // namespace hydrolink
