// The bounds of the model's range that a run's validity findings test against: hl.simulate's
// (python/hydrolink/validity.py reads these numbers through the bindings) and the FMU's
// (fmi/instance.cpp). One home for the numbers; each detector's message is its caller's.
#pragma once

#include <cmath>

namespace hydrolink {

// rad. The equations take sin x = x and cos x = 1 for every roll and pitch angle (eqs 2.1-2.4,
// 2.26-2.33); cos x departs from 1 by 1 % at arccos(0.99) = 0.1415 rad (8.1 deg), sin x / x
// from 1 by 1 % only at 0.245 rad: the tighter of the two is the bound.
inline const double kSmallAngleBound = std::acos(0.99);

// -, the transition Reynolds number of the thesis' laminar pipe law (eq 2.38; Sec. 3.7: "the
// maximum Reynolds number in the pipes is much smaller than the transition number (R_e = 2200)").
constexpr double kLaminarReynolds = 2200.0;

// m/s, the strut velocities the multi-stage damper's characteristic is given for (Sec. 5.2,
// Figs 5.1-5.6 against strut velocity 0-0.5 m/s, as Figs 3.7, 3.8): beyond it the fully open
// valve is extrapolated. As a flow: the roll mode's (A_1 + A_2) x 0.5 m/s per strut.
constexpr double kDamperVelocityRange = 0.5;

}  // namespace hydrolink
