// The physical bound of every FMU input: |value| above it is refused (kError naming the
// variable), as a non-finite value is. The one C++ home of these numbers. They are the
// "usual range" upper ends of python/hydrolink/plausibility.py's RANGES (hl.excitation's
// inputs), widened 10x: a value there is not a study outside the usual range but a wrong
// unit or a corrupt signal (1e300 m of road), which the solver cannot integrate.
// tests/python/test_fmi.py::test_input_bounds_come_from_the_plausibility_table checks that
// they still equal 10x the table's values.
#pragma once

namespace hydrolink::fmi {

constexpr double kInputBoundWidening = 10.0;
// plausibility.py: Range(_X, "height", 0.0, 1.0, "m", ...): road obstacles up to a 1 m drop.
constexpr double kRoadHeightBound = kInputBoundWidening * 1.0;  // m, road.<station>
// plausibility.py: Range(_X, "rate (road)", 0.0, 500.0, "m/s", ...): a kerb step 1 ms apart.
constexpr double kRoadRateBound = kInputBoundWidening * 500.0;  // m/s, road_rate.<station>
// plausibility.py: Range(_X, "amplitude (acceleration)", 0.0, 15.0, "m/s^2", ...): 1.5 g.
constexpr double kAccelerationBound = kInputBoundWidening * 15.0;  // m/s^2, lateral, longitudinal

}  // namespace hydrolink::fmi
