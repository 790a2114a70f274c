// The root of an increasing function on a bracket by safeguarded Newton ("rtsafe", Press et
// al., Numerical Recipes, Sec. 9.4): a Newton step is taken only when it stays in the
// bracket and shrinks faster than bisection would, else the bracket is bisected; the
// bracket shrinks with every evaluation. Plain Newton ping-pongs between the slopes of a
// valve's corners (multistage_damper.cpp) and a table's knots (table_damper.cpp), which both
// solve their valve law with this.
#pragma once

#include <algorithm>
#include <cmath>

namespace hydrolink {

// g_and_dg(x, g, dg) gives g(x) and g'(x); g(x0) <= 0 <= g(x1), x in [x0, x1] the first
// guess. Stops when a step is below 4e-16 max(1, |x|), g = 0 or after max_iterations.
template <class F>
double safeguarded_newton(F&& g_and_dg, double x0, double x1, double x, int max_iterations) {
  double dx_old = x1 - x0, dx = dx_old, g, dg;
  g_and_dg(x, g, dg);
  for (int it = 0; it < max_iterations; ++it) {
    if (((x - x1) * dg - g) * ((x - x0) * dg - g) > 0.0 || std::fabs(2.0 * g) > std::fabs(dx_old * dg)) {
      dx_old = dx;
      dx = 0.5 * (x1 - x0);
      x = x0 + dx;
    } else {
      dx_old = dx;
      dx = g / dg;
      x -= dx;
    }
    if (std::fabs(dx) <= 4e-16 * std::max(1.0, std::fabs(x))) break;
    g_and_dg(x, g, dg);
    if (g == 0.0) break;
    if (g < 0.0) x0 = x;
    else x1 = x;
  }
  return x;
}

}  // namespace hydrolink
