// hydrolink._core: the compiled engine. Thin: every computation lives in cpp/src.
#include "registrars.hpp"

PYBIND11_MODULE(_core, m) {
  m.doc() = "hydrolink's C++ core: roll-plane and full-vehicle hydro-pneumatic suspension models and CVODE integrator";
  register_model(m);
  register_excitation(m);
  register_simulate(m);
  register_full_vehicle(m);
}
