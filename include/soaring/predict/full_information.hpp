#pragma once
// Full-information predictor (docs/full_information.md): the glider knows the
// whole current field w(., t0) and predicts w(x, t0 + s) for leads
// 0 <= s <= H.
//
// The parts (soaring/predict/full_information/):
//   params.hpp        ScalarDecay, ModeDecay, SpatialLookup, LatticeFft,
//                     FullInformationParams and the ModalWindField concept;
//   node_lattice.hpp  the lattice path's storage: the field on the FFT
//                     lattice at the time nodes, and its interpolation;
//   predictor.hpp     FullInformation<Field, Decay> and its Slice.
// Include this header (not the parts) to get all of them.

#include "soaring/predict/full_information/node_lattice.hpp"
#include "soaring/predict/full_information/params.hpp"
#include "soaring/predict/full_information/predictor.hpp"
