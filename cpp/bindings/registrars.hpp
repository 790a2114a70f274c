// One registrar per area; module.cpp only calls them (boost-histogram's layout).
#pragma once

#include <pybind11/pybind11.h>

void register_model(pybind11::module_& m);
void register_excitation(pybind11::module_& m);
void register_simulate(pybind11::module_& m);
void register_full_vehicle(pybind11::module_& m);
