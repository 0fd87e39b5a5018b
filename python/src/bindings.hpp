#pragma once
// The parts of the module soaring._soaring (docs/python.md), one binding
// file each, called in this order by module.cpp: later parts use the types
// of earlier ones (as default arguments, for instance).

#include <pybind11/pybind11.h>

namespace soaring::python {

void bind_wind(pybind11::module_& m);      // wind.cpp: Scales, WindParams, FourierWind
void bind_dynamics(pybind11::module_& m);  // dynamics.cpp: Glider, Sailplane, planner and flight parameters
void bind_kernels(pybind11::module_& m);   // kernels.cpp: kernels, tables, the Gaussian process
void bind_flight(pybind11::module_& m);    // flight.cpp: Flight
void bind_env(pybind11::module_& m);       // env.cpp: EnvCore
void bind_study(pybind11::module_& m);     // study.cpp: the study program

}  // namespace soaring::python
